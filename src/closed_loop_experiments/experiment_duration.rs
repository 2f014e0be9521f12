//! The one check of an experiment's session length (Experiments II and III), before any
//! session is built.

/// `duration` (s) as an experiment's session length: finite and > 0.
pub(super) fn check_experiment_duration(duration: f64) -> anyhow::Result<()> {
    if !(duration.is_finite() && duration > 0.0) {
        anyhow::bail!("duration must be positive seconds, got {duration}");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_finite_positive_lengths_pass() {
        assert!(check_experiment_duration(0.5).is_ok());
        for d in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let e = check_experiment_duration(d).unwrap_err().to_string();
            assert_eq!(e, format!("duration must be positive seconds, got {d}"));
        }
    }
}
