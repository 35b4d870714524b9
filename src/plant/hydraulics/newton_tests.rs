//! The tests of `newton.rs`.

use super::*;
use crate::plant::scene::Scene;
use crate::plant::sim::{SimOptions, Simulation};
use crate::plant::vessel::{RegularConfig, VesselConfig};

/// All three circuits flowing with the vessel heaving and surging: the
/// plant, and the step's starting point (the network now, the predictor's
/// start, the actuator motion and spools the next step holds).
fn moving() -> (Simulation, State, State, ActuatorMotion, [f64; 3]) {
    let scene = Scene::builtin(&VesselConfig::Regular(RegularConfig::reference())).expect("scene");
    let opts = SimOptions {
        dt_s: scene.params.simulation.dt_s,
        tip_load_kg: 300.0,
        platform_face_x_m: None,
        contact_enabled: false,
    };
    let mut sim = Simulation::new(scene, nalgebra::Vector3::new(0.0, 0.0, 1.0), opts).expect("sim");
    sim.u = [0.6, 0.6, 0.6];
    for _ in 0..300 {
        sim.step().expect("steps");
    }
    let x0 = sim.net.x;
    let start = sim.net.predicted();
    let m = sim.actuator_motion(&sim.mech.q, &sim.mech.qd);
    let u = sim.spools();
    (sim, x0, start, m, u)
}

/// The step's backward-Euler solution by a Newton solve with a fresh
/// Jacobian (no kept W) from `start`, which must converge.
fn fresh_solution(sim: &Simulation, x0: &State, start: &State, m: &ActuatorMotion, u: &[f64; 3]) -> State {
    let mut fresh = sim.net.clone();
    fresh.chord = None;
    let (x, ok) = fresh
        .solve_backward_euler(x0, start, sim.options.dt_s, &sim.net.displacement(m), u, false)
        .expect("solves");
    assert!(ok, "a fresh Newton solve converges");
    x
}

/// Whether two states are the same, bit for bit.
fn same_state_bits(a: &State, b: &State) -> bool {
    a.iter().zip(b.iter()).all(|(u, v)| u.to_bits() == v.to_bits())
}

/// The scaled residual of the backward-Euler equations at `x`.
fn residual(net: &Network, x0: &State, x: &State, h: f64, m: &ActuatorMotion, u: &[f64; 3]) -> f64 {
    net.solver
        .scaled_norm(x - x0 - net.evaluate(x, &net.displacement(m), u, None) * h)
}

/// Chord iterations with the kept W solve the step's own equations: the
/// residual below the tolerance, and the state within the Newton
/// solver's update tolerance of a fresh Newton solve's.
#[test]
fn chord_iterations_land_on_the_backward_euler_solution() {
    let (sim, x0, start, m, u) = moving();
    let h = sim.options.dt_s;
    assert!(
        sim.net.chord.as_ref().is_some_and(|c| c.h == h),
        "a kept W for the step"
    );
    let mut chord = sim.net.clone();
    let before = chord.newton_iterations;
    let (x_chord, converged) = chord.chord_iterations(&x0, &start, h, &sim.net.displacement(&m), &u);
    assert!(converged, "the chord converges");
    assert!(chord.newton_iterations - before <= CHORD_ITERATIONS);
    let x_fresh = fresh_solution(&sim, &x0, &start, &m, &u);
    let tol = sim.net.solver.residual_tolerance_pa;
    assert!(residual(&sim.net, &x0, &x_chord, h, &m, &u) < tol);
    let apart = sim.net.solver.scaled_norm(x_chord - x_fresh);
    assert!(apart < sim.net.solver.tolerance_pa, "{apart} Pa apart");
    // a kept W for another step size is not used: the start comes back
    let (back, converged) = chord
        .clone()
        .chord_iterations(&x0, &start, h / 2.0, &sim.net.displacement(&m), &u);
    assert!(!converged && back == start);
}

/// A kept W far from the step's (here the identity, as if the network
/// had no stiffness) makes the residual grow: the chord gives up, and the
/// step is solved with a fresh Jacobian, to the same bits as a step with
/// no kept W, whose W it then keeps.
#[test]
fn a_kept_matrix_far_from_the_steps_is_given_up_for_a_fresh_one() {
    let (sim, x0, start, m, u) = moving();
    let h = sim.options.dt_s;
    let mut net = sim.net.clone();
    let identity = super::super::super::solve::factor(&Jac::identity()).expect("regular");
    net.chord = Some(Box::new(Chord { h, factors: identity }));
    // no iterate came nearer: the fresh solve starts where the chord did
    let (best, converged) = net
        .clone()
        .chord_iterations(&x0, &start, h, &sim.net.displacement(&m), &u);
    assert!(!converged && best == start);
    let mut fresh = sim.net.clone();
    fresh.chord = None;
    net.step(h, &m, &u).expect("steps");
    fresh.step(h, &m, &u).expect("steps");
    assert_eq!(net.unconverged_steps, sim.net.unconverged_steps);
    assert!(same_state_bits(&net.x, &fresh.x));
    let kept = net.chord.as_ref().expect("a fresh W kept");
    let probe = State::from_fn(|i, _| 1.0 + i as f64);
    assert!(
        (kept.factors.solve(&probe) - probe).amax() > 1e-3,
        "the identity was replaced"
    );
}

/// From a start off the step's answer (the slew circuit's PCV–DCV node
/// 0.1 to 1 bar out, as a spool's change leaves a fresh solve), Newton's full steps land on the
/// line-searched solve's answer, within the solver's tolerances, in no
/// more iterations.
#[test]
fn full_steps_land_where_the_line_search_does() {
    let (sim, x0, start, m, u) = moving();
    let h = sim.options.dt_s;
    let d = sim.net.displacement(&m);
    for offset_pa in [-1.0e4, 1.0e4, -1.0e5] {
        let mut far = start;
        far[SLEW_NODES[0]] += offset_pa;
        let solve = |damping| {
            let mut net = sim.net.clone();
            let before = net.newton_iterations;
            let step = Step { x0, h, d: &d, u: &u };
            let (x, ok) = net.newton(&step, &far, false, damping).expect("solves");
            (x, ok, net.newton_iterations - before)
        };
        let (x_full, ok_full, n_full) = solve(Damping::FullSteps);
        let (x_ls, ok_ls, n_ls) = solve(Damping::LineSearch);
        assert!(ok_full && ok_ls, "both converge from {offset_pa} Pa");
        assert!(n_full <= n_ls, "{n_full} full steps against {n_ls} line-searched");
        let tol = sim.net.solver.residual_tolerance_pa;
        assert!(residual(&sim.net, &x0, &x_full, h, &m, &u) < tol);
        let apart = sim.net.solver.scaled_norm(x_full - x_ls);
        assert!(apart < sim.net.solver.tolerance_pa, "{apart} Pa apart");
    }
}

/// Where full steps do not converge (here a start with the slew
/// circuit's PCV–DCV node 1 bar out: six do not), the solve falls back
/// to the line search from the same start, and its answer is the
/// line-searched solve's, bit for bit.
#[test]
fn a_solve_whose_full_steps_fail_is_the_line_searched_one() {
    let (sim, x0, start, m, u) = moving();
    let h = sim.options.dt_s;
    let d = sim.net.displacement(&m);
    let mut far = start;
    far[SLEW_NODES[0]] += 1.0e5;
    let step = Step { x0, h, d: &d, u: &u };
    let (_, full_converged) = sim
        .net
        .clone()
        .newton(&step, &far, false, Damping::FullSteps)
        .expect("solves");
    assert!(!full_converged, "six full steps do not converge from this start");
    let mut both = sim.net.clone();
    let (x, ok) = both.solve_backward_euler(&x0, &far, h, &d, &u, false).expect("solves");
    let mut alone = sim.net.clone();
    let (x_ls, ok_ls) = alone.newton(&step, &far, false, Damping::LineSearch).expect("solves");
    assert!(ok && ok_ls);
    assert!(same_state_bits(&x, &x_ls));
    let taken = |net: &Network| net.newton_iterations - sim.net.newton_iterations;
    assert_eq!(taken(&both), FULL_STEP_ITERATIONS as u64 + taken(&alone));
}

/// In smooth work the quadratic predictor starts at least four times
/// nearer the step's backward-Euler solution than the line through the
/// last two states (measured: 430 Pa against 2900 Pa, scaled norm).
#[test]
fn the_quadratic_predictor_starts_nearer_than_the_line() {
    let (sim, x0, start, m, u) = moving();
    assert!(sim.net.prev_increment.is_some(), "two smooth steps behind");
    let x = fresh_solution(&sim, &x0, &start, &m, &u);
    let mut line = x0 + sim.net.last_increment;
    floor_pressures(&mut line);
    let gap = |from: State| sim.net.solver.scaled_norm(from - x);
    let (quadratic, linear) = (gap(start), gap(line));
    assert!(quadratic < 0.25 * linear, "{quadratic} Pa against {linear} Pa");
}
