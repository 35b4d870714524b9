//! Results unchanged. Every built-in scenario, with both presets:
//! - writes the same trace bit for bit: the exact trace (every number as the
//!   shortest text that reads back as the same f64, 10 rows a second) hashes
//!   to the FNV-1a 64 stored in `tests/data/exact/`;
//! - gives the same summary bit for bit: a hash of every number's f64 bits,
//!   with its path, stored beside it;
//! - and, for a readable account of what moved, the summary stored in
//!   `tests/data/reference_summaries.json` (ten digits) within 1e-9.
//!
//! Those are regression baselines: this code's own answers, kept so that a
//! change of them is seen and said. `GANGWAY_UPDATE_EXACT=1 cargo test --test
//! baseline` writes them again after a deliberate change of the model.
//!
//! Independent truths, where they exist: the open-loop runs keep their key
//! figures within 0.2 % of `tests/data/baseline_summaries.json`, stored from
//! an earlier build of the same model. The two builds differ by two
//! numerical changes since: the hydraulic Jacobian's stiffness term below the
//! cavitation knee and a Newton cap of 24, which made thousands of
//! unconverged steps converge. A few baseline figures were numerically wrong;
//! they are held to the converged answer, the same run at 0.25 ms, within
//! the default step's own measured error ([`CONVERGED`]). The closed-loop
//! runs ([`CLOSED_LOOP`]) have no earlier build of the same machine: both
//! presets have since gained dynamic pressure feedback. They are held to
//! their converged answers, at half and a quarter of the step, by
//! `tests/step_convergence.rs`.
//!
//! Wall time and real-time factor are not results and are not stored.

mod scratch;
use gangway_sim::drive::runner::{run, RunOptions};
use gangway_sim::drive::scenario::Scenario;
use scratch::scratch;
use serde_json::Value;
use std::sync::atomic::AtomicBool;

const BASELINE: &str = include_str!("data/baseline_summaries.json");
const REFERENCE: &str = include_str!("data/reference_summaries.json");
const REL_TOL: f64 = 1e-9;
/// The bound on the key figures after a numerical change.
const KEY_REL_TOL: f64 = 2e-3;
/// Both figures under this are numerical noise in every unit used (m, m/s,
/// rpm, bar, N, ratio): the speeds of a joint that stands still, 1e-16 rpm
/// of slew in a luff test, 1.7e-9 m/s of luff in a slew test. 150 times
/// below the smallest figure held ([`CONVERGED`]'s 1.57e-6 m/s).
const NOISE_FLOOR: f64 = 1e-8;

/// The closed-loop scenarios: their controllers changed after the earlier
/// build was stored (dynamic pressure feedback on the luff and the
/// telescope), so that build describes another machine there.
const CLOSED_LOOP: &[&str] = &["demo", "amc", "amc-loaded", "amc-contact", "bumper", "amc-irregular"];

/// Figures of the earlier build found numerically wrong, held instead to the
/// converged answer (the same run at 0.25 ms) within the default step's own
/// error, measured: (scenario, preset, figure, the earlier build's, the
/// converged answer, the bound, relative).
///
/// The open-loop tests' telescope speed minima: a cylinder pressed into its
/// stop under full pressure has a friction band too stiff for one RK4 step
/// (see `tests/end_stops.rs`), which left a spurious velocity in the earlier
/// build. The mechanics substeps there now. `slew-test`: the telescope at
/// rest against its inner stop, −1.04e-5 m/s then, −1.5729e-6 m/s at 0.25 ms;
/// the default step gives −1.6587e-6, 5.5 % off (bound 6 %). `telescope-test`:
/// the retraction's peak, whose start leaves the outer stop, −0.81794 then,
/// −0.80535 m/s at 0.25 ms; the default step gives −0.81577, 1.29 % off
/// (bound 1.5 %; measured at 1, 0.5 and 0.25 ms: −0.8089, −0.8062, −0.8054).
/// Its rod side's peak: the earlier 449.7 bar was that spurious velocity
/// pumping the trapped chamber up during the 11 s hold at the inner stop
/// (held longer it reached 2000 bar and the run diverged); 211.45 bar at
/// 0.25 ms, 210.64 at the default step, 0.38 % off (bound 0.5 %).
/// `slew-test`'s telescope rod side at rest against the stop: 3.181 bar
/// then, 3.1019 at 0.25 ms, 3.1079 at the default step, 0.19 % off (bound
/// 0.25 %).
const CONVERGED: &[(&str, &str, &str, f64, f64, f64)] = &[
    (
        "slew-test",
        "reference",
        "tele_cyl_vel_m_s.min",
        -1.040843509208054e-5,
        -1.5729e-6,
        0.06,
    ),
    (
        "slew-test",
        "enhanced",
        "tele_cyl_vel_m_s.min",
        -1.040843509208054e-5,
        -1.5729e-6,
        0.06,
    ),
    (
        "telescope-test",
        "reference",
        "tele_cyl_vel_m_s.min",
        -0.8179427069425058,
        -0.80535,
        0.015,
    ),
    (
        "telescope-test",
        "enhanced",
        "tele_cyl_vel_m_s.min",
        -0.8179427069425058,
        -0.80535,
        0.015,
    ),
    (
        "slew-test",
        "reference",
        "p_tele_b_bar.max",
        3.180922674857383,
        3.1019,
        0.0025,
    ),
    (
        "slew-test",
        "enhanced",
        "p_tele_b_bar.max",
        3.180922674857383,
        3.1019,
        0.0025,
    ),
    (
        "telescope-test",
        "reference",
        "p_tele_b_bar.max",
        449.7223168067503,
        211.45,
        0.005,
    ),
    (
        "telescope-test",
        "enhanced",
        "p_tele_b_bar.max",
        449.7223168067503,
        211.45,
        0.005,
    ),
];

/// FNV-1a 64 over every number of a summary as its f64 bits (integers as
/// they are) and every string, each with its path, in the summary's order;
/// wall time and real-time factor left out.
fn summary_bits_fnv64(v: &Value) -> String {
    fn walk(path: &str, v: &Value, out: &mut String) {
        match v {
            Value::Number(n) if n.is_f64() => {
                out.push_str(&format!("{path}=f{:016x}\n", n.as_f64().unwrap_or(f64::NAN).to_bits()))
            }
            Value::Number(n) => out.push_str(&format!("{path}=i{n}\n")),
            Value::Object(o) => {
                for (k, x) in o
                    .iter()
                    .filter(|(k, _)| *k != "wall_time_s" && *k != "real_time_factor")
                {
                    walk(&format!("{path}.{k}"), x, out);
                }
            }
            Value::Array(a) => {
                for (k, x) in a.iter().enumerate() {
                    walk(&format!("{path}[{k}]"), x, out);
                }
            }
            other => out.push_str(&format!("{path}={other}\n")),
        }
    }
    let mut text = String::new();
    walk("summary", v, &mut text);
    gangway_sim::drive::record::fnv64(&text)
}

/// The stored exact hashes of a run: (trace, summary bits).
fn exact_hashes(scenario: &str, preset: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/exact")
        .join(format!("{scenario}-{preset}.txt"))
}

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
            exact_trace: true,
        };
        let sc = Scenario::load(scenario).expect("built-in loads");
        let summary = run(&sc, &opts, &AtomicBool::new(false)).expect("runs");
        let trace = std::fs::read_to_string(dir.join("trace.csv")).expect("a trace");
        let _ = std::fs::remove_dir_all(&dir);
        let got = serde_json::to_value(&summary).expect("serialises");
        // the exact trace and the summary's bits
        let hashes = format!(
            "trace {}\nsummary {}\n",
            gangway_sim::drive::record::fnv64(&trace),
            summary_bits_fnv64(&got)
        );
        let stored = exact_hashes(scenario, preset);
        if std::env::var_os("GANGWAY_UPDATE_EXACT").is_some() {
            std::fs::write(&stored, &hashes).expect("writes the hashes");
        }
        let want_hashes = std::fs::read_to_string(&stored)
            .unwrap_or_else(|e| panic!("{}: {e} (GANGWAY_UPDATE_EXACT=1 writes it)", stored.display()));
        assert_eq!(
            hashes, want_hashes,
            "{scenario} / {preset}: the exact trace or the summary's bits changed"
        );
        let mut diffs = Vec::new();
        diff("summary", &r["summary"], &got, &mut diffs);
        assert!(diffs.is_empty(), "{scenario} / {preset} changed:\n{}", diffs.join("\n"));
        // and within 0.2 % of the earlier build's figures
        if CLOSED_LOOP.contains(&scenario) {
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
            let converged = CONVERGED.iter().find(|c| c.0 == scenario && c.1 == preset && c.2 == k);
            if let Some(c) = converged {
                assert_eq!(
                    *a,
                    Some(c.3),
                    "{scenario} / {preset}: {k}'s earlier figure is not the one held"
                );
            }
            let (a, tol) = match converged {
                Some(c) => (Some(c.4), c.5),
                None => (*a, KEY_REL_TOL),
            };
            let ok = match (a, b) {
                (Some(a), Some(b)) => {
                    (a - b).abs() <= tol * a.abs().max(b.abs()) || (a.abs() < NOISE_FLOOR && b.abs() < NOISE_FLOOR)
                }
                (a, b) => a == *b,
            };
            assert!(
                ok,
                "{scenario} / {preset}: {k} moved from {a:?} to {b:?} (more than {:.2} %)",
                100.0 * tol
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

/// The bits' hash sees one ulp of any figure, and nothing else moves it.
#[test]
fn one_ulp_of_a_figure_changes_the_summary_s_bits() {
    let v: Value = serde_json::json!({"a": 0.1, "b": {"c": 2.0, "n": 3}, "s": "x", "wall_time_s": 1.0});
    let base = summary_bits_fnv64(&v);
    assert_eq!(base, summary_bits_fnv64(&v.clone()));
    let mut w = v.clone();
    w["a"] = serde_json::json!(f64::from_bits(0.1f64.to_bits() + 1));
    assert_ne!(base, summary_bits_fnv64(&w));
    let mut w = v.clone();
    w["b"]["c"] = serde_json::json!(f64::from_bits(2.0f64.to_bits() - 1));
    assert_ne!(base, summary_bits_fnv64(&w));
    // the wall time is not a result
    let mut w = v.clone();
    w["wall_time_s"] = serde_json::json!(2.0);
    assert_eq!(base, summary_bits_fnv64(&w));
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
