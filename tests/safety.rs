//! The safety system against the behaviour it is specified to have: every fault in
//! AMC and in bumper mode completes with finite values and the alarm sequence
//! the README states; the pump trip is ridden out on the accumulator; no
//! automatic lift-off starts without its full countdown, but for a logged
//! hard limit; the lift-off ends clear of the platform and of the end stops;
//! bad fault entries name their key.

use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::{Action, Session, SessionOptions};
use gangway_sim::plant::control::{Axis, Mode};
use gangway_sim::plant::safety::{Fault, FaultKind, LogEntry, LogEvent, SafetyState};
use gangway_sim::plant::scene::SceneSource;

/// The spec's reference motion with 300 kg at the tip and the bumper on the
/// platform (the built-in `bumper` scenario), plus a little sway and yaw so
/// that a slew without torque has something to drift with. `mode` is
/// `bumper` or `amc` (AMC with the bumper 0.2 m off the face).
fn scenario(mode: &str, duration_s: f64) -> Scenario {
    let face = if mode == "bumper" { 9.29 } else { 9.50 };
    let toml = format!(
        r#"
name = "safety-{mode}"
duration_s = {duration_s}
[initial]
slew_deg = 0.0
luff_deg = 0.0
telescope_m = 1.5
[vessel]
kind = "regular"
sway = {{ amplitude = 0.2, period_s = 10.0 }}
yaw = {{ amplitude = 0.01, period_s = 14.0 }}
[load]
tip_mass_kg = 300.0
[platform]
contact = true
face_x_m = {face}
[control]
preset = "enhanced"
force_target_n = 4000.0
[[events]]
t_s = 0.0
mode = "{mode}"
"#
    );
    Scenario::from_toml(&toml, "safety.toml").expect("test scenario")
}

/// [`scenario`] on DP in the design wind and current (from ahead).
fn on_dp(mode: &str, duration_s: f64) -> Scenario {
    let mut sc = scenario(mode, duration_s);
    sc.station = Some(gangway_sim::plant::station::StationConfig {
        dp: true,
        wind_m_s: 15.0,
        wind_from_deg: 0.0,
        current_m_s: 0.5,
        current_from_deg: 0.0,
        seed: 3,
    });
    sc
}

fn session(sc: Scenario) -> Session {
    Session::load(sc, &SceneSource::default(), &SessionOptions::default()).expect("starts")
}

/// Runs to `until_s`, checking every sample is finite; `on_step` may act.
fn run_to(s: &mut Session, until_s: f64, mut on_step: impl FnMut(&mut Session)) {
    while s.t_s() < until_s - 1e-9 {
        s.run(s.steps() + 1, &mut []).expect("no divergence");
        let smp = s.sample();
        let q = smp.joints.position;
        assert!(
            q.iter().chain(smp.joints.rate.iter()).all(|v| v.is_finite())
                && smp.contact_force_n.is_finite()
                && smp.pressures.max_actuator_pa.is_finite(),
            "non-finite at t = {}",
            smp.t_s
        );
        on_step(s);
    }
}

/// The first `event` of `name` from `after_s` on (less a step: a time summed
/// from 2 ms steps falls a rounding short of its round value).
fn first(log: &[LogEntry], event: &str, name: &str, after_s: f64) -> Option<f64> {
    log.iter()
        .find(|e| e.event.name() == event && e.name.name() == name && e.t_s >= after_s - 1e-3)
        .map(|e| e.t_s)
}

const FAULT_T_S: f64 = 20.0;

/// Each fault: the condition the README says is raised first, and within how
/// long, in (AMC, bumper) mode; `None`: the system has nothing to see.
/// The first condition raised and the time it may take, s.
type Expect = Option<(&'static str, f64)>;

fn expected(kind: FaultKind) -> (Expect, Expect) {
    use FaultKind::*;
    match kind {
        MruLoss => (Some(("mru1_lost", 0.01)), Some(("mru1_lost", 0.01))),
        MruFreeze => (Some(("mru1_lost", 0.3)), Some(("mru1_lost", 0.3))),
        MruDrift => (Some(("mru_disagree", 4.0)), Some(("mru_disagree", 4.0))),
        LoadCellFail => (None, Some(("load_cell_implausible", 2.0))),
        LoadCellDrift => (
            Some(("load_cell_implausible", 2.0)),
            Some(("load_cell_implausible", 2.0)),
        ),
        FalseLanded => (Some(("landed_implausible", 2.0)), None),
        PumpTrip => (Some(("pump_stopped", 0.01)), Some(("pump_stopped", 0.01))),
        DcvStuck => (
            Some(("valve_telescope_not_following", 2.0)),
            Some(("contact_force", 2.0)),
        ),
        TelescopeFreeze => (Some(("telescope_stalled", 3.0)), Some(("telescope_stalled", 3.0))),
        SlewMotorLoss => (Some(("valve_saturation", 2.0)), Some(("valve_saturation", 2.0))),
        ReliefStuckOpen => (Some(("valve_saturation", 2.0)), Some(("contact_force", 2.0))),
        EstopFail => (Some(("estop_failed", 0.01)), Some(("estop_failed", 0.01))),
        // the station-keeping faults, on the vessel on DP (`on_dp`): red at
        // the DP's next cycle when the thrust goes or the reference jumps,
        // a drive-off the DP does not see: the telescope's stroke warns first
        DpDriftOff => (Some(("dp_status", 0.3)), Some(("dp_status", 0.3))),
        DpDriveOff => (Some(("telescope_stroke", 10.0)), Some(("telescope_stroke", 10.0))),
        PositionReferenceJump => (Some(("dp_status", 0.3)), Some(("dp_status", 0.3))),
    }
}

fn fault(kind: FaultKind) -> Fault {
    Fault {
        kind,
        axis: match kind {
            FaultKind::DcvStuck => Some(Axis::Telescope),
            FaultKind::ReliefStuckOpen => Some(Axis::Luff),
            _ => None,
        },
        rate: match kind {
            FaultKind::MruDrift => 0.02,
            FaultKind::LoadCellDrift => 2000.0,
            _ => 0.0,
        },
    }
}

/// Each fault in each mode for `secs` after it: finite, and the stated condition first.
fn every_fault(secs: f64) {
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for kind in FaultKind::ALL {
        let (amc, bumper) = expected(kind);
        for (mode, want) in [("amc", amc), ("bumper", bumper)] {
            let make = if kind.needs_station_keeping() { on_dp } else { scenario };
            let mut s = session(make(mode, FAULT_T_S + secs));
            run_to(&mut s, FAULT_T_S, |_| {});
            assert_eq!(
                s.rig().safety_state(),
                SafetyState::Normal,
                "{mode}: normal before the fault"
            );
            s.apply(Action::InjectFault(fault(kind))).expect("injects");
            if kind == FaultKind::EstopFail {
                s.apply(Action::EStop).expect("pressed");
            }
            run_to(&mut s, FAULT_T_S + secs, |_| {});
            let log = s.rig().safety.log();
            let raised: Vec<&str> = log
                .iter()
                .filter(|e| e.event == LogEvent::Raise && e.t_s >= FAULT_T_S - 1e-3)
                .map(|e| e.name.name())
                .collect();
            // the stated condition is the first one raised, within its time
            let first_raise = log
                .iter()
                .find(|e| e.event == LogEvent::Raise && e.t_s >= FAULT_T_S - 1e-3);
            match (want, first_raise) {
                (Some((name, within_s)), Some(e)) if e.name.name() == name && e.t_s - FAULT_T_S <= within_s + 1e-3 => {}
                (None, None) => {}
                _ => failures.push(format!(
                    "{} in {mode}: want {want:?}, got {:?}",
                    kind.name(),
                    first_raise.map(|e| (e.name, e.t_s - FAULT_T_S))
                )),
            }
            report.push(format!(
                "{} {mode}: {raised:?} → {:?}",
                kind.name(),
                s.rig().safety_state()
            ));
        }
    }
    eprintln!("{}", report.join("\n"));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn every_fault_in_amc_and_bumper_mode_is_seen_as_the_readme_states() {
    every_fault(30.0);
}

/// The 10-minute version of the test above.
#[test]
#[ignore = "ten minutes of every fault, long in a test build: scripts/long-tests.sh runs it in release"]
fn every_fault_for_ten_minutes() {
    every_fault(600.0);
}

#[test]
fn a_pump_trip_in_bumper_mode_is_ridden_out_on_the_accumulator_for_60_s() {
    let mut s = session(scenario("bumper", FAULT_T_S + 75.0));
    run_to(&mut s, FAULT_T_S, |_| {});
    let f_d = 4000.0;
    s.apply(Action::InjectFault(Fault::new(FaultKind::PumpTrip)))
        .expect("trips");
    let target = s.rig().controller.target_in_world().expect("a target");
    let (mut worst_tip, mut worst_force) = (0.0_f64, 0.0_f64);
    run_to(&mut s, FAULT_T_S + 60.0, |s| {
        let smp = s.sample();
        let mut d = smp.tip_in_world - target;
        d.x = 0.0; // along the face the bumper is pressed, not positioned
        worst_tip = worst_tip.max(d.norm());
        worst_force = worst_force.max((smp.contact_force_n - f_d).abs() / f_d);
    });
    let log = s.rig().safety.log();
    let warned = first(log, "state", "prealarm", FAULT_T_S).or(first(log, "state", "alarm", FAULT_T_S));
    assert!(
        warned.is_some_and(|t| t - FAULT_T_S <= 1.0),
        "prealarm or alarm within 1 s: {warned:?}"
    );
    // measured 7.2 mm and 9.3 % (the book's figures), held with a margin
    // of a few millimetres and under a percent: the run is the same bits
    // on every machine, so only a change of the model moves them
    assert!(worst_tip <= 0.010, "tip within 10 mm for 60 s: {worst_tip:.4} m");
    assert!(
        worst_force <= 0.10,
        "force within ±10 % of F_d: {:.1} %",
        worst_force * 100.0
    );
    assert_ne!(s.rig().safety_state(), SafetyState::LiftOff, "still connected at 60 s");
    eprintln!(
        "pump trip: tip {:.1} mm, force {:.1} %, accumulator {:.0} bar at 60 s",
        worst_tip * 1e3,
        worst_force * 100.0,
        s.sample().pressures.pump_pa / 1e5
    );
}

/// Checks a finished lift-off: clear of the platform, no end stop, done.
fn lift_off_completes(s: &mut Session, within_s: f64) {
    let t0 = s.t_s();
    let mut end_stop = false;
    run_to(s, t0 + within_s, |s| {
        let a = s.sample().control.alarms;
        end_stop |= a.names().contains("end_stop");
    });
    assert!(!end_stop, "the lift-off hit an end stop");
    assert!(s.rig().lift_off_done(), "the lift-off reached its pose");
    assert_eq!(s.sample().contact_force_n, 0.0, "the bumper is clear of the platform");
    assert_eq!(s.rig().controller.mode(), Mode::Joint);
    s.apply(Action::SafetyReset).expect("a finished lift-off resets");
    assert_eq!(s.rig().safety_state(), SafetyState::Normal);
}

#[test]
fn the_countdown_runs_in_full_before_an_automatic_lift_off() {
    let mut s = session(scenario("bumper", 80.0));
    run_to(&mut s, FAULT_T_S, |_| {});
    s.apply(Action::InjectFault(Fault::new(FaultKind::LoadCellFail)))
        .expect("fails");
    let countdown = s.scene().params.safety.countdown_s;
    let mut lifted = None;
    run_to(&mut s, FAULT_T_S + 20.0, |s| {
        if lifted.is_none() && s.rig().safety_state() == SafetyState::LiftOff {
            lifted = Some(s.t_s());
        }
    });
    let log = s.rig().safety.log();
    let alarm = first(log, "state", "alarm", FAULT_T_S).expect("alarm raised");
    let lifted = lifted.expect("lifted off");
    assert!(
        lifted - alarm >= countdown - 1e-6,
        "alarm {alarm} s, lift-off {lifted} s"
    );
    assert!(log.iter().any(|e| e.severity.name() == "lift_off_countdown"));
    lift_off_completes(&mut s, 30.0);
}

#[test]
fn a_hard_limit_lifts_off_at_once_and_is_logged() {
    let mut s = session(scenario("bumper", 60.0));
    run_to(&mut s, FAULT_T_S, |_| {});
    // the operator asks for a force far above the bumper's limit
    s.apply(Action::SetForceTarget(45_000.0)).expect("set");
    run_to(&mut s, FAULT_T_S + 15.0, |_| {});
    let log = s.rig().safety.log();
    let entry = log.iter().find(|e| e.name.name() == "lift_off").expect("a lift-off");
    assert_eq!(entry.severity.name(), "lift_off_hard_limit", "{entry:?}");
    assert!(
        s.sample().contact_force_n < 25_000.0,
        "the force limit was never passed by much"
    );
    lift_off_completes(&mut s, 25.0);
}

#[test]
fn the_operator_lifts_off_and_the_estop_centres_the_valves() {
    let mut s = session(scenario("bumper", 80.0));
    run_to(&mut s, FAULT_T_S, |_| {});
    s.apply(Action::LiftOff).expect("lift-off");
    assert_eq!(s.rig().safety_state(), SafetyState::LiftOff);
    assert!(
        s.apply(Action::RequestMode(Mode::Amc)).is_err(),
        "no mode during a lift-off"
    );
    lift_off_completes(&mut s, 30.0);
    s.apply(Action::EStop).expect("pressed");
    let until = s.t_s() + 2.0;
    run_to(&mut s, until, |_| {});
    let smp = s.sample();
    assert_eq!(smp.valve_signals, [0.0; 3], "valves centred");
    assert_eq!(smp.control.safety.state, SafetyState::Estop);
    assert!(
        smp.joints.rate[2].abs() < 0.01,
        "the telescope holds: {}",
        smp.joints.rate[2]
    );
}

#[test]
fn bad_fault_entries_name_their_key() {
    let text = |faults: &str| {
        let toml = format!(
            "name = \"x\"\nduration_s = 60.0\n[initial]\nslew_deg = 0.0\nluff_deg = 0.0\ntelescope_m = 1.5\n{faults}"
        );
        Scenario::from_toml(&toml, "bad.toml").err().map(|e| e.to_string())
    };
    for (faults, key, words) in [
        (
            "[[faults]]\nt_s = 5.0\nkind = \"pump_stall\"",
            "faults[0].kind",
            "pump_trip",
        ),
        (
            "[[faults]]\nt_s = 5.0\nkind = \"dcv_stuck\"",
            "faults[0].axis",
            "telescope",
        ),
        (
            "[[faults]]\nt_s = 5.0\nkind = \"dcv_stuck\"\naxis = \"boom\"",
            "faults[0].axis",
            "slew",
        ),
        (
            "[[faults]]\nt_s = 90.0\nkind = \"pump_trip\"",
            "faults[0].t_s",
            "within the run",
        ),
        ("[[faults]]\nt_s = 5.0\nkind = \"mru_drift\"", "faults[0].rate", "m/s"),
        (
            "[[faults]]\nt_s = 5.0\nkind = \"pump_trip\"\nclear_t_s = 2.0",
            "faults[0].clear_t_s",
            "after t_s",
        ),
    ] {
        let e = text(faults).unwrap_or_else(|| panic!("{faults} accepted"));
        assert!(e.contains("bad.toml") && e.contains(key) && e.contains(words), "{e}");
    }
}

#[test]
fn faults_on_the_timeline_are_injected_and_cleared() {
    let mut sc = scenario("amc", 30.0);
    let extra = r#"
[[faults]]
t_s = 5.0
kind = "pump_trip"
clear_t_s = 12.0
"#;
    let toml = format!(
        "{}{extra}",
        r#"name = "t"
duration_s = 30.0
[initial]
slew_deg = 0.0
luff_deg = 0.0
telescope_m = 1.5
[[events]]
t_s = 0.0
mode = "amc"
"#
    );
    sc = Scenario::from_toml(&toml, "t.toml").unwrap_or(sc);
    let mut s = session(sc);
    let mut seen = (false, false);
    run_to(&mut s, 20.0, |s| {
        let names = s.sample().control.safety.faults.names();
        if (5.0..12.0).contains(&s.t_s()) {
            seen.0 |= names == "pump_trip";
        } else if s.t_s() > 12.1 {
            seen.1 |= !names.is_empty();
        }
    });
    assert!(seen.0, "the fault was in effect");
    assert!(!seen.1, "and cleared");
    let log = s.rig().safety.log();
    assert!(first(log, "raise", "pump_stopped", 5.0).is_some());
    assert!(first(log, "clear", "pump_stopped", 12.0).is_some());
}

fn irregular(duration_s: f64) -> Scenario {
    let toml = format!(
        r#"
name = "sea"
duration_s = {duration_s}
[initial]
slew_deg = 0.0
luff_deg = 0.0
telescope_m = 1.5
[vessel]
kind = "irregular"
hs_m = 2.0
tp_s = 8.0
heading_deg = 180.0
seed = 3
[platform]
contact = false
"#
    );
    Scenario::from_toml(&toml, "sea.toml").expect("test scenario")
}

#[test]
fn an_hs_ramp_scales_the_sea_and_the_monitor_sees_the_new_hs() {
    let mut a = session(irregular(40.0));
    let mut b = session(irregular(40.0));
    a.apply(Action::SetSeaState {
        hs_m: 3.0,
        tp_s: None,
        heading_deg: None,
        ramp_s: 10.0,
    })
    .expect("an irregular sea");
    run_to(&mut a, 12.0, |_| {});
    run_to(&mut b, 12.0, |_| {});
    // linear response: after the ramp the motion is 1.5 times the same sea's
    let (va, vb) = (a.rig().plant.vessel_state(), b.rig().plant.vessel_state());
    for k in 0..6 {
        assert!(
            (va.dof[k] - 1.5 * vb.dof[k]).abs() <= 1e-12 * (1.0 + vb.dof[k].abs()),
            "dof {k}: {} vs 1.5 × {}",
            va.dof[k],
            vb.dof[k]
        );
    }
    assert_eq!(a.rig().hs_m(), Some(3.0));
    let log = a.rig().safety.log();
    assert!(
        first(log, "raise", "sea_state", 0.0).is_some(),
        "Hs above the in-service limit"
    );
}

#[test]
fn a_new_heading_fades_in_without_a_jump_and_then_is_the_sea() {
    let mut s = session(irregular(40.0));
    run_to(&mut s, 5.0, |_| {});
    let before = s.rig().plant.vessel_state();
    s.apply(Action::SetSeaState {
        hs_m: 2.0,
        tp_s: Some(9.0),
        heading_deg: Some(150.0),
        ramp_s: 20.0,
    })
    .expect("a valid sea");
    assert_eq!(
        s.rig().plant.vessel_state().dof,
        before.dof,
        "no jump at the start of the fade"
    );
    // during the fade the rates and accelerations are the derivatives of the
    // motion (central differences over the 2 ms steps)
    let mut states = Vec::new();
    run_to(&mut s, 26.0, |s| states.push(s.rig().plant.vessel_state()));
    let dt = s.dt_s();
    let mut worst: f64 = 0.0;
    for w in states.windows(3).step_by(97) {
        for k in 0..6 {
            let fd = (w[2].dof[k] - w[0].dof[k]) / (2.0 * dt);
            let fdd = (w[2].dof_rate[k] - w[0].dof_rate[k]) / (2.0 * dt);
            worst = worst
                .max((fd - w[1].dof_rate[k]).abs() / (1.0 + w[1].dof_rate[k].abs()))
                .max((fdd - w[1].dof_acc[k]).abs() / (1.0 + w[1].dof_acc[k].abs()));
        }
    }
    assert!(worst < 1e-4, "rates consistent with the motion: {worst:e}");
    assert!(!s.rig().plant.fading(), "the fade ended");
    // the new sea alone now: the same as a session started in it
    let mut fresh_sc = irregular(40.0);
    if let gangway_sim::plant::vessel::VesselConfig::Irregular(c) = &mut fresh_sc.vessel {
        c.tp_s = 9.0;
        c.heading_deg = 150.0;
    }
    let mut fresh = session(fresh_sc);
    run_to(&mut fresh, 26.0, |_| {});
    assert_eq!(s.rig().plant.vessel_state().dof, fresh.rig().plant.vessel_state().dof);
    let bad = s.apply(Action::SetSeaState {
        hs_m: 2.0,
        tp_s: Some(50.0),
        heading_deg: None,
        ramp_s: 1.0,
    });
    assert!(
        bad.is_err_and(|e| e.to_string().contains("tp_s")),
        "a Tp out of range is refused"
    );
}
