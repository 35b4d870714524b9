//! The closed loop's linear modes (`gangway-sim modes`) against independent
//! truths, and the damping the controllers give the oil columns at their own
//! 500 Hz.

use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::Session;
use gangway_sim::drive::session::SessionOptions;
use gangway_sim::plant::control::Axis;
use gangway_sim::plant::sim::modes::{self, LoopMode, Part};

/// A session run to `t_s` (a control period's start) at the default step.
fn session_at(scenario: &str, controller: &str, t_s: f64) -> Session {
    let opts = SessionOptions {
        dt_s: None,
        controller: Some(controller.into()),
    };
    let mut s = Session::load(Scenario::load(scenario).unwrap(), &Default::default(), &opts).unwrap();
    s.run(s.step_at(t_s), &mut []).unwrap();
    s
}

/// The oscillatory mode of `axis` between 2 and 100 Hz with the least damping.
fn weakest(modes: &[LoopMode], axis: &str) -> LoopMode {
    *modes
        .iter()
        .filter(|m| m.part == axis && (2.0..100.0).contains(&m.frequency_hz))
        .min_by(|a, b| a.damping_ratio.total_cmp(&b.damping_ratio))
        .unwrap_or_else(|| panic!("no {axis} mode in {modes:?}"))
}

#[test]
fn the_sampled_loop_tends_to_the_continuous_one_as_its_rate_rises() {
    // two independent constructions: a matrix exponential of the plant with a
    // zero-order-held controller, and the controller's rates in continuous time
    let s = session_at("amc-loaded", "reference", 30.0);
    let part = Part::Axis(Axis::Telescope);
    let lin = modes::linearise(s.rig()).unwrap();
    let cont = weakest(
        &modes::continuous_modes(&modes::continuous_matrix(&lin, part), part).expect("the eigenvalues converge"),
        "telescope",
    );
    let mut last_gap = f64::INFINITY;
    for rate in [2000.0, 20000.0, 200000.0] {
        let dt = 1.0 / rate;
        let c = modes::controller_jacobians(s.rig(), dt);
        let m = weakest(
            &modes::discrete_modes(&modes::sampled_matrix(&lin, &c, part, dt), part, dt)
                .expect("the eigenvalues converge"),
            "telescope",
        );
        let gap = (m.damping_ratio - cont.damping_ratio).abs() + (m.frequency_hz / cont.frequency_hz - 1.0).abs();
        assert!(
            gap < last_gap,
            "at {rate} Hz the gap {gap} did not shrink from {last_gap}"
        );
        last_gap = gap;
    }
    assert!(
        last_gap < 2e-3,
        "at 200 kHz still {last_gap} from the continuous loop {cont:?}"
    );
}

#[test]
fn the_schemes_map_tends_to_the_exact_one_as_its_step_shrinks() {
    // the fixed-step scheme's linear map over one 2 ms period, at ever
    // smaller steps, against the plant integrated exactly
    let s = session_at("amc-loaded", "reference", 20.0);
    let part = Part::Axis(Axis::Telescope);
    let lin = modes::linearise(s.rig()).unwrap();
    let period = 2e-3;
    let c = modes::controller_jacobians(s.rig(), period);
    let exact = weakest(
        &modes::discrete_modes(&modes::sampled_matrix(&lin, &c, part, period), part, period)
            .expect("the eigenvalues converge"),
        "telescope",
    );
    let mut gaps = Vec::new();
    for steps in [1u64, 4, 16, 64] {
        let m = modes::scheme_matrix(&lin, &c, part, period / steps as f64, steps);
        let mode = weakest(
            &modes::discrete_modes(&m, part, period).expect("the eigenvalues converge"),
            "telescope",
        );
        gaps.push((mode.damping_ratio - exact.damping_ratio).abs());
    }
    for w in gaps.windows(2) {
        assert!(w[1] < w[0], "the scheme's damping error did not shrink: {gaps:?}");
    }
    // backward Euler is first order: a quarter of the step, about a quarter of the error
    assert!(gaps[3] < 0.05 * gaps[0], "{gaps:?}");
}

#[test]
fn the_plants_hydraulic_jacobian_is_the_networks_analytic_one() {
    // the telescope circuit's rows of the differenced plant against the
    // analytic partial derivatives the network stamps
    let s = session_at("amc-loaded", "reference", 30.0);
    let p = &s.rig().plant;
    let (a, _) = modes::plant_jacobians(p).unwrap();
    let (_, j) = p
        .net
        .derivative(&p.net.x, &p.actuator_motion(&p.mech.q, &p.mech.qd), &p.spools());
    for &r in &gangway_sim::plant::hydraulics::TELE_NODES {
        let scale = (0..gangway_sim::plant::hydraulics::N)
            .map(|c| j[(r, c)].abs())
            .fold(0.0, f64::max);
        for c in 0..gangway_sim::plant::hydraulics::N {
            let d = (a[(6 + r, 6 + c)] - j[(r, c)]).abs();
            assert!(
                d <= 1e-5 * scale,
                "row {r} column {c}: differenced {} against analytic {}",
                a[(6 + r, 6 + c)],
                j[(r, c)]
            );
        }
    }
}

/// The weakest telescope and luff pairs at 500 Hz, plant exact, for one instant.
fn at_500_hz(s: &Session, params_rig: Option<&gangway_sim::plant::sim::Rig>) -> [LoopMode; 2] {
    let rig = params_rig.unwrap_or(s.rig());
    let lin = modes::linearise(rig).unwrap();
    let dt = 1.0 / 500.0;
    let c = modes::controller_jacobians(rig, dt);
    [Axis::Telescope, Axis::Luff].map(|axis| {
        let part = Part::Axis(axis);
        weakest(
            &modes::discrete_modes(&modes::sampled_matrix(&lin, &c, part, dt), part, dt)
                .expect("the eigenvalues converge"),
            axis.name(),
        )
    })
}

#[test]
fn every_oil_column_is_damped_at_the_controllers_own_rate() {
    for (scenario, preset) in [
        ("amc-loaded", "reference"),
        ("amc-loaded", "enhanced"),
        ("bumper", "enhanced"),
    ] {
        for t in [10.0, 30.0, 50.0] {
            let s = session_at(scenario, preset, t);
            for m in at_500_hz(&s, None) {
                assert!(
                    m.damping_ratio >= 0.1,
                    "{scenario}/{preset} at {t} s: {:.1} Hz {} at zeta {:.3}",
                    m.frequency_hz,
                    m.part,
                    m.damping_ratio
                );
            }
        }
    }
}

#[test]
fn without_its_pressure_feedback_the_telescope_is_not_damped_at_500_hz() {
    // the cause, shown: the source's gains alone leave the oil column at
    // zeta below 0.1 (below zero at some instants) at 500 Hz
    let s = session_at("amc-loaded", "reference", 10.0);
    let mut rig = s.rig().clone();
    rig.controller.gains.telescope.k_pf = 0.0;
    rig.controller.gains.luff.k_pf = 0.0;
    let [tele, _] = at_500_hz(&s, Some(&rig));
    assert!(tele.damping_ratio < 0.0, "{tele:?}");
    assert!((30.0..50.0).contains(&tele.frequency_hz), "{tele:?}");
}
