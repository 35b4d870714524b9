//! The safety system in the panels: the trainee's traffic light, countdown
//! banner, stroke-usage bar, force gauge, alarm list and safety buttons; and
//! the instructor station (a window the trainee's view hides, `I` or
//! `--instructor`): the fault menu, live or scheduled, sea-state ramps, the
//! alarm log.

use super::Command;
pub use crate::drive::live::SafetyView;
use crate::drive::session::Action;
use crate::plant::control::Axis;
use crate::plant::safety::{Fault, FaultKind, Level, SafetyState, TrafficLight};

/// The instructor station's edits in progress.
#[derive(Debug, Clone)]
pub struct InstructorState {
    pub open: bool,
    pub kind: FaultKind,
    pub axis: Axis,
    pub rate: f64,
    /// Delay before a scheduled fault, s.
    pub delay_s: f64,
    /// Faults waiting for their time (sim time s, fault).
    pub scheduled: Vec<(f64, Fault)>,
    pub hs_m: f64,
    pub tp_s: f64,
    pub heading_deg: f64,
    pub ramp_s: f64,
    /// The note being typed (stored in the recording for the debrief).
    pub note: String,
}

impl Default for InstructorState {
    fn default() -> Self {
        Self {
            open: false,
            kind: FaultKind::PumpTrip,
            axis: Axis::Telescope,
            rate: 0.02,
            delay_s: 10.0,
            scheduled: Vec::new(),
            hs_m: 3.0,
            tp_s: 8.0,
            heading_deg: 180.0,
            ramp_s: 60.0,
            note: String::new(),
        }
    }
}

pub fn light_color(l: TrafficLight) -> egui::Color32 {
    match l {
        TrafficLight::Green => egui::Color32::from_rgb(60, 200, 90),
        TrafficLight::Yellow => egui::Color32::from_rgb(240, 200, 40),
        TrafficLight::Red => egui::Color32::from_rgb(230, 50, 40),
    }
}

/// The trainee's safety block: light, state, gauges, alarms and buttons.
pub fn trainee_panel(ui: &mut egui::Ui, status: &super::Status, cmds: &mut Vec<Command>) {
    let safety = &status.sample.control.safety;
    let v = &status.safety;
    let light = safety.state.light();
    ui.horizontal(|ui| {
        let (rect, _) = ui.allocate_exact_size(egui::vec2(22.0, 22.0), egui::Sense::hover());
        ui.painter().circle_filled(rect.center(), 10.0, light_color(light));
        ui.strong(format!("{} ({})", safety.state.name(), light.name()));
    });
    if let Some(left) = safety.warning_remaining_s {
        ui.colored_label(light_color(TrafficLight::Red), format!("lift-off in {left:.1} s"));
    }
    // no word of the injected faults: the trainee finds them from what the
    // machine senses (the instructor station lists them)
    ui.add(egui::ProgressBar::new(v.stroke_usage as f32).text(format!("stroke {:.0} %", v.stroke_usage * 100.0)));
    // the vessel's DP status, as its DP operator raises it (not a fault name)
    if let Some(dp) = &v.dp {
        let colour = match dp.status {
            crate::plant::station::DpStatus::Green => TrafficLight::Green,
            crate::plant::station::DpStatus::Yellow => TrafficLight::Yellow,
            crate::plant::station::DpStatus::Red => TrafficLight::Red,
        };
        ui.horizontal(|ui| {
            ui.label("DP");
            ui.colored_label(light_color(colour), dp.status.name().to_uppercase());
            ui.label(format!("offset {:.1} m, wind {:.0} m/s", dp.offset_m, dp.wind_m_s));
        });
    }
    let f = status.sample.contact_force_n;
    let frac = (f / v.force_limit_n.max(1.0)).clamp(0.0, 1.0) as f32;
    ui.add(egui::ProgressBar::new(frac).text(format!(
        "force {:.1} kN (F_d {:.1})",
        f / 1e3,
        status.force_target_n / 1e3
    )));
    accumulator_gauge(ui, v);
    // one list of what is active: the safety system's conditions, then the
    // machine's own alarms (end stops, reliefs, …) that none of them names
    ui.strong("Active");
    let machine = status.sample.control.alarms;
    if v.active.is_empty() && machine.is_empty() {
        ui.colored_label(light_color(TrafficLight::Green), "nothing");
    }
    for (cond, level, ack) in &v.active {
        let text = cond.text();
        let color = if *level >= Level::Alarm {
            light_color(TrafficLight::Red)
        } else {
            light_color(TrafficLight::Yellow)
        };
        let mark = if *ack { "" } else { UNACKNOWLEDGED };
        ui.colored_label(color, format!("{}: {text}{mark}", level.name()));
    }
    for a in machine.iter() {
        ui.colored_label(light_color(TrafficLight::Yellow), format!("machine: {}", a.text()));
    }
    ui.horizontal_wrapped(|ui| {
        let unacked = v.active.iter().any(|a| !a.2);
        if ui.add_enabled(unacked, egui::Button::new("Acknowledge")).clicked() {
            cmds.push(Command::Session(Action::Acknowledge));
        }
        if ui
            .add_enabled(safety.warning_remaining_s.is_some(), egui::Button::new("Extend"))
            .clicked()
        {
            cmds.push(Command::Session(Action::ExtendCountdown));
        }
        let can_lift = !matches!(safety.state, SafetyState::LiftOff | SafetyState::Estop);
        if ui.add_enabled(can_lift, egui::Button::new("Lift off")).clicked() {
            cmds.push(Command::Session(Action::LiftOff));
        }
        let estop = egui::Button::new(egui::RichText::new("E-STOP").strong().color(egui::Color32::WHITE))
            .fill(egui::Color32::from_rgb(180, 20, 20));
        if ui.add(estop).clicked() {
            cmds.push(Command::Session(Action::EStop));
        }
        let resettable =
            safety.state == SafetyState::Estop || (safety.state == SafetyState::LiftOff && v.lift_off_done);
        if ui.add_enabled(resettable, egui::Button::new("Reset")).clicked() {
            cmds.push(Command::Session(Action::SafetyReset));
        }
    });
}

/// The mark after a condition not yet acknowledged (a glyph the panels'
/// fonts have: the text tests check).
pub const UNACKNOWLEDGED: &str = " •";

/// The emergency accumulator's pressure against its limits: the bar runs
/// from the gas precharge (empty) to the pump's setting (charged).
fn accumulator_gauge(ui: &mut egui::Ui, v: &SafetyView) {
    let (empty, full) = v.accumulator_scale_bar;
    let frac = ((v.accumulator_bar - empty) / (full - empty).max(1.0)).clamp(0.0, 1.0) as f32;
    let l = v.accumulator_limits_bar;
    let color = if v.accumulator_bar <= l.alarm {
        light_color(TrafficLight::Red)
    } else if v.accumulator_bar <= l.prealarm {
        light_color(TrafficLight::Yellow)
    } else {
        ui.visuals().selection.bg_fill
    };
    // the label above the bar, not on it: no one text colour reads on both
    // the yellow (or red) fill and the bar's dark empty part
    ui.label(format!("accumulator {:.0} bar", v.accumulator_bar));
    ui.add(egui::ProgressBar::new(frac).fill(color).desired_height(10.0));
    ui.small(format!(
        "low at {:.0} bar, alarm at {:.0}, lift-off reserve {:.0}",
        l.prealarm, l.alarm, l.action
    ));
}

/// The red banner while `alarm` counts down; it flashes while the horn sounds
/// (the visual strobe: no audio device is assumed).
pub fn countdown_banner(ctx: &egui::Context, status: &super::Status) {
    let safety = &status.sample.control.safety;
    let Some(left) = safety.warning_remaining_s else {
        return;
    };
    let flash = safety.horn && (status.sample.t_s * 2.0).fract() < 0.5;
    let fill = if flash {
        egui::Color32::from_rgb(255, 230, 0)
    } else {
        egui::Color32::from_rgb(200, 30, 30)
    };
    egui::Area::new(egui::Id::unique("countdown"))
        .anchor(egui::Align2::CENTER_TOP, [0.0, 12.0])
        .show(ctx, |ui| {
            egui::Frame::new().fill(fill).inner_margin(10.0).show(ui, |ui| {
                ui.label(
                    egui::RichText::new(format!("CLEAR THE GANGWAY: lift-off in {left:.1} s"))
                        .size(22.0)
                        .strong()
                        .color(egui::Color32::WHITE),
                );
            });
        });
}

/// The instructor station: a side panel beside the trainee's, so that it
/// never covers the 3-D view.
pub fn instructor_panel(
    root: &mut egui::Ui,
    st: &mut InstructorState,
    status: &super::Status,
    cmds: &mut Vec<Command>,
) {
    let t = status.sample.t_s;
    // scheduled faults whose time has come
    let (due, later): (Vec<_>, Vec<_>) = st.scheduled.drain(..).partition(|(at, _)| *at <= t);
    st.scheduled = later;
    cmds.extend(due.into_iter().map(|(_, f)| Command::Session(Action::InjectFault(f))));
    if !st.open {
        return;
    }
    let mut open = st.open;
    egui::Panel::right("instructor")
        .frame(egui::Frame::side_top_panel(root.style()))
        .resizable(true)
        .default_size(300.0)
        .show(root, |ui| {
            ui.horizontal(|ui| {
                ui.strong("Instructor station");
                if ui.small_button("close (I)").clicked() {
                    open = false;
                }
            });
            egui::ScrollArea::vertical().show(ui, |ui| instructor_body(ui, st, status, cmds));
        });
    st.open = open;
}

fn instructor_body(ui: &mut egui::Ui, st: &mut InstructorState, status: &super::Status, cmds: &mut Vec<Command>) {
    let t = status.sample.t_s;
    let safety = &status.sample.control.safety;
    ui.horizontal(|ui| {
        ui.label("trainee:");
        ui.colored_label(light_color(safety.state.light()), safety.state.name());
        if let Some(h) = status.safety.hs_m {
            ui.label(format!("Hs {h:.2} m"));
        }
    });
    ui.separator();
    ui.strong("Faults");
    egui::ComboBox::new("fault-kind", "fault")
        .selected_text(st.kind.name())
        .show_ui(ui, |ui| {
            // the station-keeping faults only on a vessel that keeps station
            for k in FaultKind::ALL {
                if !k.needs_station_keeping() || status.safety.dp.is_some() {
                    ui.selectable_value(&mut st.kind, k, k.name());
                }
            }
        });
    if st.kind.needs_axis() {
        egui::ComboBox::new("fault-axis", "axis")
            .selected_text(st.axis.name())
            .show_ui(ui, |ui| {
                for a in Axis::ALL {
                    ui.selectable_value(&mut st.axis, a, a.name());
                }
            });
    }
    if let Some(unit) = st.kind.rate_unit() {
        ui.add(
            egui::DragValue::new(&mut st.rate)
                .speed(0.01)
                .suffix(format!(" {unit}")),
        );
    }
    let fault = Fault {
        kind: st.kind,
        axis: st.kind.needs_axis().then_some(st.axis),
        rate: if st.kind.rate_unit().is_some() { st.rate } else { 0.0 },
    };
    ui.horizontal(|ui| {
        if ui.button("Inject now").clicked() {
            cmds.push(Command::Session(Action::InjectFault(fault)));
        }
        ui.add(egui::DragValue::new(&mut st.delay_s).range(0.0..=600.0).suffix(" s"));
        if ui.button("Schedule").clicked() {
            st.scheduled.push((t + st.delay_s, fault));
        }
    });
    for (at, f) in &st.scheduled {
        ui.small(format!("{} at t = {at:.1} s", f.label()));
    }
    let active = safety.faults.names();
    if !active.is_empty() {
        ui.label(format!("in effect: {active}"));
        if ui.button("Clear the selected fault").clicked() {
            cmds.push(Command::Session(Action::ClearFault {
                kind: fault.kind,
                axis: fault.axis,
            }));
        }
    }
    ui.separator();
    ui.strong("Sea state");
    ui.add_enabled_ui(status.safety.hs_m.is_some(), |ui| {
        ui.add(egui::Slider::new(&mut st.hs_m, 0.0..=6.0).text("Hs (m)"));
        ui.add(egui::Slider::new(&mut st.tp_s, 3.0..=16.0).text("Tp (s)"));
        ui.add(egui::Slider::new(&mut st.heading_deg, 0.0..=360.0).text("heading (deg)"));
        ui.add(egui::Slider::new(&mut st.ramp_s, 0.0..=600.0).text("ramp (s)"));
        if ui.button("Apply").clicked() {
            cmds.push(Command::Session(Action::SetSeaState {
                hs_m: st.hs_m,
                tp_s: Some(st.tp_s),
                heading_deg: Some(st.heading_deg),
                ramp_s: st.ramp_s,
            }));
        }
    });
    if status.safety.hs_m.is_none() {
        ui.small("a prescribed motion: it fades into this sea over the ramp");
    }
    ui.separator();
    ui.strong("Instructor's note");
    ui.add(
        egui::TextEdit::multiline(&mut st.note)
            .desired_rows(2)
            .hint_text("what the trainee did, for the debrief"),
    );
    if ui
        .add_enabled(!st.note.trim().is_empty(), egui::Button::new("Add the note"))
        .clicked()
    {
        let text = std::mem::take(&mut st.note).trim().to_string();
        cmds.push(Command::Session(Action::InstructorNote(text)));
    }
    ui.separator();
    ui.strong("Alarm log");
    for l in crate::plant::safety::readable_log(&status.safety.log_tail).iter().rev() {
        let count = if l.count > 1 {
            format!("  ×{}", l.count)
        } else {
            String::new()
        };
        ui.label(format!("{:7.1} s  {}{count}", l.t_s, l.text));
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::drive::session::Session;
    use crate::gui::ui::{draw, History, Status, UiState, VesselChoice};

    /// Every text the panels lay out for `status`, and the commands of the pass.
    fn texts(state: &mut UiState, status: &Status) -> (Vec<String>, Vec<Command>) {
        let ctx = egui::Context::default();
        let mut cmds = Vec::new();
        let mut out = None;
        for _ in 0..3 {
            let input = egui::RawInput {
                screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 720.0))),
                ..Default::default()
            };
            let mut o = ctx.run_ui(input, |ui| cmds.extend(draw(ui, state, status, &History::default())));
            // (no renderer here: the font atlas is not uploaded anywhere)
            o.textures_delta.clear();
            out = Some(o);
        }
        let shapes = out.expect("ran").shapes;
        let mut found = Vec::new();
        for s in shapes {
            if let egui::epaint::Shape::Text(t) = s.shape {
                found.push(t.galley.text().to_string());
            }
        }
        (found, cmds)
    }

    /// A bumper session in alarm (a failed load cell), so that the safety
    /// block, the countdown and the alarm lists all show.
    pub(in crate::gui::ui) fn alarmed_session() -> Session {
        let sc = crate::drive::scenario::Scenario::load("bumper").expect("built-in");
        let mut s = Session::load(sc, &Default::default(), &Default::default()).expect("starts");
        s.apply(Action::InjectFault(Fault::new(FaultKind::LoadCellFail)))
            .expect("fails");
        let mut alarmed = crate::drive::session::Each(|s: &Session| match s.rig().safety_state() {
            SafetyState::Alarm => crate::drive::session::Flow::Stop,
            _ => crate::drive::session::Flow::Continue,
        });
        s.run(u64::MAX, &mut [&mut alarmed]).expect("steps");
        assert_eq!(s.rig().safety_state(), SafetyState::Alarm);
        s
    }

    #[test]
    fn the_trainee_sees_light_countdown_and_alarm_and_the_instructor_station_hides() {
        let session = alarmed_session();
        let status = Status::from_session(&session, VesselChoice::Scenario);
        let mut state = UiState::new("bumper");
        let (found, _) = texts(&mut state, &status);
        let has = |t: &str| found.iter().any(|f| f.contains(t));
        assert!(has("alarm (red)"), "{found:?}");
        assert!(has("CLEAR THE GANGWAY: lift-off in"), "the countdown banner");
        assert!(has("load cell disagrees"), "the alarm list");
        assert!(
            !found.iter().any(|f| f.contains("load_cell_fail")),
            "the trainee's panel never names the injected fault: {found:?}"
        );
        assert!(!has("Instructor station"), "hidden from the trainee by default");
        state.instructor.open = true;
        let (found, _) = texts(&mut state, &status);
        assert!(found.iter().any(|f| f.contains("Instructor station")));
        assert!(found.iter().any(|f| f.contains("Alarm log")));
    }

    #[test]
    fn a_scheduled_fault_is_sent_when_its_time_comes() {
        let session = alarmed_session();
        let status = Status::from_session(&session, VesselChoice::Scenario);
        let mut state = UiState::new("bumper");
        let f = Fault::new(FaultKind::PumpTrip);
        state.instructor.scheduled = vec![(status.sample.t_s - 0.1, f), (status.sample.t_s + 5.0, f)];
        let (_, cmds) = texts(&mut state, &status);
        assert_eq!(
            cmds,
            vec![Command::Session(Action::InjectFault(f))],
            "the due one, once"
        );
        assert_eq!(state.instructor.scheduled.len(), 1, "the later one waits");
    }

    /// The WCAG 2 contrast ratio of two colours (1 to 21).
    fn contrast(a: egui::Color32, b: egui::Color32) -> f64 {
        let lum = |c: egui::Color32| {
            let lin = |v: u8| {
                let s = v as f64 / 255.0;
                if s <= 0.04045 {
                    s / 12.92
                } else {
                    ((s + 0.055) / 1.055).powf(2.4)
                }
            };
            0.2126 * lin(c.r()) + 0.7152 * lin(c.g()) + 0.0722 * lin(c.b())
        };
        let (hi, lo) = {
            let (x, y) = (lum(a), lum(b));
            (x.max(y), x.min(y))
        };
        (hi + 0.05) / (lo + 0.05)
    }

    #[test]
    fn the_accumulator_label_reads_at_every_level_and_colour() {
        let session = alarmed_session();
        let base = Status::from_session(&session, VesselChoice::Scenario);
        let (empty, full) = base.safety.accumulator_scale_bar;
        let l = base.safety.accumulator_limits_bar;
        // charged, just under the prealarm (yellow), under the alarm (red), empty
        for bar in [full, l.prealarm - 1.0, l.alarm - 1.0, empty] {
            let mut status = base.clone();
            status.safety.accumulator_bar = bar;
            let mut state = UiState::new("bumper");
            let (ctx, shapes) = crate::gui::ui::text_tests::last_pass(draw, &mut state, &status);
            let label = format!("accumulator {bar:.0} bar");
            let (k, text) = shapes
                .iter()
                .enumerate()
                .find_map(|(k, s)| match &s.shape {
                    egui::epaint::Shape::Text(t) if t.galley.job.text == label => Some((k, t)),
                    _ => None,
                })
                .unwrap_or_else(|| panic!("no label {label:?} laid out"));
            let section = text.galley.job.sections.first().expect("a section").format.color;
            let ink = text
                .override_text_color
                .unwrap_or(if section == egui::Color32::PLACEHOLDER {
                    text.fallback_color
                } else {
                    section
                });
            let at = text.visual_bounding_rect().center();
            // what lies under it: the last filled rectangle painted before it
            // there, else the panels' backdrop
            let paper = shapes[..k]
                .iter()
                .rev()
                .find_map(|s| match &s.shape {
                    egui::epaint::Shape::Rect(r) if r.rect.contains(at) && r.fill.a() == 255 => Some(r.fill),
                    _ => None,
                })
                .unwrap_or_else(|| crate::gui::ui::backdrop(&ctx));
            let ratio = contrast(ink, paper);
            assert!(
                ratio >= 4.5,
                "at {bar:.0} bar the label {ink:?} on {paper:?} has a contrast of {ratio:.2}:1 (WCAG AA asks 4.5:1)"
            );
        }
    }
}
