//! Eq. (27) and (28) as the paper evaluates them (section 7.2.1): summed over the simulation
//! time step ts = 6 ms (the vehicle's step), not over the 12 ms control cycle, and eq. (28)
//! as printed, a sum of per-sample ratios.
//!
//! The reference ŷ exists at every vehicle step; the expected output y^e only once per control
//! cycle (the MPMCA's y^e_k, the output over the cycle's segment). y^e is **held** over the
//! cycle's vehicle steps: the MPMCA's acceleration is constant over a cycle, so the specific
//! force it expects is too (rates, which it lets vary linearly, are held at the cycle's start).

use super::cueing_cost::cueing_cost;
use super::normalized_error::{normalized_error, normalized_error_per_sample};

/// The metrics of one session at the vehicle step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperTimeStepMetrics {
    /// Eq. (27) summed over the vehicle steps, y^e held.
    pub cueing_cost_j_y: f64,
    /// Eq. (28) as printed (Σ err²/ŷ² per sample) over the vehicle steps, per channel
    /// [fx, fy, fz, ωx, ωy, ωz].
    pub normalized_error_per_sample: [f64; 6],
    /// Eq. (28) as the ratio of sums (the bench's reading) over the same samples.
    pub normalized_error: [f64; 6],
    /// Vehicle steps summed.
    pub samples: usize,
}

/// The metrics of `expected` (one y^e per control cycle from t = 0, non-finite rows skipped)
/// against `reference` (ŷ at every vehicle step from t = 0), with `steps_per_cycle` vehicle
/// steps per cycle: cycle k's y^e is held over steps k·steps_per_cycle … +steps_per_cycle − 1.
/// `weights` is W_y's diagonal. `None` without a step reference (an excitation source) or a
/// step count of 0.
pub fn paper_time_step_metrics(
    expected: &[[f64; 6]],
    reference: &[[f64; 6]],
    steps_per_cycle: usize,
    weights: &[f64; 6],
) -> Option<PaperTimeStepMetrics> {
    if reference.is_empty() || steps_per_cycle == 0 {
        return None;
    }
    let mut held = Vec::with_capacity(reference.len());
    let mut steps = Vec::with_capacity(reference.len());
    for (k, e) in expected.iter().enumerate() {
        if !e.iter().all(|v| v.is_finite()) {
            continue;
        }
        for s in 0..steps_per_cycle {
            match reference.get(k * steps_per_cycle + s) {
                Some(r) if r.iter().all(|v| v.is_finite()) => {
                    held.push(*e);
                    steps.push(*r);
                }
                _ => {}
            }
        }
    }
    Some(PaperTimeStepMetrics {
        cueing_cost_j_y: cueing_cost(&held, &steps, weights),
        normalized_error_per_sample: normalized_error_per_sample(&held, &steps),
        normalized_error: normalized_error(&held, &steps),
        samples: held.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ramp_held_over_two_steps_gives_the_closed_forms() {
        // ŷ_fx(t) = c·t at ts = 6 ms, y^e = ŷ at each 12 ms cycle start, held: the first step
        // of a cycle has no error, the second c·ts. Over K cycles (weight 1 on fx):
        //   eq. (27): K·c·ts (the 12 ms form, sampled at the cycle starts, gives 0);
        //   eq. (28) printed: Σ_k (c ts)² / (c (2k+1) ts)² = Σ_{k<K} 1/(2k+1)²
        //     = π²/8 − Σ_{k≥K} 1/(2k+1)² ≈ π²/8 − 1/(4K) (error O(K⁻³));
        //   eq. (28) ratio of sums: K / Σ_{j<2K} j² = K·6 / ((2K−1)·2K·(4K−1)).
        let (c, ts, k_max) = (0.3, 0.006, 2000usize);
        let reference: Vec<[f64; 6]> = (0..2 * k_max)
            .map(|j| [c * j as f64 * ts, 0.0, 9.81, 0.0, 0.0, 0.0])
            .collect();
        let expected: Vec<[f64; 6]> = (0..k_max).map(|k| reference[2 * k]).collect();
        let w = [1.0, 1.0, 0.25, 100.0, 100.0, 100.0];
        let m = paper_time_step_metrics(&expected, &reference, 2, &w).unwrap();
        assert_eq!(m.samples, 2 * k_max);
        let j = k_max as f64 * c * ts;
        assert!((m.cueing_cost_j_y - j).abs() < 1e-9 * j, "{m:?}");
        assert_eq!(cueing_cost(&expected, &expected, &w), 0.0);
        let k = k_max as f64;
        let printed = std::f64::consts::PI.powi(2) / 8.0 - 1.0 / (4.0 * k);
        assert!(
            (m.normalized_error_per_sample[0] - printed).abs() < 1e-8,
            "{} vs {printed}",
            m.normalized_error_per_sample[0]
        );
        let ratio = k * 6.0 / ((2.0 * k - 1.0) * 2.0 * k * (4.0 * k - 1.0));
        assert!((m.normalized_error[0] - ratio).abs() < 1e-12 * ratio.max(1e-12) + 1e-18);
        // Channels without error sum to 0 in both readings.
        assert_eq!(m.normalized_error_per_sample[1], 0.0);
        assert_eq!(m.normalized_error[2], 0.0);
    }

    #[test]
    fn skipped_rows_and_a_missing_step_reference() {
        let reference = vec![[1.0, 0.0, 9.81, 0.0, 0.0, 0.0]; 5];
        // Cycle 1 has no y^e (a NaN row); cycle 2 has only one step of reference left.
        let expected = [
            [2.0, 0.0, 9.81, 0.0, 0.0, 0.0],
            [f64::NAN; 6],
            [3.0, 0.0, 9.81, 0.0, 0.0, 0.0],
        ];
        let w = [1.0; 6];
        let m = paper_time_step_metrics(&expected, &reference, 2, &w).unwrap();
        // Steps 0, 1 (error 1) and 4 (error 2): J = 1 + 1 + 2; printed e_fx = 1 + 1 + 4.
        assert_eq!(m.samples, 3);
        assert!((m.cueing_cost_j_y - 4.0).abs() < 1e-12);
        assert!((m.normalized_error_per_sample[0] - 6.0).abs() < 1e-12);
        assert!(paper_time_step_metrics(&expected, &[], 2, &w).is_none());
    }
}
