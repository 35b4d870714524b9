//! Every key of `assets/params.toml` has a physical range, and each range is
//! enforced: a value just outside either end, or `nan`, is refused with the
//! file, the key and the range. The cross-field rules are refused with their
//! reason, and the step is checked against the stiffest mode (oil columns, end
//! stops, the bumper contact).

mod scratch;
use gangway_sim::config::param_ranges::{range_of, KeyRange};
use gangway_sim::config::params::{Params, DEFAULT_PARAMS_TOML};
use scratch::scratch;

fn numeric_keys(t: &toml::Table, prefix: &str, out: &mut Vec<String>) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(t) => numeric_keys(t, &key, out),
            toml::Value::Float(_) | toml::Value::Integer(_) => out.push(key),
            _ => {}
        }
    }
}

fn set(doc: &mut toml::Table, key: &str, v: f64) {
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts.pop().expect("a key");
    let mut t = doc;
    for p in parts {
        t = t
            .get_mut(p)
            .and_then(|v| v.as_table_mut())
            .expect("a table on the path");
    }
    t.insert(last.to_string(), toml::Value::Float(v));
}

/// Just outside each end: the bound itself where it is strict, a hair past it where it is not.
fn outside(r: &KeyRange) -> [f64; 2] {
    let hair = |b: f64| (b.abs() * 1e-6).max(1e-12);
    [
        if r.open.0 { r.lo } else { r.lo - hair(r.lo) },
        if r.open.1 { r.hi } else { r.hi + hair(r.hi) },
    ]
}

fn doc() -> toml::Table {
    toml::from_str(DEFAULT_PARAMS_TOML).expect("the built-in file parses")
}

#[test]
fn every_key_has_a_range_and_the_built_in_values_lie_inside() {
    let mut keys = Vec::new();
    numeric_keys(&doc(), "", &mut keys);
    assert!(keys.len() > 150, "{} keys", keys.len());
    for k in &keys {
        assert!(range_of(k).is_some(), "{k} has no range");
    }
    Params::from_toml(DEFAULT_PARAMS_TOML, "params.toml").expect("the built-in file is valid");
}

#[test]
fn each_key_just_outside_its_range_or_nan_is_refused_by_name() {
    let mut keys = Vec::new();
    numeric_keys(&doc(), "", &mut keys);
    let mut checked = 0;
    for key in &keys {
        let r = range_of(key).expect("a range");
        for v in outside(r).into_iter().chain([f64::NAN]) {
            let mut d = doc();
            set(&mut d, key, v);
            let text = toml::to_string(&d).expect("serialises");
            let e = match Params::from_toml(&text, "params.toml") {
                Ok(_) => panic!("{key} = {v} accepted (range {})", r.interval()),
                Err(e) => e.to_string(),
            };
            assert!(
                e.contains("params.toml") && e.contains(key.as_str()),
                "{key} = {v}: {e}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 3 * keys.len());
}

#[test]
fn the_cross_field_rules_are_refused_with_their_reason() {
    let cases = [
        ("hydraulics.luff.cbv_crack_bar", 170.0, "full-open"),
        ("hydraulics.telescope.relief_crack_bar", 250.0, "pump setting"),
        ("hydraulics.luff.rod_diameter_m", 0.1, "thinner than the piston"),
        ("hydraulics.accumulator.precharge_bar", 210.0, "pump setting"),
        ("hydraulics.fluid.orifice_laminar_dp_bar", 5.0, "rated drop"),
        ("safety.envelope.hs_m.alarm", 2.0, "ordered"),
    ];
    for (key, v, words) in cases {
        let mut d = doc();
        set(&mut d, key, v);
        let e = Params::from_toml(&toml::to_string(&d).unwrap(), "params.toml")
            .err()
            .map(|e| e.to_string())
            .unwrap_or_else(|| panic!("{key} = {v} accepted"));
        assert!(e.contains(key) && e.contains(words), "{key}: {e}");
    }
}

fn scene_with(key: &str, v: f64) -> Result<gangway_sim::plant::scene::Scene, String> {
    scene_with_all(&[(key, v)])
}

fn scene_with_all(values: &[(&str, f64)]) -> Result<gangway_sim::plant::scene::Scene, String> {
    let mut d = doc();
    for (key, v) in values {
        set(&mut d, key, *v);
    }
    let key = values.iter().map(|(k, _)| *k).collect::<Vec<_>>().join("+");
    let dir = scratch("ranges");
    let path = dir.join(format!("{key}.toml"));
    std::fs::write(&path, toml::to_string(&d).unwrap()).unwrap();
    let r = gangway_sim::plant::scene::Scene::load(None, Some(&path), &gangway_sim::plant::vessel::VesselConfig::Still);
    r.map_err(|e| e.to_string())
}

#[test]
fn the_model_dependent_rules_name_the_key_and_state_the_limit() {
    // the end-stop margin against the model's strokes (1e30 used to panic in the controller)
    let e = scene_with("control.alarms.end_stop_margin", 1e30)
        .err()
        .expect("refused");
    assert!(e.contains("end_stop_margin"), "{e}");
    let scene = gangway_sim::plant::scene::Scene::builtin(&gangway_sim::plant::vessel::VesselConfig::Still).unwrap();
    let col = scene.step_limit();
    // the step limit, computed from the loaded parameters: the stiffest column
    // is the telescope's, and the built-in 2 ms step resolves it
    assert!(col.dt_max_s > 0.002 && col.dt_max_s < 0.01, "{col:?}");
    // a softer oil (a quarter of the bulk modulus) halves the column's ω and
    // doubles its limit; the telescope's end stop is then the stiffest mode
    let soft = scene_with("hydraulics.fluid.bulk_modulus_pa", 2.5e8).expect("valid");
    let column = |s: &gangway_sim::plant::scene::Scene| {
        s.step_modes()
            .into_iter()
            .find(|m| m.mode == "telescope oil column")
            .expect("a telescope column")
    };
    let ratio = column(&soft).dt_max_s / col.dt_max_s;
    assert!((ratio - 2.0).abs() < 1e-9, "{ratio}");
    assert_eq!(soft.step_limit().mode, "telescope end stop");
    // a step past the limit is refused with the limit stated
    let e = scene_with("simulation.dt_s", 0.009).err().expect("refused");
    assert!(e.contains("simulation.dt_s") && e.contains("2/ω"), "{e}");
    assert_eq!(col.mode, "telescope oil column");
}

#[test]
fn the_step_must_resolve_the_end_stops_and_the_contact_too() {
    // a telescope end stop of 1e9 N/m on its 321 kg (ω = 1765 rad/s, ω·dt = 3.5)
    // diverged at the 2 ms step (measured: node 17 past 2000 bar at 21.7 s of
    // telescope-test); it is refused, naming the stop and its key
    let e = scene_with("hydraulics.telescope.end_stop_stiffness_n_m", 1e9)
        .err()
        .expect("refused");
    assert!(
        e.contains("simulation.dt_s")
            && e.contains("telescope end stop")
            && e.contains("hydraulics.telescope.end_stop_stiffness_n_m"),
        "{e}"
    );
    // 3e8 N/m (ω·dt = 1.9) ran telescope-test to its end: it is accepted, and it
    // is then the stiffest mode
    let scene = scene_with("hydraulics.telescope.end_stop_stiffness_n_m", 3e8).expect("valid");
    let lim = scene.step_limit();
    assert_eq!(lim.mode, "telescope end stop");
    assert!((lim.omega_rad_s - (3e8 / lim.mass_kg).sqrt()).abs() < 1e-9);
    // the bumper at the top of its range (steel on steel, 1e8 N/m) is resolved
    // at 2 ms; with a soft oil and stiff end stops it sets the limit, and a
    // step of 3.7 ms is refused naming it
    let stiff = [
        ("contact.stiffness_n_m", 1e8),
        ("hydraulics.fluid.bulk_modulus_pa", 2.5e8),
        ("hydraulics.luff.end_stop_stiffness_n_m", 1e6),
        ("hydraulics.telescope.end_stop_stiffness_n_m", 1e6),
    ];
    let lim = scene_with_all(&stiff).expect("valid").step_limit();
    assert_eq!(lim.mode, "bumper contact");
    assert!(lim.dt_max_s > 0.002 && lim.dt_max_s < 0.004, "{lim:?}");
    let e = scene_with_all(&[stiff.as_slice(), &[("simulation.dt_s", 0.0037)]].concat())
        .err()
        .expect("refused");
    assert!(
        e.contains("bumper contact") && e.contains("contact.stiffness_n_m"),
        "{e}"
    );
}

#[test]
fn live_gains_are_held_to_the_parameter_files_ranges() {
    use gangway_sim::drive::session::{Action, Refusal, Session, SessionOptions};
    let sc = gangway_sim::drive::scenario::Scenario::load("amc").unwrap();
    let scene = gangway_sim::plant::scene::Scene::builtin(&sc.vessel).unwrap();
    let mut s = Session::new(sc, scene, &SessionOptions::default()).unwrap();
    let before = s.rig().controller.gains.clone();
    // the preset's own gains pass
    gangway_sim::config::param_ranges::check_gains(&before).expect("the built-in preset is in range");
    for (value, what) in [(f64::NAN, "NaN"), (1e5, "above the range"), (-1.0, "negative")] {
        let mut g = before.clone();
        g.luff.k_p = value;
        let r = s.apply(Action::SetGains(Box::new(g)));
        match r {
            Err(Refusal::Gains(e)) => {
                assert_eq!(e.key, "control.presets.live.luff.k_p", "{what}");
                assert!(e.reason.contains("[0, 10000]"), "{what}: {}", e.reason);
            }
            other => panic!("{what}: {other:?}"),
        }
        assert_eq!(s.rig().controller.gains, before, "{what}: a refusal changes nothing");
    }
    // the top of the range is taken, and the session steps on
    let mut g = before.clone();
    g.luff.k_p = 1e4;
    s.apply(Action::SetGains(Box::new(g))).expect("in range");
    for _ in 0..100 {
        s.run(s.steps() + 1, &mut []).expect("a step");
    }
}

/// The step is resolved by one rule wherever it comes from: a session's
/// asked step (the command line's `--dt`, a recording's), and the parameter
/// file's own, meet the same limits with the same reason.
#[test]
fn a_step_is_judged_by_one_rule_for_the_command_line_and_the_file() {
    use gangway_sim::drive::session::{Session, SessionError, SessionOptions};
    use gangway_sim::plant::scene::{Scene, StepError};
    use gangway_sim::plant::vessel::VesselConfig;
    let scene = Scene::builtin(&VesselConfig::Still).expect("the built-in scene");
    let limit = scene.step_limit();
    let too_long = limit.dt_max_s * 1.01;
    assert!(too_long < gangway_sim::config::params::DT_MAX_S, "{limit:?}");
    let judged = scene.check_step(too_long).expect_err("past the stiffest mode");
    assert!(matches!(judged, StepError::Stiff { .. }), "{judged}");
    // a session asked for it refuses it with that error
    let scenario = gangway_sim::drive::scenario::Scenario::load("amc").expect("built-in");
    let opts = SessionOptions {
        dt_s: Some(too_long),
        ..Default::default()
    };
    match Session::new(scenario.clone(), scene.clone(), &opts) {
        Err(SessionError::Step(e)) => assert_eq!(e, judged),
        Err(e) => panic!("refused for another reason: {e}"),
        Ok(_) => panic!("a session ran at {too_long} s"),
    }
    // a parameter file that asks for it is refused with the same reason
    let text = DEFAULT_PARAMS_TOML.replace("dt_s = 0.002", &format!("dt_s = {too_long}"));
    assert!(text.contains(&format!("dt_s = {too_long}")), "the file names its step");
    let dir = scratch("one-step-rule");
    let file = dir.join("params.toml");
    std::fs::write(&file, text).expect("written");
    let err = Scene::load(None, Some(&file), &VesselConfig::Still)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.contains("simulation.dt_s") && err.contains(&judged.reason()),
        "{err}"
    );
    // no step asked: the file's, which passes
    assert_eq!(scene.resolve_step(None), Ok(scene.params.simulation.dt_s));
    let session = Session::new(scenario, scene.clone(), &SessionOptions::default()).expect("the file's step runs");
    assert_eq!(session.dt_s(), scene.params.simulation.dt_s);
    // and a step that is not positive, or over the ceiling, is out of range
    for bad in [0.0, -0.001, f64::NAN, 0.02] {
        assert!(matches!(scene.check_step(bad), Err(StepError::Range { .. })), "{bad}");
    }
}
