//! Golden byte fixtures of both channels (fixtures/protocol/, documented in docs/protocol.md):
//! decode each, check every field against the values written in the fixture, re-encode and
//! compare byte for byte.

use hil::reference::{
    decode_datagram, encode_pull, encode_reference, Reference, ReferenceDatagram, MAX_HORIZON,
};
use hil::rsi::axis_map::{from_wire, to_wire};
use hil::rsi::{ImuSample, PlantStatus, RobMessage, SenMessage, RSI_MAX_DATAGRAM};
use std::path::PathBuf;

fn fixture(name: &str) -> Vec<u8> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../fixtures/protocol")
        .join(name);
    std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn d(x: f64) -> f64 {
    x.to_radians()
}

#[test]
fn rob_state_fixture_decodes_to_its_values_and_re_encodes_identically() {
    let bytes = fixture("rob_state.xml");
    let m = RobMessage::decode(&bytes).unwrap();
    // Values as written in the fixture: E1 = 4450 mm, A1 = 10 deg, ...
    assert_eq!(m.ipoc, 123456);
    assert_eq!(m.delay, 3);
    assert_eq!(m.status, PlantStatus::Running);
    let s = m.state;
    assert_eq!(
        s.position_actual,
        [
            4.45,
            d(10.0),
            d(-65.9),
            d(-82.5),
            d(86.5),
            d(17.2),
            d(-86.5),
            d(88.8)
        ]
    );
    assert_eq!(s.position_setpoint[1], d(12.25));
    assert_eq!(s.position_setpoint[7], d(90.0));
    assert_eq!(
        s.cartesian_actual,
        [1.2345, -0.25, 5.0, d(90.0), d(0.5), d(-45.0)]
    );
    assert_eq!(
        s.cartesian_setpoint,
        [1.2346, -0.2501, 5.0, d(90.0), d(0.5), d(-45.25)]
    );
    assert_eq!(
        s.imu,
        Some(ImuSample {
            specific_force: [0.125, -0.5, 9.81],
            angular_rate: [0.01, -0.02, 0.005],
        })
    );
    let mut out = [0u8; RSI_MAX_DATAGRAM];
    let n = m.encode(&mut out).unwrap();
    assert_eq!(
        std::str::from_utf8(&out[..n]).unwrap(),
        std::str::from_utf8(&bytes).unwrap()
    );
}

#[test]
fn sen_fixtures_decode_to_their_values_and_re_encode_identically() {
    let bytes = fixture("sen_correction.xml");
    let m = SenMessage::decode(&bytes).unwrap();
    assert_eq!(m.ipoc, 123456);
    let c = m.correction;
    // EK E1 = 12.5 mm → 0.0125 m; Vel E1 = 500 mm/s; Acc E1 = −250 mm/s².
    assert_eq!(
        c.position,
        [
            0.0125,
            d(0.5),
            d(-1.75),
            d(2.5),
            0.0,
            d(0.25),
            d(-5.0),
            d(1.0)
        ]
    );
    assert_eq!(
        c.velocity,
        Some([0.5, d(1.0), d(-2.5), 0.0, 0.0, 0.0, 0.0, d(5.0)])
    );
    assert_eq!(
        c.acceleration,
        Some([-0.25, 0.0, 0.0, 0.0, 0.0, 0.0, d(10.0), d(-1.0)])
    );
    let mut out = [0u8; RSI_MAX_DATAGRAM];
    let n = m.encode(&mut out).unwrap();
    assert_eq!(&out[..n], &bytes[..]);

    let hello = fixture("sen_hello.xml");
    let h = SenMessage::decode(&hello).unwrap();
    assert_eq!(h.ipoc, 0);
    assert_eq!(h.correction.position, [0.0; 8]);
    let n = h.encode(&mut out).unwrap();
    assert_eq!(&out[..n], &hello[..]);
}

#[test]
fn full_krc4_fixture_decodes_and_round_trips_through_the_canonical_form() {
    // A KR C4 datagram with the send elements of fixtures/rsi/cuebench_rsi_ethernet.xml, as a
    // KRC formats it (TYPE in capitals, line breaks and indentation, four decimals, motor
    // currents, technology parameters, digital inputs). Values: the pose of
    // src/nodes/flange_pose.rs's hand-computed test (A2 = −90°, A3 = 90°, A6 = 0.3 rad =
    // 17.1887°: flange at 1815 mm, 2290 mm, C = −17.1887°), rail 4450 mm, cabin 88.8085°.
    let bytes = fixture("rob_krc4.xml");
    let m = RobMessage::decode(&bytes).unwrap();
    assert_eq!(m.ipoc, 4208163);
    assert_eq!(m.delay, 0);
    assert_eq!(m.status, PlantStatus::Running);
    assert_eq!(m.state.imu, None);
    let s = m.state;
    assert_eq!(
        s.cartesian_actual,
        [1.815, 0.0, 2.29, 0.0, 0.0, d(-17.1887)]
    );
    assert_eq!(s.cartesian_setpoint, s.cartesian_actual);
    assert_eq!(
        s.position_actual,
        [
            4.45,
            0.0,
            d(-90.0),
            d(90.0),
            0.0,
            0.0,
            d(17.1887),
            d(88.8085)
        ]
    );
    assert_eq!(s.position_setpoint, s.position_actual);
    // Canonical re-encoding keeps every field the decoder keeps (MACur, MECur, Tech and DiL
    // are read past, and sent as 0 by our plant, which has no model for them).
    let mut out = [0u8; RSI_MAX_DATAGRAM];
    let n = m.encode(&mut out).unwrap();
    assert_eq!(RobMessage::decode(&out[..n]).unwrap(), m);
    let text = std::str::from_utf8(&out[..n]).unwrap();
    assert!(
        text.starts_with(
            "<Rob Type=\"KUKA\"><RIst X=\"1815\" Y=\"0\" Z=\"2290\" A=\"0\" B=\"0\" \
             C=\"-17.1887\"/><RSol X=\"1815\""
        ),
        "{text}"
    );
}

#[test]
fn our_rob_keeps_the_ros_drivers_rules_even_with_the_longest_values() {
    // The canonical fixture, and a state whose every number takes the most characters the
    // encoder ever writes for this robot: axes at three-digit degrees with 17 significant
    // digits (|q| ≤ 3.0159 rad, rail ≤ 9.3 m), poses at four-digit millimetres, IMU values
    // at ten significant digits below 1, the largest IPOC and the largest Delay the decoder
    // takes (1e9 − 1).
    let fixture_bytes = fixture("rob_state.xml");
    let view = hil::sim::driver_rules::check_rob(&fixture_bytes).unwrap();
    assert_eq!(view.ipoc, 123456);
    let long = |k: usize| -(2.9 + 0.0101 * k as f64 + std::f64::consts::PI * 1e-9);
    let mut q = [0.0; 8];
    for (k, v) in q.iter_mut().enumerate() {
        *v = long(k);
    }
    q[0] = 9.299_999_999_999_97;
    let state = hil::rsi::RobotState {
        position_actual: q,
        position_setpoint: q.map(|v| v * 0.999_999_999_7),
        cartesian_actual: [-2.999_999_9, -2.888_888_8, -2.777_777_7, -3.1, -1.5, -3.0],
        cartesian_setpoint: [-2.999_999_8, -2.888_888_7, -2.777_777_6, -3.1, -1.5, -3.0],
        imu: Some(ImuSample {
            specific_force: [
                -0.123_456_789_012_3,
                -0.234_567_890_123_4,
                -9.876_543_210_98,
            ],
            angular_rate: [
                -0.012_345_678_901_2,
                -0.023_456_789_012_3,
                -0.034_567_890_123_4,
            ],
        }),
    };
    let m = RobMessage {
        ipoc: u64::MAX,
        delay: 999_999_999,
        status: PlantStatus::Stopping,
        state,
    };
    let mut out = [0u8; RSI_MAX_DATAGRAM];
    let n = m.encode(&mut out).unwrap();
    let view =
        hil::sim::driver_rules::check_rob(&out[..n]).unwrap_or_else(|e| panic!("{e}: {} bytes", n));
    assert_eq!(view.ipoc, u64::MAX);
    assert_eq!(view.stat, Some(1));
    assert!(n <= hil::sim::driver_rules::DRIVER_BUFFER, "{n} bytes");
    // Axis values cross the wire in full precision: what comes back is exactly the SI → wire →
    // SI conversion of hil::rsi::axis_map (no loss in the text); the IMU to ten significant
    // digits.
    let back = RobMessage::decode(&out[..n]).unwrap();
    let through = |v: &[f64; 8]| {
        let mut o = [0.0; 8];
        for (axis, x) in o.iter_mut().enumerate() {
            *x = from_wire(axis, to_wire(axis, v[axis]));
        }
        o
    };
    assert_eq!(back.state.position_actual, through(&q));
    assert_eq!(
        back.state.position_setpoint,
        through(&m.state.position_setpoint)
    );
    let f = back.state.imu.unwrap().specific_force;
    assert_eq!(f[2], -9.876_543_211);
}

#[test]
fn sen_with_stop_fixtures_decode_and_round_trip() {
    // Canonical: our encoder writes <Stop>1</Stop> when the sensor asks for a stop.
    let bytes = fixture("sen_stop.xml");
    let m = SenMessage::decode(&bytes).unwrap();
    assert_eq!(m.ipoc, 123468);
    assert!(m.stop);
    assert_eq!(m.correction.position[0], 0.0125);
    assert_eq!(m.correction.position[6], d(-5.0));
    let mut out = [0u8; RSI_MAX_DATAGRAM];
    let n = m.encode(&mut out).unwrap();
    assert_eq!(&out[..n], &bytes[..]);

    // A ROS driver's reply (kroshu/kuka_drivers' form): XML declaration, its own Type,
    // whitespace and line breaks, six-axis AK with no EK, <Stop>0</Stop>. The rail and the
    // cabin get a zero correction: they stay at their start.
    let driver = SenMessage::decode(&fixture("sen_driver_reply.xml")).unwrap();
    assert_eq!(driver.ipoc, 4208163);
    assert!(!driver.stop);
    assert_eq!(driver.correction.position[1], 0.1f64.to_radians());
    assert_eq!(driver.correction.position[2], (-0.05f64).to_radians());
    assert_eq!(driver.correction.position[6], 1.0f64.to_radians());
    assert_eq!(driver.correction.position[0], 0.0);
    assert_eq!(driver.correction.position[7], 0.0);
    let n = driver.encode(&mut out).unwrap();
    assert_eq!(SenMessage::decode(&out[..n]).unwrap(), driver);
}

#[test]
fn plain_kuka_fixture_without_extensions_decodes() {
    // Shaped like a KR C4 datagram: TYPE in capitals, RSol/Tech/DiL elements we skip,
    // whitespace between elements, no IMU, no set-points of the external axes.
    let m = RobMessage::decode(&fixture("rob_kuka_plain.xml")).unwrap();
    assert_eq!(m.ipoc, 4208163);
    assert_eq!(m.delay, 0);
    assert_eq!(m.state.imu, None);
    assert_eq!(m.state.position_actual[0], 2.0);
    assert_eq!(m.state.position_actual[2], d(-90.0));
    assert_eq!(m.state.position_setpoint[2], d(-90.0));
}

#[test]
fn reference_fixtures_decode_to_their_values_and_re_encode_identically() {
    // CRC trailers of both files were checked with Python's zlib.crc32 (0xa6382e83, 0xfecdc501).
    let bytes = fixture("reference_n3.bin");
    assert_eq!(bytes.len(), 92 + 48 * 3);
    let mut r = Reference::with_capacity(MAX_HORIZON);
    assert_eq!(
        decode_datagram(&bytes, &mut r),
        Ok(ReferenceDatagram::Reference)
    );
    assert_eq!(r.sequence, 42);
    assert_eq!(r.time, 1.5);
    assert_eq!(r.dt, 0.012);
    assert_eq!(r.current, [0.25, -0.5, 9.81, 0.01, -0.02, 0.03]);
    assert_eq!(r.prediction.len(), 3);
    for (k, row) in r.prediction.iter().enumerate() {
        assert_eq!(
            *row,
            [0.25 + 0.125 * (k + 1) as f64, -0.5, 9.81, 0.01, -0.02, 0.03]
        );
    }
    assert_eq!(
        u32::from_le_bytes([bytes[232], bytes[233], bytes[234], bytes[235]]),
        0xa638_2e83
    );
    let mut out = Vec::new();
    encode_reference(&r, 42, &mut out).unwrap();
    assert_eq!(out, bytes);

    let pull = fixture("pull.bin");
    assert_eq!(
        decode_datagram(&pull, &mut r),
        Ok(ReferenceDatagram::Pull {
            sequence: 7,
            time: 0.084
        })
    );
    assert_eq!(&encode_pull(7, 0.084).unwrap()[..], &pull[..]);
    assert_eq!(
        u32::from_le_bytes([pull[24], pull[25], pull[26], pull[27]]),
        0xfecd_c501
    );
}
