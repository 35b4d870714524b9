//! egui without a window: a context fed a fixed screen, run for a few passes so
//! that windows have their size (egui sizes a new window on its first pass).

use super::{draw, History, Status, UiState};

/// Tessellated panels and every texture change they need, for one image.
pub struct Painted {
    pub primitives: Vec<egui::ClippedPrimitive>,
    pub textures: egui::TexturesDelta,
    pub pixels_per_point: f32,
}

/// Lays the panels out for a `size` (pixels) image and tessellates them.
pub fn paint(
    size: (u32, u32),
    pixels_per_point: f32,
    state: &mut UiState,
    status: &Status,
    history: &History,
) -> Painted {
    let ctx = egui::Context::default();
    setup(&ctx);
    let mut textures = egui::TexturesDelta::default();
    let mut last = None;
    for _ in 0..3 {
        let input = egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(size.0 as f32, size.1 as f32) / pixels_per_point,
            )),
            time: Some(0.0),
            ..Default::default()
        };
        let mut out = ctx.run_ui(input, |ui| {
            draw(ui, state, status, history);
        });
        textures.append(std::mem::take(&mut out.textures_delta));
        last = Some(out);
    }
    let out = last.expect("three passes ran");
    let primitives = ctx.tessellate(out.shapes, pixels_per_point);
    Painted {
        primitives,
        textures,
        pixels_per_point,
    }
}

/// The look of the panels (dark, no animations: a screenshot is one instant).
pub fn setup(ctx: &egui::Context) {
    ctx.set_theme(egui::Theme::Dark);
    ctx.all_styles_mut(|s| s.animation_time = 0.0);
}
