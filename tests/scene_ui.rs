//! What the panels draw over the 3-D view: the distance cue at the
//! tip in the console view says the model's gap to the platform face, where the
//! tip is; the CCTV inset has its caption and the same distance.
#![cfg(feature = "gui")]

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::{Session, SessionOptions};
use gangway_sim::gui::render::{CameraPreset, CameraRig, SceneView};
use gangway_sim::gui::ui::view::{distance_cue_text, project, CUE_LIFT};
use gangway_sim::gui::ui::{draw, History, Status, UiState, VesselChoice};
use gangway_sim::model::kinematics::link_poses_in_world;
use gangway_sim::plant::scene::SceneSource;
use nalgebra::{Isometry3, Vector3};

/// Face 0.5 m ahead of the bumper at the start.
const FACE_GAP_M: f64 = 0.5;

/// The `amc` scenario with the platform's face 0.5 m ahead of the bumper, at
/// `t_s`: the tip held off the platform.
fn session_at(t_s: f64) -> Session {
    let text = include_str!("../assets/scenarios/amc.toml").replace(
        "[platform]\ncontact = false",
        &format!("[platform]\ncontact = true\nface_gap_m = {FACE_GAP_M}"),
    );
    let sc = Scenario::from_toml(&text, "amc-platform.toml").unwrap();
    let mut s = Session::load(sc, &SceneSource::default(), &SessionOptions::default()).unwrap();
    while s.sample().t_s < t_s - 1e-9 {
        s.run(s.steps() + 1, &mut []).unwrap();
    }
    s
}

#[test]
fn the_console_view_shows_the_models_distance_to_the_platform_at_the_tip() {
    let session = session_at(3.0);
    let sample = session.sample();
    let model = &session.scene().model;
    // the oracle: the face stands FACE_GAP_M ahead of where the bumper started,
    // its outward normal (the URDF's) along −x
    let start = session_at(0.0).sample().tip_in_world;
    let poses = link_poses_in_world(model, &Isometry3::identity(), &sample.joints.position);
    let normal = poses[model.link_index("platform_face").unwrap()].rotation * Vector3::x();
    assert!((normal + Vector3::x()).norm() < 1e-12);
    let gap = (start.x + FACE_GAP_M) - sample.tip_in_world.x;
    assert!(gap > 0.05, "the tip is off the platform at 3 s ({gap} m)");
    assert!((sample.gap_to_face_m.unwrap() - gap).abs() < 1e-9);

    let status = Status::from_session(&session, VesselChoice::Scenario);
    let rig = CameraRig::new(model, &SceneView::world_from_vessel(&sample), &sample.joints.position);
    let camera = CameraPreset::Console.camera(&rig);
    let mut ui_state = UiState::new("amc");
    ui_state.camera = Some(CameraPreset::Console);
    ui_state.view_camera = Some(camera);
    let history = History::default();
    let central = std::cell::Cell::new(None);
    let mut h = Harness::builder().with_size((1280.0, 720.0)).build_ui(|ui| {
        draw(ui, &mut ui_state, &status, &history);
        central.set(ui_state.central);
    });
    h.step();
    h.step();
    let text = distance_cue_text(gap);
    assert!(text.starts_with(&format!("{gap:.2} m")), "{text}");
    // the cue, and the inset's caption with the same distance
    let cues: Vec<_> = h.query_all_by_label(&text).collect();
    assert_eq!(cues.len(), 2, "the console cue and the CCTV caption");
    h.get_by_label("CCTV · tip");
    // the console cue stands over the tip: its label's bottom centre is CUE_LIFT above it
    let central = central.get().expect("the panels ran");
    let tip = project(&camera, &sample.tip_in_world, central).unwrap();
    assert!(central.contains(tip));
    let near = cues.iter().any(|n| {
        let r = n.rect();
        (r.center().x - tip.x).abs() < 2.0 && (r.bottom() - (tip.y - CUE_LIFT)).abs() < 8.0
    });
    assert!(
        near,
        "no cue over the tip at {tip:?}: {:?}",
        cues.iter().map(|n| n.rect()).collect::<Vec<_>>()
    );
}

#[test]
fn other_views_have_no_cue_and_the_inset_can_be_switched_off() {
    let session = session_at(1.0);
    let status = Status::from_session(&session, VesselChoice::Scenario);
    let gap = session.sample().gap_to_face_m.unwrap();
    let mut ui_state = UiState::new("amc");
    ui_state.camera = Some(CameraPreset::Side);
    ui_state.show_cctv = false;
    let history = History::default();
    let mut h = Harness::builder().with_size((1280.0, 720.0)).build_ui(|ui| {
        draw(ui, &mut ui_state, &status, &history);
    });
    h.step();
    h.step();
    assert!(h.query_by_label(&distance_cue_text(gap)).is_none());
    assert!(h.query_by_label("CCTV · tip").is_none());
    // the view settings are in the panel
    h.get_by_label("night");
    h.get_by_label("CCTV inset (tip camera)");
}
