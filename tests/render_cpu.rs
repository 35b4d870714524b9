//! The renderer's CPU side: primitives, mesh files (STL binary and ASCII, OBJ),
//! the cylinders placed between their mounts, the cameras, the sea.
#![cfg(feature = "gui")]

use gangway_sim::kinematics::{link_poses_in_world, tip_in_base, JointVector};
use gangway_sim::render::camera::OrbitCamera;
use gangway_sim::render::frame::{SceneGeometry, SeaGrid, MESH_CYLINDER, STILL_WATER_Z_M};
use gangway_sim::render::{CameraPreset, Mesh};
use gangway_sim::scene::Scene;
use gangway_sim::vessel::{RegularConfig, VesselConfig};
use nalgebra::{Isometry3, Point3, Vector3};

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("gangway-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn outward(m: &Mesh) {
    // closed convex primitives centred on the origin: every normal points away from it
    for (p, n) in m.positions.iter().zip(&m.normals) {
        let d = p[0] * n[0] + p[1] * n[1] + p[2] * n[2];
        assert!(d > 0.0, "normal {n:?} at {p:?} points inwards");
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        assert!((len - 1.0).abs() < 1e-5);
    }
    assert_eq!(m.indices.len() % 3, 0);
    assert!(m.indices.iter().all(|i| (*i as usize) < m.positions.len()));
}

#[test]
fn primitives_have_their_size_and_outward_normals() {
    let b = Mesh::unit_box();
    assert_eq!(b.bounds(), ([-0.5; 3], [0.5; 3]));
    outward(&b);
    let c = Mesh::unit_cylinder(32);
    let (lo, hi) = c.bounds();
    assert!((hi[2] - 0.5).abs() < 1e-6 && (lo[2] + 0.5).abs() < 1e-6 && (hi[0] - 1.0).abs() < 1e-6);
    outward(&c);
    let s = Mesh::unit_sphere(12, 24);
    for p in &s.positions {
        assert!(((p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt() - 1.0).abs() < 1e-5);
    }
    outward(&s);
    let cap = Mesh::capsule(0.2, 1.0, 12, 24);
    let (lo, hi) = cap.bounds();
    assert!(
        (hi[2] - 0.7).abs() < 1e-5 && (lo[2] + 0.7).abs() < 1e-5,
        "{lo:?} {hi:?}"
    );
}

#[test]
fn stl_binary_and_ascii_and_obj_load_with_scale() {
    let tri = [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
    // binary STL: 80-byte header, count, one facet
    let mut bin = vec![0u8; 80];
    bin.extend(1u32.to_le_bytes());
    for v in [[0.0f32, 0.0, 1.0]].iter().chain(tri.iter()) {
        for c in v {
            bin.extend(c.to_le_bytes());
        }
    }
    bin.extend([0u8, 0]);
    let p = tmp("tri.stl");
    std::fs::write(&p, &bin).unwrap();
    let m = Mesh::load(&p, [2.0, 3.0, 1.0]).unwrap();
    assert_eq!(m.indices.len(), 3);
    assert_eq!(m.bounds().1, [2.0, 3.0, 0.0]);
    assert!((m.normals[0][2] - 1.0).abs() < 1e-6);
    let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    let p = tmp("tri_ascii.stl");
    std::fs::write(&p, ascii).unwrap();
    assert_eq!(Mesh::load(&p, [1.0; 3]).unwrap().indices.len(), 3);
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    let p = tmp("quad.obj");
    std::fs::write(&p, obj).unwrap();
    let m = Mesh::load(&p, [1.0; 3]).unwrap();
    assert_eq!(m.indices.len(), 6, "the quad is triangulated");
    assert!(m.normals.iter().all(|n| (n[2] - 1.0).abs() < 1e-6));
    // errors name the file
    let e = Mesh::load(&tmp("missing.stl"), [1.0; 3]).unwrap_err().to_string();
    assert!(e.contains("missing.stl"), "{e}");
    let p = tmp("model.dae");
    std::fs::write(&p, "x").unwrap();
    assert!(Mesh::load(&p, [1.0; 3])
        .unwrap_err()
        .to_string()
        .contains("unsupported"));
}

#[test]
fn a_urdf_mesh_visual_is_loaded_and_a_missing_one_is_named() {
    let dir = tmp("urdf");
    std::fs::create_dir_all(&dir).unwrap();
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::fs::write(dir.join("fairing.obj"), obj).unwrap();
    let urdf = gangway_sim::DEFAULT_URDF.replacen(
        "<visual name=\"base_ring\">",
        "<visual name=\"fairing\"><geometry><mesh filename=\"fairing.obj\" scale=\"2 2 2\"/></geometry></visual>\n    <visual name=\"base_ring\">",
        1,
    );
    let path = dir.join("scene.urdf");
    std::fs::write(&path, &urdf).unwrap();
    let model = gangway_sim::model::load_urdf_file(&path).unwrap();
    let g = SceneGeometry::new(&model).unwrap();
    assert!(
        g.meshes.iter().any(|m| m.bounds().1 == [2.0, 2.0, 0.0]),
        "the OBJ, scaled ×2"
    );
    std::fs::remove_file(dir.join("fairing.obj")).unwrap();
    let model = gangway_sim::model::load_urdf_file(&path).unwrap();
    let e = SceneGeometry::new(&model).unwrap_err().to_string();
    assert!(e.contains("fairing.obj"), "{e}");
}

#[test]
fn the_cylinders_span_their_mounts_at_any_pose() {
    let scene = Scene::builtin(&VesselConfig::Still).unwrap();
    let model = &scene.model;
    let g = SceneGeometry::new(model).unwrap();
    let pose = Isometry3::translation(0.3, -0.2, 0.8);
    for (luff, tele) in [(-0.26, 0.0), (0.0, 1.5), (0.43, 3.0)] {
        let q = JointVector::new(0.4, luff, tele);
        let items = g.draw_items(model, &pose, &q, None, None);
        let poses = link_poses_in_world(model, &pose, &q);
        let at = |name: &str| poses[model.link_index(name).unwrap()].translation.vector;
        let cyl: Vec<_> = items.iter().filter(|i| i.mesh == MESH_CYLINDER).collect();
        for (base, rod) in [
            ("luff_cyl_base_mount", "luff_cyl_rod_mount"),
            ("tele_cyl_base_mount", "tele_cyl_rod_mount"),
        ] {
            let (a, b) = (at(base), at(rod));
            let end = |m: &glam::Mat4, z: f32| {
                let v = m.transform_point3(glam::Vec3::new(0.0, 0.0, z));
                Vector3::new(v.x as f64, v.y as f64, v.z as f64)
            };
            // a barrel starts at the base mount; a rod ends at the rod mount
            assert!(
                cyl.iter().any(|i| (end(&i.world_from_mesh, -0.5) - a).norm() < 1e-4),
                "{base}"
            );
            assert!(
                cyl.iter().any(|i| (end(&i.world_from_mesh, 0.5) - b).norm() < 1e-4),
                "{rod}"
            );
        }
    }
}

#[test]
fn presets_look_at_their_subject_and_the_orbit_camera_round_trips() {
    let pose = Isometry3::translation(0.2, 0.0, 0.5);
    let tip = Point3::new(9.3, 0.0, 1.82);
    for p in CameraPreset::ALL {
        let c = p.camera(&pose, &tip);
        let (x, y) = c
            .project(
                &Point3::new(c.target.x as f64, c.target.y as f64, c.target.z as f64),
                640,
                360,
            )
            .unwrap();
        assert!(
            (x - 320.0).abs() < 1e-2 && (y - 180.0).abs() < 1e-2,
            "{}: target at ({x}, {y})",
            p.name()
        );
        assert_eq!(CameraPreset::parse(p.name()), Some(p));
        let o = OrbitCamera::from_camera(&c).camera();
        assert!((o.eye - c.eye).length() < 1e-3, "{}", p.name());
    }
    // the tip close-up sees the tip in the middle
    let c = CameraPreset::TipCloseUp.camera(&pose, &tip);
    let (x, y) = c.project(&tip, 100, 100).unwrap();
    assert!((x - 50.0).abs() < 1e-3 && (y - 50.0).abs() < 1e-3);
    // points behind the eye do not project
    let behind = c.eye + (c.eye - c.target) * 2.0;
    assert!(c
        .project(
            &Point3::new(behind.x as f64, behind.y as f64, behind.z as f64),
            100,
            100
        )
        .is_none());
}

#[test]
fn the_sea_surface_is_the_wave_model_and_the_vessel_rides_it() {
    let scene = Scene::builtin(&VesselConfig::Regular(RegularConfig::reference())).unwrap();
    let sea = SeaGrid::new(33, 320.0);
    for t in [0.0, 3.0, 7.5] {
        let (p, n) = sea.surface(scene.vessel.as_ref(), t, 0.0, 0.0);
        assert_eq!(p.len(), 33 * 33);
        for (v, nv) in p.iter().zip(&n).step_by(37) {
            let eta = scene.vessel.wave_elevation_m(t, v[0] as f64, v[1] as f64);
            assert!((v[2] as f64 - (STILL_WATER_Z_M + eta)).abs() < 1e-4);
            assert!(nv[2] > 0.9);
        }
        // the grid's centre vertex is at the vessel: its heave is the wave's height there
        let centre = p[16 * 33 + 16];
        let heave = scene.vessel.state(t).dof[2];
        assert!((centre[2] as f64 - (STILL_WATER_Z_M + heave)).abs() < 1e-3, "t = {t}");
    }
    let model = &scene.model;
    let tip = tip_in_base(model, &JointVector::new(0.0, 0.0, 1.5));
    assert!((tip.x - 9.30).abs() < 1e-9);
}
