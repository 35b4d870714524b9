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

mod scratch;
use gangway_sim::drive::runner::{run_with, RunOptions};
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::output::trace::{RunInfo, Summary, SummaryBuilder};
use gangway_sim::plant::scene::Scene;
use gangway_sim::plant::sim::Sample;
use scratch::scratch;
use std::sync::atomic::AtomicBool;

const FINE_DT_S: f64 = 0.25e-3;

struct Run {
    summary: Summary,
    /// The summary's extremes over the rows after the settling time.
    settled: Summary,
}

fn run(scenario: &str, controller: Option<&str>, duration_s: Option<f64>, dt_s: Option<f64>, rows_hz: f64) -> Run {
    let sc = Scenario::load(scenario).unwrap();
    let scratch = scratch(&format!(
        "conv-{scenario}-{}-{}",
        controller.unwrap_or("default"),
        dt_s.map_or("default".into(), |d| d.to_string())
    ));
    let dir = scratch.to_path_buf();
    let opts = RunOptions {
        out_dir: dir.clone(),
        duration_s,
        dt_s,
        sample_hz: rows_hz,
        progress: false,
        controller: controller.map(String::from),
        scene: Default::default(),
        plots: false,
        exact_trace: false,
    };
    let scene = Scene::builtin(&sc.vessel).unwrap();
    let dt = dt_s.unwrap_or(scene.params.simulation.dt_s);
    let mut settled = SummaryBuilder::new(dt, scene.model.limits);
    let summary = run_with(
        &sc,
        &opts,
        &AtomicBool::new(false),
        &mut |s: &Sample| {
            let step = (s.t_s / dt).round() as u64;
            if step >= settled.settle_step() {
                settled.add(step, s)
            }
        },
        &mut [],
    )
    .expect("the scenario runs");
    let settled = settled.finish(RunInfo {
        scenario: summary.scenario.clone(),
        status: summary.status.clone(),
        wall_time_s: 0.0,
        newton_iterations: 0,
        substepped_steps: summary.substepped_steps,
        unconverged_steps: summary.unconverged_steps,
        controller: summary.controller.clone(),
        refusals: Vec::new(),
        alarm_log: Vec::new(),
        alarm_log_dropped: 0,
    });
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
    let (peaks, after) = if peaks_after_settling {
        (&r.settled, " after settling")
    } else {
        (s, "")
    };
    for k in keys {
        let e = peaks.extreme(k).unwrap_or_else(|| panic!("{k} in the summary"));
        // a pressure's peak; a speed's both extremes
        v.push((format!("{k} max{after}"), e.max, Tol::Rel));
        if !k.ends_with("_bar") {
            v.push((format!("{k} min{after}"), e.min, Tol::Rel));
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
    // matched by name: a figure missing from either run fails, never shifts
    // the pairs
    let names = |v: &[(String, f64, Tol)]| v.iter().map(|(n, ..)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&c), names(&f), "{scenario}: the two runs give different figures");
    for (name, a, tol) in &c {
        let b = &f.iter().find(|(n, ..)| n == name).expect("matched above").1;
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
