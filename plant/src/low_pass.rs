//! Second-order Butterworth low-pass filter, discretised with the bilinear transform and
//! frequency prewarping (cutoff exact in discrete time), one filter per signal channel.

/// A three-channel second-order low-pass filter (direct form II transposed).
#[derive(Debug, Clone)]
pub(crate) struct LowPass3 {
    b: [f64; 3],
    a: [f64; 2],
    state: [[f64; 2]; 3],
}

impl LowPass3 {
    /// Butterworth (ζ = 1/√2) at `cutoff_hz`, sampled every `dt` s; requires
    /// 0 < cutoff < 1/(2 dt). The state starts at `initial` (steady state, no start transient).
    pub(crate) fn butterworth(cutoff_hz: f64, dt: f64, initial: [f64; 3]) -> LowPass3 {
        let k = (std::f64::consts::PI * cutoff_hz * dt).tan();
        let q = std::f64::consts::FRAC_1_SQRT_2;
        let norm = 1.0 / (1.0 + k / q + k * k);
        let b0 = k * k * norm;
        let b = [b0, 2.0 * b0, b0];
        let a = [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm];
        let mut f = LowPass3 {
            b,
            a,
            state: [[0.0; 2]; 3],
        };
        for (c, &x) in initial.iter().enumerate() {
            // Steady state of DF2T for constant input x (unit DC gain): y = x.
            f.state[c][1] = b[2] * x - a[1] * x;
            f.state[c][0] = b[1] * x - a[0] * x + f.state[c][1];
        }
        f
    }

    /// Filters one sample per channel in place.
    pub(crate) fn filter(&mut self, x: &mut [f64; 3]) {
        for (c, v) in x.iter_mut().enumerate() {
            let s = &mut self.state[c];
            let y = self.b[0] * *v + s[0];
            s[0] = self.b[1] * *v - self.a[0] * y + s[1];
            s[1] = self.b[2] * *v - self.a[1] * y;
            *v = y;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gain_at_cutoff_is_minus_3_db_and_dc_gain_is_one() {
        // Analytic: a Butterworth filter has |H| = 1/√2 at its cutoff and 1 at DC.
        let dt = 1e-3;
        let fc = 20.0;
        let mut f = LowPass3::butterworth(fc, dt, [9.81, 0.0, 0.0]);
        let n = 20_000;
        let mut peak = 0.0f64;
        for k in 0..n {
            let t = k as f64 * dt;
            let mut x = [9.81, (2.0 * std::f64::consts::PI * fc * t).sin(), 0.0];
            f.filter(&mut x);
            assert!((x[0] - 9.81).abs() < 1e-9, "DC channel moved: {}", x[0]);
            if k > n / 2 {
                peak = peak.max(x[1].abs());
            }
        }
        assert!(
            (peak - std::f64::consts::FRAC_1_SQRT_2).abs() < 2e-3,
            "gain {peak}"
        );
    }
}
