//! The live plots: a scrolling window of the last 30 s of the simulation.

use crate::output::trace::plots::LIVE_PLOTS;
use crate::output::trace::Series;
use crate::plant::sim::Sample;
use egui_plot::{HLine, Legend, Line, Plot, PlotPoints};
use std::collections::VecDeque;

/// Recent samples for the plots (the simulation thread sends them at 50 Hz of
/// simulated time).
#[derive(Debug, Clone, Default)]
pub struct History {
    samples: VecDeque<Sample>,
}

impl History {
    /// Seconds of history kept.
    pub const WINDOW_S: f64 = 30.0;

    pub fn push(&mut self, s: Sample) {
        if self.samples.back().is_some_and(|b| s.t_s < b.t_s) {
            self.samples.clear(); // a reset: time went back
        }
        self.samples.push_back(s);
        while self.samples.front().is_some_and(|f| f.t_s < s.t_s - Self::WINDOW_S) {
            self.samples.pop_front();
        }
    }
    pub fn len(&self) -> usize {
        self.samples.len()
    }
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }
    pub fn clear(&mut self) {
        self.samples.clear();
    }
    /// At most this many points per plotted line (tessellating thousands of
    /// points per frame costs more than the 3-D view on a software renderer).
    const MAX_POINTS: usize = 300;

    /// One schema series as a plot line, thinned to `MAX_POINTS`.
    fn line(&self, series: &Series) -> Line<'static> {
        let stride = self.samples.len().div_ceil(Self::MAX_POINTS).max(1);
        let pts: PlotPoints = series
            .points(self.samples.iter().step_by(stride))
            .into_iter()
            .map(|(t, v)| [t, v])
            .collect();
        Line::new(series.label.to_string(), pts)
    }
}

/// The live plots side by side (the schema's [`LIVE_PLOTS`]); the force plot
/// also shows the ±10 % band about F_d.
pub fn draw(ui: &mut egui::Ui, h: &History, force_target_n: f64) {
    let w = (ui.available_width() / LIVE_PLOTS.len() as f32 - 8.0).max(100.0);
    let height = ui.available_height() - 4.0;
    ui.horizontal(|ui| {
        for spec in &LIVE_PLOTS {
            let mut plot = Plot::new(spec.title.to_string())
                .width(w)
                .height(height)
                .legend(Legend::default())
                .allow_drag(false)
                .allow_zoom(false)
                .allow_scroll(false);
            plot = match spec.title {
                "force" => plot.include_y(0.0),
                "valves" => plot.include_y(-1.0).include_y(1.0),
                _ => plot,
            };
            plot.show(ui, |p| {
                for series in spec.series {
                    p.line(h.line(series));
                }
                if spec.title == "force" {
                    p.hline(HLine::new("F_d +10 %", force_target_n * 1.1));
                    p.hline(HLine::new("F_d −10 %", force_target_n * 0.9));
                }
            });
        }
    });
}
