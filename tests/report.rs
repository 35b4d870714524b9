//! The debrief report: one self-contained HTML file per
//! recording, with the score, the conditions, the timeline, the instructor's
//! notes and SVG plots; opened in a real headless Chromium (from the system
//! packages; `scripts/test.sh` installs it), which must draw a page that is
//! not blank, with no console error. Without Chromium that part says so and
//! skips.

mod scratch;
use gangway_sim::drive::exercise::Exercise;
use gangway_sim::drive::record::{Header, Recorder, Recording};
use gangway_sim::drive::report::{collect, render_html};
use gangway_sim::drive::session::{Action, Session, SessionOptions};
use scratch::{scratch, Scratch};
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> Scratch {
    scratch(&format!("report-{name}"))
}

fn report_of(path: &Path) -> (gangway_sim::drive::report::ReportData, String) {
    let rec = Recording::read(path).unwrap();
    let ex = rec.header.exercise.as_deref().map(|n| Exercise::load(n).unwrap());
    let data = collect(&rec, &path.display().to_string(), &Default::default(), ex.as_ref()).unwrap();
    let html = render_html(&data).unwrap();
    (data, html)
}

/// An exercise session with an instructor's note, recorded.
fn recorded_with_note(dir: &Path) -> PathBuf {
    let ex = Exercise::load("emergency").unwrap();
    let source = Default::default();
    let mut s = Session::load(ex.scenario.clone(), &source, &SessionOptions::default()).unwrap();
    let mut header = Header::new(&ex.scenario, &source, None, None).unwrap();
    header.exercise = Some("emergency".into());
    let path = dir.join("note.jsonl");
    let mut rec = Recorder::create(&path, &header).unwrap();
    while s.t_s() < 40.0 {
        if s.steps() == 16_000 {
            s.apply(Action::InstructorNote("watch the <light> & the countdown".into()))
                .unwrap();
        }
        if s.steps() == 15_500 {
            s.apply(Action::Acknowledge).unwrap();
            s.apply(Action::LiftOff).unwrap();
        }
        s.run(s.steps() + 1, &mut [&mut rec]).unwrap();
    }
    rec.end(s.steps());
    path
}

#[test]
fn the_report_holds_score_conditions_timeline_notes_and_plots() {
    let d = tmp("content");
    let path = recorded_with_note(&d);
    let (data, html) = report_of(&path);
    // the score of the exercise (lifted off 1 s after the pump trip's warning)
    let score = data.score.as_ref().expect("scored");
    assert!(html.contains("Debrief: Emergency: pump trip during a transfer"));
    assert!(html.contains(&format!("{:.1} of {:.0}", score.total, score.max)));
    // the conditions: sea, preset, the scenario's fault with its time
    assert!(
        html.contains("regular swell: surge 0.50 m at 12 s, heave 1.00 m at 12 s") && html.contains("enhanced"),
        "conditions"
    );
    // the trainee reads of the swell, not of a document
    assert!(!html.contains("spec"), "the report cites a specification");
    assert_eq!(data.faults.len(), 1);
    assert!((data.faults[0].0 - 30.0).abs() < 1e-6 && data.faults[0].1 == "pump_trip");
    assert!(html.contains("pump_trip at 30.0 s"));
    // the timeline: the operator's actions, the safety states, the alarms, in order
    let kinds: Vec<&str> = data.timeline.iter().map(|e| e.kind).collect();
    for k in ["scenario", "operator", "state", "alarm", "note"] {
        assert!(kinds.contains(&k), "{k} in {kinds:?}");
    }
    assert!(data.timeline.windows(2).all(|w| w[0].t_s <= w[1].t_s));
    assert!(data
        .timeline
        .iter()
        .any(|e| e.kind == "operator" && e.text == "lift off" && (e.t_s - 31.0).abs() < 1e-6));
    // the note, escaped
    assert_eq!(data.notes.len(), 1);
    assert!((data.notes[0].0 - 32.0).abs() < 1e-6 && data.notes[0].1 == "watch the <light> & the countdown");
    assert!(html.contains("watch the &lt;light&gt; &amp; the countdown"));
    // three inline SVG plots, the tip excursion in mm among them; nothing external
    assert_eq!(html.matches("<svg").count(), 3);
    assert!(html.contains("tip − target in the world (mm)"));
    // the states' durations say they are durations
    assert!(html.contains("<th>safety state</th><th>time in state</th>"));
    assert!(!html.contains("src=\"http") && !html.contains("<script") && !html.contains("<link"));
    // the force is the highest of each 0.1 s: the plot keeps the landing peak
    let peak = data.samples.iter().map(|s| s.force_n).fold(0.0, f64::max);
    assert!(peak >= 3000.0, "{peak}");
}

#[test]
fn every_exercise_recording_has_a_report() {
    let entries: Vec<_> = std::fs::read_dir("tests/data/exercises").unwrap().flatten().collect();
    assert!(
        !entries.is_empty(),
        "tests/data/exercises holds no recording to report on"
    );
    for entry in entries {
        let (data, html) = report_of(&entry.path());
        let s = data.score.expect("scored");
        assert!(
            html.contains(if s.pass { "PASS" } else { "FAIL" }),
            "{:?}",
            entry.path()
        );
        for f in &s.failing {
            assert!(html.contains(&f.replace('<', "&lt;")), "{f}");
        }
    }
}

fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser", "google-chrome"].into_iter().find(|c| {
        std::process::Command::new(c)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

#[test]
#[ignore = "needs Chromium: scripts/test.sh runs it where it is, and fails in CI where it is not"]
fn the_report_opens_in_a_headless_browser_with_no_console_error() {
    let browser = chromium().expect("the browser test needs Chromium (scripts/test.sh installs the chromium package)");
    let d = tmp("browser");
    let html_path = d.join("report.html");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_gangway-sim"))
        .args(["report", "tests/data/exercises/hold-for-transfer-good.jsonl", "--out"])
        .arg(&html_path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let png = d.join("shot.png");
    let out = std::process::Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--enable-logging=stderr",
            "--v=0",
            "--window-size=1100,2400",
            &format!("--user-data-dir={}", d.join("profile").display()),
            &format!("--screenshot={}", png.display()),
        ])
        .arg(format!("file://{}", html_path.canonicalize().unwrap().display()))
        .output()
        .unwrap();
    let log = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{log}");
    // console messages come as "CONSOLE(line)"; the report has none, least of all errors
    let console: Vec<&str> = log.lines().filter(|l| l.contains("CONSOLE")).collect();
    assert!(console.is_empty(), "{console:?}");
    // a page, not a blank: many colours, and much of it not white
    let img = image::open(&png).expect("a screenshot").to_rgb8();
    let mut colours = std::collections::HashSet::new();
    let mut inked = 0usize;
    for p in img.pixels() {
        colours.insert(p.0);
        if p.0.iter().any(|&c| c < 200) {
            inked += 1;
        }
    }
    let share = inked as f64 / (img.width() * img.height()) as f64;
    assert!(colours.len() > 50, "{} colours", colours.len());
    assert!(share > 0.02, "ink on {:.1} % of the page", 100.0 * share);
}
