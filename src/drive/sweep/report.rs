//! The operability report of a finished sweep: one CSV row per case, the
//! limiting Hs per heading and Tp (JSON), and a chart of the limit.

use super::case::{CaseResult, Question};
use super::spec::SweepSpec;
use super::SweepError;
use crate::output::plot::{plot_polar, PolarPanel};
use crate::plant::safety::Limits;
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
    /// Where the limit sits on the grid: `within` it, `at_least` (every Hs of
    /// the grid workable: the limit is the top or above), or `below` (not
    /// even the lowest Hs workable).
    pub bound: Bound,
    /// The limit as it reads: "2.0 m", "≥ 3.0 m" or "< 1.0 m".
    pub limit: String,
    /// What failed first above the limit (empty when every Hs is workable).
    pub limited_by: String,
    /// Every seed's verdict at the first Hs that fails, so that one seed's
    /// failure (a contact loss in one realisation of the sea) is seen beside
    /// the seeds that passed (empty when every Hs is workable).
    pub seeds_above: Vec<SeedVerdict>,
    /// Whether every seed's line passes up to its first failure and fails
    /// above it, as a search assumes: known from a full grid, `null` from a
    /// search (which does not run the cases that would tell).
    pub monotone: Option<bool>,
}

/// Where a limit sits on the sweep's grid of Hs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Bound {
    Within,
    AtLeast,
    Below,
}

/// One seed's case at one Hs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeedVerdict {
    pub hs_m: f64,
    pub seed: u64,
    pub workable: bool,
    pub failing: String,
    pub force_deviation_fraction: f64,
    pub tip_excursion_m: f64,
    /// Conditions at alarm level after the settling time (`contact_lost`
    /// among them when the bumper left the platform).
    pub alarms: Vec<String>,
    /// The light this question reads: time red and share yellow.
    pub light: super::light::LightFigures,
}

/// The answer to one of a sweep's two questions.
#[derive(Debug, Clone, PartialEq, Serialize)]
struct Answer {
    /// The question, as it reads.
    asks: String,
    /// Cases workable for this question.
    workable: usize,
    limits: Vec<Limit>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
struct Report<'a> {
    sweep: &'a str,
    fingerprint: String,
    mode: super::SweepMode,
    /// How the limits were found, as it reads.
    method: &'static str,
    /// The cases run (a search runs some of the grid's).
    cases: usize,
    cases_in_grid: usize,
    /// The parameter file's in-service sea limit, Hs in m (null: not known
    /// to the folder, one written by an older build).
    in_service_hs_m: Option<Limits>,
    /// Where this machine, as configured, lets people cross: every
    /// criterion, the in-service sea limit's condition and its light included.
    machine: Answer,
    /// What the compensation can do: the same criteria with the in-service
    /// sea limit set aside.
    compensation: Answer,
}

/// The two questions as the report and the chart word them.
fn asks(q: Question, sea: Option<Limits>) -> String {
    let sea = sea.map_or("the parameter file's".to_string(), |l| {
        format!("prealarm Hs {:.1} m, alarm {:.1} m", l.prealarm, l.alarm)
    });
    match q {
        Question::Machine => format!(
            "where this machine, as configured, lets people cross: every criterion, with the in-service sea limit ({sea}) and the light it sets"
        ),
        Question::Compensation => format!(
            "what the compensation can do: the same criteria with the in-service sea limit ({sea}) set aside"
        ),
    }
}

/// The limits from the results (in case order), for one question.
pub fn limits(spec: &SweepSpec, results: &[CaseResult], q: Question) -> Vec<Limit> {
    let mut hs: Vec<f64> = spec.hs_m.clone();
    hs.sort_by(f64::total_cmp);
    let by_index: std::collections::BTreeMap<usize, &CaseResult> = results.iter().map(|r| (r.case.index, r)).collect();
    let groups = super::search::groups(spec);
    let mut out = Vec::new();
    for &heading_deg in &spec.heading_deg {
        for &tp_s in &spec.tp_s {
            let monotone = match spec.search {
                super::Search::Limits => None,
                super::Search::Grid => groups
                    .iter()
                    .find(|g| g.heading_deg == heading_deg && g.tp_s == tp_s)
                    .and_then(|g| super::search::monotone(g, &by_index, q)),
            };
            let at = |h: f64| {
                results
                    .iter()
                    .filter(move |r| r.case.hs_m == h && r.case.tp_s == tp_s && r.case.heading_deg == heading_deg)
            };
            let mut limit = None;
            let mut limited_by = String::new();
            let mut seeds_above = Vec::new();
            for &h in &hs {
                if let Some(bad) = at(h).find(|r| !r.verdict(q).0) {
                    limited_by = format!("Hs {h} m, seed {}: {}", bad.case.seed, bad.verdict(q).1);
                    seeds_above = at(h)
                        .map(|r| SeedVerdict {
                            hs_m: h,
                            seed: r.case.seed,
                            workable: r.verdict(q).0,
                            failing: r.verdict(q).1.to_string(),
                            force_deviation_fraction: r.force_deviation_fraction,
                            tip_excursion_m: r.tip_excursion_m,
                            alarms: r.alarms_for(q).cloned().collect(),
                            light: r.light_for(q),
                        })
                        .collect();
                    break;
                }
                limit = Some(h);
            }
            let (bound, text) = match (limit, hs.first(), hs.last()) {
                (None, Some(lo), _) => (Bound::Below, format!("< {lo:.1} m")),
                (Some(l), _, Some(hi)) if l == *hi => (Bound::AtLeast, format!("≥ {l:.1} m")),
                (Some(l), _, _) => (Bound::Within, format!("{l:.1} m")),
                (None, None, _) => (Bound::Below, "no Hs in the grid".into()),
            };
            out.push(Limit {
                heading_deg,
                tp_s,
                limiting_hs_m: limit,
                bound,
                limit: text,
                limited_by,
                seeds_above,
                monotone,
            });
        }
    }
    out
}

fn csv_text(results: &[CaseResult]) -> String {
    let mut t = String::from(
        "case,hs_m,tp_s,heading_deg,seed,status,tip_excursion_m,force_deviation_fraction,stroke_usage,alarms,prealarms,\
         red_light_s,prealarm_fraction,red_light_without_sea_limit_s,prealarm_fraction_without_sea_limit,\
         unconverged_steps,workable,failing,compensation_workable,compensation_failing,stopped_at_s,stopped_by\n",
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
            "{},{},{},{},{},{},{:.6e},{:.6e},{:.6e},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{},{},{},{},{},{},{}\n",
            c.index,
            c.hs_m,
            c.tp_s,
            c.heading_deg,
            c.seed,
            quote(&r.status.to_string()),
            r.tip_excursion_m,
            r.force_deviation_fraction,
            r.stroke_usage,
            r.alarms.join("+"),
            r.prealarms.join("+"),
            r.light.red_s,
            r.light.prealarm_fraction,
            r.light_without_sea_limit.red_s,
            r.light_without_sea_limit.prealarm_fraction,
            r.unconverged_steps,
            yes_no(r.workable),
            r.failing,
            yes_no(r.compensation_workable),
            r.compensation_failing,
            r.stopped_at_s.map_or(String::new(), |t| t.to_string()),
            r.stopped_by
        ));
    }
    t
}

fn yes_no(b: bool) -> &'static str {
    if b {
        "yes"
    } else {
        "no"
    }
}

/// Writes `operability.csv`, `operability.json` and `operability.png` into
/// `dir`; `in_service_hs_m` is the parameter file's sea limit, to name it.
pub fn write(
    dir: &Path,
    spec: &SweepSpec,
    results: &[CaseResult],
    in_service_hs_m: Option<Limits>,
) -> Result<(), SweepError> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| SweepError::Io { path: p, source }
    };
    let csv = dir.join("operability.csv");
    std::fs::write(&csv, csv_text(results)).map_err(io(&csv))?;
    let answer = |q: Question| Answer {
        asks: asks(q, in_service_hs_m),
        workable: results.iter().filter(|r| r.verdict(q).0).count(),
        limits: limits(spec, results, q),
    };
    let report = Report {
        sweep: &spec.name,
        fingerprint: spec.fingerprint(),
        mode: spec.mode,
        method: match spec.search {
            super::Search::Grid => "every case of the grid",
            super::Search::Limits => {
                "search along Hs per seed, heading and Tp (bisection), assuming that a case that passes at some Hs passes at every lower Hs of its seed, heading and Tp; `sweep --grid` checks it"
            }
        },
        cases: results.len(),
        cases_in_grid: spec.cases().len(),
        in_service_hs_m,
        machine: answer(Question::Machine),
        compensation: answer(Question::Compensation),
    };
    let json = dir.join("operability.json");
    std::fs::write(&json, crate::output::trace::to_json_pretty(&report).unwrap_or_default()).map_err(io(&json))?;
    // one line per Tp (radius 0 where not even the lowest Hs works), a
    // limit at the top of the grid marked "≥" and one below it "<"
    let series = |limits: &[Limit]| -> Vec<(String, Vec<crate::output::plot::PolarPoint>)> {
        spec.tp_s
            .iter()
            .map(|tp| {
                let pts = limits
                    .iter()
                    .filter(|l| l.tp_s == *tp)
                    .map(|l| {
                        let mark = match l.bound {
                            Bound::Within => "",
                            Bound::AtLeast => "≥",
                            Bound::Below => "<",
                        };
                        (l.heading_deg, l.limiting_hs_m.unwrap_or(0.0), mark)
                    })
                    .collect();
                (format!("Tp {tp} s"), pts)
            })
            .collect()
    };
    let sea = in_service_hs_m.map_or(String::new(), |l| format!(" (Hs {:.1} m prealarm)", l.prealarm));
    let panels: [PolarPanel; 2] = [
        (
            format!("the machine as configured: the in-service sea limit{sea} applied"),
            series(&report.machine.limits),
        ),
        (
            format!("the compensation alone: the in-service sea limit{sea} set aside"),
            series(&report.compensation.limits),
        ),
    ];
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
        &panels,
    )?;
    Ok(())
}
