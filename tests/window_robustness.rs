//! The window survives what goes wrong around it, where it
//! can be tested without a display:
//! - a simulation that stops shows its reason in a window with a reset, and
//!   the reset button sends the reset (egui_kittest drives the real panels);
//! - a resize to zero is ignored by the surface and the offscreen renderer
//!   draws again after it (see `tests/screenshot.rs` for sizes).
#![cfg(feature = "gui")]

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::{Session, SessionOptions};
use gangway_sim::gui::ui::{draw, Command, History, Status, UiState, VesselChoice};
use gangway_sim::plant::scene::SceneSource;
use std::cell::RefCell;

fn status() -> Status {
    let sc = Scenario::load("amc").unwrap();
    let session = Session::load(sc, &SceneSource::default(), &SessionOptions::default()).unwrap();
    Status::from_session(&session, VesselChoice::Still)
}

#[test]
fn a_stopped_simulation_shows_why_and_offers_a_reset() {
    let mut st = status();
    st.failure = Some(
        "the simulation diverged at t = 12.3400 s: hydraulic node 15 (telescope chamber A (piston side)) reached 2400 bar\nstate: q = [0, 0, 0]"
            .into(),
    );
    let cmds = RefCell::new(Vec::new());
    let mut ui_state = UiState::new("amc");
    let history = History::default();
    let mut h = Harness::builder().with_size((1280.0, 720.0)).build_ui(|ui| {
        let c = draw(ui, &mut ui_state, &st, &history);
        cmds.borrow_mut().extend(c);
    });
    h.step();
    h.step();
    // the first line is shown, the dump sits under "Details"
    h.get_by_label("The simulation stopped");
    assert!(h
        .query_by_label_contains("hydraulic node 15 (telescope chamber A (piston side)) reached 2400 bar")
        .is_some());
    assert!(
        h.query_by_label_contains("state: q").is_none(),
        "the dump is folded away"
    );
    cmds.borrow_mut().clear();
    h.get_by_label("Reset the simulation").click();
    h.step();
    h.step();
    let sent = cmds.borrow();
    assert!(
        sent.contains(&Command::Reset {
            scenario: "amc".into(),
            vessel: VesselChoice::Still
        }),
        "{sent:?}"
    );
}

#[test]
fn a_running_simulation_shows_no_failure_window_and_every_widget_is_named() {
    // the harness also checks that every widget has an accessible name (it
    // found the unlabelled scenario, preset and fault lists); the instructor
    // station is open so that its lists are checked too
    let st = status();
    let mut ui_state = UiState::new("amc");
    ui_state.instructor.open = true;
    let history = History::default();
    let mut h = Harness::builder().with_size((1280.0, 720.0)).build_ui(|ui| {
        draw(ui, &mut ui_state, &st, &history);
    });
    h.step();
    assert!(h.query_by_label("The simulation stopped").is_none());
    h.get_by_label("Instructor station");
}

/// A device of the software renderer, watched.
fn watched_device() -> (wgpu::Device, wgpu::Queue, gangway_sim::gui::render::DeviceHealth) {
    let inst = gangway_sim::gui::render::offscreen::instance();
    let (_adapter, device, queue) = gangway_sim::gui::render::offscreen::device(&inst, None)
        .unwrap_or_else(|e| panic!("no device (is Mesa's lavapipe installed?): {e}"));
    let health = gangway_sim::gui::render::DeviceHealth::watch(&device);
    (device, queue, health)
}

#[test]
fn a_lost_device_is_reported_with_its_reason() {
    let (device, queue, health) = watched_device();
    assert!(health.problem().is_none());
    device.destroy();
    // wgpu loses a destroyed device once its queue is empty, at the next poll
    queue.submit([]);
    let _ = device.poll(wgpu::PollType::Poll);
    let p = health.problem().expect("the loss is reported");
    assert!(p.contains("graphics device was lost") && p.contains("destroyed"), "{p}");
}

#[test]
fn a_gpu_error_is_kept_for_the_window_instead_of_panicking() {
    let (device, _queue, health) = watched_device();
    // a mapped buffer whose size is not a multiple of 4 is a validation error,
    // which wgpu's default handler turns into a panic
    let _ = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("invalid"),
        size: 3,
        usage: wgpu::BufferUsages::MAP_WRITE,
        mapped_at_creation: true,
    });
    let p = health.problem().expect("the error is kept");
    assert!(p.contains("refused a command"), "{p}");
    // only the first problem is kept: it is the cause
    let _ = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("invalid again"),
        size: 5,
        usage: wgpu::BufferUsages::MAP_WRITE,
        mapped_at_creation: true,
    });
    assert_eq!(health.problem().as_deref(), Some(p.as_str()));
}
