//! Side-by-side runs of one scenario with several controller presets: each run's
//! outputs in `DIR/PRESET/`, and `DIR/compare.png` with the tip's residual
//! motion and the contact force of every preset on the same axes (from the
//! samples in memory, not re-read from the CSV).

use crate::drive::runner::{run_with, RunError, RunOptions, Summary};
use crate::drive::scenario::Scenario;
use crate::output::plot::{plot_panels, Panel};
use crate::output::trace::plots::COMPARE_PLOTS;
use crate::output::trace::{Series, Thinned, PLOT_POINTS};
use crate::plant::sim::Sample;
use std::sync::atomic::AtomicBool;

/// Runs `scenario` once per preset into `opts.out_dir/PRESET` and plots them together.
pub fn compare(
    scenario: &Scenario,
    presets: &[String],
    opts: &RunOptions,
    interrupt: &AtomicBool,
) -> Result<Vec<Summary>, RunError> {
    let mut summaries = Vec::new();
    let mut runs: Vec<(String, Vec<Sample>)> = Vec::new();
    for p in presets {
        let mut o = opts.clone();
        o.out_dir = opts.out_dir.join(p);
        o.controller = Some(p.clone());
        let mut rows = Thinned::new(PLOT_POINTS);
        summaries.push(run_with(scenario, &o, interrupt, &mut |s| rows.push(*s), &mut [])?);
        runs.push((p.clone(), rows.samples()));
    }
    let any_contact = summaries
        .iter()
        .any(|s| s.extreme("contact_force_n").is_some_and(|r| r.max > 0.0));
    let panels: Vec<Panel> = COMPARE_PLOTS
        .iter()
        .filter(|(_, column, _)| *column != "contact_force_n" || any_contact)
        .map(|(title, column, scale)| Panel {
            title: title.to_string(),
            series: runs
                .iter()
                .map(|(name, rows)| (name.clone(), Series::new("", column, *scale).points(rows.iter())))
                .collect(),
        })
        .collect();
    let path = opts.out_dir.join("compare.png");
    plot_panels(&path, &format!("{}: controller presets", scenario.name), &panels)?;
    Ok(summaries)
}
