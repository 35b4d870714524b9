//! The operability report of a finished sweep: one CSV row per case, the
//! limiting Hs per heading and Tp (JSON), and a chart of the limit.

use super::case::CaseResult;
use super::spec::SweepSpec;
use super::SweepError;
use crate::plot::plot_polar;
use serde::Serialize;
use std::path::Path;

/// The workable limit at one heading and peak period.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Limit {
    pub heading_deg: f64,
    pub tp_s: f64,
    /// The largest Hs of the grid at which this and every lower Hs is workable
    /// with every seed (`null`: not even the lowest).
    pub limiting_hs_m: Option<f64>,
    /// What failed first above the limit (empty when every Hs is workable).
    pub limited_by: String,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
struct Report<'a> {
    sweep: &'a str,
    fingerprint: String,
    mode: super::SweepMode,
    cases: usize,
    workable: usize,
    limits: Vec<Limit>,
}

/// The limits from the results (in case order).
pub fn limits(spec: &SweepSpec, results: &[CaseResult]) -> Vec<Limit> {
    let mut hs: Vec<f64> = spec.hs_m.clone();
    hs.sort_by(f64::total_cmp);
    let mut out = Vec::new();
    for &heading_deg in &spec.heading_deg {
        for &tp_s in &spec.tp_s {
            let at = |h: f64| {
                results
                    .iter()
                    .filter(move |r| r.case.hs_m == h && r.case.tp_s == tp_s && r.case.heading_deg == heading_deg)
            };
            let mut limit = None;
            let mut limited_by = String::new();
            for &h in &hs {
                if let Some(bad) = at(h).find(|r| !r.workable) {
                    limited_by = format!("Hs {h} m, seed {}: {}", bad.case.seed, bad.failing);
                    break;
                }
                limit = Some(h);
            }
            out.push(Limit {
                heading_deg,
                tp_s,
                limiting_hs_m: limit,
                limited_by,
            });
        }
    }
    out
}

fn csv_text(results: &[CaseResult]) -> String {
    let mut t = String::from(
        "case,hs_m,tp_s,heading_deg,seed,status,tip_excursion_m,force_band_fraction,stroke_usage,alarms,unconverged_steps,workable,failing\n",
    );
    let quote = |s: &str| {
        if s.contains([',', '"', '\n']) {
            format!("\"{}\"", s.replace('"', "\"\""))
        } else {
            s.to_string()
        }
    };
    for r in results {
        let c = &r.case;
        t.push_str(&format!(
            "{},{},{},{},{},{},{:.6e},{:.6e},{:.6e},{},{},{},{}\n",
            c.index,
            c.hs_m,
            c.tp_s,
            c.heading_deg,
            c.seed,
            quote(&r.status),
            r.tip_excursion_m,
            r.force_band_fraction,
            r.stroke_usage,
            r.alarms.join("+"),
            r.unconverged_steps,
            if r.workable { "yes" } else { "no" },
            r.failing
        ));
    }
    t
}

/// Writes `operability.csv`, `operability.json` and `operability.png` into `dir`.
pub fn write(dir: &Path, spec: &SweepSpec, results: &[CaseResult]) -> Result<(), SweepError> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| SweepError::Io { path: p, source }
    };
    let csv = dir.join("operability.csv");
    std::fs::write(&csv, csv_text(results)).map_err(io(&csv))?;
    let limits = limits(spec, results);
    let report = Report {
        sweep: &spec.name,
        fingerprint: spec.fingerprint(),
        mode: spec.mode,
        cases: results.len(),
        workable: results.iter().filter(|r| r.workable).count(),
        limits: limits.clone(),
    };
    let json = dir.join("operability.json");
    std::fs::write(&json, serde_json::to_string_pretty(&report).unwrap_or_default()).map_err(io(&json))?;
    // one line per Tp (radius 0 where not even the lowest Hs works)
    let series: Vec<(String, Vec<(f64, f64)>)> = spec
        .tp_s
        .iter()
        .map(|tp| {
            let pts = limits
                .iter()
                .filter(|l| l.tp_s == *tp)
                .map(|l| (l.heading_deg, l.limiting_hs_m.unwrap_or(0.0)))
                .collect();
            (format!("Tp {tp} s"), pts)
        })
        .collect();
    // heading on the compass (head seas, 180°, at the top), limiting Hs as the radius
    let step = if spec.hs_m.iter().fold(0.0f64, |a, b| a.max(*b)) > 4.0 {
        1.0
    } else {
        0.5
    };
    plot_polar(
        &dir.join("operability.png"),
        &format!(
            "{}: limiting Hs by wave heading ({:?}; 180° = head seas)",
            spec.name, spec.mode
        ),
        "m",
        180.0,
        step,
        &series,
    )?;
    Ok(())
}
