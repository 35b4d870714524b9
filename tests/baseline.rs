//! Results unchanged. Every built-in scenario, with both presets:
//! - writes the trace of `tests/data/reference_summaries.json` byte for byte
//!   (its `trace_fnv64`, at 10 rows a second);
//! - gives the `summary.json` stored there exactly
//!   (within 1e-9 relative; strings and counts equal): a refactor that moves a
//!   result by a bit is caught;
//! - keeps its key figures within 0.2 % of `tests/data/baseline_summaries.json`,
//!   stored from an earlier build of the same model. The two differ by
//!   two numerical changes since: the hydraulic Jacobian's stiffness term below the
//!   cavitation knee and a Newton cap of 24, which made thousands of
//!   unconverged steps converge. One baseline figure was found wrong and is
//!   replaced by the converged answer ([`CORRECTED`]). This holds for the
//!   runs without the AMC loop (the open-loop tests): both presets have
//!   since gained dynamic pressure feedback, a change of the machine, so the
//!   closed-loop runs ([`CONTROLLER_CHANGED`]) are held to their converged
//!   answers by `tests/step_convergence.rs` instead, and to the reference
//!   summaries here.
//!
//! Wall time and real-time factor are not results and are not stored.

mod scratch;
use gangway_sim::runner::{run, RunOptions};
use gangway_sim::Scenario;
use scratch::scratch;
use serde_json::Value;
use std::sync::atomic::AtomicBool;

const BASELINE: &str = include_str!("data/baseline_summaries.json");
const REFERENCE: &str = include_str!("data/reference_summaries.json");
const REL_TOL: f64 = 1e-9;
/// The bound on the key figures after a numerical change.
const KEY_REL_TOL: f64 = 2e-3;
/// Below this the difference of two figures is numerical noise in every unit
/// used (m, m/s, rpm, bar, N, ratio): slew speeds of 1e-16 in a luff test.
const KEY_ABS_TOL: f64 = 1e-6;

/// The scenarios whose runs close the AMC loop, whose controllers changed
/// after the baseline was stored (dynamic pressure feedback on the luff and
/// the telescope): the baseline describes another machine there.
const CONTROLLER_CHANGED: &[&str] = &["demo", "amc", "amc-loaded", "amc-contact", "bumper", "amc-irregular"];

/// Baseline figures found numerically wrong, with the converged answer the
/// key figure is held to instead: (scenario, preset, figure, baseline,
/// converged). `amc-irregular`/enhanced's luff rod-side peak: the baseline's
/// solver accepted a step that its line search had cut short as converged
/// (a small update because it was cut, at a counterbalance valve's opening).
/// A solve with both tolerances 100 times tighter gives 46.2133 bar; the
/// default settings give it within 0.01 % since Newton's small-update test
/// counts only full steps (unit test
/// `runner::tests::the_default_solver_gives_the_converged_peak`).
///
/// The open-loop tests' telescope speed minima: a cylinder pressed into its
/// stop under full pressure has a friction band too stiff for one RK4 step
/// (see `tests/end_stops.rs`), which left a spurious velocity in the
/// baseline. The mechanics substeps there now. `slew-test`: the telescope at
/// rest against its inner stop, −1.04e-5 m/s in the baseline, −1.57e-6 m/s at
/// 0.25 ms (held to that). `telescope-test`: the retraction's peak, whose
/// start leaves the outer stop, −0.81794 in the baseline and −0.80535 m/s at
/// 0.25 ms; the default step now gives −0.81577, nearer the converged answer,
/// and is held to that (the 1.3 % left is the step's own, measured at 1, 0.5
/// and 0.25 ms: −0.8089, −0.8062, −0.8054). And its rod side's peak: the
/// baseline's 449.7 bar was that spurious velocity pumping the trapped
/// chamber up during the 11 s hold at the inner stop (held longer it reached
/// 2000 bar and the run diverged); the trapped peak is 211.45 bar at 0.25 ms
/// and 210.64 bar at the default step, held to that. `slew-test`'s telescope
/// rod side, at rest against the stop: 3.181 bar in the baseline, 3.1019 at
/// 0.25 ms, 3.1079 at the default step (held to the converged answer).
const CORRECTED: &[(&str, &str, &str, f64, f64)] = &[
    (
        "amc-irregular",
        "enhanced",
        "p_luff_b_bar.max",
        46.57847189646495,
        46.2133,
    ),
    (
        "slew-test",
        "reference",
        "tele_cyl_vel_m_s.min",
        -1.040843509208054e-5,
        -1.5729e-6,
    ),
    (
        "slew-test",
        "enhanced",
        "tele_cyl_vel_m_s.min",
        -1.040843509208054e-5,
        -1.5729e-6,
    ),
    (
        "telescope-test",
        "reference",
        "tele_cyl_vel_m_s.min",
        -0.8179427069425058,
        -0.81577,
    ),
    (
        "telescope-test",
        "enhanced",
        "tele_cyl_vel_m_s.min",
        -0.8179427069425058,
        -0.81577,
    ),
    ("slew-test", "reference", "p_tele_b_bar.max", 3.180922674857383, 3.1019),
    ("slew-test", "enhanced", "p_tele_b_bar.max", 3.180922674857383, 3.1019),
    (
        "telescope-test",
        "reference",
        "p_tele_b_bar.max",
        449.7223168067503,
        210.639,
    ),
    (
        "telescope-test",
        "enhanced",
        "p_tele_b_bar.max",
        449.7223168067503,
        210.639,
    ),
];

/// The key figures of a summary: compensation, residuals, force
/// extremes, peak speeds and pressures.
fn key_figures(s: &Value) -> Vec<(String, Option<f64>)> {
    let mut out = Vec::new();
    for k in [
        "compensation_x",
        "compensation_z",
        "residual_tip_range_x_m",
        "residual_tip_range_z_m",
    ] {
        out.push((k.to_string(), s[k].as_f64()));
    }
    for k in ["min", "mean", "max"] {
        out.push((
            format!("contact_force_after_settle_n.{k}"),
            s["contact_force_after_settle_n"][k].as_f64(),
        ));
    }
    out.push(("contact_force_n.max".into(), s["contact_force_n"]["max"].as_f64()));
    for k in [
        "luff_cyl_vel_m_s",
        "tele_cyl_vel_m_s",
        "slew_rate_rpm",
        "motor_speed_rad_s",
    ] {
        for m in ["min", "max"] {
            out.push((format!("{k}.{m}"), s[k][m].as_f64()));
        }
    }
    if let Some(obj) = s.as_object() {
        for (k, v) in obj.iter().filter(|(k, _)| k.ends_with("_bar")) {
            out.push((format!("{k}.max"), v["max"].as_f64()));
        }
    }
    // by name: a summary's keys and a stored one's come in their own orders
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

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

fn runs<'a>(file: &'a Value, scenario: &str) -> Vec<&'a Value> {
    file["runs"]
        .as_array()
        .expect("runs")
        .iter()
        .filter(|r| r["scenario"] == scenario)
        .collect()
}

fn check(scenario: &str) {
    let reference: Value = serde_json::from_str(REFERENCE).expect("reference parses");
    let baseline: Value = serde_json::from_str(BASELINE).expect("baseline parses");
    let want = runs(&reference, scenario);
    assert_eq!(want.len(), 2, "{scenario}: one reference per preset");
    for r in want {
        let preset = r["preset"].as_str().expect("preset");
        let scratch = scratch(&format!("baseline-{scenario}-{preset}"));
        let dir = scratch.to_path_buf();
        let opts = RunOptions {
            out_dir: dir.clone(),
            duration_s: r["duration_s"].as_f64(),
            dt_s: None,
            sample_hz: 10.0,
            progress: false,
            controller: Some(preset.into()),
            scene: Default::default(),
            plots: false,
            exact_trace: false,
        };
        let sc = Scenario::load(scenario).expect("built-in loads");
        let summary = run(&sc, &opts, &AtomicBool::new(false)).expect("runs");
        let trace = std::fs::read_to_string(dir.join("trace.csv")).expect("a trace");
        let _ = std::fs::remove_dir_all(&dir);
        // the trace itself, byte for byte (its FNV-1a 64 at 10 rows a second)
        assert_eq!(
            gangway_sim::record::fnv64(&trace),
            r["trace_fnv64"].as_str().expect("a stored trace hash"),
            "{scenario} / {preset}: the trace changed"
        );
        let got = serde_json::to_value(&summary).expect("serialises");
        let mut diffs = Vec::new();
        diff("summary", &r["summary"], &got, &mut diffs);
        assert!(diffs.is_empty(), "{scenario} / {preset} changed:\n{}", diffs.join("\n"));
        // and within 0.2 % of the earlier build's figures
        if CONTROLLER_CHANGED.contains(&scenario) {
            continue;
        }
        let old = runs(&baseline, scenario)
            .into_iter()
            .find(|b| b["preset"] == preset)
            .expect("a baseline per preset");
        let old = key_figures(&old["summary"]);
        let new = key_figures(&got);
        assert_eq!(old.len(), new.len());
        for ((k, a), (k_new, b)) in old.iter().zip(&new) {
            assert_eq!(k, k_new, "{scenario} / {preset}: the key figures differ in their names");
            let corrected = CORRECTED
                .iter()
                .find(|c| c.0 == scenario && c.1 == preset && c.2 == k)
                .map(|c| {
                    assert_eq!(
                        *a,
                        Some(c.3),
                        "{scenario} / {preset}: {k}'s baseline is not the corrected one"
                    );
                    Some(c.4)
                });
            let a = &corrected.unwrap_or(*a);
            let ok = match (a, b) {
                (Some(a), Some(b)) => {
                    (a - b).abs() <= KEY_REL_TOL * a.abs().max(b.abs()) || (a - b).abs() <= KEY_ABS_TOL
                }
                (a, b) => a == b,
            };
            assert!(
                ok,
                "{scenario} / {preset}: {k} moved from {a:?} to {b:?} (more than 0.2 %)"
            );
        }
        // the same alarms (the solver's own alarm is new: it reports the steps above)
        let raised: Vec<&str> = summary
            .machine_alarms()
            .map(|(k, _)| k)
            .filter(|k| *k != "solver_unconverged")
            .collect();
        assert_eq!(raised, {
            let a = &runs(&baseline, scenario)
                .into_iter()
                .find(|b| b["preset"] == preset)
                .expect("baseline")["summary"]["alarms"];
            a.as_object()
                .expect("alarms")
                .keys()
                .map(String::as_str)
                .collect::<Vec<_>>()
        });
        // no step is accepted unconverged
        assert_eq!(
            summary.unconverged_steps, 0,
            "{scenario} / {preset}: {} unconverged steps",
            summary.unconverged_steps
        );
        // and none is silent: each is listed with its time and raises the alarm
        assert_eq!(summary.unconverged_at_s.len() as u64, summary.unconverged_steps);
        assert_eq!(
            summary.conditions.contains_key("solver_unconverged"),
            summary.unconverged_steps > 0
        );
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
