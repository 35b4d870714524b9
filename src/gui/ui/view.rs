//! The view's settings (time of day, floodlights, visibility, the CCTV inset)
//! and what the panels draw over the 3-D view: the distance cue at the tip in
//! the console view and the CCTV inset's frame and caption.

use super::{Status, UiState};
use crate::gui::render::lighting::{Conditions, Floodlights, TimeOfDay};
use crate::gui::render::{Camera, CameraPreset};

/// The inset's width as a fraction of the 3-D view's, and its margin, points.
const INSET_FRACTION: f32 = 0.3;
const INSET_MARGIN: f32 = 10.0;

/// The text of the distance cue for a gap to the platform face, m (what the
/// console view shows at the tip).
pub fn distance_cue_text(gap_m: f64) -> String {
    if gap_m <= 0.0 {
        format!("in contact · {:.0} mm pressed in", -gap_m * 1e3)
    } else {
        format!("{gap_m:.2} m to the platform")
    }
}

/// The panel section: time of day, floodlights, visibility, the inset.
pub fn settings(ui: &mut egui::Ui, state: &mut UiState) {
    ui.strong("View");
    let c = &mut state.conditions;
    ui.horizontal(|ui| {
        for t in TimeOfDay::ALL {
            ui.selectable_value(&mut c.time_of_day, t, t.name());
        }
    });
    egui::ComboBox::from_label("floodlights")
        .selected_text(c.floodlights.name())
        .show_ui(ui, |ui| {
            for f in Floodlights::ALL {
                ui.selectable_value(&mut c.floodlights, f, f.name());
            }
        });
    let (lo, hi) = Conditions::VISIBILITY_RANGE_M;
    ui.add(
        egui::Slider::new(&mut c.visibility_m, lo..=hi)
            .logarithmic(true)
            .fixed_decimals(0)
            .text("visibility m"),
    );
    ui.checkbox(&mut c.ripples, "wind ripples on the sea");
    ui.checkbox(&mut state.show_cctv, "CCTV inset (tip camera)");
}

/// Where the CCTV inset goes in the 3-D view `central` (points): its top-right
/// corner, 16:9.
pub fn inset_rect(central: egui::Rect) -> egui::Rect {
    let w = (central.width() * INSET_FRACTION).max(64.0);
    let h = w * 9.0 / 16.0;
    egui::Rect::from_min_size(
        egui::pos2(central.max.x - w - INSET_MARGIN, central.min.y + INSET_MARGIN),
        egui::vec2(w, h),
    )
}

/// The size of the inset's image, pixels, when it is shown: the inset's
/// rectangle, or a CCTV feed's resolution at most (shown scaled to the inset).
pub fn inset_size_px(state: &UiState, pixels_per_point: f32) -> Option<(u32, u32)> {
    if !state.show_cctv || state.camera == Some(CameraPreset::Cctv) || state.inset_texture.is_none() {
        return None;
    }
    let r = inset_rect(state.central?);
    let px = |v: f32| (v * pixels_per_point).round().max(0.0) as u32;
    let (w, h) = (px(r.width()).max(1), px(r.height()).max(1));
    let scale = (CCTV_PIXELS.0 as f32 / w as f32).min(1.0);
    let size = |v: u32| ((v as f32 * scale).round() as u32).max(1);
    Some((size(w), size(h)))
}

/// The CCTV image's largest size, pixels (a 320 × 180 feed: the inset is small,
/// and a software renderer pays for every pixel).
pub const CCTV_PIXELS: (u32, u32) = (320, 180);

/// Draws the overlays over the 3-D view `central` (points).
pub fn overlays(ctx: &egui::Context, state: &UiState, status: &Status, central: egui::Rect) {
    let s = &status.sample;
    if state.show_cctv && state.camera != Some(CameraPreset::Cctv) {
        let r = inset_rect(central);
        // the image as an area of its own, shown before its captions so they lie on top
        egui::Area::new(egui::Id::unique("cctv image"))
            .fixed_pos(r.min)
            .interactable(false)
            .order(egui::Order::Background)
            .show(ctx, |ui| {
                if let Some(texture) = state.inset_texture {
                    ui.add(egui::Image::new((texture, r.size())).alt_text("CCTV image from the gangway tip"));
                } else {
                    ui.allocate_space(r.size());
                }
                ui.painter().rect_stroke(
                    r,
                    0.0,
                    egui::Stroke::new(2.0, egui::Color32::from_gray(20)),
                    egui::StrokeKind::Outside,
                );
            });
        label(
            ctx,
            "cctv caption",
            r.left_top() + egui::vec2(4.0, 4.0),
            egui::Align2::LEFT_TOP,
            "CCTV · tip",
        );
        if let Some(g) = s.gap_to_face_m {
            let at = r.left_bottom() + egui::vec2(4.0, -4.0);
            label(
                ctx,
                "cctv distance",
                at,
                egui::Align2::LEFT_BOTTOM,
                &distance_cue_text(g),
            );
        }
    }
    if state.camera == Some(CameraPreset::Console) {
        if let (Some(camera), Some(gap)) = (&state.view_camera, s.gap_to_face_m) {
            if let Some(at) = project(camera, &s.tip_in_world, central).filter(|p| central.contains(*p)) {
                let painter = ctx.layer_painter(egui::LayerId::new(egui::Order::Background, egui::Id::unique("cue")));
                let leader = [at, at - egui::vec2(0.0, CUE_LIFT)];
                painter.line_segment(leader, egui::Stroke::new(3.5, egui::Color32::BLACK));
                painter.line_segment(leader, egui::Stroke::new(1.5, egui::Color32::WHITE));
                painter.circle_stroke(at, 5.0, egui::Stroke::new(2.0, egui::Color32::WHITE));
                let text = distance_cue_text(gap);
                label(
                    ctx,
                    "distance cue",
                    at - egui::vec2(0.0, CUE_LIFT),
                    egui::Align2::CENTER_BOTTOM,
                    &text,
                );
            }
        }
    }
}

/// How far above the tip the distance cue's label sits, points.
pub const CUE_LIFT: f32 = 36.0;

/// The point `p` in the 3-D view `central` (points), if in front of the camera.
pub fn project(camera: &Camera, p: &nalgebra::Point3<f64>, central: egui::Rect) -> Option<egui::Pos2> {
    let size = |v: f32| v.round().max(1.0) as u32;
    let (x, y) = camera.project(p, size(central.width()), size(central.height()))?;
    Some(central.min + egui::vec2(x, y))
}

/// A caption on a dark plate, anchored at `at` (an egui label: readable by
/// screen readers and by the UI tests).
fn label(ctx: &egui::Context, id: &str, at: egui::Pos2, align: egui::Align2, text: &str) {
    // the inset's captions are smaller: the inset is a third of the view
    let size = if id.starts_with("cctv") { 12.0 } else { 15.0 };
    egui::Area::new(egui::Id::unique(id))
        .fixed_pos(at)
        .pivot(align)
        .interactable(false)
        .order(egui::Order::Background)
        .show(ctx, |ui| {
            egui::Frame::new()
                .fill(egui::Color32::from_black_alpha(170))
                .corner_radius(3.0)
                .inner_margin(3.0)
                .show(ui, |ui| {
                    ui.label(egui::RichText::new(text).color(egui::Color32::WHITE).size(size));
                });
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cue_says_metres_off_and_millimetres_in() {
        assert_eq!(distance_cue_text(1.234), "1.23 m to the platform");
        assert_eq!(distance_cue_text(-0.004), "in contact · 4 mm pressed in");
    }

    #[test]
    fn the_inset_sits_in_the_top_right_corner() {
        let central = egui::Rect::from_min_size(egui::pos2(250.0, 0.0), egui::vec2(800.0, 500.0));
        let r = inset_rect(central);
        assert!(central.contains_rect(r));
        assert!((r.max.x - (central.max.x - INSET_MARGIN)).abs() < 1e-3);
        assert!((r.width() / r.height() - 16.0 / 9.0).abs() < 1e-3);
    }
}
