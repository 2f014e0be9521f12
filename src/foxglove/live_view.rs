//! The live view of a running session: taps hand records and plant reports to an encoder
//! thread (never blocking: a full queue drops and counts), which turns them into the same
//! messages as `recording.mcap` and publishes them on a `hil::foxglove::LiveServer`. Measured
//! signals are aligned as in the recording, so the view runs the measurement lag behind
//! (the transport delay, 48 ms by default); `/vehicle/velocity` is `null` live (it is
//! filled from the vehicle after the session). Pacing is the session's: wall time in real
//! time, as fast as it runs in lockstep.

use std::collections::VecDeque;
use std::net::SocketAddr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{self, Receiver, SyncSender, TrySendError};
use std::sync::Arc;
use std::thread::JoinHandle;

use hil::foxglove::{ChannelSpec, LivePublisher, LiveServer, LiveSettings, LiveStats};
use plant::CycleReport;

use super::plant_messages::PlantMessages;
use super::record_messages::RecordMessages;
use super::sample::Sample;
use super::topics::{Topic, MESSAGE_ENCODING, SCHEMA_ENCODING};
use crate::run_folder::CycleRecord;

/// Where `--live` listens without an address: loopback, Foxglove's default port.
pub const LIVE_DEFAULT_ADDR: &str = "127.0.0.1:8765";

/// Records and reports queued for the encoder before new ones are dropped (≈ 50 s of cycles).
const TAP_QUEUE: usize = 4096;

// Records go by value (Copy): boxing them would allocate on the controller's thread every
// cycle; a report's clone allocates anyway, so it goes boxed.
#[allow(clippy::large_enum_variant)]
enum Item {
    Record(CycleRecord),
    Report(Box<CycleReport>),
    End,
}

/// Hands a session's records and reports to the live view; cheap to clone, never blocks.
#[derive(Clone)]
pub struct LiveTap {
    tx: SyncSender<Item>,
    dropped: Arc<AtomicU64>,
}

impl LiveTap {
    fn send(&self, item: Item) {
        if let Err(TrySendError::Full(_)) = self.tx.try_send(item) {
            self.dropped.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// A controller record (measured signals as they arrived, not yet aligned).
    pub fn record(&self, r: &CycleRecord) {
        self.send(Item::Record(*r));
    }

    /// A plant report.
    pub fn report(&self, r: &CycleReport) {
        self.send(Item::Report(Box::new(r.clone())));
    }
}

/// What the live view did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LiveViewStats {
    /// The server's figures.
    pub server: LiveStats,
    /// Records and reports dropped before encoding (encoder queue full).
    pub dropped_taps: u64,
}

/// A running live view.
pub struct LiveView {
    server: LiveServer,
    tap: LiveTap,
    encoder: Option<JoinHandle<()>>,
}

/// The channel specs of `topics` (channel id = topic index + 1).
pub fn channel_specs(topics: &[Topic]) -> Vec<ChannelSpec> {
    topics
        .iter()
        .map(|t| {
            let d = t.def();
            ChannelSpec {
                id: channel_id(*t),
                topic: d.name.into(),
                encoding: MESSAGE_ENCODING.into(),
                schema_name: d.schema_name.into(),
                schema: d.schema.into(),
                schema_encoding: SCHEMA_ENCODING.into(),
            }
        })
        .collect()
}

/// The live channel id of a topic.
pub fn channel_id(t: Topic) -> u32 {
    t.0 as u32 + 1
}

impl LiveView {
    /// Starts serving `topics` at `listen`. Records go through `records` (aligned by
    /// `lag` cycles first), reports through `reports`; a side left `None` publishes nothing.
    pub fn start(
        listen: SocketAddr,
        topics: &[Topic],
        records: Option<RecordMessages>,
        reports: Option<PlantMessages>,
        lag: usize,
    ) -> anyhow::Result<LiveView> {
        let server = LiveServer::bind(
            LiveSettings {
                listen,
                ..LiveSettings::default()
            },
            channel_specs(topics),
        )
        .map_err(|e| anyhow::anyhow!("--live {listen}: cannot listen: {e}"))?;
        let (tx, rx) = mpsc::sync_channel(TAP_QUEUE);
        let publisher = server.publisher();
        let allowed: Vec<Topic> = topics.to_vec();
        let encoder = std::thread::Builder::new()
            .name("foxglove-encoder".into())
            .spawn(move || encode(rx, publisher, &allowed, records, reports, lag))?;
        Ok(LiveView {
            server,
            tap: LiveTap {
                tx,
                dropped: Arc::new(AtomicU64::new(0)),
            },
            encoder: Some(encoder),
        })
    }

    /// The bound address.
    pub fn local_addr(&self) -> SocketAddr {
        self.server.local_addr()
    }

    /// Subscriptions the connected viewers hold.
    pub fn subscriptions(&self) -> u64 {
        self.server.subscriptions()
    }

    /// A tap for the session's sinks.
    pub fn tap(&self) -> LiveTap {
        self.tap.clone()
    }

    /// Publishes what is queued (and the last, unaligned rows), then closes the connections.
    pub fn finish(mut self) -> LiveViewStats {
        let _ = self.tap.tx.send(Item::End);
        if let Some(e) = self.encoder.take() {
            let _ = e.join();
        }
        let dropped_taps = self.tap.dropped.load(Ordering::Relaxed);
        LiveViewStats {
            server: self.server.finish(),
            dropped_taps,
        }
    }
}

fn encode(
    rx: Receiver<Item>,
    publisher: LivePublisher,
    allowed: &[Topic],
    mut records: Option<RecordMessages>,
    mut reports: Option<PlantMessages>,
    lag: usize,
) {
    let mut window: VecDeque<CycleRecord> = VecDeque::with_capacity(lag + 1);
    let mut out: Vec<Sample> = Vec::new();
    let publish = |out: &mut Vec<Sample>| {
        for s in out.drain(..) {
            if allowed.contains(&s.topic) {
                publisher.publish(channel_id(s.topic), s.log_time_ns, s.payload);
            }
        }
    };
    let mut emit = |r: &CycleRecord, out: &mut Vec<Sample>| {
        if let Some(m) = records.as_mut() {
            m.push(r, out);
        }
    };
    while let Ok(item) = rx.recv() {
        match item {
            Item::Record(r) => {
                window.push_back(r);
                if window.len() > lag {
                    // Row k takes its measured signals from row k + lag (session::align_measurements).
                    let newest = *window.back().expect("not empty");
                    let mut k = window.pop_front().expect("longer than lag");
                    k.measured = newest.measured;
                    k.position_measured = newest.position_measured;
                    emit(&k, &mut out);
                }
            }
            Item::Report(r) => {
                if let Some(p) = reports.as_mut() {
                    p.push(&r, &mut out);
                }
            }
            Item::End => break,
        }
        publish(&mut out);
    }
    for mut k in window.drain(..) {
        k.measured = [f64::NAN; 6];
        k.position_measured = [f64::NAN; 8];
        emit(&k, &mut out);
    }
    publish(&mut out);
}
