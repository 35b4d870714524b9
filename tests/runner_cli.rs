//! `gangway-sim run`: outputs, and every kind of bad input as a clear message
//! with the trace written so far kept.

mod scratch;
use scratch::{scratch, Scratch};
use std::process::{Command, Stdio};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gangway-sim"))
}

fn tmp(tag: &str) -> Scratch {
    scratch(&format!("cli-{tag}"))
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_builtin_run_writes_trace_summary_and_plots() {
    let d = tmp("ok");
    let out = d.join("tele");
    let (code, stdout, err) = run(&[
        "run",
        "telescope-test",
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "3",
        "--sample-hz",
        "50",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("real time"));
    let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let header = trace.lines().next().unwrap();
    let want: Vec<&str> = gangway_sim::output::trace::COLUMNS.iter().map(|c| c.name).collect();
    assert_eq!(
        header.split(',').collect::<Vec<_>>(),
        want,
        "the schema's columns, in order"
    );
    assert_eq!(
        trace.lines().count(),
        1 + 3 * 50 + 1,
        "a row at t = 0 and 50 per second"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    // the speed is the benchmarks' to judge: here only that it is reported
    assert!(summary["real_time_factor"].as_f64().is_some_and(|r| r > 0.0));
    assert!(summary["tele_cyl_vel_m_s"]["max"].as_f64().unwrap() > 0.3);
    for png in ["actuators.png", "pressures.png", "tip.png"] {
        let bytes = std::fs::read(out.join(png)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG");
    }
}

#[test]
fn no_plots_writes_the_trace_and_summary_only() {
    let d = tmp("noplots");
    let out = d.join("o");
    let (code, _, err) = run(&[
        "run",
        "slew-test",
        "--out",
        out.to_str().unwrap(),
        "--duration",
        "1",
        "--no-plots",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.join("trace.csv").exists() && out.join("summary.json").exists());
    for png in ["actuators.png", "pressures.png", "tip.png"] {
        assert!(!out.join(png).exists(), "{png} written");
    }
}

#[test]
fn a_scenario_file_runs_and_bad_files_are_named() {
    let d = tmp("files");
    let good = d.join("hold.toml");
    std::fs::write(
        &good,
        "duration_s = 1.0\n[initial]\nslew_deg = 10\nluff_deg = 5\ntelescope_m = 1.0\n[load]\ntip_mass_kg = 300\n",
    )
    .unwrap();
    let (code, _, err) = run(&["run", good.to_str().unwrap(), "--out", d.join("o1").to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let cases = [
        ("syntax.toml", "duration_s = \n", vec!["syntax.toml", "line 1", "column"]),
        ("unknown.toml", "duration_s = 1\ncolour = 3\n[initial]\nslew_deg = 0\nluff_deg = 0\ntelescope_m = 1\n", vec!["unknown.toml", "colour"]),
        ("range.toml", "duration_s = 1\n[initial]\nslew_deg = 0\nluff_deg = 40\ntelescope_m = 1\n", vec!["range.toml", "initial.luff_deg"]),
        ("spool.toml", "duration_s = 1\n[initial]\nslew_deg = 0\nluff_deg = 0\ntelescope_m = 1\n[[events]]\nt_s = 0.5\nu_luff = 2\n", vec!["events[0].u_luff"]),
    ];
    for (name, text, wants) in cases {
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        let (code, _, err) = run(&["run", p.to_str().unwrap(), "--out", d.join("o2").to_str().unwrap()]);
        assert_eq!(code, 1, "{name}");
        assert!(!err.contains("panicked"), "{err}");
        for w in wants {
            assert!(err.contains(w), "{name}: {err:?} should mention {w:?}");
        }
    }
}

#[test]
fn unknown_scenario_bad_options_and_unwritable_output() {
    let (code, _, err) = run(&["run", "no-such-scenario"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("unknown scenario 'no-such-scenario'") && err.contains("telescope-test"),
        "{err}"
    );
    let d = tmp("opts");
    let (code, _, err) = run(&["run", "slew-test", "--dt", "0", "--out", d.join("x").to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(err.contains("--dt"), "{err}");
    let (code, _, err) = run(&[
        "run",
        "slew-test",
        "--sample-hz",
        "-5",
        "--out",
        d.join("x").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("--sample-hz"), "{err}");
    // a file where the output folder should be
    let blocker = d.join("blocker");
    std::fs::write(&blocker, "x").unwrap();
    let (code, _, err) = run(&["run", "slew-test", "--out", blocker.join("out").to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("cannot write the output") && err.contains("blocker"),
        "{err}"
    );
}

#[test]
fn ctrl_c_leaves_a_complete_flushed_trace() {
    interrupted_by("-INT");
}

#[test]
fn sigterm_is_handled_as_ctrl_c() {
    interrupted_by("-TERM");
}

fn interrupted_by(signal: &str) {
    let d = tmp(&format!("int{signal}"));
    let out = d.join("o");
    let child = bin()
        .args(["run", "slew-test", "--duration", "3000", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // wait until the run is under way, then interrupt it as Ctrl-C would
    let trace = out.join("trace.csv");
    for _ in 0..200 {
        if trace.metadata().map(|m| m.len() > 10_000).unwrap_or(false) {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    let result = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(1), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    let text = std::fs::read_to_string(&trace).unwrap();
    assert!(text.ends_with('\n'), "the last row is complete");
    let widths: Vec<usize> = text.lines().map(|l| l.split(',').count()).collect();
    assert!(
        widths.len() > 10 && widths.iter().all(|w| *w == widths[0]),
        "every row has every column"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    assert!(!out.join(".gangway-sim.lock").exists(), "the lock is released");
}

#[test]
fn two_runs_never_write_to_one_folder() {
    let d = tmp("lock");
    let out = d.join("o");
    std::fs::create_dir_all(&out).unwrap();
    let lock = out.join(gangway_sim::drive::runner::LOCK_FILE);
    // a live writer (this test's own process) holds it: refused, nothing written
    std::fs::write(&lock, std::process::id().to_string()).unwrap();
    let (code, _, err) = run(&["run", "slew-test", "--duration", "1", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("another run") && err.contains(&std::process::id().to_string()),
        "{err}"
    );
    assert!(!out.join("trace.csv").exists());
    // a lock left by a process that is gone is taken over
    std::fs::write(&lock, "4000000000").unwrap();
    let (code, _, err) = run(&["run", "slew-test", "--duration", "1", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.join("trace.csv").exists() && !lock.exists());
}

#[test]
fn compare_runs_each_preset_and_plots_them_together() {
    let d = tmp("compare");
    let (code, stdout, err) = run(&["compare", "amc", "--out", d.to_str().unwrap(), "--duration", "4"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("| reference |") && stdout.contains("| enhanced |"),
        "{stdout}"
    );
    assert!(d.join("compare.png").metadata().unwrap().len() > 10_000);
    for p in ["reference", "enhanced"] {
        let summary = std::fs::read_to_string(d.join(p).join("summary.json")).unwrap();
        assert!(summary.contains(&format!("\"controller\": \"{p}\"")), "{summary}");
        assert!(summary.contains("\"compensation_x\""));
    }
    let (code, _, err) = run(&["run", "amc", "--controller", "turbo", "--out", d.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("turbo") && err.contains("enhanced") && err.contains("reference"),
        "{err}"
    );
}

#[cfg(feature = "gui")]
#[test]
fn without_a_display_the_window_says_what_to_do_instead() {
    let out = bin()
        .arg("window")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("no display") && err.contains("xvfb-run") && err.contains("gangway-sim run"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

#[cfg(feature = "gui")]
#[test]
fn screenshot_writes_a_png_and_bad_options_are_named() {
    let d = tmp("shot");
    let png = d.join("s.png");
    let (code, stdout, err) = run(&[
        "screenshot",
        "amc",
        "--time",
        "1",
        "--camera",
        "side",
        "--size",
        "200x120",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("200x120"), "{stdout}");
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (200, 120));
    let (code, _, err) = run(&["screenshot", "--camera", "drone"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("drone") && err.contains("overview, operator, side, tip, platform"),
        "{err}"
    );
    let (code, _, err) = run(&["screenshot", "--size", "big"]);
    assert_eq!(code, 1);
    assert!(err.contains("WIDTHxHEIGHT"), "{err}");
}

#[cfg(feature = "gui")]
#[test]
fn a_user_urdf_with_a_mesh_runs_and_renders() {
    let d = tmp("user-urdf");
    // a cube as OBJ, hung on the king as a "cabin"
    let obj = "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n\
               f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
    std::fs::create_dir_all(d.join("meshes")).unwrap();
    std::fs::write(d.join("meshes/cabin.obj"), obj).unwrap();
    // the built-in scene as it was before its generated meshes: primitives only
    let urdf = include_str!("data/primitives.urdf").replacen(
        "<visual name=\"head\">",
        "<visual name=\"cabin\"><origin xyz=\"-1.2 0 1.6\" rpy=\"0 0 0\"/><geometry><mesh filename=\"package://gangway/meshes/cabin.obj\" scale=\"0.5 0.5 0.5\"/></geometry><material name=\"tp_yellow\"/></visual>\n    <visual name=\"head\">",
        1,
    );
    let path = d.join("gangway.urdf");
    std::fs::write(&path, urdf).unwrap();
    let png = d.join("u.png");
    let (code, _, err) = run(&[
        "--urdf",
        path.to_str().unwrap(),
        "screenshot",
        "amc",
        "--no-ui",
        "--size",
        "160x90",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(png.exists());
    let (code, _, err) = run(&[
        "--urdf",
        path.to_str().unwrap(),
        "run",
        "amc",
        "--duration",
        "1",
        "--out",
        d.join("run").to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    // a missing mesh is named, not a panic
    std::fs::remove_file(d.join("meshes/cabin.obj")).unwrap();
    let (code, _, err) = run(&[
        "--urdf",
        path.to_str().unwrap(),
        "screenshot",
        "--out",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("cabin.obj") && !err.contains("panicked"), "{err}");
}

#[test]
#[cfg(target_os = "linux")]
fn a_full_disk_is_a_clear_error_naming_the_trace() {
    // trace.csv on /dev/full: every write fails with ENOSPC, as on a full disk
    let d = scratch("full");
    std::os::unix::fs::symlink("/dev/full", d.join("trace.csv")).unwrap();
    let (code, _, err) = run(&["run", "slew-test", "--duration", "5", "--out", d.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("trace.csv") && err.contains("No space left"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn run_record_then_replay_from_the_command_line() {
    let d = scratch("cli-replay");
    let (rec, a, b) = (d.join("r.jsonl"), d.join("a"), d.join("b"));
    let s = |p: &std::path::Path| p.to_str().unwrap().to_string();
    let (code, _, err) = run(&[
        "run",
        "bumper",
        "--duration",
        "3",
        "--sample-hz",
        "50",
        "--no-plots",
        "--record",
        &s(&rec),
        "--out",
        &s(&a),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = run(&["replay", &s(&rec), "--no-plots", "--out", &s(&b)]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("replayed 0 actions over 3.0 s"), "{out}");
    assert_eq!(
        std::fs::read(a.join("trace.csv")).unwrap(),
        std::fs::read(b.join("trace.csv")).unwrap(),
        "the same trace"
    );
    // a recording cut mid-line replays what it has and says where it stopped
    let text = std::fs::read_to_string(&rec).unwrap();
    std::fs::write(&rec, format!("{text}{{\"step\": 10, \"act")).unwrap();
    let (code, _, err) = run(&["replay", &s(&rec), "--no-plots", "--out", &s(&b)]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("line 2") && err.contains("truncated"), "{err}");
    // not a recording at all
    std::fs::write(&rec, "hello").unwrap();
    let (code, _, err) = run(&["replay", &s(&rec), "--out", &s(&b)]);
    assert_eq!(code, 1);
    assert!(err.contains("r.jsonl") && err.contains("line 1"), "{err}");
}

/// A bumper run in an irregular sea whose MRU 1 drifts from 30 s: the
/// MRUs disagree, the countdown runs, and the safety system lifts off.
const MRU_DRIFT: &str = r#"
description = "bumper in an irregular sea, MRU 1 drifting from 30 s"
duration_s = 80.0
[initial]
slew_deg = 0.0
luff_deg = 0.0
telescope_m = 1.5
[vessel]
kind = "irregular"
hs_m = 2.0
tp_s = 8.0
seed = 1
[load]
tip_mass_kg = 300.0
[platform]
contact = true
face_gap_m = -0.004
[control]
preset = "enhanced"
[[events]]
t_s = 0.0
mode = "bumper"
[[faults]]
t_s = 30.0
kind = "mru_drift"
rate = 0.05
"#;

#[test]
fn the_run_report_leads_with_the_safety_system_and_quotes_no_compensation_past_a_lift_off() {
    let d = tmp("drift");
    let file = d.join("drift.toml");
    std::fs::write(&file, MRU_DRIFT).unwrap();
    let out = d.join("out");
    let (code, stdout, err) = run(&[
        "run",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--no-plots",
    ]);
    assert_eq!(code, 0, "{err}");
    let lines: Vec<&str> = stdout.lines().collect();
    // after the run's first line: the first warning, the alarm with its
    // cause, the lift-off, and the state at the end, before any figure
    assert!(lines[1].starts_with("safety: first warning at 3"), "{stdout}");
    let alarm = lines
        .iter()
        .position(|l| l.contains("safety state alarm") && l.contains("mru_disagree"));
    let lift = lines.iter().position(|l| l.contains("lift-off (lift_off_countdown)"));
    let end = lines
        .iter()
        .position(|l| l.starts_with("safety: at the end lift_off (red)"));
    let figures = lines.iter().position(|l| l.starts_with("compensation"));
    assert!(
        matches!((alarm, lift, end, figures), (Some(a), Some(l), Some(e), Some(f)) if a < l && l < e && e < f),
        "{stdout}"
    );
    // the compensation's figures stop at the lift-off, and say so
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let until = summary["compensating_until_s"].as_f64().expect("a lift-off");
    assert!((40.0..45.0).contains(&until), "{until}");
    assert!(stdout.contains(&format!("to {until:.2} s")), "{stdout}");
    for key in ["compensation_x", "compensation_z"] {
        let c = summary[key].as_f64().unwrap();
        assert!(c > 0.0, "{key} {c}: over the compensating part only");
    }
    // no percentage below −100 % anywhere in the report
    for word in stdout.split_whitespace() {
        if let Ok(v) = word.parse::<f64>() {
            let pct = stdout.contains(&format!("{word} %"));
            assert!(!pct || v >= -100.0, "{word} % in {stdout}");
        }
    }
}
