//! The vehicle side's speed benchmark (`cuebench bench vehicle`): wall time per control cycle
//! of the vehicle node on the default scenario (the helicopter's vehicle steps with the
//! synthetic pilot, plus the predictor: PMP over the horizon, or EDP) and of one CWA cycle on
//! the PMP flight's reference; each case timed cycle by cycle by the one wall clock after
//! [`VEHICLE_BENCH_WARM_UP`] untimed cycles, summarised by `metrics::percentiles` (s).

use std::hint::black_box;

use controller::washout::Cwa;
use controller::Clock;
use models::cms::Cms;
use serde::Serialize;

use crate::metrics::{percentiles, Percentiles};
use crate::nodes::cueing_client::InstantClock;
use crate::scenario::{from_overlay_str, limits::check_cycles, resolve, Scenario};
use crate::vehicle::Vehicle;

/// Untimed cycles run before each case's timed ones.
pub const VEHICLE_BENCH_WARM_UP: usize = 100;

/// The figures of one case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VehicleBenchCase {
    /// What the case times.
    pub case: &'static str,
    /// Cycles timed.
    pub cycles: usize,
    /// Wall time per cycle, s.
    pub time_s: Percentiles,
}

/// `cycles` timed cycles of `s`'s vehicle after the warm-up.
fn time_vehicle(clock: &InstantClock, s: &Scenario, cycles: usize) -> anyhow::Result<Vec<f64>> {
    let mut v = Vehicle::from_scenario(s)?;
    for _ in 0..VEHICLE_BENCH_WARM_UP {
        v.next_cycle();
    }
    let mut t = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let t0 = clock.now();
        black_box(v.next_cycle());
        t.push((clock.now() - t0).as_secs_f64());
    }
    Ok(t)
}

/// Checks `cycles` (≥ 1, and with the warm-up at most 24 h of the default scenario's cycles);
/// the message completes "the cycle count ...".
pub fn check_vehicle_bench_cycles(cycles: usize) -> Result<(), String> {
    if cycles == 0 {
        return Err("must be ≥ 1".into());
    }
    let dt = resolve("default").map_err(|e| e.to_string())?.prediction.dt;
    check_cycles(
        (cycles as u64).saturating_add(VEHICLE_BENCH_WARM_UP as u64),
        dt,
    )
    .map_err(|m| format!("(+ {VEHICLE_BENCH_WARM_UP} warm-up) {m}"))
}

/// Runs the three cases (PMP vehicle, EDP vehicle, CWA) with `cycles` timed cycles each.
pub fn run_vehicle_bench(cycles: usize) -> anyhow::Result<Vec<VehicleBenchCase>> {
    check_vehicle_bench_cycles(cycles).map_err(|m| anyhow::anyhow!("the cycle count {m}"))?;
    let dt = resolve("default")?.prediction.dt;
    let total = (cycles + VEHICLE_BENCH_WARM_UP) as f64 * dt + 1.0;
    let pmp = from_overlay_str(&format!("duration = {total}\n"), "bench pmp")?;
    let edp = from_overlay_str(
        &format!("duration = {total}\n[prediction]\nmethod = \"edp\"\n"),
        "bench edp",
    )?;
    let clock = InstantClock::started_now();
    let summarise = |t: &[f64]| percentiles(t).ok_or_else(|| anyhow::anyhow!("no timings"));
    let mut cases = Vec::new();
    let t = time_vehicle(&clock, &pmp, cycles)?;
    cases.push(VehicleBenchCase {
        case: "vehicle cycle, PMP (2 × 6 ms steps + 409-step prediction)",
        cycles,
        time_s: summarise(&t)?,
    });
    let t = time_vehicle(&clock, &edp, cycles)?;
    cases.push(VehicleBenchCase {
        case: "vehicle cycle, EDP (2 × 6 ms steps + decay)",
        cycles,
        time_s: summarise(&t)?,
    });
    // CWA on the reference of the PMP flight.
    let mut v = Vehicle::from_scenario(&pmp)?;
    let mut cwa = Cwa::new(
        Cms::default_fixture(),
        &pmp.controller.cwa,
        pmp.prediction.dt,
    )?;
    let mut t = Vec::with_capacity(cycles);
    for j in 0..cycles + VEHICLE_BENCH_WARM_UP {
        let reference = v.next_cycle().reference;
        let t0 = clock.now();
        black_box(cwa.step(&reference));
        if j >= VEHICLE_BENCH_WARM_UP {
            t.push((clock.now() - t0).as_secs_f64());
        }
    }
    cases.push(VehicleBenchCase {
        case: "CWA cycle (cues + task-priority law + saturation + output)",
        cycles,
        time_s: summarise(&t)?,
    });
    Ok(cases)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_cases_of_the_asked_cycles() {
        let cases = run_vehicle_bench(3).unwrap();
        assert_eq!(cases.len(), 3);
        for c in &cases {
            assert_eq!((c.cycles, c.time_s.count), (3, 3), "{}", c.case);
        }
    }

    #[test]
    fn cycle_counts_out_of_range_are_refused() {
        assert_eq!(check_vehicle_bench_cycles(0).unwrap_err(), "must be ≥ 1");
        // 86 400 s / 0.012 s = 7 200 000 cycles in all (scenario::limits), warm-up included.
        assert!(check_vehicle_bench_cycles(7_200_000 - VEHICLE_BENCH_WARM_UP).is_ok());
        let e = check_vehicle_bench_cycles(7_200_001 - VEHICLE_BENCH_WARM_UP).unwrap_err();
        assert!(
            e.starts_with("(+ 100 warm-up) must be in 1..=7200000"),
            "{e}"
        );
    }
}
