//! A suite's results as one HTML page: per shot, the golden, the render and
//! the diff side by side, with the figures judged. The page and its images
//! sit in one folder (the golden is copied beside the render), so a CI job
//! can keep the folder as one artifact.

use super::{describe, Outcome, SuiteReport};
use crate::drive::report::html::esc;
use std::fmt::Write;
use std::path::Path;

const STYLE: &str = "body{font-family:sans-serif;margin:2em;color:#222}\
table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:4px 8px;vertical-align:top;text-align:left}\
img{max-width:360px;height:auto;display:block}td:first-child{min-width:16em;max-width:24em}.pass{color:#1a7f37;font-weight:bold}\
.fail{color:#c62828;font-weight:bold}th{background:#f2f2f2}";

/// Writes `report.html` into `out_dir` (with each golden copied there as
/// `NAME.golden.png`) and returns its path.
pub fn write_html(report: &SuiteReport, out_dir: &Path) -> std::io::Result<std::path::PathBuf> {
    let mut h = String::new();
    let _ = write!(
        h,
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>Screenshots: {}</title><style>{STYLE}</style></head><body>",
        esc(&report.suite.display().to_string())
    );
    let n = report.results.len();
    let passed = report.results.iter().filter(|r| r.outcome.ok()).count();
    let _ = write!(
        h,
        "<h1>Screenshots: {}</h1><p>{passed} of {n} shots passed ({} failed, {} errors) in {:.1} s.</p>",
        esc(&report.suite.display().to_string()),
        report.failures(),
        report.errors(),
        report.seconds
    );
    h.push_str("<table><tr><th>shot</th><th>golden</th><th>render</th><th>diff</th></tr>");
    for r in &report.results {
        let class = if r.outcome.ok() { "pass" } else { "fail" };
        let golden_copy = format!("{}.golden.png", r.name);
        let golden_cell = if !matches!(r.outcome, Outcome::Updated)
            && r.golden.exists()
            && std::fs::copy(&r.golden, out_dir.join(&golden_copy)).is_ok()
        {
            img(&golden_copy)
        } else {
            "—".to_string()
        };
        let cell = |p: &Option<std::path::PathBuf>| {
            p.as_ref()
                .and_then(|p| p.file_name())
                .map_or("—".to_string(), |f| img(&f.to_string_lossy()))
        };
        let _ = write!(
            h,
            "<tr><td><b>{}</b><br>{} · camera {}<br><span class=\"{class}\">{}</span></td><td>{golden_cell}</td><td>{}</td><td>{}</td></tr>",
            esc(&r.name),
            esc(&r.scenario),
            r.camera,
            esc(&describe(r)),
            cell(&r.render),
            cell(&r.diff)
        );
    }
    h.push_str("</table><p>In a diff, red marks the pixels that differ by more than the threshold; grey is the golden, faded.</p></body></html>\n");
    let path = out_dir.join("report.html");
    std::fs::write(&path, h)?;
    Ok(path)
}

fn img(file: &str) -> String {
    format!("<a href=\"{0}\"><img src=\"{0}\" alt=\"{0}\"></a>", esc(file))
}
