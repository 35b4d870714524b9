//! The caption a video carries in its corner: the time, the mode, the sea
//! state and the tip's excursion, on a dark plate, drawn by egui over the
//! 3-D view as the window's own captions are.

use crate::gui::render::UiPaint;

/// egui's context kept across frames: its font atlas is uploaded once, with
/// the first frame.
pub struct Overlay {
    ctx: egui::Context,
    first: bool,
}

/// One frame's tessellated caption.
pub struct OverlayPaint {
    pub primitives: Vec<egui::ClippedPrimitive>,
    pub textures: egui::TexturesDelta,
    pub pixels_per_point: f32,
}

impl OverlayPaint {
    pub fn ui_paint(&mut self) -> UiPaint<'_> {
        UiPaint {
            primitives: &self.primitives,
            textures: std::mem::take(&mut self.textures),
            pixels_per_point: self.pixels_per_point,
            backdrop: egui::Color32::BLACK,
        }
    }
}

impl Default for Overlay {
    fn default() -> Self {
        let ctx = egui::Context::default();
        crate::gui::ui::headless::setup(&ctx);
        Self { ctx, first: true }
    }
}

impl Overlay {
    /// `lines` in the top left corner of a `size` (pixels) image; the text is
    /// scaled with the image's height (15 points at 720 pixels, never under
    /// 12 pixels).
    pub fn paint(&mut self, size: (u32, u32), lines: &[String]) -> OverlayPaint {
        let pixels_per_point = (size.1 as f32 / 720.0).max(0.8);
        let mut textures = egui::TexturesDelta::default();
        // a new area is sized on its first pass and drawn on the next; later
        // frames take a second pass too, so that the plate fits a line that
        // grew (the time's digits, a bumper force)
        let passes = if self.first { 3 } else { 2 };
        self.first = false;
        let mut shapes = Vec::new();
        for _ in 0..passes {
            let input = crate::gui::ui::headless::raw_input(size, pixels_per_point);
            let mut out = self.ctx.run_ui(input, |ui| caption(ui.ctx(), lines));
            textures.append(std::mem::take(&mut out.textures_delta));
            shapes = out.shapes;
        }
        OverlayPaint {
            primitives: self.ctx.tessellate(shapes, pixels_per_point),
            textures,
            pixels_per_point,
        }
    }
}

fn caption(ctx: &egui::Context, lines: &[String]) {
    egui::Area::new(egui::Id::unique("video caption"))
        .fixed_pos(egui::pos2(10.0, 10.0))
        .interactable(false)
        .show(ctx, |ui| {
            egui::Frame::new()
                .fill(egui::Color32::from_black_alpha(170))
                .corner_radius(4.0)
                .inner_margin(6.0)
                .show(ui, |ui| {
                    for line in lines {
                        ui.add(
                            egui::Label::new(
                                egui::RichText::new(line)
                                    .color(egui::Color32::WHITE)
                                    .size(15.0)
                                    .monospace(),
                            )
                            .extend(),
                        );
                    }
                });
        });
}
