//! PNG plots of a run's main signals (plotters, bitmap backend, a bundled font).

use plotters::prelude::*;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A plot could not be drawn or written.
#[derive(Debug, Error)]
#[error("{}: cannot draw the plot: {message}", path.display())]
pub struct PlotError {
    pub path: PathBuf,
    /// plotters' own message (its error types are generic over the backend).
    pub message: String,
}

/// DejaVu Sans (see assets/fonts/DejaVu-LICENSE.txt), so text renders on any machine.
static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// One panel: a title with its unit and named series of (t, value).
pub struct Panel {
    pub title: String,
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

/// Line colours, in order (matplotlib's first six).
const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Draws the panels stacked vertically into a PNG at `path`, against time.
pub fn plot_panels(path: &Path, title: &str, panels: &[Panel]) -> Result<(), PlotError> {
    plot_panels_with(path, title, "t (s)", panels)
}

/// [`plot_panels`] with another quantity along x.
pub fn plot_panels_with(path: &Path, title: &str, x_desc: &str, panels: &[Panel]) -> Result<(), PlotError> {
    register_font();
    let height = 40 + 260 * panels.len() as u32;
    let root = BitMapBackend::new(path, (1100, height)).into_drawing_area();
    draw_panels(&root, title, x_desc, panels).map_err(|e| PlotError {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    root.present().map_err(|e| PlotError {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// The panels as an SVG document (for a self-contained HTML report), each
/// panel `panel_height` pixels high.
pub fn svg_panels(title: &str, x_desc: &str, panels: &[Panel], panel_height: u32) -> Result<String, PlotError> {
    register_font();
    let mut svg = String::new();
    {
        let height = 40 + panel_height * panels.len() as u32;
        let root = SVGBackend::with_string(&mut svg, (1000, height)).into_drawing_area();
        let err = |message| PlotError {
            path: PathBuf::from("(svg)"),
            message,
        };
        draw_panels(&root, title, x_desc, panels).map_err(|e| err(e.to_string()))?;
        root.present().map_err(|e| err(e.to_string()))?;
    }
    Ok(svg)
}

/// Draws the panels stacked vertically on any plotters backend.
fn draw_panels<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    x_desc: &str,
    panels: &[Panel],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let areas = root.split_evenly((panels.len(), 1));
    let colours = COLOURS;
    for (area, panel) in areas.iter().zip(panels) {
        let pts = panel.series.iter().flat_map(|(_, s)| s.iter());
        let (mut t0, mut t1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for (t, y) in pts {
            t0 = t0.min(*t);
            t1 = t1.max(*t);
            y0 = y0.min(*y);
            y1 = y1.max(*y);
        }
        if t0 >= t1 {
            t1 = t0 + 1.0;
        }
        let (y0, y1) = y_axis(y0, y1);
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, y0..y1)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .label_style(("sans-serif", 12))
            .draw()?;
        for (k, (name, s)) in panel.series.iter().enumerate() {
            let c = colours[k % colours.len()];
            chart
                .draw_series(LineSeries::new(s.iter().copied(), c.stroke_width(2)))?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()?;
    }
    Ok(())
}

/// One point of a polar line: the angle (degrees), the radius, and a mark
/// drawn beside it ("" for none; "≥" for a value at the top of its grid,
/// "<" for one below its bottom).
pub type PolarPoint = (f64, f64, &'static str);

/// One chart of a polar figure: its title and its series, each (label,
/// points).
pub type PolarPanel = (String, Vec<(String, Vec<PolarPoint>)>);

/// The direction (degrees) for the rings' labels: midway between two spokes
/// (drawn every 30°), as far as can be from every point's angle, so that no
/// line runs through them.
fn label_direction(series: &[(String, Vec<PolarPoint>)]) -> f64 {
    let gap = |a: f64, b: f64| {
        let d = (a - b).rem_euclid(360.0);
        d.min(360.0 - d)
    };
    (0..12)
        .map(|i| 15.0 + 30.0 * i as f64)
        .max_by(|&a, &b| {
            let far = |x: f64| {
                series
                    .iter()
                    .flat_map(|(_, p)| p.iter().map(move |q| gap(x, q.0)))
                    .fold(360.0, f64::min)
            };
            far(a).total_cmp(&far(b)).then(b.total_cmp(&a))
        })
        .unwrap_or(15.0)
}

/// Polar charts of limits against direction, side by side on one scale:
/// the direction `top_deg` is drawn at the top and angles grow clockwise;
/// rings mark the radius every `ring_step`.
pub fn plot_polar(
    path: &Path,
    title: &str,
    radius_label: &str,
    top_deg: f64,
    ring_step: f64,
    panels: &[PolarPanel],
) -> Result<(), PlotError> {
    register_font();
    let err = |e: &dyn std::fmt::Display| PlotError {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    let (w, h) = (760u32, 720u32);
    let root = BitMapBackend::new(path, (w * panels.len().max(1) as u32, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root.titled(title, ("sans-serif", 20)).map_err(|e| err(&e))?;
    let r_max = panels
        .iter()
        .flat_map(|(_, s)| s.iter().flat_map(|(_, p)| p.iter().map(|(_, r, _)| *r)))
        .fold(ring_step, f64::max);
    let rings = (r_max / ring_step).ceil().max(1.0);
    for (area, (subtitle, series)) in root.split_evenly((1, panels.len().max(1))).iter().zip(panels) {
        let area = area.titled(subtitle, ("sans-serif", 16)).map_err(|e| err(&e))?;
        polar_panel(&area, w, h, radius_label, top_deg, ring_step, rings, series).map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}

/// One polar chart on `root`, a `w` × `h` area, with `rings` rings.
#[allow(clippy::too_many_arguments)]
fn polar_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    w: u32,
    h: u32,
    radius_label: &str,
    top_deg: f64,
    ring_step: f64,
    rings: f64,
    series: &[(String, Vec<PolarPoint>)],
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (cx, cy, r_px) = (w as f64 / 2.0 - 60.0, h as f64 / 2.0 - 30.0, 280.0);
    let scale = r_px / (rings * ring_step);
    let at = |deg: f64, r: f64| {
        let a = (deg - top_deg).to_radians();
        ((cx + r * scale * a.sin()) as i32, (cy - r * scale * a.cos()) as i32)
    };
    let grey = RGBColor(200, 200, 200);
    let labels_deg = label_direction(series);
    for k in 1..=rings as usize {
        let r = k as f64 * ring_step;
        let ring: Vec<(i32, i32)> = (0..=72).map(|i| at(i as f64 * 5.0, r)).collect();
        root.draw(&PathElement::new(ring, grey.stroke_width(1)))?;
        let (x, y) = at(labels_deg, r);
        root.draw(&Text::new(
            format!("{r} {radius_label}"),
            (x + 4, y + 2),
            ("sans-serif", 12),
        ))?;
    }
    for i in 0..12 {
        let deg = i as f64 * 30.0;
        root.draw(&PathElement::new(
            vec![at(deg, 0.0), at(deg, rings * ring_step)],
            grey.stroke_width(1),
        ))?;
        let (x, y) = at(deg, rings * ring_step * 1.08);
        root.draw(&Text::new(format!("{deg:.0}°"), (x - 12, y - 6), ("sans-serif", 12)))?;
    }
    for (k, (label, pts)) in series.iter().enumerate() {
        let c = COLOURS[k % COLOURS.len()];
        let mut sorted = pts.clone();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        let line: Vec<(i32, i32)> = sorted.iter().map(|(d, r, _)| at(*d, *r)).collect();
        // the first lines drawn widest, so that a line another one covers
        // (two periods with the same limits) still shows beside it
        let width = 3 + 3 * (series.len() - 1 - k) as u32;
        root.draw(&PathElement::new(line.clone(), c.stroke_width(width)))?;
        for (p, (_, _, mark)) in line.into_iter().zip(&sorted) {
            root.draw(&Circle::new(p, 4, c.filled()))?;
            if !mark.is_empty() {
                root.draw(&Text::new(
                    mark.to_string(),
                    (p.0 + 6, p.1 - 16),
                    ("sans-serif", 16).into_font().color(&c),
                ))?;
            }
        }
        let ly = 40 + 22 * k as i32;
        root.draw(&PathElement::new(
            vec![(w as i32 - 140, ly), (w as i32 - 116, ly)],
            c.stroke_width(3),
        ))?;
        root.draw(&Text::new(label.clone(), (w as i32 - 110, ly - 7), ("sans-serif", 14)))?;
    }
    if series.iter().any(|(_, p)| p.iter().any(|q| !q.2.is_empty())) {
        let ly = 40 + 22 * series.len() as i32;
        for (k, note) in ["≥: at least (the top", "of the grid), <: below", "the lowest"]
            .iter()
            .enumerate()
        {
            root.draw(&Text::new(
                note.to_string(),
                (w as i32 - 140, ly + 16 * k as i32),
                ("sans-serif", 12),
            ))?;
        }
    }
    Ok(())
}

/// The y axis for data spanning [lo, hi]: 8 % of the span either side; a flat
/// series (an all-zero contact force) gets ±10 % of its value, at least ±1,
/// so its ticks read apart instead of all "0.0"; no data gives [−1, 1].
pub(crate) fn y_axis(lo: f64, hi: f64) -> (f64, f64) {
    if lo > hi || !lo.is_finite() || !hi.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-9 * hi.abs().max(lo.abs()).max(1.0) {
        let c = 0.5 * (lo + hi);
        let half = (0.1 * c.abs()).max(1.0);
        return (c - half, c + half);
    }
    (lo - 0.08 * span, hi + 0.08 * span)
}

#[cfg(test)]
mod axis_tests {
    use super::{label_direction, y_axis};

    #[test]
    fn the_rings_labels_keep_clear_of_every_line() {
        // the standard sweep's headings, about head seas at the top
        let pts = |d: &[f64]| d.iter().map(|&h| (h, 2.0, "")).collect::<Vec<_>>();
        let series = vec![("Tp 8 s".to_string(), pts(&[150.0, 180.0, 210.0]))];
        let at = label_direction(&series);
        for h in [150.0, 180.0, 210.0] {
            let d = (at - h).rem_euclid(360.0);
            assert!(d.min(360.0 - d) >= 90.0, "labels at {at}° run into the line at {h}°");
        }
        // and midway between two spokes (every 30°)
        assert_eq!(at % 30.0, 15.0, "{at}");
    }

    #[test]
    fn a_flat_series_gets_an_axis_that_reads() {
        assert_eq!(y_axis(0.0, 0.0), (-1.0, 1.0));
        assert_eq!(y_axis(4000.0, 4000.0), (3600.0, 4400.0));
        assert_eq!(y_axis(f64::MAX, f64::MIN), (-1.0, 1.0), "no data");
        let (a, b) = y_axis(0.0, 10.0);
        assert!((a + 0.8).abs() < 1e-12 && (b - 10.8).abs() < 1e-12);
    }
}
