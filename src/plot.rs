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
static FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");

/// One panel: a title with its unit and named series of (t, value).
pub struct Panel {
    pub title: String,
    pub series: Vec<(String, Vec<(f64, f64)>)>,
}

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
    let err = |e: &dyn std::fmt::Display| PlotError {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(|e| err(&e))?;
    let areas = root.split_evenly((panels.len(), 1));
    let colours = [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
        RGBColor(255, 127, 14),
        RGBColor(148, 103, 189),
        RGBColor(23, 190, 207),
    ];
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
        let pad = ((y1 - y0) * 0.08).max(1e-9);
        let (y0, y1) = if y0 > y1 { (-1.0, 1.0) } else { (y0 - pad, y1 + pad) };
        let mut chart = ChartBuilder::on(area)
            .caption(&panel.title, ("sans-serif", 16))
            .margin(8)
            .x_label_area_size(28)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, y0..y1)
            .map_err(|e| err(&e))?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(|e| err(&e))?;
        for (k, (name, s)) in panel.series.iter().enumerate() {
            let c = colours[k % colours.len()];
            chart
                .draw_series(LineSeries::new(s.iter().copied(), c.stroke_width(2)))
                .map_err(|e| err(&e))?
                .label(name.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
