//! Two renderings compared as the goldens are: the mean absolute channel
//! difference, and the fraction of pixels off by more than a level in any
//! channel.
#![allow(dead_code)]

use image::RgbaImage;

/// Tolerance: mean absolute channel difference at most 1.5/255, and at most
/// 0.5 % of the pixels differing by more than 48 in any channel (Vulkan and GL,
/// or two Mesa versions, differ by a handful of edge pixels).
pub const MEAN_TOL: f64 = 1.5;
pub const OUTLIER_LEVEL: u8 = 48;
pub const OUTLIER_FRACTION: f64 = 0.005;

/// (mean channel difference /255, fraction of outlier pixels) of two
/// images of one size.
pub fn difference(a: &RgbaImage, b: &RgbaImage) -> (f64, f64) {
    assert_eq!(a.dimensions(), b.dimensions(), "the images' sizes");
    let (mut sum, mut outliers) = (0u64, 0u64);
    for (p, q) in a.pixels().zip(b.pixels()) {
        let mut worst = 0u8;
        for c in 0..3 {
            let d = p[c].abs_diff(q[c]);
            sum += d as u64;
            worst = worst.max(d);
        }
        if worst > OUTLIER_LEVEL {
            outliers += 1;
        }
    }
    let n = (a.width() * a.height()) as f64;
    (sum as f64 / (3.0 * n), outliers as f64 / n)
}

/// Whether two images are alike within the tolerance.
pub fn alike(a: &RgbaImage, b: &RgbaImage) -> bool {
    let (mean, frac) = difference(a, b);
    mean <= MEAN_TOL && frac <= OUTLIER_FRACTION
}
