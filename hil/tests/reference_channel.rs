//! Reference sender and receiver machines over the virtual network: push with loss and
//! reordering, pull with retries, peer filtering.

use hil::reference::{
    ReceiverEvent, ReceiverSettings, Reference, ReferenceReceiver, ReferenceSender, SenderEvent,
};
use hil::sim::{Impairments, VirtualNetwork};
use std::net::SocketAddr;
use std::time::Duration;

const VEHICLE: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(std::net::Ipv4Addr::LOCALHOST), 7000);
const MPMCA: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(std::net::Ipv4Addr::LOCALHOST), 7001);
const OTHER: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(std::net::Ipv4Addr::LOCALHOST), 7002);

fn reference_at(t: f64) -> Reference {
    let mut r = Reference::with_capacity(409);
    r.time = t;
    r.dt = 0.012;
    r.prediction = vec![[t, 0.0, 9.81, 0.0, 0.0, 0.0]; 409];
    r
}

fn ms(v: u64) -> Duration {
    Duration::from_millis(v)
}

#[test]
fn push_with_loss_reordering_and_duplicates_keeps_the_newest_reference() {
    let mut net = VirtualNetwork::new(5);
    net.set_link(
        VEHICLE,
        MPMCA,
        Impairments {
            latency: ms(1),
            jitter: ms(2),
            loss: 0.05,
            duplication: 0.05,
            reorder: 0.05,
            reorder_delay: ms(10),
            corruption: 0.02,
            ..Impairments::default()
        },
    );
    let mut tx = ReferenceSender::new(MPMCA);
    let mut rx = ReferenceReceiver::new(ReceiverSettings::default());
    let mut newest_seen = 0;
    for k in 0..2000u64 {
        let now = ms(6 * k);
        tx.send(now, &reference_at(k as f64 * 0.006)).unwrap();
        let t = tx.poll_transmit().unwrap();
        net.send(now, VEHICLE, t.destination, t.payload);
        if k % 50 == 0 {
            net.inject(now, OTHER, MPMCA, b"garbage");
        }
        while let Some(d) = net.pop_due(now) {
            rx.handle_datagram(now, d.from, &d.payload);
        }
        while let Some(e) = rx.poll_event() {
            if let ReceiverEvent::NewReference { sequence, .. } = e {
                assert!(sequence > newest_seen, "sequence went backwards");
                newest_seen = sequence;
            }
        }
    }
    let s = rx.stats();
    let n = net.stats();
    // Every delivered datagram is accounted for exactly once.
    let counted = s.accepted + s.stale + s.foreign + rx.decode_errors().total();
    assert_eq!(counted, n.delivered);
    // 40 garbage datagrams; the first arrives before the session is bound, so it is decoded
    // (and rejected as too short) instead of being foreign.
    assert_eq!(s.foreign, 39);
    // Every corrupted datagram is rejected (CRC or magic); a corrupted one duplicated counts
    // twice.
    let rejected = rx.decode_errors().total() - 1;
    assert!(
        rejected >= n.corrupted && rejected <= 2 * n.corrupted,
        "{rejected} vs {}",
        n.corrupted
    );
    assert!(s.stale > 0 && s.accepted > 1700, "{s:?}");
    assert_eq!(rx.peer(), Some(VEHICLE));
}

#[test]
fn pull_is_retried_until_answered_and_covers_the_requested_time() {
    let mut tx = ReferenceSender::new(MPMCA);
    let mut rx = ReferenceReceiver::new(ReceiverSettings {
        peer: Some(VEHICLE),
        ..ReceiverSettings::default()
    });
    assert!(!rx.covers(0.0));
    rx.pull(ms(0), 0.036);
    let p = rx.poll_transmit().unwrap();
    assert_eq!(p.destination, VEHICLE);
    // This first pull is lost on the way: never delivered.
    assert_eq!(rx.poll_timeout(), Some(ms(50)));
    rx.handle_timeout(ms(50));
    let retry = rx.poll_transmit().unwrap().payload.to_vec();
    assert_eq!(rx.stats().pulls, 2);
    tx.handle_datagram(ms(51), MPMCA, &retry);
    assert_eq!(tx.poll_event(), Some(SenderEvent::Pull { time: 0.036 }));
    // A reference for an earlier time does not satisfy the pull; the exact time does.
    tx.send(ms(52), &reference_at(0.030)).unwrap();
    let early = tx.poll_transmit().unwrap().payload.to_vec();
    rx.handle_datagram(ms(53), VEHICLE, &early);
    assert!(rx.pull_pending() && !rx.covers(0.036));
    tx.send(ms(54), &reference_at(0.036)).unwrap();
    let exact = tx.poll_transmit().unwrap().payload.to_vec();
    rx.handle_datagram(ms(55), VEHICLE, &exact);
    assert!(!rx.pull_pending() && rx.covers(0.036));
    assert_eq!(rx.latest().unwrap().prediction[408][0], 0.036);
    // The same datagram again is stale; a pull replayed to the vehicle too.
    rx.handle_datagram(ms(56), VEHICLE, &exact);
    tx.handle_datagram(ms(56), MPMCA, &retry);
    assert_eq!(rx.stats().stale, 1);
    assert_eq!(tx.stats().stale_pulls, 1);
    // Silence for 100 ms → lost, once.
    rx.handle_timeout(ms(155));
    let events: Vec<_> = std::iter::from_fn(|| rx.poll_event()).collect();
    assert_eq!(events.last(), Some(&ReceiverEvent::ReferenceLost));
}
