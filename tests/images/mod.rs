//! Two renderings compared as the goldens are, by the library's screenshot
//! comparison (`output::image_diff`) at its default tolerance.
#![allow(dead_code)]

use gangway_sim::output::image_diff::{self, Tolerance};
use image::RgbaImage;

/// The default tolerance's bounds: the mean absolute channel difference, the
/// level over which a pixel is an outlier, and the outliers' largest share.
pub const MEAN_TOL: f64 = 1.5;
pub const OUTLIER_LEVEL: u8 = 48;
pub const OUTLIER_FRACTION: f64 = 0.005;

/// (mean channel difference /255, fraction of outlier pixels) of two
/// images of one size.
pub fn difference(a: &RgbaImage, b: &RgbaImage) -> (f64, f64) {
    let d = image_diff::difference(a, b, OUTLIER_LEVEL).expect("the images' sizes");
    (d.mean, d.share)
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
