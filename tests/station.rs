//! The gangway on a vessel that keeps station on DP: the slow motion carries
//! the machine and the telescope takes it up; each station-keeping fault is
//! seen by the safety system, from what the machine and the DP sense, before
//! the telescope reaches its end stop; a session on DP records, checkpoints
//! and replays bit for bit, its faults with it.

mod scratch;
use gangway_sim::drive::record::{CheckpointCheck, Header, Recorder, Recording};
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::{Action, Before, Session, SessionOptions};
use gangway_sim::model::TELESCOPE;
use gangway_sim::plant::safety::{Fault, FaultKind, LogEvent};
use gangway_sim::plant::scene::SceneSource;

/// Bumper mode on the platform with 300 kg at the tip, on DP in the design
/// wind and current (15 m/s and 0.5 m/s, from ahead) and the regular swell;
/// `lift_off`: whether the safety system lifts off by itself.
fn on_dp(duration_s: f64, lift_off: bool) -> Scenario {
    on_dp_in(duration_s, lift_off, 15.0)
}

/// [`on_dp`] in a wind of `wind_m_s`.
fn on_dp_in(duration_s: f64, lift_off: bool, wind_m_s: f64) -> Scenario {
    let toml = format!(
        r#"
name = "dp-bumper"
duration_s = {duration_s}
[initial]
slew_deg = 0.0
luff_deg = 0.0
telescope_m = 1.5
[vessel]
kind = "regular"
[load]
tip_mass_kg = 300.0
[platform]
contact = true
face_x_m = 9.29
[control]
preset = "enhanced"
[safety]
auto_lift_off = {lift_off}
[station]
wind_m_s = {wind_m_s}
current_m_s = 0.5
seed = 5
[[events]]
t_s = 0.0
mode = "bumper"
"#
    );
    Scenario::from_toml(&toml, "dp-bumper.toml").expect("test scenario")
}

fn session(sc: Scenario) -> Session {
    Session::load(sc, &SceneSource::default(), &SessionOptions::default()).expect("starts")
}

const FAULT_T_S: f64 = 30.0;

/// The station-keeping faults: drift-off, drive-off, reference jump.
fn station_faults() -> impl Iterator<Item = FaultKind> {
    FaultKind::ALL.into_iter().filter(|k| k.needs_station_keeping())
}

/// The fault at 30 s with no lift-off: when the safety system first raised
/// a condition after it, and when the telescope reached its end stop (s
/// after the fault; `None`: not within `secs`).
fn detection_and_end_stop(kind: FaultKind, secs: f64) -> (Option<f64>, Option<f64>, Vec<String>) {
    let mut s = session(on_dp(FAULT_T_S + secs, false));
    s.run(s.step_at(FAULT_T_S), &mut []).expect("steps");
    // (the bumper's landing at t = 0 raises and clears the force at once)
    assert!(
        s.rig()
            .safety
            .log()
            .iter()
            .all(|e| e.event != LogEvent::Raise || e.t_s < 1.0),
        "quiet before the fault"
    );
    s.apply(Action::InjectFault(Fault::new(kind))).expect("injects");
    let upper = s.rig().plant.scene.model.limits.upper[TELESCOPE];
    let mut stop = None;
    let mut watch = gangway_sim::drive::session::Each(|s: &Session| {
        // (the end stop's cushion holds it within millimetres of its limit)
        if stop.is_none() && s.rig().plant.mech.q[TELESCOPE] >= upper - 0.01 {
            stop = Some(s.t_s() - FAULT_T_S);
        }
        gangway_sim::drive::session::Flow::Continue
    });
    s.run(s.step_at(FAULT_T_S + secs), &mut [&mut watch]).expect("steps");
    let raised: Vec<_> = s
        .rig()
        .safety
        .log()
        .iter()
        .filter(|e| e.event == LogEvent::Raise && e.t_s >= FAULT_T_S - 1e-3)
        .map(|e| (e.t_s - FAULT_T_S, e.name.name().to_string()))
        .collect();
    let names = raised.iter().map(|(t, n)| format!("{n} at {t:.2} s")).collect();
    (raised.first().map(|(t, _)| *t), stop, names)
}

#[test]
fn each_station_keeping_fault_is_raised_before_the_telescope_reaches_its_stop() {
    for kind in station_faults() {
        let (seen, stop, raised) = detection_and_end_stop(kind, 90.0);
        eprintln!("{}: end stop at {stop:?} s; raised {raised:?}", kind.name());
        let seen = seen.unwrap_or_else(|| panic!("{}: nothing raised", kind.name()));
        let stop = stop.unwrap_or_else(|| panic!("{}: the telescope never reached its stop", kind.name()));
        assert!(seen < stop, "{}: raised at {seen} s, stop at {stop} s", kind.name());
    }
}

#[test]
fn with_the_lift_off_on_no_station_keeping_fault_takes_the_telescope_to_its_stop_connected() {
    for kind in station_faults() {
        let mut s = session(on_dp(FAULT_T_S + 40.0, true));
        s.run(s.step_at(FAULT_T_S), &mut []).expect("steps");
        s.apply(Action::InjectFault(Fault::new(kind))).expect("injects");
        let upper = s.rig().plant.scene.model.limits.upper[TELESCOPE];
        let mut longest_connected = 0.0_f64;
        let mut watch = gangway_sim::drive::session::Each(|s: &Session| {
            if s.sample().contact_force_n > 0.0 {
                longest_connected = longest_connected.max(s.rig().plant.mech.q[TELESCOPE]);
            }
            gangway_sim::drive::session::Flow::Continue
        });
        s.run(s.step_at(FAULT_T_S + 40.0), &mut [&mut watch]).expect("steps");
        eprintln!(
            "{}: telescope at most {longest_connected:.3} m on the face (stop {upper} m)",
            kind.name()
        );
        assert!(
            longest_connected < upper - 0.1,
            "{}: {longest_connected} m",
            kind.name()
        );
        assert_eq!(
            s.rig().safety_state(),
            gangway_sim::plant::safety::SafetyState::LiftOff,
            "{}",
            kind.name()
        );
    }
}

#[test]
fn the_telescope_takes_up_the_vessels_slow_drift_in_bumper_mode() {
    // a drift-off with no lift-off: the vessel drifts astern and the
    // telescope extends by what the slow motion carried the pedestal, the
    // bumper on the face. Compared a swell period (12 s) apart, where the
    // waves' motion is the same, what is left is the slow drift.
    let after_s = 12.0;
    let mut s = session(on_dp(FAULT_T_S + after_s, false));
    s.run(s.step_at(FAULT_T_S), &mut []).expect("steps");
    let tele0 = s.rig().plant.mech.q[TELESCOPE];
    let x0 = s.rig().plant.station().expect("on DP").pose()[0];
    s.apply(Action::InjectFault(Fault::new(FaultKind::DpDriftOff)))
        .expect("injects");
    let mut on_face = true;
    let mut watch = gangway_sim::drive::session::Each(|s: &Session| {
        on_face &= s.sample().contact_force_n > 1000.0;
        gangway_sim::drive::session::Flow::Continue
    });
    s.run(s.step_at(FAULT_T_S + after_s), &mut [&mut watch]).expect("steps");
    let drift = x0 - s.rig().plant.station().expect("on DP").pose()[0];
    let extended = s.rig().plant.mech.q[TELESCOPE] - tele0;
    assert!(drift > 0.3, "drifted {drift} m astern");
    assert!(
        (extended - drift).abs() < 0.05 * drift,
        "telescope {extended} m for {drift} m"
    );
    assert!(on_face, "the bumper stayed on the face");
}

#[test]
fn a_session_on_dp_records_checkpoints_and_replays_bit_for_bit() {
    let d = scratch::scratch("station");
    let sc = on_dp(24.0, true);
    let source = SceneSource::default();
    let path = d.join("r.jsonl");
    let mut header = Header::new(&sc, &source, None, None).unwrap();
    header.duration_s = Some(24.0);
    let mut rec = Recorder::create(&path, &header).unwrap();
    let mut s = session(sc);
    let fault_at = s.step_at(12.0);
    let mut instructor = Before(|s: &mut Session| {
        if s.steps() == fault_at {
            s.apply(Action::InjectFault(Fault::new(FaultKind::PositionReferenceJump)))
                .unwrap();
        }
    });
    let end = s.step_at(24.0);
    let mut live = Vec::new();
    let mut sampled = gangway_sim::drive::session::Each(|s: &Session| {
        live.push(s.sample());
        gangway_sim::drive::session::Flow::Continue
    });
    s.run(end, &mut [&mut instructor, &mut rec, &mut sampled]).unwrap();
    rec.end(s.steps());
    rec.finish().unwrap();
    let recording = Recording::read(&path).unwrap();
    assert_eq!(recording.records.len(), 1, "the fault");
    assert_eq!(recording.checkpoints.len(), 2, "at 10 and 20 s");
    // the replay passes through both checkpoints and gives every sample again
    let mut records = recording.checked_records();
    let mut replay = recording.session("r.jsonl", &source).unwrap();
    let mut k = 0;
    let mut compared = gangway_sim::drive::session::Each(|s: &Session| {
        assert!(s.sample() == live[k], "t = {}", s.t_s());
        k += 1;
        gangway_sim::drive::session::Flow::Continue
    });
    replay.run(end, &mut [&mut records, &mut compared]).unwrap();
    assert_eq!(
        records.check,
        CheckpointCheck {
            checked: 2,
            first_divergence: None
        }
    );
    // a session restored from the second checkpoint goes on as the live one
    let start = recording.session("r.jsonl", &source).unwrap();
    let (mut from, next) = recording.session_before(end - 1, &start, "r.jsonl").unwrap();
    assert_eq!(from.steps(), s.step_at(20.0));
    assert_eq!(next, 1);
    from.run(end, &mut []).unwrap();
    assert!(from.sample() == *live.last().unwrap(), "restored and run on");
    assert!(
        from.rig().plant.station().unwrap().faults().reference_offset_m[0] > 0.0,
        "the fault travels in the checkpoint"
    );
}

#[test]
fn a_station_keeping_fault_on_a_vessel_without_it_is_refused_by_name() {
    // live: refused, with its reason, and nothing injected
    let mut sc = on_dp(5.0, true);
    sc.station = None;
    let mut s = session(sc);
    let e = s
        .apply(Action::InjectFault(Fault::new(FaultKind::DpDriftOff)))
        .unwrap_err()
        .to_string();
    assert!(e.contains("dp_drift_off") && e.contains("station keeping"), "{e}");
    assert!(s.rig().faults().is_empty());
    // in a scenario file: the key is named
    let text = r#"
duration_s = 10.0
[initial]
slew_deg = 0.0
luff_deg = 0.0
telescope_m = 1.5
[[faults]]
t_s = 2.0
kind = "position_reference_jump"
"#;
    let e = Scenario::from_toml(text, "nodp.toml").unwrap_err().to_string();
    assert!(
        e.contains("nodp.toml") && e.contains("faults[0].kind") && e.contains("[station]"),
        "{e}"
    );
    // a station table's bad value is named too
    let bad = format!("{text}[station]\nwind_m_s = 90.0\n")
        .replace("[[faults]]\nt_s = 2.0\nkind = \"position_reference_jump\"\n", "");
    let e = Scenario::from_toml(&bad, "wind.toml").unwrap_err().to_string();
    assert!(e.contains("station.wind_m_s") && e.contains("90"), "{e}");
}

/// AMC clear of the platform (the controller holds the slew against the
/// wind), no tip load, on DP in a wind of 9 m/s from port: the only external
/// load on the joints is the wind's. (The slew's cross-port reliefs crack at
/// 50 bar, 8 kN·m at the slewing ring: a beam wind much past 11 m/s turns the
/// gangway with it.)
fn beam_wind() -> Session {
    let mut sc = on_dp(4.0, true);
    sc.load.tip_mass_kg = 0.0;
    sc.platform.contact = false;
    sc.events[0].mode = Some("amc".into());
    if let Some(st) = sc.station.as_mut() {
        st.wind_m_s = 9.0;
        st.wind_from_deg = 90.0;
    }
    session(sc)
}

#[test]
fn the_winds_drag_on_the_gangway_loads_the_slew_by_its_lever_and_raises_the_wind_alarm() {
    let mut s = beam_wind();
    s.run(s.step_at(2.0), &mut []).expect("steps");
    let plant = &s.rig().plant;
    let st = plant.station().expect("on DP");
    // across the boom (pointing forward), to starboard: ¼ ρ C A U² at the tip
    let u = st.wind_m_s(s.t_s() - s.dt_s());
    let w = &st.params().wind;
    let want = 0.25 * w.air_density_kg_m3 * w.gangway_drag * w.gangway_area_m2 * u * u;
    let [fx, fy] = plant.gangway_wind_on_tip_n();
    assert!(
        fy < 0.0 && (fy.abs() - want).abs() < 0.01 * want,
        "{fy} N against {want} N"
    );
    assert!(fx.abs() < 0.05 * want, "{fx}");
    // on the joints: the slew takes its moment about its axis, x F_y − y F_x
    // with the tip in the base frame
    let v = plant.vessel_state();
    let tip = v.world_from_vessel.inverse() * s.sample().tip_in_world;
    let f = v.world_from_vessel.rotation.inverse() * nalgebra::Vector3::new(fx, fy, 0.0);
    let slew = plant.external_joint_forces_now()[0];
    let lever = tip.x * f.y - tip.y * f.x;
    assert!((slew - lever).abs() < 1e-6 * lever.abs(), "{slew} N·m against {lever}");
    assert!(slew.abs() > 1000.0, "{slew} N·m");
    // 22 m/s from ahead, with its gusts: the wind's warning; 15 m/s is
    // inside the limits
    let raised = |s: &Session| s.rig().safety.log().iter().any(|e| e.name.name() == "wind");
    let mut windy = session(on_dp_in(4.0, true, 22.0));
    windy.run(windy.step_at(2.0), &mut []).expect("steps");
    assert!(raised(&windy), "the wind warning");
    let mut calm = session(on_dp(4.0, true));
    calm.run(calm.step_at(2.0), &mut []).expect("steps");
    assert!(!raised(&calm), "15 m/s is inside the limits");
}
