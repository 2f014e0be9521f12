//! The CMS emulator's speed benchmark (`cuebench bench plant`): the plant on the default
//! fixture driven through a smooth multi-axis swing around the neutral pose x̂ (so the servo,
//! mount, IMU and clearance monitor all work as in a run), timed per control cycle by the one
//! wall clock. Reports the real-time factor (simulated seconds per wall second) and the wall
//! time per physics step (each cycle's wall time over its physics steps; p50/p99/max over the
//! cycles, `metrics::percentiles`).

use anyhow::Context;
use controller::Clock;
use models::cms::{AxisVector, Cms, N_AXES};
use plant::{AxisCommand, MountConfig, Plant, PlantConfig, PlantStatus};
use serde::Serialize;

use crate::metrics::percentiles;
use crate::nodes::cueing_client::InstantClock;

/// Longest simulated time one bench run may ask for, s.
pub const PLANT_BENCH_MAX_S: f64 = 3600.0;

/// The cabin mount the benchmarked plant has.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlantBenchMount {
    /// `PlantConfig::default()`'s compliant mount.
    Default,
    /// `MountConfig::stiff()`.
    Stiff,
}

impl PlantBenchMount {
    /// The report's name of the mount.
    pub fn name(self) -> &'static str {
        match self {
            Self::Default => "default",
            Self::Stiff => "stiff",
        }
    }
}

/// What one plant bench run does.
#[derive(Clone, Copy, Debug)]
pub struct PlantBench {
    /// The cabin mount.
    pub mount: PlantBenchMount,
    /// Simulated seconds to run, in (0, [`PLANT_BENCH_MAX_S`]].
    pub duration_s: f64,
}

impl PlantBench {
    /// The duration's range check; the message completes "the duration ...".
    pub fn validate(&self) -> Result<(), String> {
        let s = self.duration_s;
        if s.is_finite() && s > 0.0 && s <= PLANT_BENCH_MAX_S {
            Ok(())
        } else {
            Err(format!("must be in (0, 3600], got {s}"))
        }
    }
}

/// What `cuebench bench plant` prints (and writes with `--json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlantBenchReport {
    /// [`PlantBenchMount::name`] of the mount.
    pub mount: &'static str,
    /// Simulated time, s (whole control cycles).
    pub simulated_s: f64,
    /// Wall time of the whole loop, s.
    pub wall_s: f64,
    /// `simulated_s / wall_s`.
    pub real_time_factor: f64,
    /// Wall time per physics step, median over the cycles, µs.
    pub step_us_p50: f64,
    /// See `step_us_p50`: 99th percentile.
    pub step_us_p99: f64,
    /// See `step_us_p50`: largest.
    pub step_us_max: f64,
    /// The plant's physics step, s.
    pub physics_step_s: f64,
    /// Control cycles run.
    pub cycles: usize,
}

/// Axis swing around x̂: q_i = x̂_i + A_i (1 − cos ω_i t) (rad, m for the rail), within every
/// limit; velocity its time derivative.
fn swing(q0: &AxisVector, t: f64) -> AxisCommand {
    const AMP: [f64; N_AXES] = [0.15, 0.12, 0.06, -0.08, 0.1, 0.08, -0.1, 0.08];
    const W: [f64; N_AXES] = [1.9, 2.3, 2.9, 2.1, 1.7, 2.7, 2.5, 1.6];
    let mut c = AxisCommand::hold(*q0);
    for i in 0..N_AXES {
        c.position[i] += AMP[i] * (1.0 - (W[i] * t).cos());
        c.velocity[i] = AMP[i] * W[i] * (W[i] * t).sin();
    }
    c
}

/// Runs `bench`: ⌈duration / cycle⌉ control cycles of the swing. An error if the duration is
/// out of range, the plant cannot be built or it stops during the run.
pub fn run_plant_bench(bench: &PlantBench) -> anyhow::Result<PlantBenchReport> {
    bench
        .validate()
        .map_err(|m| anyhow::anyhow!("the duration {m}"))?;
    let cms = Cms::default_fixture();
    let mut config = PlantConfig::default();
    if bench.mount == PlantBenchMount::Stiff {
        config.mount = MountConfig::stiff();
    }
    let cycle_s = config.step_s * config.cycle_steps as f64;
    let steps = config.cycle_steps as f64;
    let step_s = config.step_s;
    let mut plant = Plant::new(&cms, config).context("building the plant")?;
    let q0 = cms.neutral();
    let cycles = (bench.duration_s / cycle_s).ceil() as usize;
    let mut per_step_us = Vec::with_capacity(cycles);
    let clock = InstantClock::started_now();
    let start = clock.now();
    for k in 0..cycles {
        let command = swing(&q0, k as f64 * cycle_s);
        let t0 = clock.now();
        let report = plant.cycle(Some(&command));
        per_step_us.push((clock.now() - t0).as_secs_f64() * 1e6 / steps);
        if report.status != PlantStatus::Running {
            anyhow::bail!("the plant stopped during the benchmark: {:?}", report.stop);
        }
    }
    let wall_s = (clock.now() - start).as_secs_f64();
    let steps_us =
        percentiles(&per_step_us).ok_or_else(|| anyhow::anyhow!("the benchmark ran no cycle"))?;
    let simulated_s = cycles as f64 * cycle_s;
    Ok(PlantBenchReport {
        mount: bench.mount.name(),
        simulated_s,
        wall_s,
        real_time_factor: simulated_s / wall_s,
        step_us_p50: steps_us.p50,
        step_us_p99: steps_us.p99,
        step_us_max: steps_us.max,
        physics_step_s: step_s,
        cycles,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_run_counts_whole_cycles() {
        // 0.05 s at the default 12 ms cycle (PlantConfig::default) is ⌈4.17⌉ = 5 cycles, 60 ms
        // simulated; a work count, not a time.
        let r = run_plant_bench(&PlantBench {
            mount: PlantBenchMount::Stiff,
            duration_s: 0.05,
        })
        .unwrap();
        let c = PlantConfig::default();
        let cycle_s = c.step_s * c.cycle_steps as f64;
        assert_eq!(r.cycles, (0.05 / cycle_s).ceil() as usize);
        assert_eq!(r.simulated_s, r.cycles as f64 * cycle_s);
        assert_eq!(r.mount, "stiff");
        assert!(r.step_us_p50 <= r.step_us_p99 && r.step_us_p99 <= r.step_us_max);
    }

    #[test]
    fn an_out_of_range_duration_is_refused_before_running() {
        for s in [0.0, -1.0, f64::NAN, 3600.5] {
            let e = run_plant_bench(&PlantBench {
                mount: PlantBenchMount::Default,
                duration_s: s,
            })
            .unwrap_err();
            assert!(e.to_string().contains("must be in (0, 3600]"), "{e}");
        }
    }
}
