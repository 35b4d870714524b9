//! Every number that enters the simulator is held to one range table
//! (`gangway_sim::config::limits`) at every door: a scenario file, a sweep
//! file, the instructor console and the FMU. Each door refuses a value just
//! past either end of a range, naming the key, and takes both ends.

use gangway_sim::config::limits::{self, InputRange};
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::drive::session::Action;
use gangway_sim::drive::sweep::SweepSpec;
use gangway_sim::plant::safety::{Fault, FaultKind};

/// A scenario with `{v}` where the value goes.
const SCENARIO: &str = r#"
duration_s = 10.0
[initial]
slew_deg = 0.0
luff_deg = 0.0
telescope_m = 1.5
"#;

const SWEEP: &str = r#"
name = "doors"
mode = "bumper"
duration_s = 6.0
hs_m = [1.0]
tp_s = [8.0]
heading_deg = [180.0]
seeds = [1]
[criteria]
max_tip_excursion_m = 0.1
"#;

/// One input at each of its doors: the key a file names, the file's text
/// with `{v}` for the value (`None`: not a door of that input), the console
/// action, and the FMU's variables.
struct Input {
    range: InputRange,
    scenario: Option<(&'static str, &'static str)>,
    sweep: Option<(&'static str, &'static str)>,
    console: Option<fn(f64) -> Action>,
    fmu: &'static [&'static str],
}

fn sea(hs_m: f64, tp_s: Option<f64>, heading_deg: Option<f64>) -> Action {
    Action::SetSeaState {
        hs_m,
        tp_s,
        heading_deg,
        ramp_s: 10.0,
    }
}

fn drift(kind: FaultKind, rate: f64) -> Fault {
    Fault { kind, axis: None, rate }
}

fn inputs() -> Vec<Input> {
    vec![
        Input {
            range: limits::TIP_MASS_KG,
            scenario: Some(("load.tip_mass_kg", "[load]\ntip_mass_kg = {v}\n")),
            sweep: Some(("tip_mass_kg", "tip_mass_kg = {v}\n")),
            console: None,
            fmu: &["tip_mass"],
        },
        Input {
            range: limits::FORCE_TARGET_N,
            scenario: Some(("control.force_target_n", "[control]\nforce_target_n = {v}\n")),
            sweep: Some(("force_target_n", "force_target_n = {v}\n")),
            console: Some(Action::SetForceTarget),
            fmu: &["force_target"],
        },
        Input {
            range: limits::TIP_VELOCITY_M_S,
            scenario: Some((
                "events[0].tip_vel_m_s",
                "[[events]]\nt_s = 1.0\ntip_vel_m_s = [0.0, {v}, 0.0]\n",
            )),
            sweep: None,
            console: Some(|v| Action::TipVelocity([0.0, v, 0.0])),
            fmu: &[
                "command.tip_velocity[0]",
                "command.tip_velocity[1]",
                "command.tip_velocity[2]",
            ],
        },
        Input {
            range: limits::JOYSTICK,
            scenario: Some(("events[0].u_luff", "[[events]]\nt_s = 1.0\nu_luff = {v}\n")),
            sweep: None,
            console: Some(|v| Action::Joystick([0.0, v, 0.0])),
            fmu: &["command.joystick[0]", "command.joystick[1]", "command.joystick[2]"],
        },
        Input {
            range: limits::HEADING_DEG,
            scenario: Some((
                "vessel.heading_deg",
                "[vessel]\nkind = \"irregular\"\nhs_m = 1.0\ntp_s = 8.0\nheading_deg = {v}\n",
            )),
            sweep: Some(("heading_deg[0]", "heading_deg = [{v}]\n")),
            console: Some(|v| sea(1.0, None, Some(v))),
            fmu: &["sea.heading"],
        },
        Input {
            range: limits::HS_M,
            scenario: Some((
                "vessel.hs_m",
                "[vessel]\nkind = \"irregular\"\nhs_m = {v}\ntp_s = 8.0\n",
            )),
            sweep: Some(("hs_m[0]", "hs_m = [{v}]\n")),
            console: Some(|v| sea(v, None, None)),
            fmu: &["sea.hs"],
        },
        Input {
            range: limits::TP_S,
            scenario: Some((
                "vessel.tp_s",
                "[vessel]\nkind = \"irregular\"\nhs_m = 1.0\ntp_s = {v}\n",
            )),
            sweep: Some(("tp_s[0]", "tp_s = [{v}]\n")),
            console: Some(|v| sea(1.0, Some(v), None)),
            fmu: &["sea.tp"],
        },
        Input {
            range: limits::GAMMA,
            scenario: Some((
                "vessel.gamma",
                "[vessel]\nkind = \"irregular\"\nhs_m = 1.0\ntp_s = 8.0\ngamma = {v}\n",
            )),
            sweep: Some(("gamma", "gamma = {v}\n")),
            console: None,
            fmu: &["sea.gamma"],
        },
        Input {
            range: limits::MRU_DRIFT_RATE_M_S,
            scenario: Some((
                "faults[0].rate",
                "[[faults]]\nt_s = 1.0\nkind = \"mru_drift\"\nrate = {v}\n",
            )),
            sweep: None,
            console: Some(|v| Action::InjectFault(drift(FaultKind::MruDrift, v))),
            fmu: &["fault.mru_drift.rate"],
        },
        Input {
            range: limits::LOAD_CELL_DRIFT_RATE_N_S,
            scenario: Some((
                "faults[0].rate",
                "[[faults]]\nt_s = 1.0\nkind = \"load_cell_drift\"\nrate = {v}\n",
            )),
            sweep: None,
            console: Some(|v| Action::InjectFault(drift(FaultKind::LoadCellDrift, v))),
            fmu: &["fault.load_cell_drift.rate"],
        },
        Input {
            range: limits::REGULAR_ROTATION_RAD,
            scenario: Some((
                "vessel.roll.amplitude",
                "[vessel]\nkind = \"regular\"\nroll = { amplitude = {v}, period_s = 10.0 }\n",
            )),
            sweep: None,
            console: None,
            fmu: &[],
        },
        Input {
            range: limits::REGULAR_TRANSLATION_M,
            scenario: Some((
                "vessel.heave.amplitude",
                "[vessel]\nkind = \"regular\"\nheave = { amplitude = {v}, period_s = 10.0 }\n",
            )),
            sweep: None,
            console: None,
            fmu: &[],
        },
    ]
}

/// Just past each end of a range, and both ends (a drift's rate must not be 0,
/// which neither end is).
fn outside(r: &InputRange) -> [f64; 2] {
    let step = (r.hi - r.lo) * 0.01;
    [r.lo - step, r.hi + step]
}

fn scenario_text(template: &str, v: f64) -> String {
    // a sea-state table replaces the default still vessel; a fault or an
    // event comes after the tables
    format!("{SCENARIO}{}", template.replace("{v}", &format!("{v:?}")))
}

fn sweep_text(key: &str, template: &str, v: f64) -> String {
    let line = template.replace("{v}", &format!("{v:?}"));
    let axis = key.split('[').next().unwrap_or(key);
    let kept: Vec<&str> = SWEEP.lines().filter(|l| !l.starts_with(&format!("{axis} ="))).collect();
    // top-level keys go before the [criteria] table
    let at = kept.iter().position(|l| l.starts_with('[')).unwrap_or(kept.len());
    let mut lines: Vec<String> = kept.iter().map(|l| l.to_string()).collect();
    lines.insert(at, line.trim_end().to_string());
    lines.join("\n") + "\n"
}

#[test]
fn every_door_holds_every_input_to_the_one_range_table() {
    for input in inputs() {
        let r = &input.range;
        let ends = [r.lo, r.hi].map(|v| {
            if v == 0.0 && input.range.unit.ends_with("/s") {
                1e-3
            } else {
                v
            }
        });
        if let Some((key, template)) = input.scenario {
            for v in outside(r) {
                let e = Scenario::from_toml(&scenario_text(template, v), "doors.toml")
                    .expect_err(&format!("scenario {key} = {v}"))
                    .to_string();
                assert!(e.contains(key) && e.contains(&r.text()), "scenario {key} = {v}: {e}");
            }
            for v in ends {
                Scenario::from_toml(&scenario_text(template, v), "doors.toml")
                    .unwrap_or_else(|e| panic!("scenario {key} = {v}: {e}"));
            }
        }
        if let Some((key, template)) = input.sweep {
            for v in outside(r) {
                let e = SweepSpec::from_toml(&sweep_text(key, template, v), "doors.toml")
                    .expect_err(&format!("sweep {key} = {v}"))
                    .to_string();
                assert!(e.contains(key) && e.contains(&r.text()), "sweep {key} = {v}: {e}");
            }
            for v in ends {
                SweepSpec::from_toml(&sweep_text(key, template, v), "doors.toml")
                    .unwrap_or_else(|e| panic!("sweep {key} = {v}: {e}"));
            }
        }
        if let Some(action) = input.console {
            for v in outside(r) {
                let e = gangway_sim::serve::protocol::check_action(&action(v)).expect_err(&format!("console {v}"));
                assert!(e.to_string().contains(&r.text()), "console {v}: {e}");
            }
            for v in ends {
                gangway_sim::serve::protocol::check_action(&action(v)).unwrap_or_else(|e| panic!("console {v}: {e}"));
            }
        }
        for name in input.fmu {
            let var = gangway_sim::fmi::variables::gangway()
                .iter()
                .chain(gangway_sim::fmi::variables::vessel())
                .find(|v| v.name == *name)
                .unwrap_or_else(|| panic!("no FMU variable {name}"));
            // a parameter's −1 means "the scenario's": its lower bound is that
            let lo = if name == &"tip_mass" || name == &"force_target" {
                -1.0
            } else {
                r.lo
            };
            assert_eq!((var.min, var.max), (Some(lo), Some(r.hi)), "FMU {name}");
        }
    }
}
