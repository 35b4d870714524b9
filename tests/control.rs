//! Control (model equations §7 and §8): the reference scenarios with both presets, the mode
//! interlocks, saturation at the workspace limits, the MRU, and the pieces of
//! the enhanced controller against their own definitions.

mod scratch;
use gangway_sim::drive::runner::{run, RunOptions, Summary};
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::RunStatus;
use gangway_sim::plant::control::amc::dead_band_compensated;
use gangway_sim::plant::control::joint::low_pass;
use gangway_sim::plant::control::{Alarm, Mode, Mru, MruConfig};
use gangway_sim::plant::hydraulics::Dcv;
use gangway_sim::plant::hydraulics::Orifice;
use gangway_sim::plant::safety::Level;
use gangway_sim::plant::scene::Scene;
use gangway_sim::plant::sim::{Rig, SimOptions};
use gangway_sim::plant::vessel::{RegularConfig, VesselConfig, VesselState};
use nalgebra::Vector3;
use scratch::{scratch, Scratch};
use std::sync::atomic::AtomicBool;

fn out_dir(tag: &str) -> Scratch {
    scratch(&format!("control-{tag}"))
}

fn run_named(name: &str, preset: &str, duration: Option<f64>) -> Summary {
    let scenario = Scenario::load(name).unwrap();
    let dir = out_dir(&format!("{name}-{preset}-{}", duration.unwrap_or(0.0)));
    let opts = RunOptions {
        out_dir: dir.to_path_buf(),
        duration_s: duration,
        dt_s: None,
        sample_hz: 20.0,
        progress: false,
        controller: Some(preset.into()),
        scene: Default::default(),
        plots: true,
        exact_trace: false,
    };
    let s = run(&scenario, &opts, &AtomicBool::new(false)).expect("scenario runs");
    assert_eq!(s.status, RunStatus::Completed);
    assert_eq!(s.controller, preset);
    s
}

fn alarm_names(s: &Summary) -> Vec<String> {
    s.conditions.keys().cloned().collect()
}

#[test]
fn amc_reference_compensates_95_percent_without_alarms() {
    for name in ["amc", "amc-loaded"] {
        let s = run_named(name, "reference", None);
        let (cx, cz) = (s.compensation_x.unwrap(), s.compensation_z.unwrap());
        println!("{name} reference: x {:.2} %, z {:.2} %", 100.0 * cx, 100.0 * cz);
        assert!(cx >= 0.95 && cz >= 0.95, "{name}: compensation x {cx:.4}, z {cz:.4}");
        // the vessel moved as model equations §8 says: 1 m p-p surge, 2 m p-p heave
        assert!((s.vessel_range_x_m - 1.0).abs() < 0.01 && (s.vessel_range_z_m - 2.0).abs() < 0.01);
        assert!(s.conditions.is_empty(), "{name}: conditions {:?}", alarm_names(&s));
        assert!(s.refusals.is_empty());
        assert_eq!(s.contact_force_after_settle_n.max, 0.0, "no platform in {name}");
    }
}

#[test]
fn amc_enhanced_reaches_99_percent_in_x_and_98_in_z() {
    for name in ["amc", "amc-loaded"] {
        let reference = run_named(name, "reference", Some(30.0));
        let s = run_named(name, "enhanced", None);
        let (cx, cz) = (s.compensation_x.unwrap(), s.compensation_z.unwrap());
        println!("{name} enhanced: x {:.2} %, z {:.2} %", 100.0 * cx, 100.0 * cz);
        assert!(cx >= 0.99 && cz >= 0.98, "{name}: compensation x {cx:.4}, z {cz:.4}");
        assert!(s.residual_tip_range_z_m < reference.residual_tip_range_z_m);
        assert!(s.conditions.is_empty(), "{name}: conditions {:?}", alarm_names(&s));
    }
}

#[test]
fn bumper_mode_holds_a_much_narrower_force_band_than_amc_alone() {
    let amc = run_named("amc-contact", "reference", None);
    let bumper = run_named("bumper", "reference", None);
    let (fa, fb) = (amc.contact_force_after_settle_n, bumper.contact_force_after_settle_n);
    println!(
        "amc-contact force {:.0}..{:.0} N, bumper {:.0}..{:.0} N",
        fa.min, fa.max, fb.min, fb.max
    );
    // AMC alone: the force follows the residual motion (source: 3 to 19 kN)
    assert!(fa.min > 1000.0 && fa.max > 15_000.0, "{fa:?}");
    // bumper mode: centred on F_d, and its band a small part of AMC's
    assert!((fb.mean - 4000.0).abs() < 100.0, "{fb:?}");
    assert!(fb.max - fb.min < 0.25 * (fa.max - fa.min), "{fb:?} vs {fa:?}");
    assert!(bumper.first_contact_loss_t_s.is_none());
}

#[test]
fn bumper_enhanced_stays_within_10_percent_of_4000_n() {
    let s = run_named("bumper", "enhanced", None);
    let f = s.contact_force_after_settle_n;
    println!("bumper enhanced: {:.0}..{:.0} N (mean {:.0})", f.min, f.max, f.mean);
    assert!(f.min >= 3600.0 && f.max <= 4400.0, "{f:?}");
    assert!(s.first_contact_loss_t_s.is_none());
    // the only alarm is the start: the vessel surges into the platform at
    // 0.26 m/s while the gangway starts at rest; nothing after the first second
    for (name, a) in &s.conditions {
        assert!(a.first_t_s < 1.0 && a.active_s < 0.5, "{name}: {a:?}");
    }
}

#[test]
fn irregular_sea_enhanced_beats_reference_and_raises_nothing() {
    let r = run_named("amc-irregular", "reference", Some(120.0));
    let e = run_named("amc-irregular", "enhanced", Some(120.0));
    println!(
        "irregular 120 s: reference x {:.2} % z {:.2} %, enhanced x {:.2} % z {:.2} %",
        100.0 * r.compensation_x.unwrap(),
        100.0 * r.compensation_z.unwrap(),
        100.0 * e.compensation_x.unwrap(),
        100.0 * e.compensation_z.unwrap()
    );
    assert!(e.residual_tip_range_x_m < r.residual_tip_range_x_m);
    assert!(e.residual_tip_range_z_m < r.residual_tip_range_z_m);
    assert!(e.compensation_z.unwrap() > 0.98);
    // no alarm of the machine's; of the safety system's conditions only the
    // sea itself, at the in-service limit's prealarm (Hs 2.5 m), and the
    // reference's tip off its target for a while
    assert!(
        e.machine_alarms().next().is_none() && r.machine_alarms().next().is_none(),
        "{:?} {:?}",
        alarm_names(&r),
        alarm_names(&e)
    );
    assert_eq!(alarm_names(&e), ["sea_state"]);
    assert_eq!(e.conditions["sea_state"].severity, Level::Prealarm);
}

// ---------------------------------------------------------------------------
// Modes and interlocks on a rig

fn rig(preset: &str, q0: Vector3<f64>, vessel: VesselConfig, face_x: Option<f64>, mru: MruConfig) -> Rig {
    let scene = Scene::builtin(&vessel).unwrap();
    let opts = SimOptions {
        dt_s: scene.params.simulation.dt_s,
        tip_load_kg: 300.0,
        platform_face_x_m: face_x,
        contact_enabled: face_x.is_some(),
    };
    Rig::new(scene, q0, opts, preset, mru).unwrap()
}

fn amc_pose() -> Vector3<f64> {
    Vector3::new(0.0, 0.0, 1.5)
}

fn steps(rig: &mut Rig, n: usize) {
    for _ in 0..n {
        rig.step().unwrap();
    }
}

#[test]
fn entering_amc_holds_the_tip_where_it_is_and_starts_softly() {
    let mut r = rig(
        "reference",
        amc_pose(),
        VesselConfig::Regular(RegularConfig::reference()),
        None,
        MruConfig::default(),
    );
    steps(&mut r, 500); // 1 s in joint mode: the gangway rides the vessel
    let before = r.sample();
    r.request_mode(Mode::Amc).unwrap();
    let target = r.controller.target_in_world().unwrap();
    assert!(
        (target - before.tip_in_world).norm() < 1e-12,
        "target = tip at engagement"
    );
    let d = r.controller.desired().unwrap();
    assert!((d.q - before.joints.position).norm() < 1e-12);
    r.step().unwrap();
    let first = r.sample();
    // the soft start: the first valve signals are a small fraction of full
    assert!(
        first.valve_signals.iter().all(|u| u.abs() < 0.05),
        "{:?}",
        first.valve_signals
    );
    assert_eq!(first.control.mode, Mode::Amc);
    steps(&mut r, 2500); // 5 s: fully compensating
    let s = r.sample();
    assert!(
        (s.tip_in_world - target).norm() < 0.05,
        "holds the target: {:?}",
        s.tip_in_world
    );
}

#[test]
fn leaving_amc_eases_the_valves_to_the_joystick() {
    let mut r = rig(
        "reference",
        amc_pose(),
        VesselConfig::Regular(RegularConfig::reference()),
        None,
        MruConfig::default(),
    );
    r.request_mode(Mode::Amc).unwrap();
    steps(&mut r, 2000);
    let u_amc = r.sample().valve_signals;
    assert!(u_amc.iter().any(|u| u.abs() > 0.1), "compensating: {u_amc:?}");
    r.request_mode(Mode::Joint).unwrap();
    let mut prev = u_amc;
    let dt = r.plant.options.dt_s;
    let tau = r.controller.params().joystick_tau_s;
    for _ in 0..10 {
        r.step().unwrap();
        let u = r.sample().valve_signals;
        for k in 0..3 {
            // a first-order decay, not a step: each cycle removes dt/τ of it
            let expected = prev[k] * (-dt / tau).exp();
            assert!((u[k] - expected).abs() < 1e-12, "{k}: {} vs {expected}", u[k]);
        }
        prev = u;
    }
    assert!(r.controller.target_in_world().is_none());
}

#[test]
fn bumper_mode_is_refused_far_from_the_platform_and_without_one() {
    let vessel = VesselConfig::Still;
    // tip at x ≈ 9.30 m, face moved to 10.0 m: 0.70 m away, beyond the 0.30 m limit
    let mut r = rig(
        "reference",
        amc_pose(),
        vessel.clone(),
        Some(10.0),
        MruConfig::default(),
    );
    let err = r.request_mode(Mode::Bumper).unwrap_err().to_string();
    assert!(err.contains("0.70 m") && err.contains("0.30 m"), "{err}");
    assert_eq!(r.controller.mode(), Mode::Joint, "a refusal changes nothing");
    let mut none = rig("reference", amc_pose(), vessel.clone(), None, MruConfig::default());
    let err = none.request_mode(Mode::Bumper).unwrap_err().to_string();
    assert!(err.contains("no platform"), "{err}");
    // within reach (face 0.2 m ahead) it is granted; in contact too
    let mut near = rig(
        "reference",
        amc_pose(),
        vessel.clone(),
        Some(9.50),
        MruConfig::default(),
    );
    near.request_mode(Mode::Bumper).unwrap();
    assert_eq!(near.controller.mode(), Mode::Bumper);
    let mut touching = rig("reference", amc_pose(), vessel, Some(9.29), MruConfig::default());
    assert!(touching.sample().contact_force_n > 9000.0);
    touching.request_mode(Mode::Bumper).unwrap();
}

#[test]
fn bumper_mode_pushes_to_the_platform_from_a_gap_and_back_to_amc_without_a_jump() {
    // still vessel, face 0.2 m ahead of the tip: the force loop closes the gap
    let mut r = rig(
        "enhanced",
        amc_pose(),
        VesselConfig::Still,
        Some(9.50),
        MruConfig::default(),
    );
    r.request_mode(Mode::Bumper).unwrap();
    steps(&mut r, 20 * 500);
    let s = r.sample();
    assert!((s.contact_force_n - 4000.0).abs() < 200.0, "F = {}", s.contact_force_n);
    let target = r.controller.target_in_world().unwrap();
    r.request_mode(Mode::Amc).unwrap();
    let after = r.controller.target_in_world().unwrap();
    assert!(
        (after - target).norm() < 1e-12,
        "the force offset is kept in the AMC target"
    );
    steps(&mut r, 500);
    assert!((r.sample().contact_force_n - 4000.0).abs() < 400.0);
}

#[test]
fn a_target_out_of_reach_saturates_with_an_alarm_not_the_end_stop() {
    // telescope nearly out; the operator pushes the target outwards at full
    // speed. The controller's own limit is under test: the safety system's
    // lift-off is bypassed (with it, the same push ends in a hard-limit
    // lift-off: the next test)
    let mut r = rig(
        "reference",
        Vector3::new(0.0, 0.0, 2.8),
        VesselConfig::Still,
        None,
        MruConfig::default(),
    );
    r.safety.set_auto_lift_off(false);
    r.request_mode(Mode::Amc).unwrap();
    r.controller.joystick = [1.0, 0.0, 0.0];
    let mut saw_alarm = false;
    for _ in 0..(6 * 500) {
        r.step().unwrap();
        let s = r.sample();
        assert!(s.joints.position.iter().all(|v| v.is_finite()) && s.valve_signals.iter().all(|v| v.is_finite()));
        assert!(
            !s.control.alarms.contains(Alarm::EndStopTelescope),
            "drove into the stop at {}",
            s.t_s
        );
        saw_alarm |= s.control.alarms.contains(Alarm::TargetOutOfReach);
    }
    assert!(saw_alarm, "target out of reach raised");
    let lim = r.plant.scene.model.limits.upper[2];
    let q = r.sample().joints.position[2];
    assert!(q < lim && q > lim - 0.02, "held at the limit: {q}");
    // the target stopped where the workspace ends (telescope 1.5 m → tip 9.30 m), it did not run away
    let t = r.controller.target_in_world().unwrap();
    let reach = 9.30 + (lim - 1.5);
    assert!(t.x <= reach && t.x > reach - 0.02, "target {t:?}, reach {reach}");
}

#[test]
fn with_the_safety_system_the_same_push_lifts_off_before_the_end_stop() {
    let mut r = rig(
        "reference",
        Vector3::new(0.0, 0.0, 2.8),
        VesselConfig::Still,
        None,
        MruConfig::default(),
    );
    r.request_mode(Mode::Amc).unwrap();
    r.controller.joystick = [1.0, 0.0, 0.0];
    // the retraction runs at 60 % valve, about 0.2 m/s over 2.7 m
    for _ in 0..(25 * 500) {
        r.step().unwrap();
        let s = r.sample();
        assert!(
            !s.control.alarms.contains(Alarm::EndStopTelescope),
            "end stop at {}",
            s.t_s
        );
    }
    let log = r.safety.log();
    let lift = log.iter().find(|e| e.name.name() == "lift_off").expect("lifted off");
    // stroke usage passed its alarm limit first; the countdown or the hard limit ended it
    assert!(
        log.iter()
            .any(|e| e.name.name() == "telescope_stroke" && e.t_s <= lift.t_s),
        "{log:?}"
    );
    assert!(
        r.lift_off_done(),
        "retracted: {:?}, {lift:?}",
        r.sample().joints.position
    );
}

#[test]
fn the_operator_moves_the_target_at_the_bounded_speed() {
    let mut r = rig("reference", amc_pose(), VesselConfig::Still, None, MruConfig::default());
    r.request_mode(Mode::Amc).unwrap();
    let start = r.controller.target_in_world().unwrap();
    r.controller.joystick = [0.0, 1.0, 1.0]; // diagonal: the norm is bounded, not each axis
    steps(&mut r, 500);
    let moved = r.controller.target_in_world().unwrap() - start;
    let vmax = r.controller.params().tip_speed_max_m_s;
    assert!((moved.norm() - vmax * 1.0).abs() < 1e-9, "{moved:?}");
    assert!((moved.y - moved.z).abs() < 1e-12 && moved.x == 0.0);
}

// ---------------------------------------------------------------------------
// MRU

fn state_at(t: f64) -> VesselState {
    let w = std::f64::consts::TAU / 12.0;
    VesselState::from_dofs(
        [0.5 * (w * t).sin(), 0.0, (w * t).sin(), 0.0, 0.0, 0.0],
        [0.5 * w * (w * t).cos(), 0.0, w * (w * t).cos(), 0.0, 0.0, 0.0],
        [0.0; 6],
    )
}

#[test]
fn an_ideal_mru_reports_the_truth_and_a_delayed_one_the_past() {
    let mut ideal = Mru::new(MruConfig::default());
    let mut late = Mru::new(MruConfig {
        latency_s: 0.1,
        ..Default::default()
    });
    let mut slow = Mru::new(MruConfig {
        rate_hz: 10.0,
        ..Default::default()
    });
    let dt = 0.002;
    for k in 0..2000 {
        let t = k as f64 * dt;
        assert_eq!(*ideal.measure(t, &state_at(t)), state_at(t));
        let m = *late.measure(t, &state_at(t));
        let expect = state_at((t - 0.1).max(0.0));
        assert!(
            (m.dof[2] - expect.dof[2]).abs() < 1e-12,
            "t = {t}: {} vs {}",
            m.dof[2],
            expect.dof[2]
        );
        let held = *slow.measure(t, &state_at(t));
        let last_sample = (t / 0.1 + 1e-9).floor() * 0.1;
        assert!((held.dof[2] - state_at(last_sample).dof[2]).abs() < 1e-12, "t = {t}");
    }
}

#[test]
fn mru_noise_is_seeded_and_has_the_stated_spread() {
    let cfg = MruConfig {
        noise_position_m: 0.01,
        seed: 7,
        ..Default::default()
    };
    let (mut a, mut b) = (Mru::new(cfg.clone()), Mru::new(cfg));
    let mut sum2 = 0.0;
    let n = 20_000;
    for k in 0..n {
        let t = k as f64 * 0.002;
        let truth = state_at(t);
        let (ma, mb) = (*a.measure(t, &truth), *b.measure(t, &truth));
        assert_eq!(ma, mb, "same seed, same noise");
        sum2 += (ma.dof[2] - truth.dof[2]).powi(2);
    }
    let sigma = (sum2 / n as f64).sqrt();
    assert!((sigma - 0.01).abs() < 0.0005, "σ = {sigma}");
}

#[test]
fn mru_latency_degrades_compensation_and_bias_shifts_the_tip() {
    let vessel = VesselConfig::Regular(RegularConfig::reference());
    let range_after = |r: &mut Rig| {
        steps(r, 1500);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for _ in 0..(12 * 500) {
            r.step().unwrap();
            let z = r.sample().tip_in_world.z;
            lo = lo.min(z);
            hi = hi.max(z);
        }
        hi - lo
    };
    let mut ideal = rig("enhanced", amc_pose(), vessel.clone(), None, MruConfig::default());
    ideal.request_mode(Mode::Amc).unwrap();
    let mut late = rig(
        "enhanced",
        amc_pose(),
        vessel.clone(),
        None,
        MruConfig {
            latency_s: 0.05,
            ..Default::default()
        },
    );
    late.request_mode(Mode::Amc).unwrap();
    let (ri, rl) = (range_after(&mut ideal), range_after(&mut late));
    // 50 ms of delay on a 1 m, 12 s heave: about 2·1·ω·0.05 = 52 mm of error
    assert!(rl > ri + 0.03, "ideal {ri:.4} m, 50 ms late {rl:.4} m");
    let mut biased = rig(
        "enhanced",
        amc_pose(),
        VesselConfig::Still,
        None,
        MruConfig {
            bias_position_m: [0.0, 0.0, 0.1],
            ..Default::default()
        },
    );
    let z0 = biased.sample().tip_in_world.z;
    biased.request_mode(Mode::Amc).unwrap();
    steps(&mut biased, 5 * 500);
    // the bias is in the target and the estimate alike: the tip stays put
    assert!((biased.sample().tip_in_world.z - z0).abs() < 0.005);
}

// ---------------------------------------------------------------------------
// The enhanced controller's parts against their definitions

#[test]
fn dead_band_compensation_inverts_the_dcv_dead_band() {
    let dcv = Dcv {
        orifice: Orifice::from_nominal(1e-3, 5e5, 1e4),
        dead_band: 0.10,
    };
    for k in -100..=100 {
        let u = k as f64 / 100.0;
        let c = dead_band_compensated(u, 0.10);
        let (plus, minus) = dcv.openings(c);
        let opening = plus - minus;
        if u.abs() >= 0.01 {
            assert!((opening - u).abs() < 1e-12, "u = {u}: opening {opening}");
        }
        // continuous and monotonic through zero
        let next = dead_band_compensated(u + 0.005, 0.10);
        assert!(next >= c);
    }
    assert_eq!(dead_band_compensated(0.3, 0.0), 0.3);
}

#[test]
fn the_joystick_smoothing_is_an_exact_first_order_lag() {
    let (tau, dt) = (0.15, 0.002);
    let mut y = 0.0;
    for k in 1..=500 {
        y = low_pass(y, 1.0, tau, dt);
        let t = k as f64 * dt;
        assert!((y - (1.0 - (-t / tau).exp())).abs() < 1e-12);
    }
    assert_eq!(low_pass(0.3, 0.8, 0.0, dt), 0.8);
}

#[test]
fn closed_loop_runs_are_deterministic_with_a_noisy_mru() {
    let text = "duration_s = 6.0\n[initial]\nslew_deg = 0.0\nluff_deg = 0.0\ntelescope_m = 1.5\n\
                [vessel]\nkind = \"regular\"\n[mru]\nnoise_position_m = 0.002\nlatency_s = 0.02\nseed = 3\n\
                [platform]\ncontact = false\n[[events]]\nt_s = 0.0\nmode = \"amc\"\n";
    let scenario = Scenario::from_toml(text, "det.toml").unwrap();
    let read = |tag: &str| {
        let dir = out_dir(tag);
        let opts = RunOptions {
            out_dir: dir.to_path_buf(),
            duration_s: None,
            dt_s: None,
            sample_hz: 500.0,
            progress: false,
            controller: Some("enhanced".into()),
            scene: Default::default(),
            plots: true,
            exact_trace: false,
        };
        run(&scenario, &opts, &AtomicBool::new(false)).unwrap();
        let t = std::fs::read(dir.join("trace.csv")).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        t
    };
    let (a, b) = (read("cl-a"), read("cl-b"));
    assert_eq!(a, b);
    assert!(
        String::from_utf8_lossy(&a).contains(",amc,"),
        "the mode column says amc"
    );
}

#[test]
fn bad_control_input_in_a_scenario_is_named() {
    let base = "duration_s = 5.0\n[initial]\nslew_deg = 0.0\nluff_deg = 0.0\ntelescope_m = 1.5\n";
    let cases = [
        ("[[events]]\nt_s = 0.0\nmode = \"hover\"\n", "events[0].mode"),
        (
            "[[events]]\nt_s = 0.0\ntip_vel_m_s = [2.0, 0.0, 0.0]\n",
            "events[0].tip_vel_m_s",
        ),
        ("[mru]\nlatency_s = -1.0\n", "mru"),
        ("[control]\njoystick_tau_s = 9.0\n", "control.joystick_tau_s"),
        ("[control]\nforce_target_n = 0.0\n", "control.force_target_n"),
        ("[mru]\nnoise = 1.0\n", "noise"),
    ];
    for (extra, key) in cases {
        let err = Scenario::from_toml(&format!("{base}{extra}"), "bad.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("bad.toml") && err.contains(key), "{key}: {err}");
    }
    // an unknown preset is refused before anything runs, listing the presets
    let scenario = Scenario::from_toml(&format!("{base}[control]\npreset = \"turbo\"\n"), "p.toml").unwrap();
    let dir = out_dir("preset");
    let opts = RunOptions {
        plots: true,
        ..RunOptions::quiet(dir.to_path_buf())
    };
    let err = run(&scenario, &opts, &AtomicBool::new(false)).unwrap_err().to_string();
    assert!(
        err.contains("turbo") && err.contains("enhanced") && err.contains("reference"),
        "{err}"
    );
}

#[test]
fn a_refused_mode_in_a_scenario_is_logged_and_the_run_goes_on() {
    let text = "duration_s = 1.0\n[initial]\nslew_deg = 0.0\nluff_deg = 0.0\ntelescope_m = 1.5\n\
                [platform]\ncontact = true\nface_x_m = 11.0\n[[events]]\nt_s = 0.5\nmode = \"bumper\"\n";
    let scenario = Scenario::from_toml(text, "refuse.toml").unwrap();
    let dir = out_dir("refuse");
    let opts = RunOptions {
        out_dir: dir.to_path_buf(),
        duration_s: None,
        dt_s: None,
        sample_hz: 10.0,
        progress: false,
        controller: None,
        scene: Default::default(),
        plots: true,
        exact_trace: false,
    };
    let s = run(&scenario, &opts, &AtomicBool::new(false)).unwrap();
    assert_eq!(s.refusals.len(), 1, "{:?}", s.refusals);
    assert!(s.refusals[0].contains("t = 0.500 s") && s.refusals[0].contains("bumper mode refused"));
    assert_eq!(s.status, RunStatus::Completed);
}
