//! One message of a topic, encoded.

use super::topics::Topic;

/// One message: its topic, log time (ns since the session start) and JSON payload.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// The topic.
    pub topic: Topic,
    /// Log time, ns from the start of the session (cycle k at k · cycle time).
    pub log_time_ns: u64,
    /// The JSON text of the message.
    pub payload: Vec<u8>,
}

/// `t` (s, ≥ 0) in whole ns; negative or non-finite times give 0.
pub fn seconds_to_ns(t: f64) -> u64 {
    if t.is_finite() && t > 0.0 {
        (t * 1e9).round() as u64
    } else {
        0
    }
}

/// Foxglove's JSON `time`: `{"sec", "nsec"}`.
pub fn foxglove_time(ns: u64) -> serde_json::Value {
    serde_json::json!({ "sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000 })
}

/// Significant decimal digits of every non-integer number in a message: float32's precision
/// (relative error at most 5·10⁻⁷: 2 µm of rail, 1 µrad of an axis, 5 µm/s² of gravity), far
/// below any sensor's resolution. The random low digits of a double are what a compressor
/// cannot shrink: seven digits instead of seventeen make a recording 0.45 of the CSV's size
/// instead of 0.8. `recording.csv` keeps every bit; a viewer's plots do not need them.
pub const SIGNIFICANT_DIGITS: usize = 7;

/// `x` rounded to [`SIGNIFICANT_DIGITS`]: the double nearest to the rounded decimal, so its
/// shortest form (what JSON prints) has at most that many digits. Zero and non-finite values
/// stay as they are.
pub fn round_significant(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{:.*e}", SIGNIFICANT_DIGITS - 1, x)
        .parse()
        .unwrap_or(x)
}

/// Rounds every non-integer number in `v` with [`round_significant`]; integers (counts, cycle
/// numbers, times in ns) stay exact.
fn round_numbers(v: &mut serde_json::Value) {
    use serde_json::Value;
    match v {
        Value::Number(n) if n.is_f64() => {
            if let Some(r) = n
                .as_f64()
                .and_then(|x| serde_json::Number::from_f64(round_significant(x)))
            {
                *n = r;
            }
        }
        Value::Array(a) => a.iter_mut().for_each(round_numbers),
        Value::Object(m) => m.values_mut().for_each(round_numbers),
        _ => {}
    }
}

impl Sample {
    /// A sample of `topic` at `log_time_ns` holding `value` as JSON text, its numbers rounded
    /// to [`SIGNIFICANT_DIGITS`] (NaN and infinities become `null`, as JSON has no such
    /// numbers).
    pub fn json(topic: Topic, log_time_ns: u64, mut value: serde_json::Value) -> Sample {
        round_numbers(&mut value);
        Sample {
            topic,
            log_time_ns,
            payload: value.to_string().into_bytes(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_seven_significant_digits_and_integers_stay_exact() {
        // Expected values written out by hand from the decimal expansions.
        assert_eq!(round_significant(0.751_694_868_000_000_1), 0.751_694_9);
        assert_eq!(round_significant(-0.004_788_246_91), -0.004_788_247);
        assert_eq!(round_significant(9.817_063_064_623_893), 9.817_063);
        assert_eq!(round_significant(1.234_567_5e-7), 1.234_568e-7);
        assert_eq!(round_significant(0.0), 0.0);
        assert!(round_significant(f64::NAN).is_nan());
        let s = Sample::json(
            Topic(0),
            1,
            serde_json::json!({"a": 4.449_694_280_919_068_5, "n": 123_456_789_u64, "v": [1.0, 2.5e-12]}),
        );
        assert_eq!(
            String::from_utf8(s.payload).unwrap(),
            r#"{"a":4.449694,"n":123456789,"v":[1.0,2.5e-12]}"#
        );
    }
}
