//! A deterministic in-memory datagram network on a virtual clock.

use super::impairments::Impairments;
use super::seeded_rng::SeededRng;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};
use std::net::SocketAddr;
use std::time::Duration;

/// A datagram handed to its destination.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Delivery {
    /// Sender.
    pub from: SocketAddr,
    /// Destination.
    pub to: SocketAddr,
    /// Bytes (possibly corrupted).
    pub payload: Vec<u8>,
}

#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
struct InFlight {
    deliver_at: Duration,
    order: u64,
    from: SocketAddr,
    to: SocketAddr,
    payload: Vec<u8>,
}

/// What the network did, for test assertions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct NetworkStats {
    /// Datagrams offered.
    pub sent: u64,
    /// Dropped by loss or outage.
    pub lost: u64,
    /// Extra copies made.
    pub duplicated: u64,
    /// Given the extra reorder delay.
    pub reordered: u64,
    /// With a flipped bit.
    pub corrupted: u64,
    /// Handed to their destination.
    pub delivered: u64,
}

/// Datagrams in flight between addresses, impaired per direction, seeded.
pub struct VirtualNetwork {
    rng: SeededRng,
    links: HashMap<(SocketAddr, SocketAddr), Impairments>,
    queue: BinaryHeap<Reverse<InFlight>>,
    order: u64,
    stats: NetworkStats,
}

impl VirtualNetwork {
    /// An empty network; every link is perfect until [`Self::set_link`].
    pub fn new(seed: u64) -> Self {
        Self {
            rng: SeededRng::new(seed),
            links: HashMap::new(),
            queue: BinaryHeap::new(),
            order: 0,
            stats: NetworkStats::default(),
        }
    }

    /// Impair datagrams from `from` to `to`.
    pub fn set_link(&mut self, from: SocketAddr, to: SocketAddr, impairments: Impairments) {
        self.links.insert((from, to), impairments);
    }

    /// Counters.
    pub fn stats(&self) -> NetworkStats {
        self.stats
    }

    fn enqueue(
        &mut self,
        deliver_at: Duration,
        from: SocketAddr,
        to: SocketAddr,
        payload: Vec<u8>,
    ) {
        self.order += 1;
        self.queue.push(Reverse(InFlight {
            deliver_at,
            order: self.order,
            from,
            to,
            payload,
        }));
    }

    fn arrival(&mut self, now: Duration, imp: &Impairments) -> Duration {
        let t = now + self.delay(imp);
        match imp.receiver_stalls.iter().find(|&&(a, b)| t >= a && t < b) {
            Some(&(_, end)) => end,
            None => t,
        }
    }

    fn delay(&mut self, imp: &Impairments) -> Duration {
        let jitter_ns = imp.jitter.as_nanos() as u64;
        let mut d = imp.latency + Duration::from_nanos(self.rng.below(jitter_ns + 1));
        if self.rng.chance(imp.reorder) {
            self.stats.reordered += 1;
            d += imp.reorder_delay;
        }
        d
    }

    /// Send `payload` at `now`.
    pub fn send(&mut self, now: Duration, from: SocketAddr, to: SocketAddr, payload: &[u8]) {
        self.stats.sent += 1;
        let imp = self.links.get(&(from, to)).cloned().unwrap_or_default();
        if imp.outages.iter().any(|&(a, b)| now >= a && now < b) || self.rng.chance(imp.loss) {
            self.stats.lost += 1;
            return;
        }
        let mut bytes = payload.to_vec();
        if !bytes.is_empty() && self.rng.chance(imp.corruption) {
            let bit = self.rng.below(bytes.len() as u64 * 8) as usize;
            bytes[bit / 8] ^= 1 << (bit % 8);
            self.stats.corrupted += 1;
        }
        if self.rng.chance(imp.duplication) {
            self.stats.duplicated += 1;
            let at = self.arrival(now, &imp);
            self.enqueue(at, from, to, bytes.clone());
        }
        let at = self.arrival(now, &imp);
        self.enqueue(at, from, to, bytes);
    }

    /// Deliver `payload` exactly at `at`, unimpaired (for injecting foreign traffic).
    pub fn inject(&mut self, at: Duration, from: SocketAddr, to: SocketAddr, payload: &[u8]) {
        self.stats.sent += 1;
        self.enqueue(at, from, to, payload.to_vec());
    }

    /// When the next datagram arrives.
    pub fn next_delivery(&self) -> Option<Duration> {
        self.queue.peek().map(|Reverse(f)| f.deliver_at)
    }

    /// The next datagram due at or before `now`, in arrival order.
    pub fn pop_due(&mut self, now: Duration) -> Option<Delivery> {
        if self.next_delivery()? > now {
            return None;
        }
        let Reverse(f) = self.queue.pop()?;
        self.stats.delivered += 1;
        Some(Delivery {
            from: f.from,
            to: f.to,
            payload: f.payload,
        })
    }
}
