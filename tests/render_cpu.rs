//! The renderer's CPU side: primitives, mesh files (STL binary and ASCII, OBJ),
//! the cylinders placed between their mounts, the cameras, the sea.
#![cfg(feature = "gui")]

mod scratch;
use gangway_sim::gui::render::camera::OrbitCamera;
use gangway_sim::gui::render::frame::{SceneGeometry, SeaGrid, MESH_CYLINDER, STILL_WATER_Z_M};
use gangway_sim::gui::render::{CameraPreset, CameraRig, Mesh};
use gangway_sim::model::kinematics::{link_poses_in_world, tip_in_base, JointVector};
use gangway_sim::plant::scene::Scene;
use gangway_sim::plant::vessel::{RegularConfig, VesselConfig};
use nalgebra::{Isometry3, Point3, Vector3};
use scratch::{scratch, Scratch};

fn tmp(name: &str) -> (Scratch, std::path::PathBuf) {
    let d = scratch("mesh");
    let path = d.join(name);
    (d, path)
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
    let (_dir, p) = tmp("tri.stl");
    std::fs::write(&p, &bin).unwrap();
    let m = Mesh::load(&p, [2.0, 3.0, 1.0]).unwrap();
    assert_eq!(m.indices.len(), 3);
    assert_eq!(m.bounds().1, [2.0, 3.0, 0.0]);
    assert!((m.normals[0][2] - 1.0).abs() < 1e-6);
    let ascii = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
    let (_dir, p) = tmp("tri_ascii.stl");
    std::fs::write(&p, ascii).unwrap();
    assert_eq!(Mesh::load(&p, [1.0; 3]).unwrap().indices.len(), 3);
    let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
    let (_dir, p) = tmp("quad.obj");
    std::fs::write(&p, obj).unwrap();
    let m = Mesh::load(&p, [1.0; 3]).unwrap();
    assert_eq!(m.indices.len(), 6, "the quad is triangulated");
    assert!(m.normals.iter().all(|n| (n[2] - 1.0).abs() < 1e-6));
    // errors name the file
    let e = Mesh::load(&tmp("missing.stl").1, [1.0; 3]).unwrap_err().to_string();
    assert!(e.contains("missing.stl"), "{e}");
    let (_dir, p) = tmp("model.dae");
    std::fs::write(&p, "x").unwrap();
    assert!(Mesh::load(&p, [1.0; 3])
        .unwrap_err()
        .to_string()
        .contains("unsupported"));
    // malformed files are refused with their name, never a panic
    for (name, text) in [
        ("far_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"),
        ("garbage.obj", "v 0 zero 0\nf 1 2 3\n"),
        ("no_faces.obj", "v 0 0 0\nv 1 0 0\n"),
        ("short.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n"),
    ] {
        let (_dir, p) = tmp(name);
        std::fs::write(&p, text).unwrap();
        let e = Mesh::load(&p, [1.0; 3]).unwrap_err().to_string();
        assert!(e.contains(name), "{name}: {e}");
        if name.ends_with(".obj") {
            let e = Mesh::from_obj_text(name, text, [1.0; 3]).unwrap_err().to_string();
            assert!(e.contains(name), "{name}: {e}");
        }
    }
}

#[test]
fn a_urdf_mesh_visual_is_loaded_and_a_missing_one_is_named() {
    let (_dir, dir) = tmp("urdf");
    std::fs::create_dir_all(&dir).unwrap();
    let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::fs::write(dir.join("fairing.obj"), obj).unwrap();
    // the built-in scene as it was before its generated meshes: primitives only
    let urdf = include_str!("data/primitives.urdf").replacen(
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
    let scene = Scene::builtin(&VesselConfig::Still).unwrap();
    let rig = CameraRig::new(&scene.model, &pose, &JointVector::new(0.3, 0.1, 1.5));
    let tip = rig.tip;
    for p in CameraPreset::ALL {
        let c = p.camera(&rig);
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
    let c = CameraPreset::TipCloseUp.camera(&rig);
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
        let surface = sea.surface(scene.vessel.as_ref(), t, 0.0, 0.0);
        let (p, n) = (&surface.positions, &surface.normals);
        assert_eq!(p.len(), 33 * 33);
        let mut near = 0;
        for (v, nv) in p.iter().zip(n) {
            let eta = scene.vessel.wave_elevation_m(t, v[0] as f64, v[1] as f64);
            let r = (v[0].abs().max(v[1].abs())) as f64 / 160.0;
            if r <= 0.7 {
                // near the vessel and the tower: the model's elevation
                assert!((v[2] as f64 - (STILL_WATER_Z_M + eta)).abs() < 1e-4);
                near += 1;
            } else {
                // fading to still water at the edge, where the open sea joins
                assert!((v[2] as f64 - STILL_WATER_Z_M).abs() <= eta.abs() + 1e-4);
                if r > 0.999 {
                    assert!((v[2] as f64 - STILL_WATER_Z_M).abs() < 1e-4);
                }
            }
            assert!(nv[2] > 0.9);
        }
        assert!(near > 400, "{near}");
        // the regular wave runs along +x: the swell direction the ripples follow
        let [dx, dy] = surface.swell_dir.expect("a wave");
        assert!(dx > 0.999 && dy.abs() < 0.03, "({dx}, {dy})");
        // the grid's centre vertex is at the vessel: its heave is the wave's height there
        let centre = p[16 * 33 + 16];
        let heave = scene.vessel.state(t).dof[2];
        assert!((centre[2] as f64 - (STILL_WATER_Z_M + heave)).abs() < 1e-3, "t = {t}");
    }
    let model = &scene.model;
    let tip = tip_in_base(model, &JointVector::new(0.0, 0.0, 1.5));
    assert!((tip.x - 9.30).abs() < 1e-9);
}

// ---------------------------------------------------------------------------
// The generated meshes

fn generated() -> Vec<gangway_sim::gui::render::meshgen::GeneratedMesh> {
    let scene = Scene::builtin(&VesselConfig::Still).unwrap();
    gangway_sim::gui::render::meshgen::generate(&scene.model).unwrap()
}

#[test]
fn the_shipped_meshes_are_what_the_generator_makes_of_the_shipped_urdf() {
    use gangway_sim::gui::render::builtin_meshes::BUILTIN_MESHES;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    let meshes = generated();
    let mut triangles = 0;
    for m in &meshes {
        let shipped = std::fs::read_to_string(dir.join(&m.file))
            .unwrap_or_else(|e| panic!("{}: {e} (run `gangway-sim meshes`)", m.file));
        assert!(
            shipped == gangway_sim::gui::render::meshgen::obj_text(m),
            "{} is not what the URDF gives: run `gangway-sim meshes`",
            m.file
        );
        triangles += m.mesh.indices.len() / 3;
    }
    // the compiled-in list is the same files
    let mut files: Vec<String> = std::fs::read_dir(dir.join("meshes"))
        .unwrap()
        .map(|e| format!("meshes/{}", e.unwrap().file_name().to_string_lossy()))
        .collect();
    files.sort();
    let mut builtin: Vec<String> = BUILTIN_MESHES.iter().map(|(n, _)| n.to_string()).collect();
    builtin.sort();
    let mut made: Vec<String> = meshes.iter().map(|m| m.file.clone()).collect();
    made.sort();
    assert_eq!(files, builtin);
    assert_eq!(files, made);
    // every file is referenced by a visual of the built-in URDF
    for f in &files {
        assert!(
            gangway_sim::model::DEFAULT_URDF.contains(&format!("\"{f}\"")),
            "{f} is not used"
        );
    }
    // small: a few tens of thousands of triangles at most
    assert!(triangles < 30_000, "{triangles} triangles");
}

#[test]
fn the_meshes_follow_a_changed_urdf() {
    // a luffing boom 2 m longer (its envelope) and a platform 1 m higher (its joint)
    let urdf = gangway_sim::model::DEFAULT_URDF
        .replacen(
            "<origin xyz=\"3.55 0 0.525\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"7.9 1.1 1.95\"/>",
            "<origin xyz=\"4.55 0 0.525\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"9.9 1.1 1.95\"/>",
            1,
        )
        .replacen(
            "<origin xyz=\"-5.0 0 1.7\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"-5.0 0 2.7\" rpy=\"0 0 0\"/>",
            1,
        );
    assert_ne!(urdf, gangway_sim::model::DEFAULT_URDF, "the test's edits must apply");
    let model = gangway_sim::model::load_urdf_str(&urdf, "changed.urdf").unwrap();
    let meshes = gangway_sim::gui::render::meshgen::generate(&model).unwrap();
    let get = |name: &str| {
        &meshes
            .iter()
            .find(|m| m.file == format!("meshes/{name}.obj"))
            .unwrap()
            .mesh
    };
    let (lo, hi) = get("luff_boom").bounds();
    assert!(
        (lo[0] + 0.4).abs() < 1e-4 && (hi[0] - 9.5).abs() < 1e-4,
        "{lo:?} {hi:?}"
    );
    // the boat landing reaches the platform's underside, wherever that is
    let (_, hi) = get("boat_landing").bounds();
    assert!((hi[2] - (2.7 - 0.2)).abs() < 1e-4, "{hi:?}");
    for (_, (lo, hi)) in meshes.iter().map(|m| (m, m.mesh.bounds())) {
        assert!(lo.iter().chain(&hi).all(|v| v.is_finite()));
    }
}

#[test]
fn a_missing_envelope_is_named() {
    let urdf =
        gangway_sim::model::DEFAULT_URDF.replacen("<collision name=\"bridge\">", "<collision name=\"wheelhouse\">", 1);
    let model = gangway_sim::model::load_urdf_str(&urdf, "changed.urdf").unwrap();
    let e = gangway_sim::gui::render::meshgen::generate(&model)
        .unwrap_err()
        .to_string();
    assert!(e.contains("`vessel`") && e.contains("name=\"bridge\""), "{e}");
}

#[test]
fn the_built_in_scene_is_drawn_from_its_meshes_and_a_primitive_urdf_from_primitives() {
    let scene = Scene::builtin(&VesselConfig::Still).unwrap();
    let g = SceneGeometry::new(&scene.model).unwrap();
    // three unit primitives, then one mesh per generated file (the tip's bumper stays a cylinder)
    assert_eq!(g.meshes.len(), 3 + generated().len());
    let model = gangway_sim::model::load_urdf_str(include_str!("data/primitives.urdf"), "p.urdf").unwrap();
    let g = SceneGeometry::new(&model).unwrap();
    assert_eq!(g.meshes.len(), 3, "boxes, cylinders and spheres only");
}
