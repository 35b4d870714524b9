//! The FMUs in real FMI masters: FMPy validates both packages and simulates
//! the gangway against `gangway-sim run`'s own trace, bit for bit; OSP's
//! libcosim (libcosimpy) runs `examples/osp/`, the vessel FMU driving the
//! gangway FMU. The Python tools live in a venv that `scripts/test.sh`
//! makes (`target/fmu-venv`, or `GANGWAY_FMU_PYTHON`), and the FMI library
//! is the one `scripts/test.sh` builds beside the binary.

mod scratch;

use gangway_sim::fmi::tables::COLUMN_NAMES;
use gangway_sim::fmi::variables::{self, Causality, Type, VariableRole};
use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_gangway-sim");
const NEEDS: &str = "needs a Python venv with fmpy and libcosimpy and the gangway-fmu library: scripts/test.sh makes both, and fails in CI without them";

fn python() -> PathBuf {
    match std::env::var_os("GANGWAY_FMU_PYTHON") {
        Some(p) => PathBuf::from(p),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("target/fmu-venv/bin/python"),
    }
}

fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().expect("the command starts");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{cmd:?} failed:\n{text}");
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Both packages, written by `gangway-sim fmu` into `dir`.
fn packages(dir: &Path) -> (PathBuf, PathBuf) {
    let py = python();
    assert!(py.is_file(), "{} is missing ({NEEDS})", py.display());
    let g = dir.join("gangway.fmu");
    let v = dir.join("vessel.fmu");
    run_ok(Command::new(BIN).args(["fmu", "--out"]).arg(&g));
    run_ok(Command::new(BIN).args(["fmu", "--model", "vessel", "--out"]).arg(&v));
    (g, v)
}

#[test]
#[ignore = "needs a Python venv with fmpy and libcosimpy and the gangway-fmu library: scripts/test.sh makes both, and fails in CI without them"]
fn fmpy_validates_both_packages() {
    let dir = scratch::scratch("fmu-validate");
    let (g, v) = packages(&dir);
    for fmu in [g, v] {
        let fmpy = python().with_file_name("fmpy");
        let out = run_ok(Command::new(fmpy).arg("validate").arg(&fmu));
        assert!(out.contains("No problems found"), "{}: {out}", fmu.display());
    }
}

/// FMPy's result as CSV, every number written with all its digits.
const SIMULATE: &str = r#"
import sys, fmpy
fmu, out, names = sys.argv[1], sys.argv[2], sys.argv[3].split(",")
r = fmpy.simulate_fmu(fmu, stop_time=60.0, step_size=0.01, output_interval=0.01,
                      start_values={"scenario": "amc-loaded"}, output=names)
with open(out, "w") as f:
    f.write(",".join(names) + "\n")
    for row in r:
        f.write(",".join(repr(float(row[n])) for n in names) + "\n")
"#;

#[test]
#[ignore = "needs a Python venv with fmpy and libcosimpy and the gangway-fmu library: scripts/test.sh makes both, and fails in CI without them"]
fn fmpy_gives_the_runs_trace_bit_for_bit_at_every_communication_point() {
    let dir = scratch::scratch("fmu-fmpy");
    let (g, _) = packages(&dir);
    // the run, at the communication step's rate, every bit written
    let run = dir.join("run");
    run_ok(
        Command::new(BIN)
            .args([
                "run",
                "amc-loaded",
                "--no-plots",
                "--exact-trace",
                "--sample-hz",
                "100",
                "--out",
            ])
            .arg(&run),
    );
    let vars = variables::gangway();
    let outputs: Vec<&variables::Variable> = vars.iter().filter(|v| v.causality == Causality::Output).collect();
    let names: Vec<&str> = outputs.iter().map(|v| v.name.as_str()).collect();
    let result = dir.join("fmpy.csv");
    let script = dir.join("simulate.py");
    std::fs::write(&script, SIMULATE).expect("script");
    run_ok(
        Command::new(python())
            .arg(&script)
            .arg(&g)
            .arg(&result)
            .arg(names.join(",")),
    );
    let mut fmpy = csv::Reader::from_path(&result).expect("FMPy's result");
    let mut trace = csv::Reader::from_path(run.join("trace.csv")).expect("the run's trace");
    let header = trace.headers().expect("header").clone();
    let col = |name: &str| header.iter().position(|h| h == name).expect("a trace column");
    let fmpy_rows: Vec<csv::StringRecord> = fmpy.records().map(|r| r.expect("row")).collect();
    let trace_rows: Vec<csv::StringRecord> = trace.records().map(|r| r.expect("row")).collect();
    assert_eq!(fmpy_rows.len(), 6001, "t = 0 and every 10 ms to 60 s");
    assert_eq!(fmpy_rows.len(), trace_rows.len());
    let mut compared = 0;
    for (k, (f, t)) in fmpy_rows.iter().zip(&trace_rows).enumerate() {
        for (i, v) in outputs.iter().enumerate() {
            let got: f64 = f[i].parse().expect("a number");
            let want: f64 = match v.role {
                VariableRole::Column(c) => t[col(COLUMN_NAMES[c].0)].parse().expect("a number"),
                VariableRole::Mode => variables::MODE.value_of(&t[col("mode")]).expect("a mode") as f64,
                VariableRole::SafetyState => variables::SAFETY_STATE
                    .value_of(&t[col("safety_state")])
                    .expect("a state") as f64,
                VariableRole::TrafficLight => variables::TRAFFIC_LIGHT
                    .value_of(&t[col("traffic_light")])
                    .expect("a light") as f64,
                VariableRole::WarningRemaining => t[col("warning_remaining_s")].parse().unwrap_or(0.0),
                VariableRole::ReliefOpen(a) => {
                    let open = &t[col("relief_open")];
                    open.split('+')
                        .any(|n| n == gangway_sim::plant::control::Axis::ALL[a].name()) as u8 as f64
                }
                VariableRole::Alarm(a) => t[col("alarms")].split('+').any(|n| n == a.name()) as u8 as f64,
                VariableRole::FaultActive(..) => {
                    let label = v
                        .name
                        .strip_prefix("fault_active.")
                        .expect("a fault output")
                        .replacen('.', ":", 1);
                    t[col("faults")].split('+').any(|n| n == label) as u8 as f64
                }
                other => panic!("{}: an output of role {other:?}", v.name),
            };
            if v.role == VariableRole::WarningRemaining {
                // the trace writes it to the millisecond
                assert!((got - want).abs() <= 5e-4, "row {k}, {}: {got} against {want}", v.name);
            } else if v.ty == Type::Real {
                assert_eq!(
                    got.to_bits(),
                    want.to_bits(),
                    "row {k}, {}: FMPy {got:e}, run {want:e}",
                    v.name
                );
            } else {
                assert_eq!(got, want, "row {k}, {}", v.name);
            }
            compared += 1;
        }
    }
    assert_eq!(compared, 6001 * outputs.len());
}

#[test]
#[ignore = "needs a Python venv with fmpy and libcosimpy and the gangway-fmu library: scripts/test.sh makes both, and fails in CI without them"]
fn libcosim_runs_the_osp_example_within_one_percent_of_the_internal_sea() {
    let dir = scratch::scratch("fmu-osp");
    let example = dir.join("osp");
    std::fs::create_dir_all(&example).expect("folder");
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/osp");
    for f in ["OspSystemStructure.xml", "run.py"] {
        std::fs::copy(source.join(f), example.join(f)).expect("copy the example");
    }
    run_ok(
        Command::new(BIN)
            .args(["fmu", "--out"])
            .arg(example.join("gangway.fmu")),
    );
    run_ok(
        Command::new(BIN)
            .args(["fmu", "--model", "vessel", "--out"])
            .arg(example.join("vessel.fmu")),
    );
    let figures = dir.join("osp.json");
    run_ok(
        Command::new(python())
            .arg(example.join("run.py"))
            .args(["--duration", "120", "--json"])
            .arg(&figures),
    );
    let osp: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&figures).expect("figures")).expect("JSON");
    assert_eq!(osp["failed_steps"], 0);
    assert!((osp["simulated_s"].as_f64().expect("time") - 120.0).abs() < 1e-6);
    // the same scenario on its internal sea
    let run = dir.join("run");
    run_ok(
        Command::new(BIN)
            .args(["run", "amc-irregular", "--duration", "120", "--no-plots", "--out"])
            .arg(&run),
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).expect("summary")).expect("JSON");
    for key in ["compensation_x", "compensation_z"] {
        let (got, want) = (osp[key].as_f64().expect(key), summary[key].as_f64().expect(key));
        assert!((got - want).abs() <= 0.01 * want, "{key}: OSP {got}, internal {want}");
        assert!(got > 0.9, "{key} {got}: the gangway compensates");
    }
    // the vessel FMU's motion is the scenario's sea: the vessel ranges agree
    for key in ["vessel_range_x_m", "vessel_range_z_m"] {
        let (got, want) = (osp[key].as_f64().expect(key), summary[key].as_f64().expect(key));
        assert!((got - want).abs() <= 1e-3 * want, "{key}: OSP {got}, internal {want}");
    }
}
