//! The playback timeline (`window --replay`): play and pause, the time, a
//! slider to seek with the alarms marked above it, and "Take over".

use super::{Command, Status};
use crate::drive::playback::ReplayView;
use crate::plant::safety::TrafficLight;

/// The slider's value while it is dragged (a seek is sent on release).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ReplayState {
    pub dragging_s: Option<f64>,
}

fn mark_colour(light: TrafficLight) -> egui::Color32 {
    match light {
        TrafficLight::Yellow => egui::Color32::from_rgb(240, 200, 40),
        TrafficLight::Green => egui::Color32::from_rgb(90, 200, 110),
        TrafficLight::Red => egui::Color32::from_rgb(230, 70, 60),
    }
}

pub fn timeline(
    ui: &mut egui::Ui,
    state: &mut ReplayState,
    view: &ReplayView,
    status: &Status,
    cmds: &mut Vec<Command>,
) {
    ui.horizontal(|ui| {
        ui.strong("Replay");
        ui.label(&view.file);
        let label = if status.paused { "Play" } else { "Pause" };
        if ui.button(label).clicked() {
            cmds.push(Command::Pause(!status.paused));
        }
        ui.label(format!("{:.1} s of {:.1} s", status.sample.t_s, view.duration_s));
        if ui
            .button("Take over")
            .on_hover_text("go on live from this moment (recorded into a new file)")
            .clicked()
        {
            cmds.push(Command::TakeOver);
        }
    });
    let mut t = state.dragging_s.unwrap_or(status.sample.t_s);
    let width = ui.available_width() - 120.0;
    ui.spacing_mut().slider_width = width.max(100.0);
    let r = ui.add(
        egui::Slider::new(&mut t, 0.0..=view.duration_s.max(0.001))
            .text("seek (s)")
            .show_value(true),
    );
    // the marks, above the slider's track
    let rect = r.rect;
    let track = egui::Rect::from_min_size(rect.min, egui::vec2(width.max(100.0), rect.height()));
    let painter = ui.painter();
    for m in &view.marks {
        let x = track.left() + track.width() * (m.t_s / view.duration_s.max(0.001)) as f32;
        painter.line_segment(
            [egui::pos2(x, track.top() - 4.0), egui::pos2(x, track.top() + 2.0)],
            egui::Stroke::new(2.0, mark_colour(m.light)),
        );
    }
    if r.dragged() {
        state.dragging_s = Some(t);
    } else if r.drag_stopped() || r.changed() {
        state.dragging_s = None;
        cmds.push(Command::Seek(t));
    }
    if !view.marks.is_empty() {
        ui.small(format!(
            "{} marks: yellow a pre-alarm, red an alarm or action, a lift-off or an E-stop",
            view.marks.len()
        ));
    }
}
