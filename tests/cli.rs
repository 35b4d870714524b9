//! The binary: the default command does something real; bad input gives a clear
//! message and exit code 1, never a panic.

mod scratch;
use scratch::scratch;
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gangway-sim"))
        .args(args)
        .output()
        .expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_default_command_prints_the_tip_pose_as_the_vessel_moves() {
    let (code, out, err) = run(&["passive", "--duration", "6", "--every", "3"]);
    assert_eq!(code, 0, "{err}");
    let rows: Vec<Vec<f64>> = out
        .lines()
        .filter_map(|l| l.split_whitespace().map(|w| w.parse().ok()).collect())
        .collect();
    assert_eq!(rows.len(), 3, "{out}");
    // t = 0: tip at (9.30, 0, 1.82), 1 cm into the bumper, 10 kN
    assert_eq!(&rows[0][3..6], &[9.3, 0.0, 1.82]);
    assert_eq!(rows[0][7], 10000.0);
    // t = 3 s: the vessel is at the crest (x 0.5, z 1.0), the tip moved with it
    assert_eq!(&rows[1][1..3], &[0.5, 1.0]);
    assert_eq!(&rows[1][3..6], &[9.8, 0.0, 2.82]);
}

#[test]
fn bad_input_is_a_message_not_a_panic() {
    let (code, _, err) = run(&["--urdf", "/no/such.urdf", "info"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("/no/such.urdf") && err.contains("cannot read") && !err.contains("panicked"),
        "{err}"
    );
    let (code, _, err) = run(&["passive", "--joints", "0", "40", "1"]);
    assert_eq!(code, 1);
    assert!(err.contains("outside the joint limits"), "{err}");
    let (code, _, err) = run(&["passive", "--sea", "irregular", "--hs", "-1"]);
    assert_eq!(code, 1);
    assert!(err.contains("hs_m"), "{err}");
    let (code, _, _) = run(&["passive", "--every", "0"]);
    assert_eq!(code, 1);
}

#[test]
fn the_irregular_sea_runs() {
    let (code, out, err) = run(&["passive", "--sea", "irregular", "--duration", "2", "--seed", "5"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.lines().count() >= 4);
}

/// Output piped to a reader that stops early (`| head`) ends the command
/// quietly: exit 0, nothing on stderr, no panic.
#[test]
fn a_closed_pipe_ends_the_output_quietly() {
    let bin = env!("CARGO_BIN_EXE_gangway-sim");
    for args in [
        "passive --duration 20000 --every 0.01",
        "info",
        "run telescope-test --duration 0.1 --no-plots --out OUT",
    ] {
        let scratch = scratch("pipe");
        let out = scratch.join("out");
        let args = args.replace("OUT", &out.display().to_string());
        // the command's own status, after `head` has read one line and gone
        let script = format!("set -o pipefail; {bin} {args} | head -n 1 >/dev/null");
        let o = Command::new("bash").args(["-c", &script]).output().expect("bash runs");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.success(), "{args}: {:?}\n{err}", o.status);
        assert!(
            !err.contains("panicked") && !err.contains("Broken pipe"),
            "{args}: {err}"
        );
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// An exercise's score is refused for a recording of another scenario, with
/// the exercise the recording names.
#[test]
fn score_refuses_a_recording_of_another_exercise() {
    let (code, out, err) = run(&[
        "score",
        "tests/data/exercises/hold-for-transfer-good.jsonl",
        "--exercise",
        "emergency",
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.is_empty(), "no score printed: {out}");
    assert!(
        err.contains("not of exercise 'emergency'") && err.contains("which it names: hold-for-transfer"),
        "{err}"
    );
}

/// A display that is set but not there is named, with what to do, in place
/// of the windowing library's internals.
#[cfg(feature = "gui")]
#[test]
fn a_display_that_is_not_there_is_named_with_what_to_do() {
    let out = Command::new(env!("CARGO_BIN_EXE_gangway-sim"))
        .args(["window", "--no-record"])
        .env("DISPLAY", ":249")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .expect("binary runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("cannot open the display DISPLAY=:249"), "{err}");
    assert!(err.contains("xvfb-run") && !err.contains(".rs:"), "{err}");
}

#[test]
fn modes_prints_the_loops_eigenvalues_as_json() {
    let (code, out, err) = run(&["modes", "amc-loaded", "--at", "10", "--rates", "500", "--json"]);
    assert_eq!(code, 0, "{err}");
    let r: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert!((r["t_s"].as_f64().unwrap() - 10.0).abs() < 1e-9, "{}", r["t_s"]);
    assert_eq!(r["sampled"][0][0], 500.0);
    // the telescope's oil column at 500 Hz: a damped pair between 30 and 50 Hz
    let pair = r["sampled"][0][1]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| (30.0..50.0).contains(&m["frequency_hz"].as_f64().unwrap()))
        .unwrap_or_else(|| panic!("no oil-column pair in {out}"));
    assert_eq!(pair["part"], "telescope");
    assert!(pair["damping_ratio"].as_f64().unwrap() >= 0.1, "{pair}");
    // the scheme's set names its step and rate
    assert_eq!(r["scheme"][0], 0.002);
    assert_eq!(r["scheme"][1], 500.0);
}

#[test]
fn modes_refuses_bad_input_by_name() {
    for (args, says) in [
        (vec!["modes", "amc", "--part", "mast"], "--part mast"),
        (vec!["modes", "amc", "--rates", "0"], "0 Hz"),
        (vec!["modes", "amc", "--at", "-1"], "--at -1"),
    ] {
        let (code, _, err) = run(&args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(err.contains(says) && !err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn every_command_that_serves_the_console_takes_its_address_as_serve() {
    for cmd in ["serve", "window", "exercise"] {
        let (code, out, err) = run(&[cmd, "--help"]);
        assert_eq!(code, 0, "{cmd}: {err}");
        assert!(out.contains("--serve"), "{cmd} --help: {out}");
        assert!(!out.contains("--listen"), "{cmd} --help names another flag: {out}");
    }
}
