//! Vessel motion: the spec's regular motion, the JONSWAP sea through the RAOs,
//! determinism, and position/velocity/acceleration consistency.

use gangway_sim::plant::vessel::*;
use nalgebra::Vector3;
use std::f64::consts::PI;

fn irregular(seed: u64) -> IrregularSea {
    let c = IrregularConfig {
        hs_m: 2.5,
        tp_s: 8.0,
        gamma: 3.3,
        heading_deg: 150.0,
        seed,
        components: 120,
        rao: None,
    };
    IrregularSea::new(&c, &RaoTable::builtin()).unwrap()
}

#[test]
fn regular_reference_motion_is_the_spec_one() {
    let m = RegularMotion::new(RegularConfig::reference());
    for i in 0..100 {
        let t = i as f64 * 0.37;
        let s = m.state(t);
        let w = 2.0 * PI / 12.0;
        assert!((s.dof[0] - 0.5 * (w * t).sin()).abs() < 1e-15);
        assert!((s.dof[2] - (w * t).sin()).abs() < 1e-15);
        assert!(s.dof[1] == 0.0 && s.dof[3] == 0.0 && s.dof[4] == 0.0 && s.dof[5] == 0.0);
        assert!((s.world_from_vessel.translation.vector - Vector3::new(s.dof[0], 0.0, s.dof[2])).norm() < 1e-15);
        // the sea at the vessel origin rises and falls with the heave
        assert!((m.wave_elevation_m(t, 0.0, 0.0) - s.dof[2]).abs() < 1e-12);
    }
}

/// Central differences of position and orientation against the reported
/// velocity and acceleration, and of velocity against acceleration.
fn check_derivatives(m: &dyn VesselMotion, times: impl Iterator<Item = f64>, tol: f64) {
    let h = 1e-4;
    for t in times {
        let (a, s, b) = (m.state(t - h), m.state(t), m.state(t + h));
        let v_fd = (b.world_from_vessel.translation.vector - a.world_from_vessel.translation.vector) / (2.0 * h);
        assert!(
            (v_fd - s.velocity_in_world).norm() < tol * (1.0 + s.velocity_in_world.norm()),
            "velocity at {t}"
        );
        let a_fd = (b.velocity_in_world - a.velocity_in_world) / (2.0 * h);
        assert!(
            (a_fd - s.acceleration_in_world).norm() < tol * (1.0 + s.acceleration_in_world.norm()),
            "acceleration at {t}"
        );
        // angular velocity: R(t+h) R(t−h)ᵀ ≈ exp([ω] 2h), taken on quaternions (a
        // rotation matrix's acos loses digits at these micro-radian angles)
        let (ra, rb) = (a.world_from_vessel.rotation, b.world_from_vessel.rotation);
        let w_fd = (rb * ra.inverse()).scaled_axis() / (2.0 * h);
        assert!(
            (w_fd - s.angular_velocity_in_world).norm() < tol * (1.0 + s.angular_velocity_in_world.norm()),
            "angular velocity at {t}: {w_fd} vs {}",
            s.angular_velocity_in_world
        );
        let al_fd = (b.angular_velocity_in_world - a.angular_velocity_in_world) / (2.0 * h);
        assert!(
            (al_fd - s.angular_acceleration_in_world).norm() < tol * (1.0 + s.angular_acceleration_in_world.norm()),
            "angular acceleration at {t}"
        );
        for j in 0..6 {
            assert!(((b.dof[j] - a.dof[j]) / (2.0 * h) - s.dof_rate[j]).abs() < tol * (1.0 + s.dof_rate[j].abs()));
            assert!(
                ((b.dof_rate[j] - a.dof_rate[j]) / (2.0 * h) - s.dof_acc[j]).abs() < tol * (1.0 + s.dof_acc[j].abs())
            );
        }
    }
}

#[test]
fn regular_six_dof_motion_is_consistent_under_differentiation() {
    let h = |a: f64, p: f64, ph: f64| Harmonic {
        amplitude: a,
        period_s: p,
        phase_rad: ph,
    };
    let c = RegularConfig {
        surge: h(0.5, 12.0, 0.0),
        sway: h(0.3, 9.0, 1.0),
        heave: h(1.0, 12.0, 0.2),
        roll: h(0.08, 10.0, 0.5),
        pitch: h(0.05, 7.0, 2.0),
        yaw: h(0.4, 15.0, -1.0),
    };
    check_derivatives(&RegularMotion::new(c), (0..60).map(|i| i as f64 * 0.71), 1e-6);
}

#[test]
fn irregular_motion_is_consistent_under_differentiation() {
    check_derivatives(&irregular(7), (0..60).map(|i| i as f64 * 3.3), 1e-6);
}

#[test]
fn irregular_sea_is_deterministic_for_a_seed() {
    let (a, b, c) = (irregular(42), irregular(42), irregular(43));
    let mut differs = false;
    for i in 0..500 {
        let t = i as f64 * 0.5;
        let (sa, sb, sc) = (a.state(t), b.state(t), c.state(t));
        assert_eq!(
            sa.dof.map(f64::to_bits),
            sb.dof.map(f64::to_bits),
            "same seed, same motion, bit for bit"
        );
        assert_eq!(
            a.wave_elevation_m(t, 3.0, -2.0).to_bits(),
            b.wave_elevation_m(t, 3.0, -2.0).to_bits()
        );
        differs |= sa.dof[2] != sc.dof[2];
    }
    assert!(differs, "another seed gives another sea");
}

#[test]
fn jonswap_sea_has_the_requested_significant_height_and_peak() {
    let sea = irregular(3);
    assert!((sea.discrete_hs_m() - 2.5).abs() < 1e-12);
    // 4 × the standard deviation of the elevation record over 3 hours
    let n = 20_000;
    let (mut sum, mut sum2) = (0.0, 0.0);
    for i in 0..n {
        let z = sea.wave_elevation_m(i as f64 * 0.55, 0.0, 0.0);
        sum += z;
        sum2 += z * z;
    }
    let var = sum2 / n as f64 - (sum / n as f64).powi(2);
    let hs = 4.0 * var.sqrt();
    assert!((hs - 2.5).abs() < 0.15, "Hs from the record {hs}");
    // the spectrum peaks at ωp and integrates to Hs²/16 (DNV's normalisation)
    let s = Jonswap {
        hs_m: 2.5,
        tp_s: 8.0,
        gamma: 3.3,
    };
    let wp = 2.0 * PI / 8.0;
    let peak = (1..4000)
        .map(|i| i as f64 * 1e-3)
        .max_by(|a, b| s.density(*a).total_cmp(&s.density(*b)))
        .unwrap();
    assert!((peak - wp).abs() < 2e-3, "peak at {peak}");
    let m0: f64 = (1..20000).map(|i| s.density(i as f64 * 5e-4) * 5e-4).sum();
    assert!(
        (4.0 * m0.sqrt() - 2.5).abs() / 2.5 < 0.02,
        "Hs of the continuous spectrum {}",
        4.0 * m0.sqrt()
    );
}

/// The frequency (rad/s, on a 0.05 grid from 0.1 to `end` × 0.05) where
/// beam seas roll the vessel most.
fn roll_peak_rad_s(rao: &RaoTable, end: usize) -> f64 {
    let beam: Vec<f64> = (2..end).map(|i| rao.at(i as f64 * 0.05, 90.0)[3].norm()).collect();
    let i_peak = beam.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
    (i_peak + 2) as f64 * 0.05
}

/// Waves towards starboard give the opposite sway and roll, the same heave.
fn assert_mirrored(rao: &RaoTable) {
    let (p, s) = (rao.at(0.7, 60.0), rao.at(0.7, 300.0));
    assert!((p[1] + s[1]).norm() < 1e-12 && (p[3] + s[3]).norm() < 1e-12 && (p[2] - s[2]).norm() < 1e-12);
}

#[test]
fn rao_table_has_the_physical_limits() {
    let rao = RaoTable::builtin();
    // long waves: heave follows the surface, surge the orbit in head seas, no sway
    let head = rao.at(0.1, 180.0);
    assert!((head[2].norm() - 1.0).abs() < 0.02 && (head[0].norm() - 1.0).abs() < 0.02 && head[1].norm() < 1e-9);
    // beam seas: no surge or pitch, roll peaks near its natural period (10 s)
    let w_peak = roll_peak_rad_s(&rao, 60);
    assert!((w_peak - 2.0 * PI / 10.0).abs() < 0.08, "roll peak at {w_peak} rad/s");
    assert!(rao.at(0.6, 90.0)[0].norm() < 1e-9 && rao.at(0.6, 90.0)[4].norm() < 1e-9);
    // short waves: the hull averages them out
    assert!(rao.at(3.0, 180.0)[2].norm() < 0.05);
    assert_mirrored(&rao);
}

#[test]
fn the_sov_s_bem_table_has_the_physical_limits() {
    // the BEM's table as it is, about the centre of gravity
    let rao = RaoTable::from_toml(SOV_RAO_TOML, "rao.toml").unwrap();
    // long waves: heave follows the surface, surge the orbit in head seas,
    // sway none (the BEM's port–starboard noise: under 1e-3)
    let head = rao.at(0.1, 180.0);
    assert!((head[2].norm() - 1.0).abs() < 0.02 && (head[0].norm() - 1.0).abs() < 0.02 && head[1].norm() < 1e-3);
    // beam seas: roll peaks at its natural period (11.74 s with the added
    // viscous damping); surge small beside sway
    let w_peak = roll_peak_rad_s(&rao, 41);
    assert!((w_peak - 2.0 * PI / 11.74).abs() < 0.03, "roll peak at {w_peak} rad/s");
    assert!(rao.at(0.6, 90.0)[0].norm() < 0.1 * rao.at(0.6, 90.0)[1].norm());
    // short waves: the hull averages them out
    assert!(rao.at(2.0, 180.0)[2].norm() < 0.05);
    assert_mirrored(&rao);
}

#[test]
fn a_bad_rao_table_is_refused_with_the_key() {
    let text = DEFAULT_RAO_TOML.replacen("heading_deg = [0.0,", "heading_deg = [-5.0,", 1);
    let e = RaoTable::from_toml(&text, "rao.toml").unwrap_err().to_string();
    assert!(e.contains("rao.toml") && e.contains("heading_deg"), "{e}");
    let text = DEFAULT_RAO_TOML.replacen("[surge]\namplitude = [\n  [", "[surge]\namplitude = [\n  [1.0, ", 1);
    let e = RaoTable::from_toml(&text, "rao.toml").unwrap_err().to_string();
    assert!(e.contains("surge.amplitude"), "{e}");
}

#[test]
fn the_separable_sea_grid_equals_point_by_point_elevation() {
    // heading 150°: both grid axes matter; the default (point-by-point) trait method is the oracle
    let sea = irregular(7);
    let xs: Vec<f64> = (0..23).map(|i| -180.0 + 17.3 * i as f64).collect();
    let ys: Vec<f64> = (0..19).map(|j| -95.0 + 11.1 * j as f64).collect();
    for t in [0.0, 13.7, 301.2] {
        let grid = sea.wave_elevation_grid_m(t, &xs, &ys);
        assert_eq!(grid.len(), xs.len() * ys.len());
        for (j, y) in ys.iter().enumerate() {
            for (i, x) in xs.iter().enumerate() {
                let point = sea.wave_elevation_m(t, *x, *y);
                assert!((grid[j * xs.len() + i] - point).abs() < 1e-9, "t {t}, ({x}, {y})");
            }
        }
    }
    // and the regular sea's default grid is its own point values
    let reg = RegularMotion::new(RegularConfig::reference());
    let g = reg.wave_elevation_grid_m(2.0, &xs, &ys);
    assert_eq!(g[5 * xs.len() + 3], reg.wave_elevation_m(2.0, xs[3], ys[5]));
}
