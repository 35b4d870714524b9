//! A suite's results as JUnit XML, the report CI systems read (GitLab,
//! Jenkins, GitHub's test reporters): one `<testsuite>` of one `<testcase>`
//! per shot, a `<failure>` for a difference over the tolerance and an
//! `<error>` for a shot that could not be judged.

use super::{describe, Outcome, SuiteReport};
use crate::output::xml::{escape_attribute as esc, escape_text};
use std::fmt::Write;

/// The report as a JUnit XML document.
pub fn to_junit(report: &SuiteReport) -> String {
    let n = report.results.len();
    let (failures, errors) = (report.failures(), report.errors());
    let suite = esc(&report.suite.display().to_string());
    let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<testsuites name=\"gangway-sim screenshots\" tests=\"{n}\" failures=\"{failures}\" errors=\"{errors}\" time=\"{:.3}\">",
        report.seconds
    );
    let _ = writeln!(
        x,
        "  <testsuite name=\"{suite}\" tests=\"{n}\" failures=\"{failures}\" errors=\"{errors}\" skipped=\"0\" time=\"{:.3}\">",
        report.seconds
    );
    for r in &report.results {
        let _ = write!(
            x,
            "    <testcase name=\"{}\" classname=\"screenshot.{}\" time=\"{:.3}\" file=\"{}\">",
            esc(&r.name),
            esc(r.camera),
            r.seconds,
            esc(&r.golden.display().to_string())
        );
        let text = esc(&describe(r));
        match &r.outcome {
            Outcome::Failed(_) => {
                let _ = write!(
                    x,
                    "\n      <failure message=\"{text}\" type=\"screenshot-difference\">{text}</failure>"
                );
            }
            Outcome::Error(_) => {
                let _ = write!(
                    x,
                    "\n      <error message=\"{text}\" type=\"screenshot-error\">{text}</error>"
                );
            }
            Outcome::Passed(_) | Outcome::Updated => {}
        }
        let files: Vec<String> = [("render", &r.render), ("diff", &r.diff)]
            .into_iter()
            .filter_map(|(k, p)| p.as_ref().map(|p| format!("{k}: {}", p.display())))
            .chain([format!("scenario: {}", r.scenario), describe(r)])
            .collect();
        let _ = writeln!(
            x,
            "\n      <system-out>{}</system-out>\n    </testcase>",
            escape_text(&files.join("\n"))
        );
    }
    x.push_str("  </testsuite>\n</testsuites>\n");
    x
}
