//! Golden byte fixtures of both channels (fixtures/protocol/, documented in docs/protocol.md):
//! decode each, check every field against the values written in the fixture, re-encode and
//! compare byte for byte.

use hil::reference::{
    decode_datagram, encode_pull, encode_reference, Reference, ReferenceDatagram, MAX_HORIZON,
};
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
