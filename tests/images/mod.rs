//! Two renderings compared as the goldens are, by the library's screenshot
//! comparison (`output::image_diff`) at its default tolerance, and the
//! panels' region held tighter.
#![allow(dead_code)]

use gangway_sim::output::image_diff::{self, Tolerance};
use image::RgbaImage;

/// The default tolerance's bounds: the mean absolute channel difference, the
/// level over which a pixel is an outlier, and the outliers' largest share.
/// Measured on lavapipe: every golden is the same render pixel for pixel run
/// after run (0 outliers, mean 0); a bumper state moved by a fraction of a
/// pixel moved 0.1 to 0.2 % of the pixels (rail edges), which these bounds
/// catch.
pub const MEAN_TOL: f64 = 0.5;
pub const OUTLIER_LEVEL: u8 = 48;
pub const OUTLIER_FRACTION: f64 = 0.0005;

/// The panels around the 3-D view: their text and plots are drawn from
/// epaint's CPU-rasterised glyphs, copied texel for texel, so that a changed
/// label or readout changes tens of pixels there. At most this many pixels
/// may differ there by more than [`PANEL_LEVEL`].
pub const PANEL_LEVEL: u8 = 24;
pub const PANEL_MAX_PIXELS: u64 = 8;

/// (mean channel difference /255, fraction of outlier pixels) of two
/// images of one size.
pub fn difference(a: &RgbaImage, b: &RgbaImage) -> (f64, f64) {
    let d = image_diff::difference(a, b, OUTLIER_LEVEL).expect("the images' sizes");
    (d.mean, d.share)
}

/// Pixels outside the 3-D view's area `viewport` (x, y, width, height) that
/// differ by more than [`PANEL_LEVEL`]: the panels'.
pub fn panel_outliers(a: &RgbaImage, b: &RgbaImage, viewport: [u32; 4]) -> u64 {
    let [x0, y0, w, h] = viewport;
    let outside = |x: u32, y: u32| !(x >= x0 && x < x0 + w && y >= y0 && y < y0 + h);
    image_diff::difference_where(a, b, PANEL_LEVEL, &outside)
        .expect("the images' sizes")
        .differing
}

/// Whether two images are alike within the tolerance.
pub fn alike(a: &RgbaImage, b: &RgbaImage) -> bool {
    let tol = Tolerance::default();
    assert_eq!(
        (tol.max_mean, tol.threshold, tol.max_share),
        (MEAN_TOL, OUTLIER_LEVEL, OUTLIER_FRACTION)
    );
    let (mean, frac) = difference(a, b);
    mean <= MEAN_TOL && frac <= OUTLIER_FRACTION
}
