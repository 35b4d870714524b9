//! Two renderings of one scene compared as a screenshot test judges them: the
//! share of pixels whose difference passes a threshold (as pixelmatch and
//! egui_kittest's snapshots count them), and the mean difference, each with
//! its allowed bound; and a diff image that shows where they differ.
//!
//! The defaults are the ones this project's own goldens are held to. On one
//! software renderer (Mesa's lavapipe) a render is the same, pixel for
//! pixel, run after run; a state moved by a fraction of a pixel changes the
//! edges of thin rails (0.1 to 0.2 % of the pixels), and a moved camera or a
//! missing body whole regions.

use image::{Rgba, RgbaImage};
use std::path::{Path, PathBuf};
use thiserror::Error;

/// What a comparison allows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// A pixel differs when any colour channel differs by more than this,
    /// levels of 255.
    pub threshold: u8,
    /// The largest share of differing pixels that passes, 0 to 1.
    pub max_share: f64,
    /// The largest mean absolute channel difference that passes, levels of 255.
    pub max_mean: f64,
}

impl Default for Tolerance {
    /// 48 levels, 0.05 % of the pixels and a mean of 0.5 levels.
    fn default() -> Self {
        Self {
            threshold: 48,
            max_share: 0.0005,
            max_mean: 0.5,
        }
    }
}

impl Tolerance {
    /// Checks the bounds (a share in 0 to 1, a finite mean of 0 to 255).
    pub fn validate(&self) -> Result<(), ToleranceError> {
        if !(0.0..=1.0).contains(&self.max_share) {
            return Err(ToleranceError::Share(self.max_share));
        }
        if !(self.max_mean.is_finite() && (0.0..=255.0).contains(&self.max_mean)) {
            return Err(ToleranceError::Mean(self.max_mean));
        }
        Ok(())
    }
}

/// A tolerance out of its bounds.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ToleranceError {
    #[error("max share {0}: must be 0 to 1")]
    Share(f64),
    #[error("max mean {0}: must be 0 to 255 levels")]
    Mean(f64),
}

/// The figures of one comparison.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Difference {
    /// Pixels compared.
    pub pixels: u64,
    /// Pixels with a channel off by more than the threshold.
    pub differing: u64,
    /// `differing / pixels`.
    pub share: f64,
    /// Mean absolute channel difference (red, green, blue), levels of 255.
    pub mean: f64,
    /// The largest channel difference anywhere, levels.
    pub max: u8,
}

impl Difference {
    /// Whether the figures are within `tol`.
    pub fn passes(&self, tol: &Tolerance) -> bool {
        self.share <= tol.max_share && self.mean <= tol.max_mean
    }

    /// The judged figures as a sentence ("0.12 % of pixels differ by more
    /// than 48 levels (at most 0.50 %), mean 0.31 levels (at most 1.50)").
    pub fn describe(&self, tol: &Tolerance) -> String {
        format!(
            "{:.3} % of pixels ({} of {}) differ by more than {} levels (at most {:.3} %); mean difference {:.3} levels (at most {:.3}); largest {}",
            100.0 * self.share,
            self.differing,
            self.pixels,
            tol.threshold,
            100.0 * tol.max_share,
            self.mean,
            tol.max_mean,
            self.max
        )
    }
}

#[derive(Debug, Error)]
pub enum DiffError {
    #[error("{}: no golden image there (`--update` writes it)", .0.display())]
    MissingGolden(PathBuf),
    #[error("{}: cannot read the image: {reason}", path.display())]
    Unreadable { path: PathBuf, reason: String },
    #[error("the sizes differ: the golden {golden_w}x{golden_h}, the render {render_w}x{render_h} pixels")]
    Size {
        golden_w: u32,
        golden_h: u32,
        render_w: u32,
        render_h: u32,
    },
    #[error("{}: cannot write the image: {reason}", path.display())]
    Write { path: PathBuf, reason: String },
}

/// Reads a golden image, naming the file and saying whether it is missing or
/// unreadable.
pub fn read_golden(path: &Path) -> Result<RgbaImage, DiffError> {
    if !path.exists() {
        return Err(DiffError::MissingGolden(path.to_path_buf()));
    }
    image::open(path)
        .map(|i| i.to_rgba8())
        .map_err(|e| DiffError::Unreadable {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })
}

/// Writes a PNG, naming the file on failure.
pub fn write_png(image: &RgbaImage, path: &Path) -> Result<(), DiffError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| DiffError::Write {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
    }
    image.save(path).map_err(|e| DiffError::Write {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

/// The figures of `render` against `golden` with `threshold` (levels).
pub fn difference(golden: &RgbaImage, render: &RgbaImage, threshold: u8) -> Result<Difference, DiffError> {
    difference_where(golden, render, threshold, &|_, _| true)
}

/// [`difference`] over the pixels (x, y) that `keep` keeps only: a region of
/// the image, such as the panels around the 3-D view.
pub fn difference_where(
    golden: &RgbaImage,
    render: &RgbaImage,
    threshold: u8,
    keep: &dyn Fn(u32, u32) -> bool,
) -> Result<Difference, DiffError> {
    same_size(golden, render)?;
    let (mut sum, mut differing, mut max, mut pixels) = (0u64, 0u64, 0u8, 0u64);
    for ((x, y, p), q) in golden.enumerate_pixels().zip(render.pixels()) {
        if !keep(x, y) {
            continue;
        }
        pixels += 1;
        let worst = channel_worst(p, q, &mut sum);
        max = max.max(worst);
        if worst > threshold {
            differing += 1;
        }
    }
    let n = pixels.max(1) as f64;
    Ok(Difference {
        pixels,
        differing,
        share: differing as f64 / n,
        mean: sum as f64 / (3.0 * n),
        max,
    })
}

/// The diff image: the golden faded to grey, and each pixel that differs by
/// more than `threshold` in red (pixelmatch's picture).
pub fn diff_image(golden: &RgbaImage, render: &RgbaImage, threshold: u8) -> Result<RgbaImage, DiffError> {
    same_size(golden, render)?;
    let mut out = RgbaImage::new(golden.width(), golden.height());
    for ((p, q), o) in golden.pixels().zip(render.pixels()).zip(out.pixels_mut()) {
        let mut unused = 0;
        *o = if channel_worst(p, q, &mut unused) > threshold {
            Rgba([230, 20, 20, 255])
        } else {
            // luma, faded three quarters of the way to white
            let y = (299 * u32::from(p[0]) + 587 * u32::from(p[1]) + 114 * u32::from(p[2])) / 1000;
            let v = (191 + y / 4) as u8;
            Rgba([v, v, v, 255])
        };
    }
    Ok(out)
}

/// Where a render's diff image goes: beside it, `NAME.diff.png`.
pub fn diff_path(render: &Path) -> PathBuf {
    let stem = render
        .file_stem()
        .map_or_else(|| "render".into(), |s| s.to_string_lossy());
    render.with_file_name(format!("{stem}.diff.png"))
}

fn same_size(golden: &RgbaImage, render: &RgbaImage) -> Result<(), DiffError> {
    if golden.dimensions() != render.dimensions() {
        return Err(DiffError::Size {
            golden_w: golden.width(),
            golden_h: golden.height(),
            render_w: render.width(),
            render_h: render.height(),
        });
    }
    Ok(())
}

/// The largest channel difference of two pixels (red, green, blue), adding
/// the three to `sum`.
fn channel_worst(p: &Rgba<u8>, q: &Rgba<u8>, sum: &mut u64) -> u8 {
    let mut worst = 0;
    for c in 0..3 {
        let d = p[c].abs_diff(q[c]);
        *sum += u64::from(d);
        worst = worst.max(d);
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(w: u32, h: u32, v: u8) -> RgbaImage {
        RgbaImage::from_pixel(w, h, Rgba([v, v, v, 255]))
    }

    #[test]
    fn identical_images_have_no_difference() {
        let a = flat(8, 4, 100);
        let d = difference(&a, &a, 0).unwrap();
        assert_eq!((d.differing, d.mean, d.max, d.pixels), (0, 0.0, 0, 32));
        assert!(d.passes(&Tolerance::default()));
    }

    #[test]
    fn the_share_counts_pixels_over_the_threshold_only() {
        let a = flat(10, 10, 100);
        let mut b = a.clone();
        // one pixel 49 levels off (over 48), one 48 off (not over)
        b.put_pixel(0, 0, Rgba([149, 100, 100, 255]));
        b.put_pixel(1, 0, Rgba([100, 52, 100, 255]));
        let d = difference(&a, &b, 48).unwrap();
        assert_eq!(d.differing, 1);
        assert_eq!(d.share, 0.01);
        assert_eq!(d.max, 49);
        assert!((d.mean - 97.0 / 300.0).abs() < 1e-12);
        // 1 % is over the default 0.05 %
        assert!(!d.passes(&Tolerance::default()));
        // the region without the changed pixels has none
        let d = difference_where(&a, &b, 48, &|x, y| (x, y) != (0, 0)).unwrap();
        assert_eq!((d.pixels, d.differing), (99, 0));
        let loose = Tolerance {
            max_share: 0.01,
            ..Default::default()
        };
        assert!(d.passes(&loose));
    }

    #[test]
    fn a_size_mismatch_is_named() {
        let e = difference(&flat(4, 4, 0), &flat(4, 5, 0), 0).unwrap_err().to_string();
        assert!(e.contains("4x4") && e.contains("4x5"), "{e}");
    }

    #[test]
    fn the_diff_image_marks_the_differing_pixels_red() {
        let a = flat(3, 1, 0);
        let mut b = a.clone();
        b.put_pixel(2, 0, Rgba([255, 255, 255, 255]));
        let d = diff_image(&a, &b, 48).unwrap();
        assert_eq!(d.get_pixel(2, 0), &Rgba([230, 20, 20, 255]));
        assert_eq!(d.get_pixel(0, 0), &Rgba([191, 191, 191, 255]));
    }

    #[test]
    fn a_missing_golden_is_not_an_unreadable_one() {
        let dir = std::env::temp_dir().join(format!("gangway-diff-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let missing = dir.join("none.png");
        assert!(matches!(read_golden(&missing), Err(DiffError::MissingGolden(_))));
        let bad = dir.join("bad.png");
        std::fs::write(&bad, b"not a png").unwrap();
        assert!(matches!(read_golden(&bad), Err(DiffError::Unreadable { .. })));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_diff_sits_beside_the_render() {
        assert_eq!(diff_path(Path::new("out/shot.png")), PathBuf::from("out/shot.diff.png"));
    }
}
