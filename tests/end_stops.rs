//! An end stop never ends a run: each cylinder driven into each of its stops
//! with its valve saturated and held there for 120 s at the default step
//! stays bounded and still. (The slew has no stops: its joint turns freely.)
//!
//! The mode that once diverged here is the cylinder friction's smoothed band:
//! with the rod side trapped behind its counterbalance valve against a stop,
//! F_s + C_p |F_h| over v₀ = 5 mm/s is a damper of ~10⁶ N·s/m on the
//! telescope's 321 kg, a rate of ~3000 1/s that a 2 ms RK4 step cannot
//! resolve. The mechanics substeps for it.

mod scratch;
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::Session;
use gangway_sim::model::{DOF_NAMES, LUFF, TELESCOPE};
use scratch::scratch;

/// Holds `axis` (`u_luff` or `u_tele`) at `u` from 0.5 s, starting at
/// `luff_deg` and `telescope_m`, for `duration_s`.
fn hold(axis: &str, u: f64, luff_deg: f64, telescope_m: f64, duration_s: f64) -> Scenario {
    let text = format!(
        "description = \"{axis} held at {u} against its stop\"\n\
         duration_s = {duration_s:?}\n\
         [initial]\nslew_deg = 0.0\nluff_deg = {luff_deg:?}\ntelescope_m = {telescope_m:?}\n\
         [vessel]\nkind = \"still\"\n\
         [load]\ntip_mass_kg = 300.0\n\
         [platform]\ncontact = false\n\
         [control]\njoystick_tau_s = 0.0\n\
         [[events]]\nt_s = 0.5\n{axis} = {u:?}\n"
    );
    Scenario::from_toml(&text, "end-stop hold").expect("a valid scenario")
}

struct Held {
    /// The largest node pressure after the stop was reached, bar.
    p_max_bar: f64,
    p_min_bar: f64,
    /// How far the joint crept over the last 100 s (rad or m).
    creep: f64,
    /// The joint's rate at the end (rad/s or m/s).
    rate_end: f64,
    /// The furthest past the joint limit (rad or m).
    past_limit: f64,
}

fn run_hold(sc: Scenario, joint: usize) -> Held {
    let duration = sc.duration_s;
    let mut s = Session::load(sc, &Default::default(), &Default::default()).expect("starts");
    let steps = (duration / s.dt_s()).round() as u64;
    let lim = s.rig().plant.scene.model.limits;
    let mut held = Held {
        p_max_bar: f64::MIN,
        p_min_bar: f64::MAX,
        creep: 0.0,
        rate_end: 0.0,
        past_limit: 0.0,
    };
    let mut q_at_20 = None;
    for _ in 0..steps {
        s.run(s.steps() + 1, &mut [])
            .unwrap_or_else(|e| panic!("{} held at its stop: {e}", DOF_NAMES[joint]));
        let plant = &s.rig().plant;
        let q = plant.mech.q[joint];
        if s.t_s() >= 20.0 {
            let q0 = *q_at_20.get_or_insert(q);
            held.creep = held.creep.max((q - q0).abs());
            for (i, p) in plant.net.x.iter().enumerate() {
                if i != gangway_sim::plant::hydraulics::QP && i != gangway_sim::plant::hydraulics::QR {
                    held.p_max_bar = held.p_max_bar.max(p / 1e5);
                    held.p_min_bar = held.p_min_bar.min(p / 1e5);
                }
            }
        }
        held.past_limit = held.past_limit.max(lim.lower[joint] - q).max(q - lim.upper[joint]);
        held.rate_end = plant.mech.qd[joint];
    }
    held
}

fn check(name: &str, h: &Held) {
    eprintln!(
        "{name}: pressures {:.1}..{:.1} bar, creep {:.2e}, rate at the end {:.2e}, past the limit {:.2e}",
        h.p_min_bar, h.p_max_bar, h.creep, h.rate_end, h.past_limit
    );
    // the pump's 200 bar and what an impact traps behind a closed valve, far
    // from the 2000 bar the divergence check stops at
    assert!(h.p_max_bar < 260.0, "{name}: {:.1} bar", h.p_max_bar);
    assert!(h.p_min_bar >= 0.0, "{name}: {:.3} bar", h.p_min_bar);
    // held still: a stiff stop (10⁸ N/m) under at most ~200 kN
    assert!(h.creep < 1e-5, "{name}: crept {:.3e} over 100 s", h.creep);
    assert!(h.rate_end.abs() < 1e-6, "{name}: still moving at {:.3e}", h.rate_end);
    assert!(h.past_limit < 5e-3, "{name}: {:.3e} past its limit", h.past_limit);
}

#[test]
fn the_telescope_held_at_its_inner_stop_stays_bounded() {
    check(
        "telescope in",
        &run_hold(hold("u_tele", -1.0, 0.0, 1.5, 120.0), TELESCOPE),
    );
}

#[test]
fn the_telescope_held_at_its_outer_stop_stays_bounded() {
    check(
        "telescope out",
        &run_hold(hold("u_tele", 1.0, 0.0, 1.5, 120.0), TELESCOPE),
    );
}

#[test]
fn the_luff_held_at_its_upper_stop_stays_bounded() {
    check("luff up", &run_hold(hold("u_luff", 1.0, 0.0, 3.0, 120.0), LUFF));
}

#[test]
fn the_luff_held_at_its_lower_stop_stays_bounded() {
    check("luff down", &run_hold(hold("u_luff", -1.0, 0.0, 3.0, 120.0), LUFF));
}

/// The built-in telescope test run on past its own 22 s, as a user lengthens
/// it to watch the hold, through the same path `run` takes.
#[test]
fn the_telescope_test_runs_on_for_a_minute() {
    let mut sc = Scenario::load("telescope-test").expect("built-in");
    sc.duration_s = 60.0;
    check("telescope-test, 60 s", &run_hold(sc, TELESCOPE));
}

/// The mode is real: at the inner stop under the pump's pressure it needs
/// more than one substep of the default step, and in free motion none.
#[test]
fn the_mechanics_substeps_only_where_the_friction_band_is_stiff() {
    let mut s = Session::load(
        hold("u_tele", -1.0, 0.0, 1.5, 30.0),
        &Default::default(),
        &Default::default(),
    )
    .expect("starts");
    let dt = s.dt_s();
    assert_eq!(s.rig().plant.mech_substeps(dt), 1, "at rest mid-stroke");
    while s.t_s() < 10.0 {
        s.run(s.steps() + 1, &mut []).expect("steps");
    }
    assert!(
        s.rig().plant.mech_substeps(dt) >= 2,
        "pressed into the stop at {:.0} bar",
        s.rig().plant.net.x[gangway_sim::plant::hydraulics::TELE_NODES[4]] / 1e5
    );
}

/// The load-time check weighs that mode: at the default step the
/// telescope's friction band at a stop under the pump's pressure is beyond
/// one RK4 step (so the mechanics substeps), and within the substep cap.
#[test]
fn the_step_check_weighs_the_friction_band_at_a_stop() {
    let scene = gangway_sim::plant::scene::Scene::load(None, None, &gangway_sim::plant::vessel::VesselConfig::Still)
        .expect("loads");
    let dt = scene.params.simulation.dt_s;
    let [(_, luff), (name, tele)] = scene.friction_rates_per_s();
    eprintln!("friction rates at a stop: luff {luff:.0} 1/s, {name} {tele:.0} 1/s; dt {dt} s");
    assert!(tele * dt > gangway_sim::plant::sim::MECH_RATE_STEP_MAX, "{tele} 1/s");
    assert!(
        tele * dt < gangway_sim::plant::sim::MECH_RATE_STEP_MAX * gangway_sim::plant::sim::MECH_SUBSTEPS_MAX as f64
    );
    // a friction band too narrow for even the cap is refused, naming the mode
    let dir = scratch("dtcheck");
    let params =
        include_str!("../assets/params.toml").replace("smoothing_speed_m_s = 0.005", "smoothing_speed_m_s = 2.0e-5");
    assert!(
        params.contains("smoothing_speed_m_s = 2.0e-5"),
        "the parameter file names the band"
    );
    let file = dir.join("params.toml");
    std::fs::write(&file, params).unwrap();
    let err =
        gangway_sim::plant::scene::Scene::load(None, Some(&file), &gangway_sim::plant::vessel::VesselConfig::Still)
            .err()
            .expect("refused")
            .to_string();
    assert!(err.contains("friction band"), "{err}");
    assert!(err.contains("simulation.dt_s"), "{err}");
}
