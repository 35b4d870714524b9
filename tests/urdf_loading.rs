//! Model loading: the built-in scene loads as the contract says, and every kind
//! of bad URDF is refused with a message naming the file, the element and why.

mod common;
use common::model;
use gangway_sim::model::DEFAULT_URDF;
use gangway_sim::model::{load_urdf_file, load_urdf_str, ModelError, LUFF, SLEW, TELESCOPE};

/// The built-in URDF with one exact text replacement (which must occur).
fn edited(from: &str, to: &str) -> String {
    assert!(DEFAULT_URDF.contains(from), "test edit target missing: {from}");
    DEFAULT_URDF.replacen(from, to, 1)
}

fn error_of(text: &str) -> String {
    match load_urdf_str(text, "scene.urdf") {
        Ok(_) => panic!("an invalid URDF was accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "message {msg:?} should mention {p:?}");
    }
}

#[test]
fn the_builtin_scene_follows_the_contract() {
    let m = model();
    assert_eq!(m.links[0].name, "world");
    assert_eq!(m.links[m.tip_link].name, "tip");
    assert_eq!(m.links[m.bodies[SLEW].link].name, "king");
    assert_eq!(m.bodies[SLEW].parent_body, None, "the king hangs off the vessel");
    assert_eq!(m.bodies[LUFF].parent_body, Some(SLEW));
    assert_eq!(m.bodies[TELESCOPE].parent_body, Some(LUFF));
    let masses: Vec<f64> = m.bodies.iter().map(|b| b.mass.mass_kg).collect();
    assert_eq!(masses, vec![864.5, 532.2, 321.2], "decorative links carry no mass");
    assert!(m.limits.lower[SLEW].is_infinite());
    assert_eq!(m.limits.lower[LUFF], -15f64.to_radians());
    assert_eq!(m.limits.upper[LUFF], 25f64.to_radians());
    assert_eq!((m.limits.lower[TELESCOPE], m.limits.upper[TELESCOPE]), (0.0, 3.0));
    assert!(m.links.iter().any(|l| l.name == "platform") && m.platform_face_link.is_some());
    let visuals: usize = m.links.iter().map(|l| l.visuals.len()).sum();
    assert!(visuals > 20, "scene has visual geometry ({visuals})");
}

#[test]
fn the_asset_file_loads_from_disk() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/gangway.urdf");
    let m = load_urdf_file(&path).expect("assets/gangway.urdf loads");
    assert_eq!(m.links.len(), model().links.len());
}

#[test]
fn unreadable_file() {
    let e = load_urdf_file(std::path::Path::new("/no/such/dir/gangway.urdf")).unwrap_err();
    assert!(matches!(e, ModelError::Read { .. }));
    assert_mentions(&e.to_string(), &["/no/such/dir/gangway.urdf", "cannot read"]);
}

#[test]
fn malformed_xml() {
    let msg = error_of(&edited("</robot>", "</robo>"));
    assert_mentions(&msg, &["scene.urdf", "malformed"]);
    let msg = error_of("this is not xml");
    assert_mentions(&msg, &["scene.urdf", "malformed"]);
}

#[test]
fn missing_contract_joints_and_tip() {
    for (from, to, name) in [
        (r#"<joint name="slew" "#, r#"<joint name="slew2" "#, "slew"),
        (r#"<joint name="luff" "#, r#"<joint name="elevate" "#, "luff"),
        (r#"<joint name="telescope" "#, r#"<joint name="extend" "#, "telescope"),
    ] {
        let msg = error_of(&edited(from, to));
        assert_mentions(&msg, &["scene.urdf", &format!("no joint named '{name}'")]);
    }
    let text = edited(r#"<link name="tip">"#, r#"<link name="bumper_point">"#)
        .replace(r#"<child link="tip"/>"#, r#"<child link="bumper_point"/>"#);
    assert_mentions(&error_of(&text), &["no link named 'tip'"]);
}

#[test]
fn wrong_joint_types() {
    let msg = error_of(&edited(
        r#"<joint name="telescope" type="prismatic">"#,
        r#"<joint name="telescope" type="revolute">"#,
    ));
    assert_mentions(&msg, &["scene.urdf:", "joint 'telescope'", "prismatic"]);
    let msg = error_of(&edited(
        r#"<joint name="luff" type="revolute">"#,
        r#"<joint name="luff" type="continuous">"#,
    ));
    assert_mentions(&msg, &["joint 'luff'", "revolute"]);
}

#[test]
fn limits_outside_the_contract() {
    // written to four decimals: refused (model equations §2)
    let msg = error_of(&edited(r#"lower="-0.2617993877991494""#, r#"lower="-0.2618""#));
    assert_mentions(&msg, &["joint 'luff'", "limits", "full precision"]);
    let msg = error_of(&edited(
        r#"<limit lower="0" upper="3.0""#,
        r#"<limit lower="0" upper="3.5""#,
    ));
    assert_mentions(&msg, &["joint 'telescope'", "limits"]);
    let text = edited(
        r#"<joint name="slew" type="continuous">"#,
        r#"<joint name="slew" type="revolute">"#,
    )
    .replacen(
        r#"<limit effort="1.0e6" velocity="0.5"/>"#,
        r#"<limit lower="-1.0" upper="1.0" effort="1.0e6" velocity="0.5"/>"#,
        1,
    );
    assert_mentions(&error_of(&text), &["joint 'slew'", "±π"]);
}

#[test]
fn the_error_names_the_line_of_the_element() {
    let text = edited(r#"lower="-0.2617993877991494""#, r#"lower="-0.2618""#);
    let line = text.lines().position(|l| l.contains(r#"<joint name="luff""#)).unwrap() + 1;
    assert_mentions(&error_of(&text), &[&format!("scene.urdf:{line}:")]);
}

#[test]
fn non_positive_mass() {
    let msg = error_of(&edited(r#"<mass value="321.2"/>"#, r#"<mass value="-321.2"/>"#));
    assert_mentions(&msg, &["link 'tele_boom'", "mass"]);
    // zero mass on a moving body, with no inertia either
    let text = edited(r#"<mass value="532.2"/>"#, r#"<mass value="0"/>"#).replacen(
        r#"ixx="212" ixy="0" ixz="0" iyy="1973" iyz="0" izz="2170""#,
        r#"ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0""#,
        1,
    );
    assert_mentions(&error_of(&text), &["link 'luff_boom'", "positive mass"]);
}

#[test]
fn inertia_not_positive_definite_or_breaking_the_triangle_inequality() {
    let msg = error_of(&edited(r#"ixx="212" ixy="0""#, r#"ixx="-212" ixy="0""#));
    assert_mentions(&msg, &["link 'luff_boom'", "not positive definite"]);
    // products of inertia too large for the moments
    let msg = error_of(&edited(r#"ixx="421" ixy="0""#, r#"ixx="421" ixy="500""#));
    assert_mentions(&msg, &["link 'king'", "not positive definite"]);
    // positive definite, but Ixx + Iyy < Izz: no real body has it
    let msg = error_of(&edited(
        r#"ixx="75" ixy="0" ixz="0" iyy="888" iyz="0" izz="958""#,
        r#"ixx="75" ixy="0" ixz="0" iyy="888" iyz="0" izz="1200""#,
    ));
    assert_mentions(&msg, &["link 'tele_boom'", "triangle inequality"]);
}

#[test]
fn joints_whose_parent_or_child_does_not_exist() {
    let msg = error_of(&edited(
        r#"<parent link="luff_boom"/>
    <child link="tele_boom"/>"#,
        r#"<parent link="lufff_boom"/>
    <child link="tele_boom"/>"#,
    ));
    assert_mentions(&msg, &["joint 'telescope'", "parent link 'lufff_boom' does not exist"]);
    let msg = error_of(&edited(r#"<child link="tip"/>"#, r#"<child link="tipp"/>"#));
    assert_mentions(&msg, &["joint 'tip_point'", "child link 'tipp' does not exist"]);
}

#[test]
fn a_cycle_is_refused() {
    // make the king hang off the telescopic boom: king → luff_boom → tele_boom → king
    let text = edited(
        r#"<parent link="pedestal"/>
    <child link="king"/>"#,
        r#"<parent link="tele_boom"/>
    <child link="king"/>"#,
    );
    assert_mentions(&error_of(&text), &["cycle"]);
}

#[test]
fn sign_pitfalls_are_caught() {
    let msg = error_of(&edited(r#"<axis xyz="0 -1 0"/>"#, r#"<axis xyz="0 1 0"/>"#));
    assert_mentions(&msg, &["joint 'luff'", "lowers the tip"]);
    let msg = error_of(&edited(r#"<axis xyz="0 0 1"/>"#, r#"<axis xyz="0 0 -1"/>"#));
    assert_mentions(&msg, &["joint 'slew'", "+z"]);
    let msg = error_of(&edited(
        r#"<axis xyz="1 0 0"/>
    <limit lower="0" upper="3.0""#,
        r#"<axis xyz="-1 0 0"/>
    <limit lower="0" upper="3.0""#,
    ));
    assert_mentions(&msg, &["joint 'telescope'", "shortens"]);
}

#[test]
fn a_missing_prismatic_axis_defaults_to_x() {
    let m = load_urdf_str(
        &edited(
            r#"<axis xyz="1 0 0"/>
    <limit lower="0" upper="3.0""#,
            r#"<limit lower="0" upper="3.0""#,
        ),
        "scene.urdf",
    )
    .expect("axis defaults to 1 0 0");
    let tip = gangway_sim::model::kinematics::tip_in_base(&m, &nalgebra::Vector3::new(0.0, 0.0, 1.5));
    assert!((tip.x - 9.30).abs() < 1e-12);
}

#[test]
fn a_rotated_inertial_frame_rotates_only_the_tensor() {
    // Describe link 2's inertia in a frame turned 90° about x: (212, 2170, 1973)
    // with rpy = (π/2, 0, 0) is the same body; the mass matrix must not change.
    let text = edited(
        r#"<origin xyz="3.48 0 0" rpy="0 0 0"/>
      <mass value="532.2"/>
      <inertia ixx="212" ixy="0" ixz="0" iyy="1973" iyz="0" izz="2170"/>"#,
        r#"<origin xyz="3.48 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="532.2"/>
      <inertia ixx="212" ixy="0" ixz="0" iyy="2170" iyz="0" izz="1973"/>"#,
    );
    let m = load_urdf_str(&text, "scene.urdf").unwrap();
    let a = gangway_sim::physics::dynamics::Dynamics::new(&m, 9.81);
    let b = gangway_sim::physics::dynamics::Dynamics::new(&model(), 9.81);
    let q = nalgebra::Vector3::new(0.3, 0.2, 1.0);
    assert!((a.mass_matrix(&q) - b.mass_matrix(&q)).abs().max() < 1e-9);
    // the step's closed-form series holds for the rotated inertial frame too
    assert!(a.has_mass_series());
}

#[test]
fn an_extra_moving_joint_is_refused() {
    let msg = error_of(&edited(
        r#"<joint name="tip_point" type="fixed">"#,
        r#"<joint name="tip_point" type="revolute"><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>"#,
    ));
    assert_mentions(&msg, &["joint 'tip_point'", "only slew, luff and telescope"]);
}
