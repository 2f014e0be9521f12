//! Property-style robustness of every decoder: many seeded random and mutated datagrams, no
//! panic, only typed errors, and every accepted message holds finite values only.

use hil::reference::{
    decode_datagram, encode_pull, encode_reference, Reference, ReferenceDecodeError, MAX_HORIZON,
};
use hil::rsi::{RobMessage, RsiDecodeCounters, RsiDecodeError, SenMessage};
use hil::sim::SeededRng;
use std::collections::BTreeSet;
use std::path::PathBuf;

fn fixture(name: &str) -> Vec<u8> {
    std::fs::read(
        PathBuf::from(env!("CARGO_MANIFEST_DIR"))
            .join("../fixtures/protocol")
            .join(name),
    )
    .unwrap()
}

/// One random mutation of `base`.
fn mutate(rng: &mut SeededRng, base: &[u8]) -> Vec<u8> {
    let mut v = base.to_vec();
    match rng.below(9) {
        0 => {
            let bit = rng.below(v.len() as u64 * 8) as usize;
            v[bit / 8] ^= 1 << (bit % 8);
        }
        1 => {
            let i = rng.below(v.len() as u64) as usize;
            v[i] = rng.next_u64() as u8;
        }
        2 => v.truncate(rng.below(v.len() as u64) as usize),
        3 => {
            let i = rng.below(v.len() as u64 + 1) as usize;
            let n = rng.below(16) as usize;
            for _ in 0..n {
                v.insert(i, rng.next_u64() as u8);
            }
        }
        4 => {
            // Duplicate a slice (repeated elements, attributes).
            let a = rng.below(v.len() as u64) as usize;
            let b = (a + rng.below(64) as usize).min(v.len());
            let s = v[a..b].to_vec();
            let at = rng.below(v.len() as u64) as usize;
            v.splice(at..at, s);
        }
        5 => {
            // Replace a whole attribute value by a non-finite spelling.
            let words: [&[u8]; 5] = [b"NaN", b"inf", b"-inf", b"1e999", b"nan"];
            let starts: Vec<usize> = v
                .windows(2)
                .enumerate()
                .filter(|(_, w)| w == b"=\"")
                .map(|(i, _)| i + 2)
                .collect();
            if !starts.is_empty() {
                let a = starts[rng.below(starts.len() as u64) as usize];
                if let Some(len) = v[a..].iter().position(|&c| c == b'"') {
                    let w = words[rng.below(5) as usize];
                    v.splice(a..a + len, w.iter().copied());
                }
            }
        }
        6 => {
            let n = rng.below(5000) as usize;
            v = (0..n).map(|_| rng.next_u64() as u8).collect();
        }
        7 => {
            let n = rng.below(400) as usize;
            v = (0..n)
                .map(|_| b"<>/=\" ARobSenIPOC1.-"[rng.below(20) as usize])
                .collect();
        }
        _ => {
            for _ in 0..4 {
                let i = rng.below(v.len() as u64) as usize;
                v[i] ^= rng.next_u64() as u8;
            }
        }
    }
    v
}

fn error_kind(e: &RsiDecodeError) -> &'static str {
    match e {
        RsiDecodeError::Empty => "empty",
        RsiDecodeError::TooLarge { .. } => "too_large",
        RsiDecodeError::NotUtf8 { .. } => "utf8",
        RsiDecodeError::Truncated { .. } => "truncated",
        RsiDecodeError::Malformed { .. } => "malformed",
        RsiDecodeError::Unsupported { .. } => "unsupported",
        RsiDecodeError::TooManyElements { .. } => "elements",
        RsiDecodeError::TooManyAttributes { .. } => "attributes",
        RsiDecodeError::TooDeep { .. } => "deep",
        RsiDecodeError::WrongRoot { .. } => "root",
        RsiDecodeError::MissingField { .. } => "missing",
        RsiDecodeError::DuplicateField { .. } => "duplicate",
        RsiDecodeError::BadNumber { .. } => "number",
        RsiDecodeError::NonFinite { .. } => "non_finite",
        RsiDecodeError::OutOfRange { .. } => "range",
    }
}

#[test]
fn rsi_decoders_survive_30000_mutations_each_with_typed_errors() {
    let mut rng = SeededRng::new(0x5EED);
    let rob = fixture("rob_state.xml");
    let plain = fixture("rob_kuka_plain.xml");
    let sen = fixture("sen_correction.xml");
    let mut kinds = BTreeSet::new();
    let mut counters = RsiDecodeCounters::default();
    let mut accepted = 0;
    for i in 0..30_000 {
        let base = if i % 2 == 0 { &rob } else { &plain };
        let m = mutate(&mut rng, base);
        match RobMessage::decode(&m) {
            Ok(msg) => {
                accepted += 1;
                let s = msg.state;
                assert!(s
                    .position_actual
                    .iter()
                    .chain(&s.position_setpoint)
                    .chain(&s.cartesian_actual)
                    .all(|v| v.is_finite()));
                if let Some(imu) = s.imu {
                    assert!(imu
                        .specific_force
                        .iter()
                        .chain(&imu.angular_rate)
                        .all(|v| v.is_finite()));
                }
            }
            Err(e) => {
                kinds.insert(error_kind(&e));
                counters.record(&e);
            }
        }
        let m = mutate(&mut rng, &sen);
        match SenMessage::decode(&m) {
            Ok(msg) => {
                accepted += 1;
                let c = msg.correction;
                assert!(c.position.iter().all(|v| v.is_finite()));
                assert!(c
                    .velocity
                    .iter()
                    .chain(&c.acceleration)
                    .flatten()
                    .all(|v| v.is_finite()));
            }
            Err(e) => {
                kinds.insert(error_kind(&e));
                counters.record(&e);
            }
        }
    }
    // Mutations that keep a valid document (a changed digit) are accepted; most are not.
    assert!(accepted > 1000 && accepted < 40_000, "accepted {accepted}");
    assert_eq!(counters.total(), 60_000 - accepted);
    // The mutations reach every family of errors.
    for k in [
        "utf8",
        "truncated",
        "malformed",
        "root",
        "missing",
        "duplicate",
        "number",
        "non_finite",
    ] {
        assert!(kinds.contains(k), "never saw {k}: {kinds:?}");
    }
}

#[test]
fn reference_decoder_survives_20000_mutations_and_rejects_every_corruption() {
    let mut rng = SeededRng::new(0xC0FFEE);
    let mut r = Reference::with_capacity(409);
    r.time = 2.0;
    r.dt = 0.012;
    r.current = [0.0, 0.0, 9.81, 0.0, 0.0, 0.0];
    r.prediction = (0..409)
        .map(|k| [k as f64 * 1e-3, 0.0, 9.81, 0.0, 0.0, 0.0])
        .collect();
    let mut full = Vec::new();
    encode_reference(&r, 5, &mut full).unwrap();
    let pull = encode_pull(9, 1.0).unwrap().to_vec();
    let mut out = Reference::with_capacity(MAX_HORIZON);
    let capacity = out.prediction.capacity();
    let mut checksum_errors = 0;
    for i in 0..20_000 {
        let base = if i % 4 == 0 { &pull } else { &full };
        let m = mutate(&mut rng, base);
        let result = decode_datagram(&m, &mut out);
        if m != *base {
            // CRC-32 lets a changed datagram through with probability 2^-32; none may pass.
            assert!(result.is_err(), "mutation {i} accepted");
        }
        if let Err(ReferenceDecodeError::Checksum { .. }) = result {
            checksum_errors += 1;
        }
        // Decoding never grows the buffer beyond its one allocation.
        assert_eq!(out.prediction.capacity(), capacity);
    }
    assert!(checksum_errors > 5_000, "{checksum_errors}");
    // Oversized input is refused before any parsing.
    let huge = vec![0u8; 70_000];
    assert!(matches!(
        decode_datagram(&huge, &mut out),
        Err(ReferenceDecodeError::TooLarge { .. })
    ));
}
