//! The exercise's panels: the briefing before the start, the objectives as
//! they are met, and the score when the time is up.

use super::{Command, Status};
use crate::drive::exercise::live::ExerciseView;

const DONE: egui::Color32 = egui::Color32::from_rgb(90, 200, 110);
const FAIL: egui::Color32 = egui::Color32::from_rgb(230, 70, 60);

/// Whether the trainee has read the briefing and begun, and who they are.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ExerciseState {
    pub begun: bool,
    /// The briefing's trainee fields (filled from the session's trainee once).
    pub trainee_id: String,
    pub trainee_name: String,
    pub trainee_filled: bool,
}

/// The briefing, centred, until "Begin" (the session waits, paused), with
/// the trainee's identifier and name for the training record.
pub fn briefing_window(ctx: &egui::Context, state: &mut ExerciseState, view: &ExerciseView, cmds: &mut Vec<Command>) {
    if state.begun {
        return;
    }
    if !state.trainee_filled {
        state.trainee_filled = true;
        if let Some(p) = &view.trainee {
            state.trainee_id = p.id.clone();
            state.trainee_name = p.display_name.clone();
        }
    }
    briefing_shell(ctx, view, |ui| {
        ui.separator();
        ui.horizontal(|ui| {
            let id_label = ui.label("Trainee ID");
            ui.add(egui::TextEdit::singleline(&mut state.trainee_id).desired_width(120.0))
                .labelled_by(id_label.id);
            let name_label = ui.label("name");
            ui.add(egui::TextEdit::singleline(&mut state.trainee_name).desired_width(160.0))
                .labelled_by(name_label.id);
        });
        let id = state.trainee_id.trim();
        let checked = (!id.is_empty()).then(|| crate::drive::records::Person::new(id, Some(&state.trainee_name)));
        match &checked {
            Some(Err(e)) => {
                ui.colored_label(FAIL, e.to_string());
            }
            Some(Ok(_)) => {
                ui.label("the attempt goes into the training record");
            }
            None => {
                ui.label("no trainee named: the attempt is not in the training record");
            }
        }
        let ok = !matches!(checked, Some(Err(_)));
        if ui.add_enabled(ok, egui::Button::new("Begin the exercise")).clicked() {
            if let Some(Ok(p)) = checked {
                cmds.push(Command::Trainee {
                    id: p.id,
                    name: p.display_name,
                });
            }
            state.begun = true;
            cmds.push(Command::Pause(false));
        }
    });
}

/// The briefing's window: the text, the objectives and the time allowed,
/// then what `below` adds (how the exercise begins).
pub fn briefing_shell(ctx: &egui::Context, view: &ExerciseView, below: impl FnOnce(&mut egui::Ui)) {
    egui::Window::new(format!("Exercise: {}", view.title))
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.set_max_width(460.0);
            ui.label(&view.briefing);
            ui.separator();
            ui.strong("Objectives");
            for (i, (text, _)) in view.objectives.iter().enumerate() {
                ui.label(format!("{}. {text}", i + 1));
            }
            ui.label(format!("Time allowed: {:.0} s", view.duration_s));
            below(ui);
        });
}

/// The objectives in the trainee's panel: met ones with their time (plain
/// text markers: the default fonts have no check marks).
pub fn objectives_panel(ui: &mut egui::Ui, view: &ExerciseView) {
    ui.strong(format!("Exercise: {}", view.title));
    ui.label(format!("{:.0} s of {:.0} s", view.t_s, view.duration_s));
    let next = view.objectives.iter().position(|(_, t)| t.is_none());
    for (i, (text, met)) in view.objectives.iter().enumerate() {
        match met {
            Some(t) => {
                ui.colored_label(DONE, format!("[done {t:.1} s] {text}"));
            }
            None if Some(i) == next => {
                ui.strong(format!("[next] {text}"));
            }
            None => {
                ui.label(format!("[ ] {text}"));
            }
        }
    }
}

/// The score, once the time is up: pass or fail, the reasons, every rule;
/// with `cmds`, the button that tries it again (a remote seat has none: the
/// instructor restarts a served session).
pub fn score_window(ctx: &egui::Context, view: &ExerciseView, status: &Status, cmds: Option<&mut Vec<Command>>) {
    let Some(report) = &view.finished else {
        return;
    };
    egui::Window::new("Exercise score")
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.set_max_width(460.0);
            let (verdict, colour) = if report.pass { ("PASS", DONE) } else { ("FAIL", FAIL) };
            ui.heading(format!("{verdict}: {:.1} of {:.0}", report.total, report.max));
            for f in &report.failing {
                ui.colored_label(FAIL, f);
            }
            ui.colored_label(colour, format!("pass mark {:.0}", report.pass_score));
            ui.separator();
            egui::Grid::new("score-rules").striped(true).show(ui, |ui| {
                for r in &report.rules {
                    ui.label(crate::drive::exercise::score::name(r.metric));
                    ui.label(r.value.map_or("—".into(), |v| format!("{v:.2} {}", r.unit)));
                    ui.label(format!("{:.1} / {:.0}", r.points, r.max_points));
                    ui.end_row();
                }
            });
            for u in &report.unsafe_actions {
                ui.colored_label(FAIL, format!("{:.1} s: {}", u.t_s, u.what));
            }
            ui.label("The session is recorded: `gangway-sim score FILE` scores it again headless.");
            let Some(cmds) = cmds else {
                return;
            };
            if ui.button("Try again").clicked() {
                cmds.push(Command::Reset {
                    scenario: status.scenario.clone(),
                    vessel: status.vessel,
                });
            }
        });
}
