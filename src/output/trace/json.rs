//! JSON as the simulator writes it for people (`summary.json`, a score, a
//! sweep's verdicts): every number to ten significant digits, the precision
//! of the trace's cells, so a time counted in steps reads `60`, not
//! `60.00000000002736`. Files that are read back (recordings, checkpoints,
//! a sweep's case files) keep every bit.

use serde::Serialize;
use serde_json::{Number, Value};

/// `value` as pretty JSON with its numbers to ten significant digits.
pub fn to_json_pretty<T: Serialize>(value: &T) -> serde_json::Result<String> {
    let mut v = serde_json::to_value(value)?;
    round_numbers(&mut v);
    serde_json::to_string_pretty(&v)
}

/// `value` as a JSON value with its numbers to ten significant digits (the
/// console's frames: times read `3`, not `2.999999999999891`).
pub fn to_value_ten_digits<T: Serialize>(value: &T) -> serde_json::Result<Value> {
    let mut v = serde_json::to_value(value)?;
    round_numbers(&mut v);
    Ok(v)
}

/// `x` to ten significant digits (as the trace's `{:.9e}` cells).
pub fn ten_digits(x: f64) -> f64 {
    super::decimal::Sci::new(x).as_str().parse().unwrap_or(x)
}

fn round_numbers(v: &mut Value) {
    match v {
        Value::Number(n) if n.is_f64() => {
            if let Some(r) = n.as_f64().map(ten_digits).and_then(Number::from_f64) {
                *n = r;
            }
        }
        Value::Array(items) => items.iter_mut().for_each(round_numbers),
        Value::Object(fields) => fields.values_mut().for_each(round_numbers),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Figures {
        duration_s: f64,
        reaction_s: Vec<f64>,
        steps: u64,
        name: &'static str,
        peak: Option<f64>,
    }

    #[test]
    fn numbers_keep_ten_digits_and_the_fields_their_order() {
        let f = Figures {
            duration_s: 60.00000000002736,
            reaction_s: vec![39.998000000027574, 0.1 + 0.2],
            steps: 30_000,
            name: "amc",
            peak: Some(-0.11929760261253393),
        };
        let json = to_json_pretty(&f).unwrap();
        let compact: String = json.split_whitespace().collect();
        assert_eq!(
            compact,
            r#"{"duration_s":60.0,"reaction_s":[39.998,0.3],"steps":30000,"name":"amc","peak":-0.1192976026}"#
        );
    }
}
