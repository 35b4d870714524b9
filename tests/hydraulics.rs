//! Hydraulic components against first principles (model equations §6), with every expected
//! number computed from the parameter file.

mod common;

mod scratch;
use gangway_sim::config::params::Params;
use gangway_sim::plant::hydraulics::*;
use scratch::scratch;

fn params() -> HydraulicParams {
    Params::builtin().hydraulics
}

fn network() -> Network {
    Network::new(&params(), 0.984, 3.0)
}

#[test]
fn every_valve_passes_its_nominal_flow_at_its_nominal_drop() {
    let p = params();
    let net = network();
    let dp_nom = p.fluid.valve_dp_nom_bar * BAR;
    let cases = [
        (
            "slew DCV",
            net.slew.dcv.orifice.flow(1.0, dp_nom),
            p.slew.dcv_q_nom_l_min,
        ),
        (
            "slew PCV",
            net.slew.pcv.orifice.flow(1.0, dp_nom),
            p.slew.pcv_q_nom_l_min,
        ),
        (
            "luff DCV",
            net.luff.dcv.orifice.flow(1.0, dp_nom),
            p.luff.dcv_q_nom_l_min,
        ),
        (
            "luff PCV",
            net.luff.pcv.orifice.flow(1.0, dp_nom),
            p.luff.pcv_q_nom_l_min,
        ),
        (
            "telescope DCV",
            net.tele.dcv.orifice.flow(1.0, dp_nom),
            p.telescope.dcv_q_nom_l_min,
        ),
        (
            "telescope PCV",
            net.tele.pcv.orifice.flow(1.0, dp_nom),
            p.telescope.pcv_q_nom_l_min,
        ),
        (
            "luff CBV",
            net.luff.cbv_a.unwrap().pilot_valve.flow(1.0, dp_nom),
            p.luff.cbv_q_nom_l_min,
        ),
        (
            "slew relief",
            net.slew.relief.flow(p.slew.relief_crack_bar * BAR + dp_nom),
            p.slew.relief_q_nom_l_min,
        ),
        (
            "luff relief",
            net.luff.relief.flow(p.luff.relief_crack_bar * BAR + dp_nom),
            p.luff.relief_q_nom_l_min,
        ),
        (
            "telescope relief",
            net.tele.relief.flow(p.telescope.relief_crack_bar * BAR + dp_nom),
            p.telescope.relief_q_nom_l_min,
        ),
    ];
    for (name, q, q_nom_l_min) in cases {
        assert!(
            (q / L_MIN - q_nom_l_min).abs() < 1e-9 * q_nom_l_min,
            "{name}: {} l/min",
            q / L_MIN
        );
    }
    // the relief is shut below its crack pressure
    assert_eq!(net.luff.relief.flow(p.luff.relief_crack_bar * BAR - 1.0), 0.0);
    // the DCV's dead band: nothing below it, full opening at ±1
    let (plus, minus) = net.luff.dcv.openings(p.luff.dcv_dead_band * 0.99);
    assert_eq!((plus, minus), (0.0, 0.0));
    assert_eq!(net.luff.dcv.openings(1.0), (1.0, 0.0));
    assert_eq!(net.luff.dcv.openings(-1.0), (0.0, 1.0));
}

#[test]
fn the_regularised_orifice_is_odd_continuous_and_finitely_steep() {
    let xl = 0.1 * BAR;
    for x in [1.0, 100.0, 5e3, 9_999.0, 10_001.0, 5e5] {
        assert_eq!(signed_root(-x, xl), -signed_root(x, xl));
        if x >= xl {
            assert!((signed_root(x, xl) - x.sqrt()).abs() < 1e-12);
        }
    }
    // C¹ at the join: value and slope match √x
    let h = 1e-3;
    let left = (signed_root(xl, xl) - signed_root(xl - h, xl)) / h;
    let right = ((xl + h).sqrt() - xl.sqrt()) / h;
    assert!((left - right).abs() / right < 1e-4, "{left} vs {right}");
    // finite slope through zero: 1.25 / √x_l
    let slope0 = signed_root(1e-6, xl) / 1e-6;
    assert!((slope0 - 1.25 / xl.sqrt()).abs() / slope0 < 1e-6);
}

#[test]
fn the_pump_law_and_its_leakage() {
    let p = params();
    let net = network();
    let q_max = p.pump.displacement_cm3_rev * 1e-6 * p.pump.speed_rpm / 60.0;
    let pump = net.power.pump;
    assert!((pump.displacement_flow(0.0) - q_max).abs() < 1e-12);
    assert_eq!(pump.displacement_flow(p.pump.p_set_bar * BAR), 0.0);
    let half = (p.pump.p_set_bar - 0.5 * p.pump.dp_dev_bar) * BAR;
    assert!((pump.displacement_flow(half) - 0.5 * q_max).abs() < 1e-12);
    let leak = pump.leakage_flow(p.pump.p_set_bar * BAR);
    assert!((leak - (1.0 - p.pump.efficiency) * q_max).abs() < 1e-12);
}

#[test]
fn pipe_friction_follows_the_flow_laws() {
    let net = network();
    let pipe = net.power.pressure_pipe;
    let nu = params().fluid.viscosity_cst * 1e-6;
    // laminar: Hagen–Poiseuille, Δp = 128 μ l Q / (π d⁴)
    let q = 1e-4;
    assert!(pipe.reynolds(q) < 2100.0);
    let hp = 128.0 * nu * pipe.density_kg_m3 * pipe.length_m * q / (std::f64::consts::PI * pipe.diameter_m.powi(4));
    assert!((pipe.friction_loss_pa(q) - hp).abs() / hp < 1e-12);
    // turbulent: Swamee–Jain
    let q = 5e-3;
    assert!(pipe.reynolds(q) > 4000.0);
    let (d, v) = (pipe.diameter_m, q / pipe.area_m2());
    let re = v * d / nu;
    let f = 0.25 / (pipe.roughness_m / (3.7 * d) + 5.74 / re.powf(0.9)).log10().powi(2);
    let dw = 0.5 * f * pipe.density_kg_m3 * pipe.length_m / d * v * v;
    assert!((pipe.friction_loss_pa(q) - dw).abs() / dw < 1e-12);
    assert!((pipe.friction_loss_pa(-q) + dw).abs() / dw < 1e-12, "odd in the flow");
    // the blend is continuous through the transition
    let mut last = pipe.friction_loss_pa(1e-3);
    for k in 1..400 {
        let q = 1e-3 + k as f64 * 1e-5;
        let now = pipe.friction_loss_pa(q);
        assert!(now > last && now - last < 0.02 * last, "jump at Q = {q}");
        last = now;
    }
}

#[test]
fn pipe_friction_slope_is_the_derivative_of_the_loss() {
    // the analytic slope against a central difference of the loss, both
    // ways, laminar, through the blend (Re 2100-4000) and turbulent
    let net = network();
    let mut regimes = [0; 3];
    for pipe in [net.power.pressure_pipe, net.power.return_pipe] {
        for q in [1e-5_f64, 1e-4, 9e-4, 1.2e-3, 1.6e-3, 2.2e-3, 3e-3, 5e-3, 2e-2] {
            for q in [q, -q] {
                let h = 1e-6 * q.abs();
                let fd = (pipe.friction_loss_pa(q + h) - pipe.friction_loss_pa(q - h)) / (2.0 * h);
                let (loss, slope) = pipe.friction_loss_and_slope(q);
                assert_eq!(loss, pipe.friction_loss_pa(q));
                assert!(
                    (slope - fd).abs() <= 1e-6 * fd.abs(),
                    "Q = {q} m³/s (Re {:.0}): slope {slope} vs difference {fd}",
                    pipe.reynolds(q)
                );
                regimes[match pipe.reynolds(q) {
                    re if re <= 2100.0 => 0,
                    re if re < 4000.0 => 1,
                    _ => 2,
                }] += 1;
            }
        }
    }
    assert!(regimes.iter().all(|&n| n >= 4), "every regime checked: {regimes:?}");
}

#[test]
fn a_blocked_cylinder_chamber_stiffens_as_beta_over_v() {
    // Both CBVs shut (no pilot), line pressure below the chamber: the piston-side
    // chamber is sealed, and pushing the piston in at v raises it at β A v / V.
    let p = params();
    let mut net = network();
    net.pilots = [net.power.tank_pa; 3];
    let [_, la, ca, _, _] = TELE_NODES;
    net.x[la] = 3.0 * BAR;
    net.x[ca] = 15.0 * BAR; // below the 20 bar piston-side relief
    let m = ActuatorMotion {
        tele_stroke_m: 1.2,
        tele_speed_m_s: -0.01,
        ..Default::default()
    };
    let (f, _) = net.derivative(&net.x, &m, &[0.0; 3]);
    let (ap, _) = Cylinder::areas_from_diameters(p.telescope.piston_diameter_m, p.telescope.rod_diameter_m);
    let v = p.telescope.dead_volume_l * 1e-3 + ap * 1.2;
    let want = p.fluid.bulk_modulus_pa / v * ap * 0.01;
    assert!((f[ca] - want).abs() / want < 1e-9, "{} vs {want} Pa/s", f[ca]);
}

#[test]
fn volume_is_conserved_by_every_internal_element() {
    // Σ over all pressure nodes of the net inflow = pump delivery − return flow to
    // tank: every valve takes from one node what it gives to another.
    let mut net = network();
    let mut rng = common::Rng::new(12345);
    let mut rnd = || rng.uniform(0.0, 1.0);
    for _ in 0..300 {
        for i in 0..N {
            net.x[i] = if i == QP || i == QR {
                (rnd() - 0.5) * 4e-3
            } else {
                rnd() * 210.0 * BAR
            };
        }
        net.pilots = [rnd() * 200.0 * BAR, rnd() * 30.0 * BAR, rnd() * 30.0 * BAR];
        let u = [rnd() * 2.0 - 1.0, rnd() * 2.0 - 1.0, rnd() * 2.0 - 1.0];
        let inflow = net.node_inflows(&u);
        let total: f64 = (0..N).filter(|i| *i != QP && *i != QR).map(|i| inflow[i]).sum();
        let boundary = net.pump_flow() - net.x[QR];
        assert!((total - boundary).abs() < 1e-12, "{total} vs {boundary}");
    }
}

#[test]
fn the_cylinder_force_friction_and_end_stops() {
    let net = network();
    let c = net.luff.cylinder;
    let fh = c.hydraulic_force(100.0 * BAR, 10.0 * BAR);
    assert!((fh - (c.piston_area_m2 * 100.0 * BAR - c.annulus_area_m2 * 10.0 * BAR)).abs() < 1e-6);
    // friction opposes motion, saturates above v0, vanishes at rest
    assert!(c.friction(fh, 0.1) < 0.0 && c.friction(fh, -0.1) > 0.0 && c.friction(fh, 0.0) == 0.0);
    assert!((c.friction(fh, 1.0) + c.static_friction_n + c.pressure_friction * fh).abs() < 1e-9);
    // end stops push back beyond either end, never pull
    assert!(c.end_stop(-0.001, 0.0) > 0.0 && c.end_stop(c.stroke_m + 0.001, 0.0) < 0.0);
    assert_eq!(c.end_stop(0.5, 1.0), 0.0);
    assert_eq!(
        c.end_stop(-0.0001, 10.0),
        0.0,
        "a fast rebound does not pull the piston back"
    );
}

#[test]
fn bad_hydraulic_parameters_name_their_key() {
    let base = gangway_sim::config::params::DEFAULT_PARAMS_TOML;
    let cases = [
        (
            "piston_diameter_m = 0.092",
            "piston_diameter_m = 0.0",
            "hydraulics.luff.piston_diameter_m",
        ),
        (
            "hose_volume_l = 0.5 ",
            "hose_volume_l = -0.5 ",
            "hydraulics.slew.hose_volume_l",
        ),
        (
            "cbv_crack_bar = 5.0\ncbv_full_bar = 20.0",
            "cbv_crack_bar = 25.0\ncbv_full_bar = 20.0",
            "hydraulics.telescope.cbv_crack_bar",
        ),
        (
            "dcv_dead_band = 0.10\nrelief_q_nom_l_min = 20.0",
            "dcv_dead_band = 1.0\nrelief_q_nom_l_min = 20.0",
            "hydraulics.slew.dcv_dead_band",
        ),
        (
            "rod_diameter_m = 0.051",
            "rod_diameter_m = 0.2",
            "hydraulics.telescope.rod_diameter_m",
        ),
    ];
    for (from, to, key) in cases {
        assert!(base.contains(from), "edit target {from:?}");
        let text = base.replacen(from, to, 1);
        let e = Params::from_toml(&text, "params.toml").unwrap_err().to_string();
        assert!(e.contains(key), "{e:?} should name {key}");
    }
}

fn extending_telescope(seconds: f64) -> gangway_sim::plant::sim::Simulation {
    use gangway_sim::plant::scene::Scene;
    use gangway_sim::plant::sim::{SimOptions, Simulation};
    let scene = Scene::builtin(&gangway_sim::plant::vessel::VesselConfig::Still).unwrap();
    let dt = scene.params.simulation.dt_s;
    let opts = SimOptions {
        dt_s: dt,
        tip_load_kg: 0.0,
        platform_face_x_m: None,
        contact_enabled: false,
    };
    let mut sim = Simulation::new(scene, nalgebra::Vector3::new(0.0, 0.0, 0.0), opts).unwrap();
    sim.u[2] = 1.0;
    for _ in 0..(seconds / dt) as usize {
        sim.step().unwrap();
    }
    sim
}

#[test]
fn the_pcv_holds_the_dcv_drop_near_its_set_point() {
    // Steady extension: the drop from the PCV outlet to the higher load port stays
    // inside (0, Δp_set], and the P→A edge passes what the piston swallows.
    let p = params();
    let sim = extending_telescope(2.0);
    let x = &sim.net.x;
    let [n, la, _, lb, _] = TELE_NODES;
    let dp = x[n] - x[la].max(x[lb]);
    let set = p.telescope.pcv_dp_set_bar * BAR;
    assert!(
        dp > 0.8 * set && dp <= set,
        "Δp over the DCV {:.3} bar, set {:.1} bar",
        dp / BAR,
        set / BAR
    );
    let q_edge = sim.net.tele.dcv.orifice.flow(1.0, x[n] - x[la]);
    let q_piston = sim.net.tele.cylinder.piston_area_m2 * sim.mech.qd[2];
    assert!(
        (q_edge - q_piston).abs() < 0.01 * q_piston,
        "{q_edge} vs {q_piston} m³/s"
    );
}

#[test]
fn divergence_is_an_error_with_time_and_state_not_a_hang() {
    // A step too long for the stiffest mode cannot be integrated: the run must
    // stop with a message, not produce NaN or loop. A parameter file cannot ask
    // for one any more (10¹⁴ N/m is out of range; 10¹⁰ N/m is refused against
    // the 2 ms step, naming the end stop), so the step is set past the scene's
    // limit directly: 10 ms, where the oil column has ω·dt = 5.8.
    use gangway_sim::plant::scene::Scene;
    use gangway_sim::plant::sim::{SimOptions, Simulation};
    let absurd = gangway_sim::config::params::DEFAULT_PARAMS_TOML
        .replace("end_stop_stiffness_n_m = 1.0e8", "end_stop_stiffness_n_m = 1.0e14");
    let e = gangway_sim::config::params::Params::from_toml(&absurd, "p.toml")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("end_stop_stiffness_n_m") && e.contains("(100000, 10000000000]"),
        "{e}"
    );
    let text = gangway_sim::config::params::DEFAULT_PARAMS_TOML
        .replace("end_stop_stiffness_n_m = 1.0e8", "end_stop_stiffness_n_m = 1.0e10");
    let dir = scratch("params");
    let path = dir.join("params.toml");
    std::fs::write(&path, text).unwrap();
    let refused = Scene::load(None, Some(&path), &gangway_sim::plant::vessel::VesselConfig::Still);
    let e = refused.err().expect("refused").to_string();
    assert!(e.contains("telescope end stop") && e.contains("simulation.dt_s"), "{e}");
    // past the check, as a parameter file the check refuses would be: the
    // mechanics' substeps resolve the dampers, not a spring this stiff
    let mut scene = Scene::builtin(&gangway_sim::plant::vessel::VesselConfig::Still).unwrap();
    scene.params.hydraulics.telescope.end_stop_stiffness_n_m = 1.0e11;
    assert!(scene.step_limit().dt_max_s < 0.002);
    let opts = SimOptions {
        dt_s: 0.002,
        tip_load_kg: 0.0,
        platform_face_x_m: None,
        contact_enabled: false,
    };
    let mut sim = Simulation::new(scene, nalgebra::Vector3::new(0.0, 0.0, 2.9), opts).unwrap();
    sim.u[2] = 1.0;
    // (it diverges seconds into the drive, the rod side's pressure past the
    // bound, at an instant that depends on the solver's path: 4.4 s at the
    // time of writing)
    let mut error = None;
    for _ in 0..5000 {
        if let Err(e) = sim.step() {
            error = Some(e.to_string());
            break;
        }
    }
    let msg = error.expect("the run diverges within 10 s and says so");
    // one line saying what went wrong and the likely parameter, then the dump
    let (first, dump) = msg.split_once('\n').expect("two parts");
    assert!(
        first.contains("diverged at t =") && first.contains("likely parameter") && first.contains("simulation.dt_s"),
        "{first}"
    );
    assert!(dump.contains("pressures (bar)"), "{dump}");
}

#[test]
fn the_jacobian_matches_finite_differences_below_the_cavitation_knee() {
    // A sealed piston-side chamber being drained (the piston pulled out) at a
    // pressure below the cavitation knee: there the stiffness itself depends on
    // the pressure, and the Jacobian must carry that term (without it Newton
    // converged only linearly, and thousands of steps were left unconverged).
    let mut net = network();
    net.pilots = [net.power.tank_pa; 3];
    let [_, la, ca, _, _] = TELE_NODES;
    let knee = net.power.cavitation_knee_pa;
    net.x[la] = 0.1 * knee; // below the chamber: its check valve stays shut
    net.x[ca] = 0.4 * knee;
    let m = ActuatorMotion {
        tele_stroke_m: 1.2,
        tele_speed_m_s: 0.01,
        ..Default::default()
    };
    let u = [0.0; 3];
    let (f, jac) = net.derivative(&net.x, &m, &u);
    assert!(f[ca] < 0.0, "the chamber drains: {}", f[ca]);
    let h = 1e-3 * knee;
    let (mut up, mut down) = (net.x, net.x);
    up[ca] += h;
    down[ca] -= h;
    let fd = (net.derivative(&up, &m, &u).0[ca] - net.derivative(&down, &m, &u).0[ca]) / (2.0 * h);
    let rel = (jac[(ca, ca)] - fd).abs() / fd.abs();
    assert!(
        rel < 1e-4,
        "∂f/∂p: Jacobian {} vs finite difference {fd} ({rel:.1e})",
        jac[(ca, ca)]
    );
}

#[test]
fn after_a_pump_trip_the_accumulator_delivers_what_its_gas_law_says() {
    // Extend the telescope, trip the pump and open the accumulator's isolating
    // valve: the oil the accumulator passes to the line (its flow integrated
    // over the steps) equals the oil its polytropic gas law releases between
    // its start and end pressures, V₀ p₀^(1/k) (p₂^(−1/k) − p₁^(−1/k)).
    let mut sim = extending_telescope(1.0);
    sim.net.faults.pump_tripped = true;
    sim.net.accumulator_valve_open = true;
    let acc = sim.net.power.accumulator;
    let p_start = sim.net.x[ACC];
    let dt = sim.options.dt_s;
    let mut delivered_m3 = 0.0;
    for _ in 0..(3.0 / dt) as usize {
        sim.step().unwrap();
        // backward Euler: the flow at the step's end carried the step
        delivered_m3 += sim.net.accumulator_flow() * dt;
    }
    let p_end = sim.net.x[ACC];
    let oracle_m3 = acc.usable_oil_m3(p_start, p_end);
    assert!(
        p_end < p_start - 5.0 * BAR,
        "the accumulator fed the telescope: {p_start} → {p_end} Pa"
    );
    assert!(
        sim.mech.qd[2] > 0.05,
        "still extending on stored oil: {} m/s",
        sim.mech.qd[2]
    );
    // the only difference is the port oil's compression, V_port Δp / β
    let port_m3 = acc.port_volume_m3 * (p_start - p_end) / params().fluid.bulk_modulus_pa;
    assert!(
        (delivered_m3 - oracle_m3 - port_m3).abs() < 2e-3 * oracle_m3,
        "delivered {delivered_m3:.6} m³, gas law {oracle_m3:.6} m³ (+ port {port_m3:.2e})"
    );
    assert_eq!(sim.net.pump_flow(), 0.0, "a tripped pump delivers nothing");
}

#[test]
fn an_isolated_accumulator_takes_no_part_in_normal_work() {
    let sim = extending_telescope(1.0);
    assert_eq!(sim.net.accumulator_flow(), 0.0);
    assert_eq!(
        sim.net.x[ACC],
        Network::new(&params(), 0.984, 3.0).x[ACC],
        "charge kept"
    );
}

#[test]
fn the_analytic_jacobian_matches_central_differences_everywhere() {
    // Random states over the working range, every valve of every circuit in
    // play (spools either way, pilots open or shut, the accumulator's valve
    // open or closed): each analytic partial derivative of f against a central
    // difference of f itself. A kink within the difference's step would show
    // as a mismatch; at random states that is a 1e-7 chance per kink.
    let mut net = network();
    let mut rng = common::Rng::new(987654321);
    let mut rnd = || rng.uniform(0.0, 1.0);
    let mut checked = 0;
    for case in 0..200 {
        for i in 0..N {
            net.x[i] = if i == QP || i == QR {
                (rnd() - 0.5) * 4e-3
            } else {
                // some below the cavitation knee, most in the working range
                if rnd() < 0.1 {
                    rnd() * 0.5 * BAR
                } else {
                    rnd() * 230.0 * BAR
                }
            };
        }
        net.pilots = [rnd() * 200.0 * BAR, rnd() * 30.0 * BAR, rnd() * 30.0 * BAR];
        net.accumulator_valve_open = case % 2 == 0;
        net.faults.pump_tripped = case % 7 == 3;
        let u = [rnd() * 2.0 - 1.0, rnd() * 2.0 - 1.0, rnd() * 2.0 - 1.0];
        let m = ActuatorMotion {
            motor_speed_rad_s: (rnd() - 0.5) * 20.0,
            luff_stroke_m: rnd() * 0.9,
            luff_speed_m_s: (rnd() - 0.5) * 0.2,
            tele_stroke_m: rnd() * 2.9,
            tele_speed_m_s: (rnd() - 0.5) * 0.6,
        };
        let (_, jac) = net.derivative(&net.x, &m, &u);
        for j in 0..N {
            let h = if j == QP || j == QR {
                1e-9
            } else {
                1e-2 + 1e-8 * net.x[j]
            };
            let (mut up, mut down) = (net.x, net.x);
            up[j] += h;
            down[j] -= h;
            let fd = (net.derivative(&up, &m, &u).0 - net.derivative(&down, &m, &u).0) / (2.0 * h);
            for i in 0..N {
                let row_scale = jac.row(i).amax().max(1e-30);
                let err = (jac[(i, j)] - fd[i]).abs() / row_scale;
                assert!(
                    err < 1e-5,
                    "case {case}: ∂f{i}/∂x{j} analytic {:e} vs central difference {:e} (row scale {row_scale:e})",
                    jac[(i, j)],
                    fd[i]
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 200 * N * N);
}
