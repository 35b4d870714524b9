//! The live plots: a scrolling window of the last 30 s of the simulation.

use crate::sim::Sample;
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

    fn line(&self, name: &str, f: impl Fn(&Sample) -> f64) -> Line<'static> {
        let stride = self.samples.len().div_ceil(Self::MAX_POINTS).max(1);
        let pts: PlotPoints = self.samples.iter().step_by(stride).map(|s| [s.t_s, f(s)]).collect();
        Line::new(name.to_string(), pts)
    }
}

pub fn draw(ui: &mut egui::Ui, h: &History, force_target_n: f64) {
    let w = (ui.available_width() / 4.0 - 8.0).max(100.0);
    let height = ui.available_height() - 4.0;
    let plot = |id: &str| {
        Plot::new(id.to_string())
            .width(w)
            .height(height)
            .legend(Legend::default())
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
    };
    ui.horizontal(|ui| {
        plot("tip").show(ui, |p| {
            p.line(h.line("tip x m", |s| s.tip_in_world.x - 9.3));
            p.line(h.line("tip z m", |s| s.tip_in_world.z - 1.82));
            p.line(h.line("ship x m", |s| s.ship[0]));
            p.line(h.line("ship z m", |s| s.ship[2]));
        });
        plot("force").include_y(0.0).show(ui, |p| {
            p.line(h.line("contact N", |s| s.contact_force_n));
            p.hline(HLine::new("F_d +10 %", force_target_n * 1.1));
            p.hline(HLine::new("F_d −10 %", force_target_n * 0.9));
        });
        plot("pressures").show(ui, |p| {
            p.line(h.line("luff A bar", |s| s.p_luff_a_pa / 1e5));
            p.line(h.line("luff B bar", |s| s.p_luff_b_pa / 1e5));
            p.line(h.line("tele A bar", |s| s.p_tele_a_pa / 1e5));
            p.line(h.line("tele B bar", |s| s.p_tele_b_pa / 1e5));
        });
        plot("valves").include_y(-1.0).include_y(1.0).show(ui, |p| {
            p.line(h.line("u slew", |s| s.u[0]));
            p.line(h.line("u luff", |s| s.u[1]));
            p.line(h.line("u tele", |s| s.u[2]));
        });
    });
}
