//! What the panels print: every glyph is in the fonts they ship, and every key
//! a briefing or a panel names is in the key map.

use super::{draw, keys, History, Status, UiState, VesselChoice};
use crate::drive::exercise::live::ExerciseView;

/// The texts of the panels' last pass for `status`, each with the font
/// family of each of its sections; and the context that laid them out.
fn laid_out(state: &mut UiState, status: &Status) -> (egui::Context, Vec<(String, egui::FontFamily)>) {
    laid_out_by(draw, state, status)
}

/// [`laid_out`] by the panels' drawing function `panels`.
fn laid_out_by(
    panels: fn(&mut egui::Ui, &mut UiState, &Status, &History) -> Vec<super::Command>,
    state: &mut UiState,
    status: &Status,
) -> (egui::Context, Vec<(String, egui::FontFamily)>) {
    let (ctx, shapes) = last_pass(panels, state, status);
    let mut texts = Vec::new();
    for s in shapes {
        if let egui::epaint::Shape::Text(t) = s.shape {
            let job = &t.galley.job;
            for section in &job.sections {
                let text = job.text[section.byte_range.start.0..section.byte_range.end.0].to_string();
                texts.push((text, section.format.font_id.family.clone()));
            }
        }
    }
    (ctx, texts)
}

/// The shapes of the third pass of `panels` for `status` on a 1280 × 720
/// screen (the first passes settle the layout), and the context.
pub(in crate::gui::ui) fn last_pass(
    panels: fn(&mut egui::Ui, &mut UiState, &Status, &History) -> Vec<super::Command>,
    state: &mut UiState,
    status: &Status,
) -> (egui::Context, Vec<egui::epaint::ClippedShape>) {
    let ctx = egui::Context::default();
    super::headless::setup(&ctx);
    let mut out = None;
    for _ in 0..3 {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(1280.0, 720.0))),
            ..Default::default()
        };
        let mut o = ctx.run_ui(input, |ui| {
            panels(ui, state, status, &History::default());
        });
        o.textures_delta.clear();
        out = Some(o);
    }
    (ctx, out.expect("ran").shapes)
}

/// Each built-in exercise as the trainee's panels show it before the start.
fn exercise_views() -> Vec<ExerciseView> {
    crate::drive::exercise::BUILTIN
        .iter()
        .map(|(name, _)| {
            let ex = crate::drive::exercise::Exercise::load(name).expect("built-in");
            ExerciseView {
                name: ex.name.clone(),
                title: ex.title.clone(),
                briefing: ex.briefing.clone(),
                objectives: ex.objectives.iter().map(|o| (o.text.clone(), None)).collect(),
                duration_s: ex.scenario.duration_s,
                t_s: 0.0,
                points_now: 0.0,
                points_max: ex.max_points(),
                finished: None,
                seats: ex.seats.clone(),
                trainee: None,
            }
        })
        .collect()
}

/// Every pass the tests look at: the alarmed session with the help and the
/// instructor station open, and each exercise's briefing.
fn every_pass() -> Vec<(egui::Context, Vec<(String, egui::FontFamily)>)> {
    let session = super::safety::tests::alarmed_session();
    let status = Status::from_session(&session, VesselChoice::Scenario);
    let mut state = UiState::new("bumper");
    state.show_help = true;
    state.instructor.open = true;
    let mut passes = vec![laid_out(&mut state, &status)];
    for view in exercise_views() {
        let mut status = status.clone();
        status.exercise = Some(view);
        passes.push(laid_out(&mut UiState::new("bumper"), &status.clone()));
        passes.push(laid_out_by(super::operator::draw, &mut UiState::new("bumper"), &status));
    }
    passes
}

/// The non-ASCII characters of the string literals in `source` (comments left out).
fn literal_chars(source: &str) -> Vec<char> {
    let mut found = Vec::new();
    for line in source.lines() {
        let code = line.split("//").next().unwrap_or("");
        let mut inside = false;
        for c in code.chars() {
            if c == '"' {
                inside = !inside;
            } else if inside && !c.is_ascii() {
                found.push(c);
            }
        }
    }
    found
}

#[test]
fn every_glyph_the_panels_print_is_in_their_fonts() {
    let mut checked = 0;
    for (ctx, texts) in every_pass() {
        for (text, family) in &texts {
            for c in text.chars().filter(|c| !c.is_whitespace()) {
                let font = egui::FontId::new(14.0, family.clone());
                assert!(
                    ctx.fonts_mut(|f| f.has_glyph(&font, c)),
                    "{c:?} (U+{:04X}) in {text:?} has no glyph in the {family:?} fonts",
                    c as u32
                );
                checked += 1;
            }
        }
    }
    assert!(checked > 1000, "only {checked} glyphs laid out");
    // and the literals of branches that the passes above do not reach
    let ctx = egui::Context::default();
    let mut o = ctx.run_ui(Default::default(), |_| {});
    o.textures_delta.clear();
    let sources = [
        include_str!("mod.rs"),
        include_str!("operator.rs"),
        include_str!("safety.rs"),
        include_str!("exercise.rs"),
        include_str!("plots.rs"),
        include_str!("replay.rs"),
        include_str!("view.rs"),
        include_str!("keys.rs"),
        include_str!("../../plant/safety/conditions.rs"),
        include_str!("../../plant/control/alarms.rs"),
    ];
    for source in sources {
        for c in literal_chars(source) {
            for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
                let font = egui::FontId::new(14.0, family.clone());
                assert!(
                    ctx.fonts_mut(|f| f.has_glyph(&font, c)),
                    "{c:?} (U+{:04X}) in a panel's text has no glyph in the {family:?} fonts",
                    c as u32
                );
            }
        }
    }
}

#[test]
fn every_key_a_briefing_or_a_panel_names_is_in_the_key_map() {
    let mut named = Vec::new();
    for (_, texts) in every_pass() {
        for (text, _) in &texts {
            named.extend(keys::keys_named_in(text).into_iter().map(|k| (k, text.clone())));
        }
    }
    for view in exercise_views() {
        named.extend(
            keys::keys_named_in(&view.briefing)
                .into_iter()
                .map(|k| (k, view.briefing.clone())),
        );
    }
    for (key, text) in &named {
        assert!(keys::is_bound(key), "{key} is named in {text:?} but does nothing");
    }
    let keys: Vec<&str> = named.iter().map(|(k, _)| k.as_str()).collect();
    for k in ["K", "L", "P", "1", "F7", "H"] {
        assert!(keys.contains(&k), "{k} is named somewhere: {keys:?}");
    }
}

#[test]
fn the_help_lists_every_bound_key() {
    let session = super::safety::tests::alarmed_session();
    let status = Status::from_session(&session, VesselChoice::Scenario);
    let mut state = UiState::new("bumper");
    state.show_help = true;
    let (_, texts) = laid_out(&mut state, &status);
    for b in keys::BINDINGS {
        let row = keys::help_rows()
            .into_iter()
            .find(|(_, help)| *help == b.help)
            .expect("a row per binding");
        assert!(texts.iter().any(|(t, _)| *t == row.0), "the help shows {}", row.0);
        assert!(texts.iter().any(|(t, _)| t == b.help), "the help shows {}", b.help);
    }
}

/// The operator's seat shows the trainee's panels (the mode, the alarms with
/// their buttons, the exercise) and none of the simulation's own controls.
#[test]
fn the_operators_seat_has_the_trainees_panels_and_not_the_instructors() {
    let session = super::safety::tests::alarmed_session();
    let mut status = Status::from_session(&session, VesselChoice::Scenario);
    status.exercise = exercise_views().into_iter().next();
    let mut state = UiState::new("bumper");
    state.instructor.open = true;
    let texts = |(_, t): (egui::Context, Vec<(String, egui::FontFamily)>)| -> Vec<String> {
        t.into_iter().map(|(s, _)| s).collect()
    };
    let local = texts(laid_out(&mut state.clone(), &status));
    let seat = texts(laid_out_by(super::operator::draw, &mut state, &status));
    let has = |t: &[String], s: &str| t.iter().any(|x| x.contains(s));
    for shown in [
        "Bumper (3)",
        "Acknowledge",
        "Lift off",
        "E-STOP",
        "Active",
        "Exercise: ",
    ] {
        assert!(has(&seat, shown), "the operator's seat shows {shown:?}");
    }
    for local_only in ["Pause (P)", "Reset (R)", "× real time", "Scenario and sea", "Inject"] {
        assert!(has(&local, local_only), "the local window shows {local_only:?}");
        assert!(!has(&seat, local_only), "the operator's seat hides {local_only:?}");
    }
}
