//! The bumper contact (model equations §7) and the parameter file.

use gangway_sim::config::params::Params;
use gangway_sim::plant::contact::{BumperContact, ContactFace};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

fn face() -> ContactFace {
    // the reference platform face: x = 9.29 m, normal towards the vessel (−x)
    ContactFace::new(Isometry3::from_parts(
        Translation3::new(9.29, 0.0, 1.82),
        UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::PI),
    ))
}

#[test]
fn the_reference_initial_state_is_one_centimetre_and_ten_kilonewtons() {
    let c = BumperContact {
        stiffness_n_m: 1e6,
        damping_n_s_m: 0.0,
    };
    let f = c.force(&face(), &Point3::new(9.30, 0.0, 1.82), &Vector3::zeros());
    assert!((f.penetration_m - 0.01).abs() < 1e-12);
    assert!((f.force_n - 1.0e4).abs() < 1e-6);
    assert!(
        (f.force_on_tip_in_world - Vector3::new(-1.0e4, 0.0, 0.0)).norm() < 1e-6,
        "pushes the tip back (−x)"
    );
}

#[test]
fn the_spring_is_one_sided_and_damping_never_pulls() {
    let c = BumperContact {
        stiffness_n_m: 1e6,
        damping_n_s_m: 2e4,
    };
    let out = c.force(&face(), &Point3::new(9.25, 0.3, 1.5), &Vector3::new(1.0, 0.0, 0.0));
    assert_eq!(out.force_n, 0.0);
    assert!(!out.in_contact() && (out.penetration_m + 0.04).abs() < 1e-12);
    // in contact and moving in: spring plus damper
    let f_in = c.force(&face(), &Point3::new(9.30, 0.0, 1.82), &Vector3::new(0.1, 0.0, 0.0));
    assert!((f_in.force_n - (1e4 + 2e3)).abs() < 1e-6);
    // leaving fast: the damper would pull, the contact does not
    let f_out = c.force(&face(), &Point3::new(9.291, 0.0, 1.82), &Vector3::new(-1.0, 0.0, 0.0));
    assert_eq!(f_out.force_n, 0.0);
}

#[test]
fn the_builtin_parameters_load() {
    let p = Params::builtin();
    assert_eq!(p.actuators.slew_gear_ratio, 500.0);
    assert_eq!(p.contact.stiffness_n_m, 1.0e6);
    let disk = Params::from_file(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/params.toml")).unwrap();
    assert_eq!(disk, p);
}

#[test]
fn bad_parameters_name_the_key() {
    let base = gangway_sim::config::params::DEFAULT_PARAMS_TOML;
    let cases = [
        (base.replacen("dt_s = 0.002", "dt_s = 0.0", 1), "simulation.dt_s"),
        (
            base.replacen("stiffness_n_m = 1.0e6", "stiffness_n_m = -5.0", 1),
            "contact.stiffness_n_m",
        ),
        (
            base.replacen("slew_gear_ratio = 500.0", "slew_gear_ratio = 0.0", 1),
            "actuators.slew_gear_ratio",
        ),
        (base.replacen("[contact]", "[contact]\nstifness = 3.0", 1), "stifness"),
        (base.replacen("dt_s = 0.002", "dt_s = \"fast\"", 1), "dt_s"),
        (
            base.replacen("default_preset = \"reference\"", "default_preset = \"turbo\"", 1),
            "control.default_preset",
        ),
        (base.replacen("rate_hz = 500.0", "rate_hz = -1.0", 1), "control.rate_hz"),
        (
            base.replacen("dead_band_compensation = 0.10", "dead_band_compensation = 0.9", 1),
            "control.presets.enhanced.dead_band_compensation",
        ),
        (
            base.replacen("force_k_fi = 1.0e-4", "force_k_fi = -1.0e-4", 1),
            "control.presets.reference.force_k_fi",
        ),
    ];
    for (text, key) in cases {
        let e = Params::from_toml(&text, "params.toml").unwrap_err().to_string();
        assert!(e.contains("params.toml") && e.contains(key), "{e:?} should name {key}");
    }
    let e = Params::from_toml("[simulation\n", "params.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("line 1"), "TOML syntax errors give the line: {e}");
}
