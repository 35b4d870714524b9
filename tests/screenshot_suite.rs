//! Screenshot tests for a user's CI, through the command line as a CI job
//! runs them: `screenshot --compare` (its exit status, its figures, its diff
//! image, its errors) and `screenshot --suite` (the shipped example suite, its
//! JUnit report read by a JUnit parser, and its HTML page). They render on
//! Mesa's lavapipe, as the other screenshot tests do.
#![cfg(feature = "gui")]

mod bin;
use bin::{gangway, text};
use image::Rgba;
use std::path::PathBuf;

fn repo(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// `N of M` pixels in a figure line: N.
fn differing_count(out: &str) -> u64 {
    let from = out.find("of pixels (").expect("the figure names its pixel count") + "of pixels (".len();
    let count = &out[from..];
    count[..count.find(" of ").expect("N of M")].parse().expect("a count")
}

const SHOT: [&str; 7] = ["screenshot", "bumper", "--time", "3", "--size", "320x180", "--no-ui"];

#[test]
fn compare_passes_on_the_unchanged_scene_and_fails_on_a_moved_camera_with_the_diff_showing_where() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // the golden, from --update
    let mut update = SHOT.to_vec();
    update.extend(["--out", "first.png", "--compare", "golden.png", "--update"]);
    let o = gangway(&update, d);
    assert!(o.status.success(), "{}", text(&o));
    assert!(d.join("golden.png").exists());

    // the same scene: exit 0, the figure printed, a diff image with no red
    let mut same = SHOT.to_vec();
    same.extend(["--out", "again.png", "--compare", "golden.png"]);
    let o = gangway(&same, d);
    let out = text(&o);
    assert!(o.status.success(), "{out}");
    assert!(
        out.contains("matches golden.png") && out.contains("differ by more than 48 levels"),
        "{out}"
    );
    assert_eq!(differing_count(&out), 0, "{out}");
    let diff = image::open(d.join("again.diff.png")).unwrap().to_rgba8();
    assert!(diff.pixels().all(|p| *p != Rgba([230, 20, 20, 255])));

    // the camera moved: exit 1, and the diff image's red pixels are the
    // differing pixels the figure counts, where the two renders differ
    let mut moved = SHOT.to_vec();
    moved.extend(["--camera", "side", "--out", "moved.png", "--compare", "golden.png"]);
    let o = gangway(&moved, d);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(
        out.contains("differs from golden.png") && out.contains("moved.diff.png"),
        "{out}"
    );
    let counted = differing_count(&out);
    let golden = image::open(d.join("golden.png")).unwrap().to_rgba8();
    let render = image::open(d.join("moved.png")).unwrap().to_rgba8();
    let diff = image::open(d.join("moved.diff.png")).unwrap().to_rgba8();
    let mut red = 0;
    for ((g, r), p) in golden.pixels().zip(render.pixels()).zip(diff.pixels()) {
        let off = (0..3).any(|c| g[c].abs_diff(r[c]) > 48);
        assert_eq!(
            *p == Rgba([230, 20, 20, 255]),
            off,
            "a diff pixel is red exactly where the renders differ"
        );
        red += u64::from(off);
    }
    assert_eq!(red, counted);
    assert!(
        red as f64 > 0.05 * f64::from(golden.width() * golden.height()),
        "{red} pixels"
    );

    // a looser tolerance given on the command line passes the same pair
    let mut loose = moved.clone();
    loose.extend(["--max-share", "1", "--max-mean", "255"]);
    let o = gangway(&loose, d);
    assert!(o.status.success(), "{}", text(&o));
}

#[test]
fn a_missing_golden_a_size_mismatch_and_an_unreadable_file_are_errors_that_say_which() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let run = |golden: &str| {
        let mut args = SHOT.to_vec();
        args.extend(["--out", "r.png", "--compare", golden]);
        gangway(&args, d)
    };
    let o = run("none.png");
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("none.png: no golden image there"), "{}", text(&o));

    image::RgbaImage::new(100, 50).save(d.join("small.png")).unwrap();
    let o = run("small.png");
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o).contains("the sizes differ: the golden 100x50, the render 320x180"),
        "{}",
        text(&o)
    );

    std::fs::write(d.join("bad.png"), b"not an image").unwrap();
    let o = run("bad.png");
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o).contains("bad.png: cannot read the image"), "{}", text(&o));

    // a tolerance out of range is refused before anything is rendered
    let mut args = SHOT.to_vec();
    args.extend(["--out", "r2.png", "--compare", "x.png", "--max-share", "3"]);
    let o = gangway(&args, d);
    assert!(text(&o).contains("max share 3: must be 0 to 1"), "{}", text(&o));
    assert!(!d.join("r2.png").exists());
}

#[test]
fn the_example_suite_passes_and_its_junit_report_parses_as_junit() {
    let dir = tempfile::tempdir().unwrap();
    let suite = repo("assets/screenshot-suite/suite.toml");
    let junit = dir.path().join("reports/junit.xml");
    let o = gangway(
        &[
            "screenshot",
            "--suite",
            suite.to_str().unwrap(),
            "--out-dir",
            "shots",
            "--junit",
            junit.to_str().unwrap(),
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", text(&o));
    let file = std::io::BufReader::new(std::fs::File::open(&junit).unwrap());
    let suites = junit_parser::from_reader(file).expect("JUnit XML");
    assert_eq!(suites.suites.len(), 1);
    let s = &suites.suites[0];
    let cameras = ["overview", "operator", "side", "tip", "platform", "console", "cctv"];
    assert_eq!((s.tests, s.failures, s.errors), (8, 0, 0));
    for c in cameras {
        let case = s
            .cases
            .iter()
            .find(|k| k.original_name == c)
            .expect("a case per camera");
        assert!(case.status.is_success(), "{c}: {:?}", case.status);
        assert_eq!(case.classname.as_deref(), Some(format!("screenshot.{c}").as_str()));
    }
    // every built-in camera is in the example
    let names: Vec<&str> = gangway_sim::gui::render::CameraPreset::ALL
        .iter()
        .map(|p| p.name())
        .collect();
    assert_eq!(names, cameras);
    let html = std::fs::read_to_string(dir.path().join("shots/report.html")).unwrap();
    for c in cameras {
        for f in [format!("{c}.golden.png"), format!("{c}.png"), format!("{c}.diff.png")] {
            assert!(html.contains(&format!("src=\"{f}\"")), "{f}");
            assert!(dir.path().join("shots").join(&f).exists(), "{f}");
        }
    }
}

#[test]
fn a_failing_suite_reports_its_failure_and_its_error_in_junit_and_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir_all(d.join("golden")).unwrap();
    // the side camera's golden for a shot of the overview camera
    std::fs::copy(
        repo("assets/screenshot-suite/golden/side.png"),
        d.join("golden/moved.png"),
    )
    .unwrap();
    std::fs::copy(
        repo("assets/screenshot-suite/golden/overview.png"),
        d.join("golden/same.png"),
    )
    .unwrap();
    std::fs::write(
        d.join("suite.toml"),
        "[[shot]]\nname = \"same\"\nscenario = \"demo\"\nsize = \"480x270\"\npanels = false\n\
         [[shot]]\nname = \"moved\"\nscenario = \"amc\"\ntime_s = 6.0\ncamera = \"overview\"\nsize = \"480x270\"\npanels = false\n\
         [[shot]]\nname = \"lost\"\nscenario = \"demo\"\nsize = \"480x270\"\n",
    )
    .unwrap();
    let o = gangway(&["screenshot", "--suite", "suite.toml", "--out-dir", "out"], d);
    let out = text(&o);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("1 of 3 shots failed and 1 could not be judged"), "{out}");
    let file = std::io::BufReader::new(std::fs::File::open(d.join("out/junit.xml")).unwrap());
    let s = &junit_parser::from_reader(file).expect("JUnit XML").suites[0];
    assert_eq!((s.tests, s.failures, s.errors), (3, 1, 1));
    let case = |n: &str| s.cases.iter().find(|c| c.original_name == n).unwrap();
    assert!(case("same").status.is_success());
    assert!(case("moved").status.is_failure(), "{:?}", case("moved").status);
    assert!(case("lost").status.is_error(), "{:?}", case("lost").status);
    let junit = std::fs::read_to_string(d.join("out/junit.xml")).unwrap();
    assert!(junit.contains("golden/lost.png: no golden image there"), "{junit}");
}

#[test]
fn a_suite_file_with_a_bad_entry_is_refused_by_file_shot_and_key() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("s.toml"),
        "[[shot]]\nname = \"a\"\nscenario = \"demo\"\ncamera = \"drone\"\n",
    )
    .unwrap();
    let o = gangway(&["screenshot", "--suite", "s.toml"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o).contains("s.toml: shot 'a': camera 'drone': the presets are overview"),
        "{}",
        text(&o)
    );
}
