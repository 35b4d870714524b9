//! Side-by-side runs of one scenario with several controller presets: each run's
//! outputs in `DIR/PRESET/`, and `DIR/compare.png` with the tip's residual
//! motion and the contact force of every preset on the same axes.

use crate::plot::{plot_panels, Panel};
use crate::runner::{run, RunError, RunOptions, Summary};
use crate::scenario::Scenario;
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// One preset's trace columns used by the plot: t, tip x, tip z, ship x, ship z, force.
type Columns = Vec<[f64; 6]>;

fn read_columns(trace: &Path) -> Result<Columns, RunError> {
    let err = |e: &dyn std::fmt::Display| RunError::Output {
        path: trace.display().to_string(),
        error: e.to_string(),
    };
    let mut reader = csv::Reader::from_path(trace).map_err(|e| err(&e))?;
    let headers = reader.headers().map_err(|e| err(&e))?.clone();
    let idx = |name: &str| {
        headers
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| err(&format!("no column {name}")))
    };
    let cols = [
        idx("t_s")?,
        idx("tip_x_m")?,
        idx("tip_z_m")?,
        idx("ship_x_m")?,
        idx("ship_z_m")?,
        idx("contact_force_n")?,
    ];
    let mut rows = Vec::new();
    for rec in reader.records() {
        let rec = rec.map_err(|e| err(&e))?;
        let mut r = [0.0; 6];
        for (k, c) in cols.iter().enumerate() {
            r[k] = rec.get(*c).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN);
        }
        rows.push(r);
    }
    Ok(rows)
}

/// Runs `scenario` once per preset into `opts.out_dir/PRESET` and plots them together.
pub fn compare(
    scenario: &Scenario,
    presets: &[String],
    opts: &RunOptions,
    interrupt: &AtomicBool,
) -> Result<Vec<Summary>, RunError> {
    let mut summaries = Vec::new();
    let mut traces = Vec::new();
    for p in presets {
        let mut o = opts.clone();
        o.out_dir = opts.out_dir.join(p);
        o.controller = Some(p.clone());
        summaries.push(run(scenario, &o, interrupt)?);
        traces.push((p.clone(), read_columns(&o.out_dir.join("trace.csv"))?));
    }
    let series = |k: usize, sub_first: bool| -> Vec<(String, Vec<(f64, f64)>)> {
        traces
            .iter()
            .map(|(name, rows)| {
                let first = rows.first().map_or(0.0, |r| r[k]);
                let pts = rows
                    .iter()
                    .map(|r| (r[0], if sub_first { (r[k] - first) * 1e3 } else { r[k] }))
                    .collect();
                (name.clone(), pts)
            })
            .collect()
    };
    let mut panels = vec![
        Panel {
            title: "tip motion in the world, x (mm from the start)".into(),
            series: series(1, true),
        },
        Panel {
            title: "tip motion in the world, z (mm from the start)".into(),
            series: series(2, true),
        },
    ];
    if summaries.iter().any(|s| s.contact_force_n.max > 0.0) {
        panels.push(Panel {
            title: "contact force (N)".into(),
            series: series(5, false),
        });
    }
    let path = opts.out_dir.join("compare.png");
    plot_panels(&path, &format!("{}: controller presets", scenario.name), &panels).map_err(|e| RunError::Output {
        path: path.display().to_string(),
        error: e,
    })?;
    Ok(summaries)
}
