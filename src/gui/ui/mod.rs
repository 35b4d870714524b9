//! The egui panels (feature `gui`): mode, status, controller preset and gains,
//! scenario and vessel, simulation speed, camera presets, help, and the live
//! plots. `draw` only reads a [`Status`] and returns [`Command`]s: the window and
//! the offscreen screenshot share it.

pub mod exercise;
pub mod headless;
pub mod keys;
pub mod operator;
mod plots;
pub mod replay;
pub mod safety;
pub mod view;

pub use crate::drive::live::{Command, Status, VesselChoice, SPEED_RANGE};
pub use plots::History;

use crate::drive::session::Action;
use crate::gui::render::CameraPreset;
use crate::math::units::{pa_to_bar, rad_s_to_rpm};
use crate::plant::control::Mode;

/// Which panels a window draws.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Panels {
    /// Every panel: the window runs its own session.
    All,
    /// The operator's seat on a served session ([`operator::draw`]).
    Operator,
    /// None: a viewer's or the deck's seat, the 3-D view alone.
    None,
}

/// The panels' own state (what is open, edits in progress).
#[derive(Debug, Clone)]
pub struct UiState {
    pub show_help: bool,
    pub show_plots: bool,
    pub camera: Option<CameraPreset>,
    pub scenario: String,
    pub vessel: VesselChoice,
    pub hs_m: f64,
    pub tp_s: f64,
    /// The area the panels left for the 3-D view in the last pass, points.
    pub central: Option<egui::Rect>,
    /// The instructor station (hidden from the trainee's view until opened).
    pub instructor: safety::InstructorState,
    pub exercise: exercise::ExerciseState,
    pub replay: replay::ReplayState,
    /// Time of day, floodlights, visibility.
    pub conditions: crate::gui::render::lighting::Conditions,
    /// Show the tip's CCTV camera as an inset.
    pub show_cctv: bool,
    /// The camera of the 3-D view this frame (for the cues drawn over it).
    pub view_camera: Option<crate::gui::render::Camera>,
    /// The renderer's texture the CCTV inset is drawn into (`None`: no renderer, no inset).
    pub inset_texture: Option<egui::TextureId>,
}

impl UiState {
    pub fn new(scenario: &str) -> Self {
        Self {
            show_help: false,
            show_plots: true,
            camera: Some(CameraPreset::Overview),
            scenario: scenario.to_string(),
            vessel: VesselChoice::Scenario,
            hs_m: 2.5,
            tp_s: 8.0,
            central: None,
            instructor: safety::InstructorState::default(),
            exercise: Default::default(),
            replay: Default::default(),
            conditions: Default::default(),
            show_cctv: true,
            view_camera: None,
            inset_texture: None,
        }
    }
}

const RED: egui::Color32 = egui::Color32::from_rgb(230, 70, 60);
const GREEN: egui::Color32 = egui::Color32::from_rgb(90, 200, 110);

/// Draws every panel into the root `ui` (the 3-D view shows through the
/// middle); returns the operator's commands.
pub fn draw(ui: &mut egui::Ui, state: &mut UiState, status: &Status, history: &History) -> Vec<Command> {
    let mut cmds = Vec::new();
    side_panels(ui, state, status, &mut cmds, control_panel);
    if let Some(view) = &status.replay {
        egui::Panel::bottom("replay").frame(panel_frame(ui)).show(ui, |ui| {
            replay::timeline(ui, &mut state.replay, view, status, &mut cmds)
        });
    }
    plots_and_help(ui, state, status, history);
    safety::countdown_banner(ui.ctx(), status);
    if let Some(failure) = &status.failure {
        failure_window(ui.ctx(), failure, status, &mut cmds);
    }
    if let Some(view) = &status.exercise {
        exercise::briefing_window(ui.ctx(), &mut state.exercise, view, &mut cmds);
        exercise::score_window(ui.ctx(), view, status, Some(&mut cmds));
    }
    safety::instructor_panel(ui, &mut state.instructor, status, &mut cmds);
    let central = ui.available_rect_before_wrap();
    view::overlays(ui.ctx(), state, status, central);
    state.central = Some(central);
    cmds
}

/// The left panel (drawn by `left`) and the trainee's right panel: the
/// exercise's objectives, the safety system, the machine's status.
fn side_panels(
    ui: &mut egui::Ui,
    state: &mut UiState,
    status: &Status,
    cmds: &mut Vec<Command>,
    left: fn(&mut egui::Ui, &mut UiState, &Status, &mut Vec<Command>),
) {
    egui::Panel::left("control")
        .frame(panel_frame(ui))
        .resizable(false)
        .default_size(250.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| left(ui, state, status, cmds));
        });
    egui::Panel::right("status")
        .frame(panel_frame(ui))
        .resizable(false)
        .default_size(240.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| {
                if let Some(view) = &status.exercise {
                    exercise::objectives_panel(ui, view);
                    ui.separator();
                }
                safety::trainee_panel(ui, status, cmds);
                ui.separator();
                status_panel(ui, status)
            });
        });
}

/// The plots along the bottom and the keyboard's help, where they are open.
fn plots_and_help(ui: &mut egui::Ui, state: &UiState, status: &Status, history: &History) {
    if state.show_plots {
        egui::Panel::bottom("plots")
            .frame(panel_frame(ui))
            .resizable(false)
            .exact_size(200.0)
            .show(ui, |ui| plots::draw(ui, history, status.force_target_n));
    }
    if state.show_help {
        egui::Window::new("Help: keyboard joystick")
            .collapsible(false)
            .resizable(false)
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ui.ctx(), help);
    }
}

/// A side or bottom panel's frame without its fill: the renderer clears the
/// target to [`backdrop`] before the 3-D view, so the panels' ground costs a
/// memset instead of egui shading a third of the window's pixels (on a
/// software rasteriser the bare fills were 18 ms of an 80 ms frame).
fn panel_frame(ui: &egui::Ui) -> egui::Frame {
    egui::Frame::side_top_panel(ui.style()).fill(egui::Color32::TRANSPARENT)
}

/// The panels' ground colour, which whoever renders [`draw`]'s output paints
/// under it (the window and the screenshots clear their target to it).
pub fn backdrop(ctx: &egui::Context) -> egui::Color32 {
    ctx.global_style().visuals.panel_fill
}

/// The simulation stopped: what went wrong, a reset onto the same scenario
/// and sea (the preset's own gains, so absurd gains typed into the panel are
/// gone), and the state dump for whoever reports it.
fn failure_window(ctx: &egui::Context, failure: &str, status: &Status, cmds: &mut Vec<Command>) {
    let (first, dump) = failure.split_once('\n').unwrap_or((failure, ""));
    egui::Window::new("The simulation stopped")
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.set_max_width(420.0);
            ui.colored_label(RED, first);
            ui.label(format!(
                "Reset starts '{}' again with the preset's own gains.",
                status.scenario
            ));
            if ui.button("Reset the simulation").clicked() {
                cmds.push(Command::Reset {
                    scenario: status.scenario.clone(),
                    vessel: status.vessel,
                });
            }
            if !dump.is_empty() {
                egui::CollapsingHeader::new("Details").show(ui, |ui| {
                    egui::ScrollArea::vertical().max_height(160.0).show(ui, |ui| {
                        ui.monospace(dump);
                    });
                });
            }
        });
}

fn control_panel(ui: &mut egui::Ui, state: &mut UiState, status: &Status, cmds: &mut Vec<Command>) {
    ui.heading("gangway-sim");
    ui.label(format!("t = {:.2} s   {:.0} FPS", status.sample.t_s, status.fps));
    ui.separator();
    mode_buttons(ui, status, cmds);
    ui.separator();
    ui.strong("Simulation");
    ui.horizontal(|ui| {
        let label = if status.paused { "Resume (P)" } else { "Pause (P)" };
        if ui.button(label).clicked() {
            cmds.push(Command::Pause(!status.paused));
        }
        if ui.add_enabled(status.paused, egui::Button::new("Step (N)")).clicked() {
            cmds.push(Command::SingleStep);
        }
    });
    let mut speed = status.speed;
    if ui
        .add(
            egui::Slider::new(&mut speed, SPEED_RANGE.0..=SPEED_RANGE.1)
                .logarithmic(true)
                .text("× real time"),
        )
        .changed()
    {
        cmds.push(Command::Speed(speed));
    }
    ui.label(format!("drift against wall time: {:+.2} %", status.drift_pct));
    if let Some(r) = &status.recording {
        ui.small(r);
    }
    ui.separator();
    ui.strong("Scenario and sea");
    egui::ComboBox::new("scenario", "scenario")
        .selected_text(state.scenario.clone())
        .show_ui(ui, |ui| {
            for s in &status.scenarios {
                ui.selectable_value(&mut state.scenario, s.clone(), s);
            }
        });
    ui.horizontal(|ui| {
        ui.radio_value(&mut state.vessel, VesselChoice::Scenario, "scenario's");
        ui.radio_value(&mut state.vessel, VesselChoice::Still, "still");
    });
    ui.horizontal(|ui| {
        ui.radio_value(&mut state.vessel, VesselChoice::Regular, "regular");
        let irregular = matches!(state.vessel, VesselChoice::Irregular { .. });
        if ui.radio(irregular, "sea state").clicked() {
            state.vessel = VesselChoice::Irregular {
                hs_m: state.hs_m,
                tp_s: state.tp_s,
            };
        }
    });
    if let VesselChoice::Irregular { .. } = state.vessel {
        ui.add(egui::Slider::new(&mut state.hs_m, 0.5..=4.0).text("Hs m"));
        ui.add(egui::Slider::new(&mut state.tp_s, 4.0..=14.0).text("Tp s"));
        state.vessel = VesselChoice::Irregular {
            hs_m: state.hs_m,
            tp_s: state.tp_s,
        };
    }
    if ui.button("Reset (R)").clicked() {
        cmds.push(Command::Reset {
            scenario: state.scenario.clone(),
            vessel: state.vessel,
        });
    }
    ui.separator();
    ui.strong("Controller");
    egui::ComboBox::new("preset", "preset")
        .selected_text(status.preset.clone())
        .show_ui(ui, |ui| {
            for p in &status.presets {
                if ui.selectable_label(*p == status.preset, p).clicked() {
                    cmds.push(Command::Session(Action::SetPreset(p.clone())));
                }
            }
        });
    let mut g = status.gains.clone();
    let mut changed = false;
    egui::CollapsingHeader::new("gains").default_open(false).show(ui, |ui| {
        for (name, a) in [
            ("slew", &mut g.slew),
            ("luff", &mut g.luff),
            ("telescope", &mut g.telescope),
        ] {
            ui.label(name);
            changed |= ui.add(egui::Slider::new(&mut a.k_p, 0.0..=100.0).text("K_p")).changed();
            changed |= ui.add(egui::Slider::new(&mut a.k_d, 0.0..=20.0).text("K_d")).changed();
            changed |= ui.add(egui::Slider::new(&mut a.k_i, 0.0..=300.0).text("K_i")).changed();
        }
        ui.label("force loop");
        changed |= ui
            .add(
                egui::Slider::new(&mut g.force_k_fi, 0.0..=2e-4)
                    .logarithmic(true)
                    .text("K_fi m/(N s)"),
            )
            .changed();
        changed |= ui
            .add(
                egui::Slider::new(&mut g.force_k_f, 0.0..=1e-6)
                    .logarithmic(true)
                    .text("K_f m/N"),
            )
            .changed();
        changed |= ui
            .add(egui::Slider::new(&mut g.dead_band_compensation, 0.0..=0.2).text("dead band inverse"))
            .changed();
    });
    if changed {
        cmds.push(Command::Session(Action::SetGains(Box::new(g))));
    }
    let mut f = status.force_target_n;
    if ui
        .add(egui::Slider::new(&mut f, 500.0..=10_000.0).text("F_d N"))
        .changed()
    {
        cmds.push(Command::Session(Action::SetForceTarget(f)));
    }
    ui.separator();
    camera_and_view(ui, state);
    if let Some(g) = &status.gamepad {
        ui.label(format!("gamepad: {g}"));
    }
}

/// The mode's buttons and the last refusal.
fn mode_buttons(ui: &mut egui::Ui, status: &Status, cmds: &mut Vec<Command>) {
    ui.strong("Mode");
    ui.horizontal(|ui| {
        for (mode, label) in [
            (Mode::Joint, "Joint (1)"),
            (Mode::Amc, "AMC (2)"),
            (Mode::Bumper, "Bumper (3)"),
        ] {
            if ui.selectable_label(status.sample.control.mode == mode, label).clicked() {
                cmds.push(Command::Session(Action::RequestMode(mode)));
            }
        }
    });
    if let Some(r) = &status.refusal {
        ui.colored_label(RED, r);
    }
}

/// The camera's presets, the view's settings, and the plots' and help's switches.
fn camera_and_view(ui: &mut egui::Ui, state: &mut UiState) {
    ui.strong("Camera (F1–F7, drag to orbit)");
    ui.horizontal_wrapped(|ui| {
        for p in CameraPreset::ALL {
            if ui.selectable_label(state.camera == Some(p), p.name()).clicked() {
                state.camera = Some(p);
            }
        }
    });
    ui.separator();
    view::settings(ui, state);
    ui.separator();
    ui.horizontal(|ui| {
        ui.checkbox(&mut state.show_plots, "plots");
        ui.checkbox(&mut state.show_help, "help (H)");
    });
}

fn status_panel(ui: &mut egui::Ui, status: &Status) {
    let s = &status.sample;
    ui.heading("Status");
    ui.label(format!("mode: {}", s.control.mode.name()));
    ui.separator();
    ui.strong("Joints");
    egui::Grid::new("joints").num_columns(2).show(ui, |ui| {
        let rows = [
            ("slew", format!("{:+.2}°", s.joints.position[0].to_degrees())),
            ("luff", format!("{:+.2}°", s.joints.position[1].to_degrees())),
            ("telescope", format!("{:.3} m", s.joints.position[2])),
            ("luff cylinder", format!("{:.3} m", s.actuators.luff_cylinder.length_m)),
            ("tele cylinder", format!("{:.3} m", s.actuators.tele_cylinder.length_m)),
            ("slew rate", format!("{:+.2} rpm", rad_s_to_rpm(s.joints.rate[0]))),
        ];
        for (k, v) in rows {
            ui.label(k);
            ui.monospace(v);
            ui.end_row();
        }
    });
    ui.separator();
    ui.strong("Hydraulics (bar)");
    egui::Grid::new("pressures").num_columns(3).show(ui, |ui| {
        ui.label("");
        ui.label("A");
        ui.label("B");
        ui.end_row();
        for (k, p) in [
            ("slew", s.pressures.slew),
            ("luff", s.pressures.luff),
            ("telescope", s.pressures.tele),
        ] {
            ui.label(k);
            ui.monospace(format!("{:6.1}", pa_to_bar(p.a_pa)));
            ui.monospace(format!("{:6.1}", pa_to_bar(p.b_pa)));
            ui.end_row();
        }
        ui.label("pump");
        ui.monospace(format!("{:6.1}", pa_to_bar(s.pressures.pump_pa)));
        ui.end_row();
    });
    ui.label(format!(
        "valves: {:+.2} {:+.2} {:+.2}",
        s.valve_signals[0], s.valve_signals[1], s.valve_signals[2]
    ));
    ui.separator();
    ui.strong("Tip and contact");
    ui.monospace(format!(
        "tip  {:7.3} {:7.3} {:7.3} m",
        s.tip_in_world.x, s.tip_in_world.y, s.tip_in_world.z
    ));
    ui.monospace(format!(
        "ship {:+7.3} {:+7.3} {:+7.3} m",
        s.vessel.surge_m, s.vessel.sway_m, s.vessel.heave_m
    ));
    let f = s.contact_force_n;
    let color = if s.control.mode == Mode::Bumper && (f - status.force_target_n).abs() > 0.1 * status.force_target_n {
        RED
    } else {
        GREEN
    };
    ui.colored_label(color, format!("contact force {f:.0} N"));
}

/// The help panel: every key (from the one key map, [`keys`]).
fn help(ui: &mut egui::Ui) {
    egui::Grid::new("keys").num_columns(2).striped(true).show(ui, |ui| {
        for (k, v) in keys::help_rows() {
            ui.monospace(k);
            ui.label(v);
            ui.end_row();
        }
    });
}

#[cfg(test)]
mod text_tests;
