//! An attempt as an xAPI statement (IEEE 9274.1.1, the Experience API
//! 1.0.3), for a training centre's learning record store.
//!
//! - The actor is the trainee as an account: the centre's home page and the
//!   trainee's identifier (no name, no e-mail address).
//! - The verb is ADL's: `passed` or `failed` for a scored attempt,
//!   `attempted` for one that ended unscored (abandoned or interrupted).
//! - The object is the exercise, an activity whose IRI is under the centre's
//!   home page.
//! - The result holds the scaled and raw score, success, completion and the
//!   ISO 8601 duration; the context the instructor, and as extensions the
//!   sea state, the scenario and the build.
//! - The statement's id is the attempt's UUID, so that a statement sent twice
//!   is one statement to the store.

use super::AttemptRow;
use serde_json::{json, Value};

/// What every statement of one export shares.
#[derive(Debug, Clone)]
pub struct XapiContext {
    /// The centre's home page: the accounts' `homePage` and the root of the
    /// activity and extension IRIs (no trailing slash).
    pub home_page: String,
}

const ADL_VERBS: &str = "http://adlnet.gov/expapi/verbs";

/// An ISO 8601 duration of `s` seconds, to the hundredth.
fn iso_duration(s: f64) -> String {
    let s = s.max(0.0);
    let h = (s / 3600.0).floor();
    let m = ((s - 3600.0 * h) / 60.0).floor();
    let rest = s - 3600.0 * h - 60.0 * m;
    format!("PT{}H{}M{:.2}S", h as u64, m as u64, rest)
}

/// The statement of `a` (`None`: it is still running, and has none yet).
pub fn statement(a: &AttemptRow, ctx: &XapiContext) -> Option<Value> {
    let verb = match a.outcome.as_str() {
        "passed" => "passed",
        "failed" => "failed",
        "abandoned" | "interrupted" => "attempted",
        _ => return None,
    };
    let home = ctx.home_page.trim_end_matches('/');
    let account = |id: &str| json!({ "objectType": "Agent", "account": { "homePage": home, "name": id } });
    let mut result = json!({
        "completion": matches!(verb, "passed" | "failed"),
    });
    if matches!(verb, "passed" | "failed") {
        result["success"] = json!(verb == "passed");
    }
    if let (Some(raw), Some(max)) = (a.total, a.max) {
        if max > 0.0 {
            result["score"] = json!({
                "scaled": (raw / max).clamp(-1.0, 1.0),
                "raw": raw.clamp(0.0, max),
                "min": 0.0,
                "max": max,
            });
        }
    }
    if let Some(d) = a.duration_s {
        result["duration"] = json!(iso_duration(d));
    }
    let mut context = json!({
        "platform": "gangway-sim",
        "extensions": {
            format!("{home}/xapi/extensions/sea-state"): a.sea,
            format!("{home}/xapi/extensions/scenario"): a.scenario,
            format!("{home}/xapi/extensions/build"): a.build,
        },
    });
    if let Some(i) = &a.instructor {
        context["instructor"] = account(i);
    }
    Some(json!({
        "id": a.uuid,
        "actor": account(&a.trainee),
        "verb": {
            "id": format!("{ADL_VERBS}/{verb}"),
            "display": { "en-US": verb },
        },
        "object": {
            "objectType": "Activity",
            "id": format!("{home}/xapi/exercises/{}", iri_segment(&a.exercise)),
            "definition": {
                "name": { "en-US": a.exercise_title },
                "type": "http://adlnet.gov/expapi/activities/simulation",
            },
        },
        "result": result,
        "context": context,
        "timestamp": a.started,
    }))
}

/// An exercise's name (or file) as one IRI path segment: letters, digits and
/// `-._~` kept, everything else percent-encoded.
fn iri_segment(name: &str) -> String {
    name.bytes()
        .map(|b| {
            if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
                (b as char).to_string()
            } else {
                format!("%{b:02X}")
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_are_iso_8601() {
        assert_eq!(iso_duration(90.0), "PT0H1M30.00S");
        assert_eq!(iso_duration(3725.5), "PT1H2M5.50S");
        assert_eq!(iso_duration(-1.0), "PT0H0M0.00S");
    }

    #[test]
    fn an_exercise_file_is_one_iri_segment() {
        assert_eq!(iri_segment("drift-off"), "drift-off");
        assert_eq!(iri_segment("my dir/ex.toml"), "my%20dir%2Fex.toml");
    }
}
