//! The wire formats' speed benchmark (`cuebench bench rsi`): encode and decode time of one
//! message on each channel (RSI `<Rob>` and `<Sen>`, the reference datagram at N = 409), each
//! case timed call by call by the one wall clock after a warm-up; min, p50, p99 and max over
//! the calls (`metrics::percentiles`), µs.

use std::hint::black_box;

use controller::Clock;
use hil::reference::{
    decode_datagram, encode_reference, Reference, MAX_HORIZON, REFERENCE_MAX_DATAGRAM,
};
use hil::rsi::{
    Correction, ImuSample, PlantStatus, RobMessage, RobotState, RsiDecodeError, RsiEncodeError,
    SenMessage, RSI_MAX_DATAGRAM,
};
use serde::Serialize;

use crate::metrics::percentiles;
use crate::nodes::cueing_client::InstantClock;

/// Fewest timed calls per case (a smaller request is raised to this).
pub const RSI_BENCH_MIN_ITERATIONS: usize = 100;

/// Horizon of the benchmarked reference datagram (the paper's N = 409).
const REFERENCE_STEPS: usize = 409;

/// The figures of one case, µs per call.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RsiBenchCase {
    /// The case's name (`rsi_rob_encode`, ..., `reference_n409_decode`).
    pub case: &'static str,
    /// Size of the encoded message, bytes.
    pub bytes: usize,
    /// Fastest call, µs.
    pub min_us: f64,
    /// Median call, µs.
    pub p50_us: f64,
    /// 99th percentile, µs.
    pub p99_us: f64,
    /// Slowest call, µs.
    pub max_us: f64,
}

/// Times `f` `iterations` times (after min(iterations, 1000) untimed calls).
fn measure(
    clock: &InstantClock,
    case: &'static str,
    bytes: usize,
    iterations: usize,
    mut f: impl FnMut(),
) -> anyhow::Result<RsiBenchCase> {
    for _ in 0..iterations.min(1000) {
        f();
    }
    let mut samples: Vec<f64> = Vec::with_capacity(iterations);
    for _ in 0..iterations {
        let t = clock.now();
        f();
        samples.push((clock.now() - t).as_secs_f64() * 1e6);
    }
    let p = percentiles(&samples).ok_or_else(|| anyhow::anyhow!("{case}: no timing"))?;
    Ok(RsiBenchCase {
        case,
        bytes,
        min_us: samples.iter().copied().fold(f64::INFINITY, f64::min),
        p50_us: p.p50,
        p99_us: p.p99,
        max_us: p.max,
    })
}

/// A `<Rob>` state: the neutral position x̂ of DESIGN.md section 5 with typical non-round
/// values (rad, m), its set-point, a Cartesian pose and an IMU sample.
fn sample_state() -> RobMessage {
    let q = [
        4.451_234_567,
        -1.151_234,
        -1.441_234_5,
        1.421_234,
        1.511_234_56,
        0.301_234,
        -1.511_234,
        1.551_234_5,
    ];
    RobMessage {
        ipoc: 1_234_567,
        delay: 2,
        status: PlantStatus::Running,
        state: RobotState {
            position_actual: q,
            position_setpoint: q.map(|v| v + 1.0e-4),
            cartesian_actual: [
                1.912_345, 0.512_345, 2.412_345, 0.123_45, -0.023_45, 3.012_345,
            ],
            cartesian_setpoint: [
                1.912_445, 0.512_245, 2.412_445, 0.123_46, -0.023_44, 3.012_335,
            ],
            imu: Some(ImuSample {
                specific_force: [0.123_456, -0.234_567, 9.812_345],
                angular_rate: [0.012_345, -0.023_456, 0.034_567],
            }),
        },
    }
}

/// A `<Sen>` correction with position, velocity and acceleration.
fn sample_correction() -> SenMessage {
    let c = [
        0.012_345_678,
        -0.001_234_5,
        0.002_345_6,
        -0.003_456_7,
        0.004_567_8,
        -0.005_678_9,
        0.006_789,
        -0.007_891,
    ];
    SenMessage {
        ipoc: 1_234_567,
        correction: Correction {
            position: c,
            velocity: Some(c.map(|v| v * 10.0)),
            acceleration: Some(c.map(|v| v * 100.0)),
        },
        stop: false,
    }
}

/// The encode, decode and encode-then-decode cases of one RSI message, named `names`.
fn message_cases<M>(
    clock: &InstantClock,
    names: [&'static str; 3],
    iterations: usize,
    message: &M,
    encode: impl Fn(&M, &mut [u8]) -> Result<usize, RsiEncodeError>,
    decode: impl Fn(&[u8]) -> Result<M, RsiDecodeError>,
) -> anyhow::Result<[RsiBenchCase; 3]> {
    let mut buf = [0u8; RSI_MAX_DATAGRAM];
    let len = encode(message, &mut buf)?;
    let bytes = buf[..len].to_vec();
    let n = iterations;
    Ok([
        measure(clock, names[0], len, n, || {
            let _ = black_box(encode(black_box(message), &mut buf));
        })?,
        measure(clock, names[1], len, n, || {
            let _ = black_box(decode(black_box(&bytes)));
        })?,
        measure(clock, names[2], len, n, || {
            if let Ok(k) = encode(black_box(message), &mut buf) {
                let _ = black_box(decode(&buf[..k]));
            }
        })?,
    ])
}

/// Runs the eight cases with `iterations` timed calls each (at least
/// [`RSI_BENCH_MIN_ITERATIONS`]), in the order the report lists them.
pub fn run_rsi_bench(iterations: usize) -> anyhow::Result<Vec<RsiBenchCase>> {
    let n = iterations.max(RSI_BENCH_MIN_ITERATIONS);
    let clock = InstantClock::started_now();
    let mut cases = Vec::with_capacity(8);
    cases.extend(message_cases(
        &clock,
        ["rsi_rob_encode", "rsi_rob_decode", "rsi_rob_encode_decode"],
        n,
        &sample_state(),
        RobMessage::encode,
        RobMessage::decode,
    )?);
    cases.extend(message_cases(
        &clock,
        ["rsi_sen_encode", "rsi_sen_decode", "rsi_sen_encode_decode"],
        n,
        &sample_correction(),
        SenMessage::encode,
        SenMessage::decode,
    )?);
    let mut reference = Reference::with_capacity(REFERENCE_STEPS);
    reference.time = 12.345;
    reference.dt = 0.012;
    reference.prediction = (0..REFERENCE_STEPS)
        .map(|k| [0.1 * k as f64, -0.2, 9.81, 0.01, 0.02, -0.03])
        .collect();
    let mut ref_bytes = Vec::with_capacity(REFERENCE_MAX_DATAGRAM);
    encode_reference(&reference, 1, &mut ref_bytes)?;
    let mut ref_out = Reference::with_capacity(MAX_HORIZON);
    let mut tx = Vec::with_capacity(REFERENCE_MAX_DATAGRAM);
    cases.push(measure(
        &clock,
        "reference_n409_encode",
        ref_bytes.len(),
        n,
        || {
            let _ = black_box(encode_reference(black_box(&reference), 2, &mut tx));
        },
    )?);
    cases.push(measure(
        &clock,
        "reference_n409_decode",
        ref_bytes.len(),
        n,
        || {
            let _ = black_box(decode_datagram(black_box(&ref_bytes), &mut ref_out));
        },
    )?);
    Ok(cases)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_case_round_trips_and_is_ordered() {
        // The messages the cases time must decode to what was encoded (a bench of a failing
        // decode would time the error path), and the figures are ordered min ≤ p50 ≤ p99 ≤ max.
        let rob = sample_state();
        let mut buf = [0u8; RSI_MAX_DATAGRAM];
        let k = rob.encode(&mut buf).unwrap();
        assert_eq!(RobMessage::decode(&buf[..k]).unwrap().ipoc, rob.ipoc);
        let sen = sample_correction();
        let k = sen.encode(&mut buf).unwrap();
        assert_eq!(SenMessage::decode(&buf[..k]).unwrap().ipoc, sen.ipoc);
        let cases = run_rsi_bench(1).unwrap();
        assert_eq!(cases.len(), 8);
        assert_eq!(cases[7].case, "reference_n409_decode");
        assert_eq!(cases[0].bytes, cases[1].bytes);
        for c in &cases {
            assert!(c.min_us <= c.p50_us && c.p50_us <= c.p99_us && c.p99_us <= c.max_us);
        }
    }
}
