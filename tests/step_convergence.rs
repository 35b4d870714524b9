//! Every key figure at the default step agrees with the converged answer:
//! the same scenario at 0.25 ms (an eighth of the step; the controller stays
//! at its 500 Hz). Tolerances: 2 % of the value, 1 mm for the residual tip
//! ranges, 0.3 points for the compensation ratios.
//!
//! In the two scenarios that start with the bumper on the platform, the first
//! 0.05 s is a transient out of an initial state that is not in equilibrium
//! (the chambers at their start pressure, the bumper already pressed): its
//! peaks are not step-converged (they are reported, see the book's
//! step-convergence chapter), so there the peaks are taken after the settling
//! time.

use gangway_sim::runner::{run_with, RunOptions, Summary};
use gangway_sim::scenario::Scenario;
use gangway_sim::Sample;
use std::collections::BTreeMap;
use std::sync::atomic::AtomicBool;

const FINE_DT_S: f64 = 0.25e-3;

/// The peaks a summary gives, over the whole run or from the rows after `from_s`.
#[derive(Default)]
struct Peaks(BTreeMap<String, (f64, f64)>);

impl Peaks {
    fn add(&mut self, key: &str, v: f64) {
        let e = self
            .0
            .entry(key.to_string())
            .or_insert((f64::INFINITY, f64::NEG_INFINITY));
        e.0 = e.0.min(v);
        e.1 = e.1.max(v);
    }
    fn sample(&mut self, s: &Sample) {
        let p = &s.pressures;
        for (k, v) in [
            ("p_luff_a_bar", p.luff.a_pa),
            ("p_luff_b_bar", p.luff.b_pa),
            ("p_tele_a_bar", p.tele.a_pa),
            ("p_tele_b_bar", p.tele.b_pa),
            ("p_slew_a_bar", p.slew.a_pa),
            ("p_slew_b_bar", p.slew.b_pa),
        ] {
            self.add(k, v / 1e5);
        }
        let a = &s.actuators;
        self.add("luff_cyl_vel_m_s", a.luff_cylinder.velocity_m_s);
        self.add("tele_cyl_vel_m_s", a.tele_cylinder.velocity_m_s);
        self.add("motor_speed_rad_s", a.motor_speed_rad_s);
    }
}

struct Run {
    summary: Summary,
    settled: Peaks,
}

fn run(scenario: &str, controller: Option<&str>, duration_s: Option<f64>, dt_s: Option<f64>, rows_hz: f64) -> Run {
    let sc = Scenario::load(scenario).unwrap();
    let dir = std::env::temp_dir().join(format!(
        "gangway-conv-{}-{scenario}-{}-{}",
        std::process::id(),
        controller.unwrap_or("default"),
        dt_s.map_or("default".into(), |d| d.to_string())
    ));
    let opts = RunOptions {
        out_dir: dir.clone(),
        duration_s,
        dt_s,
        sample_hz: rows_hz,
        progress: false,
        controller: controller.map(String::from),
        scene: Default::default(),
        plots: false,
    };
    let mut settled = Peaks::default();
    let settle = 3.0;
    let summary = run_with(
        &sc,
        &opts,
        &AtomicBool::new(false),
        &mut |s: &Sample| {
            if s.t_s >= settle - 1e-9 {
                settled.sample(s)
            }
        },
        &mut |_| {},
    )
    .expect("the scenario runs");
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(summary.unconverged_steps, 0, "{scenario}: unconverged steps");
    Run { summary, settled }
}

/// The key figures: (name, value, tolerance kind).
fn figures(r: &Run, peaks_after_settling: bool) -> Vec<(String, f64, Tol)> {
    let s = &r.summary;
    let mut v = Vec::new();
    if let (Some(x), Some(z)) = (s.compensation_x, s.compensation_z) {
        v.push(("compensation x (%)".into(), 100.0 * x, Tol::Points));
        v.push(("compensation z (%)".into(), 100.0 * z, Tol::Points));
        v.push((
            "residual tip range x (mm)".into(),
            1e3 * s.residual_tip_range_x_m,
            Tol::Mm,
        ));
        v.push((
            "residual tip range z (mm)".into(),
            1e3 * s.residual_tip_range_z_m,
            Tol::Mm,
        ));
    }
    let f = &s.contact_force_after_settle_n;
    if f.max > 0.0 {
        v.push(("force min (N)".into(), f.min, Tol::Rel));
        v.push(("force max (N)".into(), f.max, Tol::Rel));
    }
    let keys = [
        "p_luff_a_bar",
        "p_luff_b_bar",
        "p_tele_a_bar",
        "p_tele_b_bar",
        "p_slew_a_bar",
        "p_slew_b_bar",
        "luff_cyl_vel_m_s",
        "tele_cyl_vel_m_s",
        "motor_speed_rad_s",
    ];
    for k in keys {
        let (lo, hi) = if peaks_after_settling {
            r.settled.0[k]
        } else {
            let e = s.extreme(k).unwrap_or_else(|| panic!("{k} in the summary"));
            (e.min, e.max)
        };
        let after = if peaks_after_settling { " after settling" } else { "" };
        // a speed's both extremes; a pressure's peak
        if k.ends_with("_bar") {
            v.push((format!("{k} max{after}"), hi, Tol::Rel));
        } else {
            v.push((format!("{k} max{after}"), hi, Tol::Rel));
            v.push((format!("{k} min{after}"), lo, Tol::Rel));
        }
    }
    v
}

#[derive(Clone, Copy, Debug)]
enum Tol {
    /// 2 % of the converged value (or 1e-4 of the unit, for a value near 0).
    Rel,
    /// 1 mm.
    Mm,
    /// 0.3 percentage points.
    Points,
}

impl Tol {
    fn holds(self, coarse: f64, fine: f64) -> bool {
        let d = (coarse - fine).abs();
        match self {
            Tol::Rel => d <= 0.02 * fine.abs() || d <= 1e-4,
            Tol::Mm => d <= 1.0,
            Tol::Points => d <= 0.3,
        }
    }
}

fn converged(scenario: &str, controller: Option<&str>, duration_s: Option<f64>, peaks_after_settling: bool) {
    let rows_hz = if duration_s.is_some_and(|d| d > 100.0) {
        10.0
    } else {
        500.0
    };
    let coarse = run(scenario, controller, duration_s, None, rows_hz);
    let fine = run(scenario, controller, duration_s, Some(FINE_DT_S), rows_hz);
    let (c, f) = (
        figures(&coarse, peaks_after_settling),
        figures(&fine, peaks_after_settling),
    );
    let mut failed = Vec::new();
    for ((name, a, tol), (_, b, _)) in c.iter().zip(&f) {
        let ok = tol.holds(*a, *b);
        println!(
            "{scenario}/{}: {name}: {a:.5} at the default step, {b:.5} at 0.25 ms{}",
            controller.unwrap_or("default"),
            if ok { "" } else { "  <- outside" }
        );
        if !ok {
            failed.push(format!("{name}: {a} against {b} ({tol:?})"));
        }
    }
    assert!(failed.is_empty(), "{scenario}: not step-converged: {failed:#?}");
}

#[test]
fn amc_is_step_converged() {
    converged("amc", None, None, false);
}

#[test]
fn amc_loaded_is_step_converged() {
    converged("amc-loaded", None, None, false);
}

#[test]
fn amc_loaded_enhanced_is_step_converged() {
    converged("amc-loaded", Some("enhanced"), None, false);
}

#[test]
fn amc_contact_is_step_converged() {
    converged("amc-contact", None, None, true);
}

#[test]
fn bumper_enhanced_is_step_converged_and_meets_its_band() {
    converged("bumper", Some("enhanced"), None, true);
    // the enhanced preset's goal, at both steps: the force within ±10 % of F_d
    for dt in [None, Some(FINE_DT_S)] {
        let r = run("bumper", Some("enhanced"), None, dt, 10.0);
        let f = &r.summary.contact_force_after_settle_n;
        assert!(
            f.min >= 3600.0 && f.max <= 4400.0,
            "at {dt:?}: [{}, {}] N outside 4000 N ± 10 %",
            f.min,
            f.max
        );
    }
}

#[test]
fn amc_irregular_is_step_converged_over_600_s() {
    converged("amc-irregular", None, Some(600.0), false);
}

#[test]
fn the_open_loop_tests_are_step_converged() {
    for s in ["slew-test", "luff-test", "telescope-test"] {
        converged(s, None, None, false);
    }
}

#[test]
fn bumper_reference_is_step_converged() {
    // without the pressure feedback a limit cycle (the telescope's oil
    // column, unstable at 500 Hz); with it the loop settles, and is judged
    // as the others
    converged("bumper", Some("reference"), None, true);
}
