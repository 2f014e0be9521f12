//! The RSI server and client machines driven by hand: session opening, peer filtering, IPOC
//! rules, hello retries, idle loss.

use hil::rsi::{
    ClientEvent, ClientSettings, Correction, PlantStatus, RobMessage, RobotState, RsiClient,
    RsiServer, SenMessage, SendStateError, ServerEvent, ServerSettings, SettingsError,
};
use std::net::SocketAddr;
use std::time::Duration;

const CLIENT: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(std::net::Ipv4Addr::LOCALHOST), 6001);
const OTHER: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(std::net::Ipv4Addr::LOCALHOST), 6002);
const PLANT: SocketAddr =
    SocketAddr::new(std::net::IpAddr::V4(std::net::Ipv4Addr::LOCALHOST), 6000);

fn ms(v: u64) -> Duration {
    Duration::from_millis(v)
}

fn sen(ipoc: u64, value: f64) -> Vec<u8> {
    let m = SenMessage {
        ipoc,
        correction: Correction {
            position: [value; 8],
            ..Correction::default()
        },
        stop: false,
    };
    let mut buf = [0u8; 4096];
    let n = m.encode(&mut buf).unwrap();
    buf[..n].to_vec()
}

fn rob(ipoc: u64) -> Vec<u8> {
    let m = RobMessage {
        ipoc,
        ..RobMessage::default()
    };
    let mut buf = [0u8; 4096];
    let n = m.encode(&mut buf).unwrap();
    buf[..n].to_vec()
}

#[test]
fn settings_are_validated() {
    let bad = |s: ServerSettings| RsiServer::new(s).err();
    assert_eq!(
        bad(ServerSettings {
            cycle: Duration::from_micros(4500),
            ..Default::default()
        }),
        Some(SettingsError::Cycle)
    );
    assert_eq!(
        bad(ServerSettings {
            late_limit: 0,
            ..Default::default()
        }),
        Some(SettingsError::LateLimit)
    );
    assert_eq!(
        bad(ServerSettings {
            reply_deadline: Duration::ZERO,
            ..Default::default()
        }),
        Some(SettingsError::ReplyDeadline)
    );
    assert_eq!(
        bad(ServerSettings {
            late_reply_deadline: Some(Duration::ZERO),
            ..Default::default()
        }),
        Some(SettingsError::ReplyDeadline)
    );
    assert!(RsiServer::new(ServerSettings {
        cycle: ms(4),
        ..Default::default()
    })
    .is_ok());
}

#[test]
fn the_first_hello_binds_the_session_and_others_are_dropped() {
    let mut s = RsiServer::new(ServerSettings::default()).unwrap();
    let state = RobotState::default();
    assert_eq!(
        s.send_state(ms(0), &state, PlantStatus::Running),
        Err(SendStateError::NoSession)
    );
    // A reply-looking datagram before any hello does not open the session.
    s.handle_datagram(ms(0), OTHER, &sen(12, 0.0));
    assert!(!s.is_session_open());
    assert_eq!(s.stats().unexpected, 1);
    s.handle_datagram(ms(1), CLIENT, &sen(0, 0.0));
    assert_eq!(
        s.poll_event(),
        Some(ServerEvent::SessionOpened { peer: CLIENT })
    );
    assert_eq!(s.peer(), Some(CLIENT));
    // Cycle 0 has IPOC 12 (origin), cycle 1 IPOC 24.
    assert_eq!(s.send_state(ms(2), &state, PlantStatus::Running), Ok(12));
    let t = s.poll_transmit().unwrap();
    assert_eq!(t.destination, CLIENT);
    assert_eq!(RobMessage::decode(t.payload).unwrap().ipoc, 12);
    // The same reply from another port is foreign; from the peer it is fresh.
    s.handle_datagram(ms(3), OTHER, &sen(12, 0.5));
    assert_eq!(s.stats().foreign, 1);
    assert!(s.is_waiting());
    s.handle_datagram(ms(4), CLIENT, &sen(12, 0.5));
    match s.poll_event() {
        Some(ServerEvent::CycleResolved(o)) => {
            assert!(o.fresh);
            assert_eq!(o.cycle, 0);
            // 0.5 rad went out as 28.647… deg and comes back to 0.5 rad within rounding.
            assert!((o.correction.unwrap().position[3] - 0.5).abs() < 1e-15);
        }
        e => panic!("{e:?}"),
    }
    // A repeated reply and a second hello are counted, not applied.
    s.handle_datagram(ms(5), CLIENT, &sen(12, 0.9));
    s.handle_datagram(ms(5), CLIENT, &sen(0, 0.0));
    s.handle_datagram(ms(5), CLIENT, &sen(13, 0.9));
    s.handle_datagram(ms(5), CLIENT, b"<Sen><AK A1=\"x\"/></Sen>");
    let st = s.stats();
    assert_eq!((st.stale, st.unexpected, st.unknown_ipoc), (1, 2, 1));
    assert_eq!(s.decode_errors().bad_number, 1);
    assert_eq!(s.poll_event(), None);
}

/// A server with `settings` whose session CLIENT opened at 0 ms, with the state of cycle 0
/// (IPOC 12) sent at 0 ms.
fn first_cycle_sent(settings: ServerSettings) -> RsiServer {
    let mut s = RsiServer::new(settings).unwrap();
    s.handle_datagram(ms(0), CLIENT, &sen(0, 0.0));
    let _ = s.poll_event();
    s.send_state(ms(0), &RobotState::default(), PlantStatus::Running)
        .unwrap();
    s
}

#[test]
fn a_late_reply_is_stale_and_delay_counts_late_cycles() {
    let mut s = first_cycle_sent(ServerSettings::default());
    let state = RobotState::default();
    assert_eq!(s.poll_timeout(), Some(ms(12)));
    s.handle_timeout(ms(11));
    assert!(s.is_waiting(), "not yet late at 11 ms");
    s.handle_timeout(ms(12));
    match s.poll_event() {
        Some(ServerEvent::CycleResolved(o)) => {
            assert!(!o.fresh);
            assert_eq!(o.correction, None, "nothing to hold before the first reply");
            assert_eq!(o.total_late, 1);
        }
        e => panic!("{e:?}"),
    }
    s.handle_datagram(ms(13), CLIENT, &sen(12, 0.1));
    assert_eq!(s.stats().stale, 1);
    s.send_state(ms(12), &state, PlantStatus::Stopping).unwrap();
    let m = RobMessage::decode(s.poll_transmit().unwrap().payload).unwrap();
    assert_eq!((m.ipoc, m.delay, m.status), (24, 1, PlantStatus::Stopping));
}

#[test]
fn after_a_late_cycle_the_short_deadline_holds_until_a_fresh_reply() {
    // Lockstep's settings: a patient 60 s deadline, one cycle after a late one.
    let mut s = first_cycle_sent(ServerSettings {
        reply_deadline: ms(60_000),
        late_reply_deadline: Some(ms(12)),
        ..ServerSettings::default()
    });
    let state = RobotState::default();
    assert_eq!(s.poll_timeout(), Some(ms(60_000)));
    s.handle_timeout(ms(60_000));
    assert!(matches!(s.poll_event(), Some(ServerEvent::CycleResolved(o)) if !o.fresh));
    // The cycle after the late one (IPOC 24) waits one cycle only.
    s.send_state(ms(60_000), &state, PlantStatus::Running)
        .unwrap();
    assert_eq!(s.poll_timeout(), Some(ms(60_012)));
    // A fresh reply restores the patience.
    s.handle_datagram(ms(60_005), CLIENT, &sen(24, 0.1));
    assert!(matches!(s.poll_event(), Some(ServerEvent::CycleResolved(o)) if o.fresh));
    s.send_state(ms(60_012), &state, PlantStatus::Running)
        .unwrap();
    assert_eq!(s.poll_timeout(), Some(ms(120_012)));
}

#[test]
fn the_client_says_hello_until_a_state_arrives_and_drops_old_ipocs() {
    let mut c = RsiClient::new(ClientSettings {
        peer: Some(PLANT),
        ..ClientSettings::default()
    });
    c.connect(ms(0));
    let hello = c.poll_transmit().unwrap();
    assert_eq!(hello.destination, PLANT);
    assert_eq!(SenMessage::decode(hello.payload).unwrap().ipoc, 0);
    assert_eq!(c.poll_timeout(), Some(ms(100)));
    c.handle_timeout(ms(100));
    assert!(c.poll_transmit().is_some(), "hello repeated");
    assert_eq!(c.stats().hellos, 2);
    c.handle_datagram(ms(150), OTHER, &rob(12));
    assert_eq!(c.stats().foreign, 1);
    c.handle_datagram(ms(150), PLANT, &rob(24));
    assert!(matches!(c.poll_event(), Some(ClientEvent::State(m)) if m.ipoc == 24));
    c.reply(ms(151), &Correction::default()).unwrap();
    assert_eq!(
        SenMessage::decode(c.poll_transmit().unwrap().payload)
            .unwrap()
            .ipoc,
        24
    );
    assert!(
        c.reply(ms(151), &Correction::default()).is_err(),
        "one reply per state"
    );
    c.handle_datagram(ms(160), PLANT, &rob(24));
    c.handle_datagram(ms(160), PLANT, &rob(12));
    assert_eq!((c.stats().duplicates, c.stats().out_of_order), (1, 1));
    assert_eq!(c.poll_event(), None);
    // Idle for 1 s after the last state → lost, once.
    assert_eq!(c.poll_timeout(), Some(ms(1150)));
    c.handle_timeout(ms(1150));
    assert_eq!(c.poll_event(), Some(ClientEvent::SessionLost));
    c.handle_timeout(ms(5000));
    assert_eq!(c.poll_event(), None);
}
