//! The horizon's time grid: step lengths, stage times and the stage weights of eq. (8).

use crate::config::{GridConfig, MpcConfig};

/// Stage k spans [time[k], time[k+1]) with length dt[k] (s). time[0] = 0 is "now".
#[derive(Clone, Debug, PartialEq)]
pub struct TimeGrid {
    /// Step lengths (s), one per stage; dt[0] is always the cycle time.
    pub dt: Vec<f64>,
    /// Stage start times (s), len = stages + 1; the last entry is the horizon Tp.
    pub time: Vec<f64>,
    /// Weight of stage k in eq. (8): dt[k] / Tp (= 1/N on the uniform grid).
    pub weight: Vec<f64>,
}

impl TimeGrid {
    /// Builds the grid of a validated configuration.
    pub fn new(config: &MpcConfig) -> Self {
        let n_nominal = config.horizon_steps;
        let dt0 = config.cycle_time;
        let tp = config.horizon_time();
        let dt: Vec<f64> = match config.grid {
            GridConfig::Uniform => vec![dt0; n_nominal],
            GridConfig::Geometric { stages } => {
                let sum = |r: f64| (0..stages).map(|k| dt0 * r.powi(k as i32)).sum::<f64>();
                // sum(r) is increasing in r; sum(1) = stages·dt0 <= tp. Bisect for sum(r) = tp.
                let (mut lo, mut hi) = (1.0_f64, 2.0_f64);
                while sum(hi) < tp {
                    hi *= 2.0;
                }
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if sum(mid) < tp {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                let r = 0.5 * (lo + hi);
                let mut dt: Vec<f64> = (0..stages).map(|k| dt0 * r.powi(k as i32)).collect();
                // Put the rounding residue on the last step so the horizon is exactly Tp.
                let partial: f64 = dt[..stages - 1].iter().sum();
                dt[stages - 1] = tp - partial;
                dt
            }
        };
        let mut time = Vec::with_capacity(dt.len() + 1);
        let mut t = 0.0;
        time.push(t);
        for d in &dt {
            t += d;
            time.push(t);
        }
        let weight = match config.grid {
            GridConfig::Uniform => vec![1.0 / n_nominal as f64; n_nominal],
            GridConfig::Geometric { .. } => dt.iter().map(|d| d / tp).collect(),
        };
        Self { dt, time, weight }
    }

    /// Number of stages (QP horizon length).
    pub fn stages(&self) -> usize {
        self.dt.len()
    }

    /// Whether every step equals the first one (the uniform grid).
    pub fn is_uniform(&self) -> bool {
        self.dt.iter().all(|d| *d == self.dt[0])
    }
}
