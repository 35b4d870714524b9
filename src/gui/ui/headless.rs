//! egui without a window: a context fed a fixed screen, run for a few passes so
//! that windows have their size (egui sizes a new window on its first pass).

use super::{draw, History, Status, UiState};

/// Tessellated panels and every texture change they need, for one image.
pub struct Painted {
    pub primitives: Vec<egui::ClippedPrimitive>,
    pub textures: egui::TexturesDelta,
    pub pixels_per_point: f32,
    /// The area the panels leave for the 3-D view, pixels (x, y, width, height).
    pub viewport: [u32; 4],
    /// The panels' ground, for the renderer to clear to ([`super::backdrop`]).
    pub backdrop: egui::Color32,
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
        let mut out = ctx.run_ui(raw_input(size, pixels_per_point), |ui| {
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
        viewport: central_viewport(state, size, pixels_per_point),
        backdrop: super::backdrop(&ctx),
    }
}

/// The input of one pass: a `size` (pixels) screen at time 0, nothing pressed.
pub fn raw_input(size: (u32, u32), pixels_per_point: f32) -> egui::RawInput {
    egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            egui::Pos2::ZERO,
            egui::vec2(size.0 as f32, size.1 as f32) / pixels_per_point,
        )),
        time: Some(0.0),
        ..Default::default()
    }
}

/// The look of the panels (dark, no animations: a screenshot is one instant).
pub fn setup(ctx: &egui::Context) {
    ctx.set_theme(egui::Theme::Dark);
    ctx.all_styles_mut(|s| s.animation_time = 0.0);
}

/// The central area the panels left free, in pixels (x, y, width, height);
/// all of `size` before the first pass.
pub fn central_viewport(state: &UiState, size: (u32, u32), pixels_per_point: f32) -> [u32; 4] {
    let Some(r) = state.central else {
        return [0, 0, size.0, size.1];
    };
    let px = |v: f32| (v * pixels_per_point).round().max(0.0) as u32;
    [px(r.min.x), px(r.min.y), px(r.width()).max(1), px(r.height()).max(1)]
}
