//! The binary: the default command does something real; bad input gives a clear
//! message and exit code 1, never a panic.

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
