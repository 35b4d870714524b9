//! The open-loop scenarios of model equations §8 against what the physics implies, every
//! expectation computed from the parameter file (not typed in).

mod scratch;
use gangway_sim::config::params::Params;
use gangway_sim::drive::runner::{run, RunOptions, Summary};
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::RunStatus;
use gangway_sim::plant::hydraulics::{Cylinder, BAR, L_MIN};
use scratch::{scratch, Scratch};
use std::collections::HashMap;
use std::sync::atomic::AtomicBool;

struct Trace {
    cols: HashMap<String, Vec<f64>>,
}

impl Trace {
    fn col(&self, name: &str) -> &[f64] {
        &self.cols[name]
    }
}

fn out_dir(tag: &str) -> Scratch {
    scratch(&format!("test-{tag}"))
}

fn run_scenario(name: &str, dt: Option<f64>, tag: &str) -> (Summary, Trace) {
    let scenario = Scenario::load(name).unwrap();
    let dir = out_dir(tag);
    let opts = RunOptions {
        out_dir: dir.to_path_buf(),
        duration_s: None,
        dt_s: dt,
        sample_hz: 100.0,
        progress: false,
        controller: None,
        scene: Default::default(),
        plots: true,
        exact_trace: false,
    };
    let summary = run(&scenario, &opts, &AtomicBool::new(false)).expect("scenario runs");
    let mut reader = csv::Reader::from_path(dir.join("trace.csv")).unwrap();
    let headers: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let mut cols: HashMap<String, Vec<f64>> = headers.iter().map(|h| (h.clone(), vec![])).collect();
    for rec in reader.records() {
        let rec = rec.unwrap();
        for (h, v) in headers.iter().zip(rec.iter()) {
            if let Ok(x) = v.parse::<f64>() {
                cols.get_mut(h).unwrap().push(x);
            }
        }
    }
    for f in ["summary.json", "actuators.png", "pressures.png", "tip.png"] {
        assert!(
            dir.join(f).metadata().map(|m| m.len() > 1000).unwrap_or(false),
            "{f} written"
        );
    }
    (summary, Trace { cols })
}

/// Median of `signal` over the rows where `u` has `sign` and the actuator has
/// been moving for a second (steady state), excluding the stop.
fn steady(trace: &Trace, u: &str, signal: &str, sign: f64) -> f64 {
    let (t, uu, s) = (trace.col("t_s"), trace.col(u), trace.col(signal));
    let start = (0..t.len()).find(|&i| uu[i] * sign > 0.5).unwrap();
    // the rows while moving (not resting at the stop, where only noise is left)
    let fastest = (0..t.len()).map(|i| s[i] * sign).fold(0.0, f64::max);
    let mut vals: Vec<f64> = (0..t.len())
        .filter(|&i| uu[i] * sign > 0.5 && t[i] > t[start] + 2.0 && s[i] * sign > 0.2 * fastest)
        .map(|i| s[i])
        .collect();
    vals.sort_by(f64::total_cmp);
    assert!(vals.len() > 50, "{signal}: {} steady samples", vals.len());
    vals[vals.len() / 2]
}

fn no_bad_pressures(trace: &Trace) {
    for c in [
        "p_pump_pa",
        "p_slew_a_pa",
        "p_slew_b_pa",
        "p_luff_a_pa",
        "p_luff_b_pa",
        "p_tele_a_pa",
        "p_tele_b_pa",
        "min_pressure_pa",
    ] {
        assert!(
            trace.col(c).iter().all(|p| p.is_finite() && *p >= 0.0),
            "{c} negative or NaN"
        );
    }
}

#[test]
fn telescope_test_speeds_and_relief_pressure() {
    let p = Params::builtin().hydraulics;
    let (summary, trace) = run_scenario("telescope-test", None, "tele");
    assert_eq!(summary.status, RunStatus::Completed);
    no_bad_pressures(&trace);
    let (ap, ar) = Cylinder::areas_from_diameters(p.telescope.piston_diameter_m, p.telescope.rod_diameter_m);
    let q = p.telescope.dcv_q_nom_l_min * L_MIN;
    let (out, back) = (
        steady(&trace, "u_tele", "tele_cyl_vel_m_s", 1.0),
        -steady(&trace, "u_tele", "tele_cyl_vel_m_s", -1.0),
    );
    // nominal DCV flow over piston / annulus area, a little less for PCV throttling
    for (v, nominal, what) in [(out, q / ap, "extending"), (back, q / ar, "retracting")] {
        assert!(
            v < nominal && v > 0.9 * nominal,
            "{what}: {v:.4} m/s vs nominal {nominal:.4} m/s"
        );
    }
    // at the outer stop the piston side sits at the relief setting (+ the relief's own drop)
    let (t, pa) = (trace.col("t_s"), trace.col("p_tele_a_pa"));
    let at_stop: Vec<f64> = (0..t.len())
        .filter(|&i| t[i] > 10.0 && t[i] < 11.0)
        .map(|i| pa[i])
        .collect();
    let crack = p.telescope.relief_crack_bar * BAR + p.fluid.tank_pressure_bar * BAR;
    let most = crack + p.fluid.valve_dp_nom_bar * BAR * 1.25;
    assert!(
        at_stop.iter().all(|x| *x > crack && *x < most),
        "stop pressure {:.2} bar",
        at_stop[0] / BAR
    );
}

#[test]
fn luff_test_speeds_and_relief_pressure() {
    let p = Params::builtin().hydraulics;
    let (summary, trace) = run_scenario("luff-test", None, "luff");
    assert_eq!(summary.status, RunStatus::Completed);
    no_bad_pressures(&trace);
    let (ap, ar) = Cylinder::areas_from_diameters(p.luff.piston_diameter_m, p.luff.rod_diameter_m);
    let q = p.luff.dcv_q_nom_l_min * L_MIN;
    let (out, back) = (
        steady(&trace, "u_luff", "luff_cyl_vel_m_s", 1.0),
        -steady(&trace, "u_luff", "luff_cyl_vel_m_s", -1.0),
    );
    for (v, nominal, what) in [(out, q / ap, "extending"), (back, q / ar, "retracting")] {
        assert!(
            v < nominal && v > 0.9 * nominal,
            "{what}: {v:.4} m/s vs nominal {nominal:.4} m/s"
        );
    }
    let (t, pa) = (trace.col("t_s"), trace.col("p_luff_a_pa"));
    let at_stop: Vec<f64> = (0..t.len())
        .filter(|&i| t[i] > 10.0 && t[i] < 12.0)
        .map(|i| pa[i])
        .collect();
    let crack = p.luff.relief_crack_bar * BAR + p.fluid.tank_pressure_bar * BAR;
    let most = crack + p.fluid.valve_dp_nom_bar * BAR * 1.25;
    assert!(
        at_stop.iter().all(|x| *x > crack && *x < most),
        "stop pressure {:.2} bar",
        at_stop[0] / BAR
    );
    // the boom reached both ends of its range
    let luff = trace.col("luff_rad");
    assert!(luff.iter().cloned().fold(f64::MIN, f64::max) > 25f64.to_radians() - 0.01);
    assert!(luff.last().unwrap() < &(-15f64.to_radians() + 0.01));
}

#[test]
fn slew_test_reaches_about_2_rpm_within_2_s() {
    let p = Params::builtin().hydraulics;
    let (summary, trace) = run_scenario("slew-test", None, "slew");
    assert_eq!(summary.status, RunStatus::Completed);
    no_bad_pressures(&trace);
    // nominal: DCV flow through the motor's displacement, through the gear
    let q = p.slew.dcv_q_nom_l_min * L_MIN;
    let rpm_nominal =
        q / (p.slew.motor_displacement_cm3_rev * 1e-6) * 60.0 / Params::builtin().actuators.slew_gear_ratio;
    assert!(
        (rpm_nominal - 2.0).abs() < 1e-9,
        "20 l/min through 20 cm³/rev at 500:1 is 2 rpm"
    );
    let rpm: Vec<f64> = trace
        .col("slew_rate_rad_s")
        .iter()
        .map(|w| w * 60.0 / std::f64::consts::TAU)
        .collect();
    let v = steady(&trace, "u_slew", "slew_rate_rad_s", 1.0) * 60.0 / std::f64::consts::TAU;
    assert!(v < rpm_nominal && v > 0.9 * rpm_nominal, "steady {v:.3} rpm");
    let t = trace.col("t_s");
    let reached = (0..t.len()).find(|&i| rpm[i] > 0.9 * v).map(|i| t[i]).unwrap();
    assert!(
        reached - 0.5 < 2.0,
        "90 % of the steady speed at {:.2} s after the command",
        reached - 0.5
    );
    let v_back = -steady(&trace, "u_slew", "slew_rate_rad_s", -1.0) * 60.0 / std::f64::consts::TAU;
    assert!(
        v_back < rpm_nominal && v_back > 0.9 * rpm_nominal,
        "back {v_back:.3} rpm"
    );
}

/// The open-loop tests' key results (model equations §8): steady speeds each way and the
/// piston-side pressure held at the stop.
fn key_results(name: &str, trace: &Trace) -> Vec<(String, f64)> {
    let median_between = |col: &str, t0: f64, t1: f64| {
        let t = trace.col("t_s");
        let mut v: Vec<f64> = (0..t.len())
            .filter(|&i| t[i] > t0 && t[i] < t1)
            .map(|i| trace.col(col)[i])
            .collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    match name {
        "slew-test" => vec![
            ("slew rate +".into(), steady(trace, "u_slew", "slew_rate_rad_s", 1.0)),
            ("slew rate −".into(), steady(trace, "u_slew", "slew_rate_rad_s", -1.0)),
        ],
        "luff-test" => vec![
            (
                "luff cylinder +".into(),
                steady(trace, "u_luff", "luff_cyl_vel_m_s", 1.0),
            ),
            (
                "luff cylinder −".into(),
                steady(trace, "u_luff", "luff_cyl_vel_m_s", -1.0),
            ),
            ("luff stop pressure".into(), median_between("p_luff_a_pa", 10.0, 12.0)),
        ],
        _ => vec![
            (
                "telescope cylinder +".into(),
                steady(trace, "u_tele", "tele_cyl_vel_m_s", 1.0),
            ),
            (
                "telescope cylinder −".into(),
                steady(trace, "u_tele", "tele_cyl_vel_m_s", -1.0),
            ),
            (
                "telescope stop pressure".into(),
                median_between("p_tele_a_pa", 10.0, 11.0),
            ),
        ],
    }
}

#[test]
fn key_results_hold_at_a_quarter_of_the_step() {
    let dt = Params::builtin().simulation.dt_s;
    for name in ["slew-test", "luff-test", "telescope-test"] {
        let (sa, a) = run_scenario(name, None, &format!("{name}-dt"));
        let (sb, b) = run_scenario(name, Some(dt / 4.0), &format!("{name}-dt4"));
        for ((what, x), (_, y)) in key_results(name, &a).into_iter().zip(key_results(name, &b)) {
            eprintln!(
                "{name}: {what}: {x:.6e} at dt, {y:.6e} at dt/4 ({:+.3} %)",
                100.0 * (x - y) / y
            );
            assert!(
                (x - y).abs() <= 0.01 * y.abs(),
                "{name}: {what} {x:.5} at dt vs {y:.5} at dt/4"
            );
        }
        // transient extremes (valve opening and reversal ringing) for the record
        for (what, x, y) in [
            (
                "peak luff cyl speed",
                extreme(&sa, "luff_cyl_vel_m_s").peak_abs(),
                extreme(&sb, "luff_cyl_vel_m_s").peak_abs(),
            ),
            (
                "peak tele cyl speed",
                extreme(&sa, "tele_cyl_vel_m_s").peak_abs(),
                extreme(&sb, "tele_cyl_vel_m_s").peak_abs(),
            ),
            (
                "peak pump pressure",
                extreme(&sa, "p_pump_bar").max,
                extreme(&sb, "p_pump_bar").max,
            ),
        ] {
            eprintln!(
                "{name}: transient {what}: {x:.4} at dt, {y:.4} at dt/4 ({:+.2} %)",
                100.0 * (x - y) / y
            );
        }
    }
}

#[test]
fn runs_are_deterministic_bit_for_bit() {
    let scenario = Scenario::load("telescope-test").unwrap();
    let read = |tag: &str| {
        let dir = out_dir(tag);
        // every trace number with all its bits, at every step
        let opts = RunOptions {
            duration_s: Some(4.0),
            sample_hz: 500.0,
            exact_trace: true,
            ..RunOptions::quiet(dir.to_path_buf())
        };
        let mut summary = run(&scenario, &opts, &AtomicBool::new(false)).unwrap();
        let text = std::fs::read(dir.join("trace.csv")).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        // the summary's numbers at full precision (JSON's shortest exact
        // form), but the wall clock's
        (summary.wall_time_s, summary.real_time_factor) = (0.0, 0.0);
        (text, serde_json::to_string(&summary).unwrap())
    };
    let (a, b) = (read("det-a"), read("det-b"));
    assert_eq!(a.0, b.0, "the exact traces differ");
    assert_eq!(a.1, b.1, "the summaries differ in their bits");
}

fn extreme(s: &gangway_sim::drive::runner::Summary, key: &str) -> gangway_sim::output::trace::Range {
    s.extreme(key).unwrap_or_else(|| panic!("summary has no {key}"))
}
