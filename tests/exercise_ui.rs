//! The exercise's panels, driven through egui_kittest: the briefing waits for
//! "Begin", the objectives show which is next and which are met, and the score
//! window gives the verdict with its reasons and a "Try again".
#![cfg(feature = "gui")]

use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use gangway_sim::drive::exercise::live::{ExerciseView, LiveExercise};
use gangway_sim::drive::exercise::Exercise;
use gangway_sim::drive::session::{Action, Session, SessionOptions};
use gangway_sim::gui::ui::{draw, Command, History, Status, UiState, VesselChoice};
use gangway_sim::plant::control::Mode;
use gangway_sim::plant::safety::TrafficLight;
use gangway_sim::plant::scene::SceneSource;
use std::cell::RefCell;

/// The approach exercise after `steps` steps, AMC engaged at the start.
fn running(steps: u64, finish: bool) -> (Status, ExerciseView) {
    let mut ex = Exercise::load("approach-and-connect").unwrap();
    if finish {
        ex.scenario.duration_s = steps as f64 * 0.002;
    }
    let mut s = Session::load(ex.scenario.clone(), &SceneSource::default(), &SessionOptions::default()).unwrap();
    let mut live = LiveExercise::attach(ex, &s);
    s.apply(Action::RequestMode(Mode::Amc)).unwrap();
    s.run(steps, &mut [&mut live]).unwrap();
    let mut st = Status::from_session(&s, VesselChoice::Scenario);
    st.exercise = Some(live.view());
    (st, live.view())
}

fn harness<'a>(st: &'a Status, ui_state: &'a mut UiState, cmds: &'a RefCell<Vec<Command>>) -> Harness<'a> {
    let history = Box::leak(Box::new(History::default()));
    let mut h = Harness::builder().with_size((1280.0, 720.0)).build_ui(move |ui| {
        let c = draw(ui, ui_state, st, history);
        cmds.borrow_mut().extend(c);
    });
    h.step();
    h.step();
    h
}

#[test]
fn the_briefing_waits_for_begin() {
    let (st, _) = running(10, false);
    let mut ui_state = UiState::new("x");
    let cmds = RefCell::new(Vec::new());
    let mut h = harness(&st, &mut ui_state, &cmds);
    assert_eq!(
        h.query_all_by_label("Exercise: Approach and connect").count(),
        2,
        "window and panel"
    );
    assert!(h.query_by_label_contains("Engage motion compensation").is_some());
    assert!(h.query_by_label("Trainee ID").is_some(), "the trainee's field");
    h.get_by_label("Begin the exercise").click();
    h.step();
    h.step();
    assert!(cmds.borrow().contains(&Command::Pause(false)), "{:?}", cmds.borrow());
    assert!(
        !cmds.borrow().iter().any(|c| matches!(c, Command::Trainee { .. })),
        "no trainee named: none sent"
    );
    assert!(h.query_by_label("Begin the exercise").is_none(), "the briefing closes");
}

#[test]
fn the_objectives_show_what_is_met_and_what_is_next() {
    let (st, view) = running(20, false);
    assert!(view.objectives[0].1.is_some(), "AMC engaged: {:?}", view.objectives);
    let mut ui_state = UiState::new("x");
    ui_state.exercise.begun = true;
    let cmds = RefCell::new(Vec::new());
    let h = harness(&st, &mut ui_state, &cmds);
    assert!(h.query_by_label_contains("] Engage AMC").is_some());
    assert!(h.query_by_label("[next] Land the bumper on the platform").is_some());
    assert!(h.query_by_label("Exercise score").is_none(), "not finished");
}

#[test]
fn the_score_window_gives_the_verdict_and_a_retry() {
    let (st, view) = running(500, true);
    let report = view.finished.expect("finished");
    assert!(!report.pass);
    let mut ui_state = UiState::new("x");
    ui_state.exercise.begun = true;
    let cmds = RefCell::new(Vec::new());
    let mut h = harness(&st, &mut ui_state, &cmds);
    h.get_by_label("Exercise score");
    assert!(h.query_by_label_contains("FAIL:").is_some());
    assert!(h.query_by_label_contains("objective 2 not met").is_some());
    h.get_by_label("Try again").click();
    h.step();
    h.step();
    assert!(
        cmds.borrow().iter().any(|c| matches!(c, Command::Reset { .. })),
        "{:?}",
        cmds.borrow()
    );
}

#[test]
fn the_instructor_types_a_note_into_the_recording() {
    let (st, _) = running(5, false);
    let mut ui_state = UiState::new("x");
    ui_state.exercise.begun = true;
    ui_state.instructor.open = true;
    let cmds = RefCell::new(Vec::new());
    let mut h = harness(&st, &mut ui_state, &cmds);
    let field = h.get_by_role(egui::accesskit::Role::MultilineTextInput);
    field.focus();
    field.type_text("late acknowledge");
    h.step();
    h.get_by_label("Add the note").click();
    h.step();
    h.step();
    assert!(
        cmds.borrow()
            .contains(&Command::Session(Action::InstructorNote("late acknowledge".into()))),
        "{:?}",
        cmds.borrow()
    );
}

#[test]
fn the_replay_timeline_plays_marks_its_alarms_and_takes_over() {
    use gangway_sim::drive::playback::{Mark, ReplayView};
    let (mut st, _) = running(5, false);
    st.exercise = None;
    st.paused = true;
    st.replay = Some(ReplayView {
        file: "recordings/x.jsonl".into(),
        duration_s: 60.0,
        marks: vec![
            Mark {
                t_s: 12.0,
                light: TrafficLight::Yellow,
                text: "raise sea_state".into(),
            },
            Mark {
                t_s: 30.0,
                light: TrafficLight::Red,
                text: "escalate tip_excursion".into(),
            },
        ],
    });
    let mut ui_state = UiState::new("x");
    let cmds = RefCell::new(Vec::new());
    let mut h = harness(&st, &mut ui_state, &cmds);
    assert!(h.query_by_label_contains("2 marks").is_some());
    assert!(h.query_by_label_contains("of 60.0 s").is_some());
    h.get_by_label("Play").click();
    h.step();
    h.get_by_label("Take over").click();
    h.step();
    h.step();
    let sent = cmds.borrow();
    assert!(sent.contains(&Command::Pause(false)), "{sent:?}");
    assert!(sent.contains(&Command::TakeOver), "{sent:?}");
}
