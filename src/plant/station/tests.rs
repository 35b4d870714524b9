//! The tests of `mod.rs`.

use super::*;
use crate::plant::vessel::{IrregularConfig, IrregularSea, RaoTable, VesselMotion};

/// Hs 2.5 m, Tp 8 s, head seas (travelling towards 180°), seed 1: the design sea.
fn design_sea() -> IrregularSea {
    let config = IrregularConfig {
        seed: 1,
        ..IrregularConfig::new(2.5, 8.0)
    };
    IrregularSea::new(&config, &RaoTable::builtin()).expect("the design sea")
}

fn calm() -> StationConfig {
    StationConfig {
        dp: true,
        wind_m_s: 0.0,
        wind_from_deg: 0.0,
        current_m_s: 0.0,
        current_from_deg: 0.0,
        seed: 1,
    }
}

/// The design condition: Hs 2.5 m, Tp 8 s, wind 15 m/s and current 0.5 m/s,
/// all from ahead (the waves travel towards 180°).
fn design() -> Station {
    let config = StationConfig {
        wind_m_s: 15.0,
        current_m_s: 0.5,
        ..calm()
    };
    station(config, Some(&design_sea()))
}

fn station(config: StationConfig, sea: Option<&IrregularSea>) -> Station {
    Station::new(Arc::new(StationParams::builtin()), config, Hull::builtin(), sea)
}

/// Runs to `t_s` in steps of `dt_s`, as the plant does.
fn run(s: &mut Station, from_s: f64, t_s: f64, dt_s: f64) {
    let n = ((t_s - from_s) / dt_s).round() as u64;
    for k in 0..n {
        let t = from_s + k as f64 * dt_s;
        s.advance(t, t + dt_s);
    }
}

#[test]
fn a_free_surge_decays_as_the_linear_dampings_exponential() {
    // no DP, no weather, no quadratic drag: (M) u̇ = −(M/T) u, u = u₀ e^(−t/T)
    let mut params = StationParams::builtin();
    params.hull.surge_drag = 0.0;
    let mut s = Station::new(
        Arc::new(params),
        StationConfig { dp: false, ..calm() },
        Hull::builtin(),
        None,
    );
    s.state.nu = [0.5, 0.0, 0.0];
    let t_decay = s.params.hull.linear_damping_time_s[0];
    run(&mut s, 0.0, 300.0, 0.25);
    let want_u = 0.5 * (-300.0 / t_decay).exp();
    let want_x = 0.5 * t_decay * (1.0 - (-300.0 / t_decay).exp());
    assert!(
        (s.state.nu[0] - want_u).abs() < 1e-9,
        "{} against {want_u}",
        s.state.nu[0]
    );
    assert!(
        (s.state.eta[0] - want_x).abs() < 1e-7,
        "{} against {want_x}",
        s.state.eta[0]
    );
}

#[test]
fn a_drifting_hull_comes_to_the_speed_where_the_currents_drag_meets_the_damping() {
    // no DP, current from ahead (towards −x): the drag on the speed through
    // the water, k |u − u_c| (u − u_c), balances the linear damping on the
    // speed over the ground, d u: k w² + d w + d u_c = 0 with w = u − u_c
    let mut s = station(
        StationConfig {
            dp: false,
            current_m_s: 0.5,
            ..calm()
        },
        None,
    );
    run(&mut s, 0.0, 3000.0, 0.25);
    let h = &s.params.hull;
    let k = 0.5 * s.rho_kg_m3 * h.surge_drag * h.beam_m * h.draught_m;
    let d = s.linear_damping[0];
    let u_c = -0.5;
    let w = (-d + (d * d - 4.0 * k * d * u_c).sqrt()) / (2.0 * k);
    let want = u_c + w;
    assert!((s.state.nu[0] - want).abs() < 1e-6, "{} against {want}", s.state.nu[0]);
    assert!(s.state.nu[1].abs() < 1e-9 && s.state.eta[2].abs() < 1e-9);
}

#[test]
fn the_dp_holds_the_design_condition_inside_its_first_footprint() {
    let mut s = design();
    let dt = 0.01;
    run(&mut s, 0.0, 600.0, dt);
    // after the first ten minutes (the integral's settling), an hour
    let (mut peak, mut sum, mut n) = (0.0_f64, 0.0, 0);
    let mut t = 600.0;
    while t < 4200.0 {
        run(&mut s, t, t + 1.0, dt);
        t += 1.0;
        peak = peak.max(s.offset_m());
        sum += s.state.eta[0];
        n += 1;
        assert_ne!(s.status(), DpStatus::Red, "t = {t}");
    }
    let mean = sum / n as f64;
    let yellow = s.params.dp.footprint_yellow_m;
    assert!(peak < yellow, "peak offset {peak} m");
    // the integral takes out the mean load
    assert!(mean.abs() < 0.2, "mean surge offset {mean} m");
    // the thrust it takes is within the capacity, astern loads met ahead
    assert!(s.thrust()[0] > 0.0 && s.thrust()[0] < s.params.dp.thrust_max[0]);
}

#[test]
fn a_drift_off_starts_at_the_thrust_it_lost_over_the_mass() {
    // steady loads only (the current; no gusts, no waves): once the thrust is
    // lost the hull accelerates at a = F/M, F the loads at the state it had,
    // from its speed u₀; as it gathers speed the damping and the drag's
    // change, c = d + 2k|u_r| per m/s, take some back: with τ = M/c,
    // u = u₀ + a τ (1 − e^(−t/τ)), x − x₀ = u₀ t + a τ (t − τ (1 − e^(−t/τ)))
    let mut s = station(
        StationConfig {
            current_m_s: 0.5,
            ..calm()
        },
        None,
    );
    run(&mut s, 0.0, 1800.0, 0.25);
    assert_eq!(s.status(), DpStatus::Green);
    let (x0, u0) = (s.state.eta[0], s.state.nu[0]);
    let (_, acc) = s.rates(1800.0, s.state.eta, s.state.nu, [0.0; 3]);
    s.set_faults(DpFaults {
        thrust_lost: true,
        ..Default::default()
    });
    run(&mut s, 1800.0, 1810.0, 0.25);
    assert_eq!(s.status(), DpStatus::Red, "the DP knows its thrust is gone");
    let dx = s.state.eta[0] - x0;
    let (m, t, a) = (s.inertia[0], 10.0_f64, acc[0]);
    let h = &s.params.hull;
    let k = 0.5 * s.rho_kg_m3 * h.surge_drag * h.beam_m * h.draught_m;
    let c = s.linear_damping[0] + 2.0 * k * (u0 + 0.5).abs();
    let tau = m / c;
    let want = u0 * t + a * tau * (t - tau * (1.0 - (-t / tau).exp()));
    assert!(a < 0.0, "the loads push astern: {a}");
    assert!((dx - want).abs() < 1e-3 * want.abs(), "{dx} against {want}");
    // and it goes on: astern, away from the platform
    run(&mut s, 1810.0, 2100.0, 0.25);
    assert!(s.state.eta[0] < x0 - 1.0, "{} from {x0}", s.state.eta[0]);
}

#[test]
fn a_reference_jump_shows_red_at_once_and_drives_the_vessel_off() {
    let mut s = design();
    run(&mut s, 0.0, 900.0, 0.25);
    let jump = s.params.dp.reference_jump_m;
    s.set_faults(DpFaults {
        reference_offset_m: [jump, 0.0],
        ..Default::default()
    });
    assert_eq!(s.status(), DpStatus::Red, "{} m sensed", s.sensed_offset_m());
    // the DP takes the jump for the vessel's own and pushes it astern
    run(&mut s, 900.0, 1100.0, 0.25);
    assert!(s.state.eta[0] < -0.5 * jump, "{}", s.state.eta[0]);
}

#[test]
fn the_slow_motion_is_the_same_bits_at_any_plant_step() {
    let (mut a, mut b) = (design(), design());
    run(&mut a, 0.0, 120.0, 0.002);
    run(&mut b, 0.0, 120.0, 0.0005);
    assert_eq!(a.state, b.state);
    let (pa, pb) = (a.pose_at(119.9991), b.pose_at(119.9991));
    assert_eq!(pa.0.map(f64::to_bits), pb.0.map(f64::to_bits));
}

#[test]
fn the_carried_motion_has_the_rates_of_its_pose_by_finite_differences() {
    // a drifting, turning hull carrying the regular swell: the composed
    // velocity and acceleration are the derivatives of the composed pose
    let mut s = station(
        StationConfig {
            dp: false,
            wind_m_s: 20.0,
            wind_from_deg: 60.0,
            ..calm()
        },
        None,
    );
    run(&mut s, 0.0, 200.0, 0.25);
    let wave = crate::plant::vessel::RegularMotion::new(crate::plant::vessel::RegularConfig::default());
    let at = |t: f64| s.carry(t, &wave.state(t));
    let (t, h) = (199.85, 1e-3);
    let (a, m, b) = (at(t - h), at(t), at(t + h));
    for j in [0, 1, 5] {
        let rate = (b.dof[j] - a.dof[j]) / (2.0 * h);
        let acc = (b.dof[j] - 2.0 * m.dof[j] + a.dof[j]) / (h * h);
        assert!(
            (rate - m.dof_rate[j]).abs() < 1e-5,
            "dof {j}: {rate} against {}",
            m.dof_rate[j]
        );
        assert!(
            (acc - m.dof_acc[j]).abs() < 1e-3,
            "dof {j}: {acc} against {}",
            m.dof_acc[j]
        );
    }
    // the slow heading has turned the hull: the carried yaw is more than the swell's
    assert!(s.state.eta[2].abs() > 1e-3, "{}", s.state.eta[2]);
}
