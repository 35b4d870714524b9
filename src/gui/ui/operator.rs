//! The operator's seat on a served session (`window --connect … --seat
//! operator`): the trainee's panels and nothing of the simulation's own
//! controls. The mode, the alarms with the safety buttons, the exercise's
//! briefing, objectives and score, the gauges and the plots are here; pause,
//! speed, scenario and sea, the gains and the instructor station are the
//! instructor's, at their own desk.

use super::{
    camera_and_view, exercise, mode_buttons, plots_and_help, safety, side_panels, view, Command, History, Status,
    UiState, RED,
};

/// Draws the operator seat's panels into the root `ui`; returns the
/// operator's commands (the seat sends the session's actions among them).
pub fn draw(ui: &mut egui::Ui, state: &mut UiState, status: &Status, history: &History) -> Vec<Command> {
    let mut cmds = Vec::new();
    side_panels(ui, state, status, &mut cmds, control_panel);
    plots_and_help(ui, state, status, history);
    safety::countdown_banner(ui.ctx(), status);
    if let Some(view) = &status.exercise {
        if status.paused && view.t_s == 0.0 {
            exercise::briefing_shell(ui.ctx(), view, |ui| {
                ui.strong("The instructor starts the exercise.");
            });
        }
        exercise::score_window(ui.ctx(), view, status, None);
    }
    let central = ui.available_rect_before_wrap();
    view::overlays(ui.ctx(), state, status, central);
    state.central = Some(central);
    cmds
}

fn control_panel(ui: &mut egui::Ui, state: &mut UiState, status: &Status, cmds: &mut Vec<Command>) {
    ui.heading("gangway-sim");
    ui.label(format!("operator's seat   t = {:.2} s", status.sample.t_s));
    if status.paused {
        ui.colored_label(RED, "paused by the instructor");
    }
    if let Some(failure) = &status.failure {
        ui.colored_label(RED, failure.lines().next().unwrap_or(""));
    }
    ui.separator();
    mode_buttons(ui, status, cmds);
    ui.label(format!("controller: {}", status.preset));
    ui.label(format!("force target: {:.0} N", status.force_target_n));
    ui.separator();
    camera_and_view(ui, state);
}
