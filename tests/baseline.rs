//! Results unchanged: every built-in scenario, with both presets, gives the
//! `summary.json` figures stored in `tests/data/baseline_summaries.json` before
//! the `Session` redesign (within 1e-9 relative; strings and counts exactly).
//! Wall time and real-time factor are not results and are not stored.

use gangway_sim::runner::{run, RunOptions};
use gangway_sim::Scenario;
use serde_json::Value;
use std::sync::atomic::AtomicBool;

const BASELINE: &str = include_str!("data/baseline_summaries.json");
const REL_TOL: f64 = 1e-9;

/// Every difference between `want` and `got`, as "path: want vs got".
fn diff(path: &str, want: &Value, got: &Value, out: &mut Vec<String>) {
    match (want, got) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (a.as_f64().unwrap_or(f64::NAN), b.as_f64().unwrap_or(f64::NAN));
            let scale = a.abs().max(b.abs());
            if a != b && (a - b).abs() > REL_TOL * scale {
                out.push(format!("{path}: {a:e} vs {b:e}"));
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            for (k, va) in a {
                match b.get(k) {
                    Some(vb) => diff(&format!("{path}.{k}"), va, vb, out),
                    None => out.push(format!("{path}.{k}: missing")),
                }
            }
            for k in b.keys().filter(|k| !a.contains_key(*k)) {
                if k != "wall_time_s" && k != "real_time_factor" {
                    out.push(format!("{path}.{k}: not in the baseline"));
                }
            }
        }
        (Value::Array(a), Value::Array(b)) if a.len() == b.len() => {
            for (k, (va, vb)) in a.iter().zip(b).enumerate() {
                diff(&format!("{path}[{k}]"), va, vb, out);
            }
        }
        (a, b) if a == b => {}
        (a, b) => out.push(format!("{path}: {a} vs {b}")),
    }
}

fn check(scenario: &str) {
    let baseline: Value = serde_json::from_str(BASELINE).expect("baseline parses");
    let runs: Vec<&Value> = baseline["runs"]
        .as_array()
        .expect("runs")
        .iter()
        .filter(|r| r["scenario"] == scenario)
        .collect();
    assert_eq!(runs.len(), 2, "{scenario}: one baseline per preset");
    for r in runs {
        let preset = r["preset"].as_str().expect("preset");
        let dir = std::env::temp_dir().join(format!("gangway-baseline-{}-{scenario}-{preset}", std::process::id()));
        let opts = RunOptions {
            out_dir: dir.clone(),
            duration_s: r["duration_s"].as_f64(),
            dt_s: None,
            sample_hz: 10.0,
            progress: false,
            controller: Some(preset.into()),
            scene: Default::default(),
            plots: false,
        };
        let sc = Scenario::load(scenario).expect("built-in loads");
        let summary = run(&sc, &opts, &AtomicBool::new(false)).expect("runs");
        let _ = std::fs::remove_dir_all(&dir);
        let got = serde_json::to_value(&summary).expect("serialises");
        let mut diffs = Vec::new();
        diff("summary", &r["summary"], &got, &mut diffs);
        assert!(diffs.is_empty(), "{scenario} / {preset} changed:\n{}", diffs.join("\n"));
    }
}

#[test]
fn demo_unchanged() {
    check("demo");
}
#[test]
fn slew_test_unchanged() {
    check("slew-test");
}
#[test]
fn luff_test_unchanged() {
    check("luff-test");
}
#[test]
fn telescope_test_unchanged() {
    check("telescope-test");
}
#[test]
fn amc_unchanged() {
    check("amc");
}
#[test]
fn amc_loaded_unchanged() {
    check("amc-loaded");
}
#[test]
fn amc_contact_unchanged() {
    check("amc-contact");
}
#[test]
fn bumper_unchanged() {
    check("bumper");
}
#[test]
fn amc_irregular_unchanged() {
    check("amc-irregular");
}

/// The comparison itself can fail: a changed figure is reported.
#[test]
fn a_changed_figure_is_caught() {
    let want: Value = serde_json::json!({"a": 1.0, "b": {"c": 2.0}, "s": "x"});
    let got: Value = serde_json::json!({"a": 1.0 + 1e-6, "b": {"c": 2.0}, "s": "y"});
    let mut d = Vec::new();
    diff("summary", &want, &got, &mut d);
    assert_eq!(d.len(), 2, "{d:?}");
}
