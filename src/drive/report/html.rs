//! The report as one HTML document: inline CSS, the plots as inline SVG, no
//! script and no external resource (it opens from a USB stick or an email).

use super::{ReportData, ReportSample};
use crate::output::plot::{svg_panels, Panel, PlotError};
use std::fmt::Write;

/// Escapes text for HTML.
pub fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em auto;max-width:1040px;color:#222}\
h1{font-size:1.6em}h2{font-size:1.25em;margin-top:1.6em;border-bottom:1px solid #ccc}\
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;vertical-align:top}\
th{background:#f2f2f2}.pass{color:#1a7f37;font-weight:bold}.fail{color:#c62828;font-weight:bold}\
.state-normal{background:#e8f5e9}.state-prealarm{background:#fff8e1}.state-alarm,.state-lift_off,.state-estop{background:#ffebee}\
.timeline td:first-child{text-align:right;font-variant-numeric:tabular-nums}.plot svg{max-width:100%;height:auto}";

fn series(samples: &[ReportSample], f: impl Fn(&ReportSample) -> Option<f64>) -> Vec<(f64, f64)> {
    samples.iter().filter_map(|s| f(s).map(|v| (s.t_s, v))).collect()
}

fn plots(d: &ReportData) -> Result<Vec<(String, String)>, PlotError> {
    let s = &d.samples;
    let band = d.force_band_fraction;
    let mut out = Vec::new();
    let excursion: Vec<(String, Vec<(f64, f64)>)> = ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(k, n)| {
            (
                format!("tip − target, {n} (mm)"),
                series(s, |p| p.excursion_mm.map(|e| e[k])),
            )
        })
        .collect();
    if excursion.iter().any(|(_, v)| !v.is_empty()) {
        out.push((
            "How far the tip strayed from its target (AMC and bumper mode), mm".to_string(),
            svg_panels(
                "Tip excursion from target",
                "t (s)",
                &[Panel {
                    title: "tip − target in the world (mm)".into(),
                    series: excursion,
                }],
                300,
            )?,
        ));
    }
    out.push((
        format!(
            "Contact force (the highest in each 0.1 s) against F_d ± {:.0} % (the band {} judges)",
            band * 100.0,
            if d.exercise_title.is_some() {
                "the exercise"
            } else {
                "an exercise by default"
            }
        ),
        svg_panels(
            "Contact force",
            "t (s)",
            &[Panel {
                title: "bumper force (N)".into(),
                series: vec![
                    ("force (N)".into(), series(s, |p| Some(p.force_n))),
                    ("F_d".into(), series(s, |p| Some(p.force_target_n))),
                    (
                        "F_d + band".into(),
                        series(s, |p| Some(p.force_target_n * (1.0 + band))),
                    ),
                    (
                        "F_d − band".into(),
                        series(s, |p| Some(p.force_target_n * (1.0 - band))),
                    ),
                ],
            }],
            300,
        )?,
    ));
    out.push((
        "Stroke used from mid-range (1: at an end stop) and the valve signals".to_string(),
        svg_panels(
            "Stroke usage and valves",
            "t (s)",
            &[
                Panel {
                    title: "stroke usage (0 mid-range, 1 end stop)".into(),
                    series: vec![
                        ("luff".into(), series(s, |p| Some(p.usage[0]))),
                        ("telescope".into(), series(s, |p| Some(p.usage[1]))),
                    ],
                },
                Panel {
                    title: "valve signals (−1 … 1)".into(),
                    series: ["slew", "luff", "telescope"]
                        .iter()
                        .enumerate()
                        .map(|(k, n)| (n.to_string(), series(s, |p| Some(p.valves[k]))))
                        .collect(),
                },
            ],
            260,
        )?,
    ));
    Ok(out)
}

/// The time spent in each safety state, s.
fn state_times(samples: &[ReportSample]) -> Vec<(String, f64)> {
    let mut out: Vec<(String, f64)> = Vec::new();
    for w in samples.windows(2) {
        let name = w[0].state.name().to_string();
        let dt = w[1].t_s - w[0].t_s;
        match out.iter_mut().find(|(n, _)| *n == name) {
            Some((_, t)) => *t += dt,
            None => out.push((name, dt)),
        }
    }
    out
}

pub fn render(d: &ReportData) -> Result<String, PlotError> {
    let mut h = String::with_capacity(256 * 1024);
    let title = d.exercise_title.clone().unwrap_or_else(|| d.scenario.clone());
    let _ = write!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>Debrief: {}</title><style>{STYLE}</style></head><body>\n",
        esc(&title)
    );
    let _ = write!(h, "<h1>Debrief: {}</h1>\n<p>{}</p>\n", esc(&title), esc(&d.description));
    // the score
    if let Some(s) = &d.score {
        let (class, verdict) = if s.pass { ("pass", "PASS") } else { ("fail", "FAIL") };
        let _ = write!(
            h,
            "<h2>Score</h2>\n<p><span class=\"{class}\">{verdict}</span>: {:.1} of {:.0} (pass mark {:.0})</p>\n",
            s.total, s.max, s.pass_score
        );
        if !s.failing.is_empty() {
            h.push_str("<ul>");
            for f in &s.failing {
                let _ = write!(h, "<li class=\"fail\">{}</li>", esc(f));
            }
            h.push_str("</ul>\n");
        }
        h.push_str("<table><tr><th>rule</th><th>value</th><th>points</th><th>why</th></tr>\n");
        for r in &s.rules {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{:.1} / {:.0}{}</td><td>{}</td></tr>",
                esc(&crate::drive::exercise::score::name(r.metric)),
                r.value.map_or("—".into(), |v| format!("{v:.2} {}", r.unit)),
                r.points,
                r.max_points,
                if r.failed {
                    " <span class=\"fail\">over the limit</span>"
                } else {
                    ""
                },
                esc(&r.reason)
            );
        }
        h.push_str("</table>\n<table><tr><th>objective</th><th>met at</th></tr>\n");
        for o in &s.objectives {
            let _ = writeln!(
                h,
                "<tr><td>{}</td><td>{}</td></tr>",
                esc(&o.text),
                o.met_at_s.map_or("not met".into(), |t| format!("{t:.1} s"))
            );
        }
        h.push_str("</table>\n");
        for u in &s.unsafe_actions {
            let _ = writeln!(h, "<p class=\"fail\">{:.1} s: {}</p>", u.t_s, esc(&u.what));
        }
    }
    // the conditions
    h.push_str("<h2>Conditions</h2>\n<table>\n");
    let faults = if d.faults.is_empty() {
        "none".to_string()
    } else {
        d.faults
            .iter()
            .map(|(t, f)| format!("{f} at {t:.1} s"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let person = |p: &Option<crate::drive::records::Person>| {
        p.as_ref()
            .map_or("not named".to_string(), |p| format!("{} ({})", p.display_name, p.id))
    };
    for (k, v) in [
        ("trainee", person(&d.trainee)),
        ("instructor", person(&d.instructor)),
        ("scenario", d.scenario.clone()),
        ("sea", d.sea.clone()),
        ("controller preset", d.preset.clone()),
        ("faults", faults),
        ("duration", format!("{:.1} s", d.duration_s)),
        ("recording", d.file.clone()),
        ("recorded by", format!("gangway-sim {}", d.build)),
    ] {
        let _ = writeln!(h, "<tr><th>{k}</th><td>{}</td></tr>", esc(&v));
    }
    h.push_str("</table>\n<table><tr><th>safety state</th><th>time in state</th></tr>\n");
    for (state, t) in state_times(&d.samples) {
        let _ = writeln!(h, "<tr class=\"state-{state}\"><td>{state}</td><td>{t:.1} s</td></tr>");
    }
    h.push_str("</table>\n");
    // the instructor's notes
    if !d.notes.is_empty() {
        h.push_str("<h2>Instructor's notes</h2>\n<table>\n");
        for (t, n) in &d.notes {
            let _ = writeln!(h, "<tr><td>{t:.1} s</td><td>{}</td></tr>", esc(n));
        }
        h.push_str("</table>\n");
    }
    // the plots
    h.push_str("<h2>Plots</h2>\n");
    for (caption, svg) in plots(d)? {
        let svg = svg.trim_start_matches(|c| c != '<');
        let svg = svg
            .strip_prefix("<?xml")
            .map_or(svg, |rest| rest.split_once("?>").map_or(rest, |(_, r)| r));
        let _ = writeln!(
            h,
            "<figure class=\"plot\">{svg}<figcaption>{}</figcaption></figure>",
            esc(&caption)
        );
    }
    // the timeline
    h.push_str("<h2>Timeline</h2>\n<table class=\"timeline\"><tr><th>t (s)</th><th>what</th><th></th></tr>\n");
    for e in &d.timeline {
        let _ = writeln!(
            h,
            "<tr><td>{:.2}</td><td>{}</td><td>{}</td></tr>",
            e.t_s,
            e.kind,
            esc(&e.text)
        );
    }
    h.push_str("</table>\n");
    if d.log_dropped > 0 {
        let _ = writeln!(
            h,
            "<p>The safety log dropped its {} oldest entries (its cap).</p>",
            d.log_dropped
        );
    }
    h.push_str("</body></html>\n");
    Ok(h)
}
