//! The headless scenario runner: steps the coupled model, writes `trace.csv`,
//! `summary.json` and PNG plots. On an error or an interrupt the trace written so
//! far is complete and flushed, and the summary says how the run ended.

use crate::plot::{plot_panels, Panel};
use crate::scenario::Scenario;
use crate::scene::{Scene, SceneError};
use crate::sim::{Rig, RigError, Sample, SimError, SimOptions};
use nalgebra::Vector3;
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;
use thiserror::Error;

#[derive(Debug, Error)]
pub enum RunError {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Sim(#[from] SimError),
    #[error("{0}")]
    Control(String),
    #[error("{path}: cannot write the output: {error}")]
    Output { path: String, error: String },
    #[error("{0}")]
    Option(String),
    #[error("interrupted at t = {0:.3} s; the trace up to then is written")]
    Interrupted(f64),
}

/// How to run a scenario.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub out_dir: PathBuf,
    pub duration_s: Option<f64>,
    pub dt_s: Option<f64>,
    pub sample_hz: f64,
    /// Show a progress bar (on a terminal) for runs that take over a second.
    pub progress: bool,
    /// Controller preset, overriding the scenario's.
    pub controller: Option<String>,
    /// The URDF and parameter files (built-in by default).
    pub scene: crate::scene::SceneSource,
}

/// The trace's columns, in order (SI units; documented in the README).
pub const COLUMNS: [&str; 36] = [
    "t_s",
    "slew_rad",
    "luff_rad",
    "telescope_m",
    "slew_rate_rad_s",
    "luff_rate_rad_s",
    "telescope_rate_m_s",
    "motor_speed_rad_s",
    "luff_cyl_len_m",
    "luff_cyl_vel_m_s",
    "tele_cyl_len_m",
    "tele_cyl_vel_m_s",
    "p_pump_pa",
    "p_slew_a_pa",
    "p_slew_b_pa",
    "p_luff_a_pa",
    "p_luff_b_pa",
    "p_tele_a_pa",
    "p_tele_b_pa",
    "u_slew",
    "u_luff",
    "u_tele",
    "ship_x_m",
    "ship_y_m",
    "ship_z_m",
    "ship_roll_rad",
    "ship_pitch_rad",
    "ship_yaw_rad",
    "tip_x_m",
    "tip_y_m",
    "tip_z_m",
    "contact_force_n",
    "mode",
    "min_pressure_pa",
    "relief_open",
    "alarms",
];

fn row(s: &Sample) -> Vec<String> {
    let f = |v: f64| format!("{v:.9e}");
    let mut r: Vec<String> = [
        s.t_s,
        s.q[0],
        s.q[1],
        s.q[2],
        s.qd[0],
        s.qd[1],
        s.qd[2],
        s.motor_speed_rad_s,
        s.luff_cyl_len_m,
        s.luff_cyl_vel_m_s,
        s.tele_cyl_len_m,
        s.tele_cyl_vel_m_s,
        s.p_pump_pa,
        s.p_slew_a_pa,
        s.p_slew_b_pa,
        s.p_luff_a_pa,
        s.p_luff_b_pa,
        s.p_tele_a_pa,
        s.p_tele_b_pa,
        s.u[0],
        s.u[1],
        s.u[2],
        s.ship[0],
        s.ship[1],
        s.ship[2],
        s.ship[3],
        s.ship[4],
        s.ship[5],
        s.tip_in_world.x,
        s.tip_in_world.y,
        s.tip_in_world.z,
        s.contact_force_n,
    ]
    .iter()
    .map(|v| f(*v))
    .collect();
    r.push(s.mode.name().into());
    r.push(f(s.min_pressure_pa));
    let names = ["slew", "luff", "telescope"];
    let open: Vec<&str> = (0..3).filter(|k| s.relief_open[*k]).map(|k| names[k]).collect();
    r.push(open.join("+"));
    r.push(s.alarms.names());
    r
}

/// Peak values of one signal.
#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

impl Range {
    fn new() -> Self {
        Self {
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }
    fn add(&mut self, v: f64) {
        self.min = self.min.min(v);
        self.max = self.max.max(v);
    }
}

/// `summary.json`: the run's key figures (documented in the README).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub scenario: String,
    /// "completed", "interrupted" or "error: …"
    pub status: String,
    pub simulated_s: f64,
    pub dt_s: f64,
    pub steps: u64,
    pub wall_time_s: f64,
    pub real_time_factor: f64,
    pub motor_speed_rad_s: Range,
    pub slew_rate_rpm: Range,
    pub luff_cyl_vel_m_s: Range,
    pub tele_cyl_vel_m_s: Range,
    pub p_pump_bar: Range,
    pub p_slew_a_bar: Range,
    pub p_slew_b_bar: Range,
    pub p_luff_a_bar: Range,
    pub p_luff_b_bar: Range,
    pub p_tele_a_bar: Range,
    pub p_tele_b_bar: Range,
    /// Lowest absolute pressure of any node, Pa (never below zero).
    pub min_pressure_pa: f64,
    pub contact_force_n: Range,
    pub newton_iterations_per_step: f64,
    pub unconverged_steps: u64,
    /// Controller preset of the run.
    pub controller: String,
    /// Spec §8: 1 − p-p(tip, world) / p-p(vessel), per axis, after `settle_s`
    /// (null when the vessel does not move along that axis).
    pub settle_s: f64,
    pub compensation_x: Option<f64>,
    pub compensation_z: Option<f64>,
    /// Peak-to-peak tip motion in the world after `settle_s`, m.
    pub residual_tip_range_x_m: f64,
    pub residual_tip_range_z_m: f64,
    /// Peak-to-peak vessel motion after `settle_s`, m.
    pub vessel_range_x_m: f64,
    pub vessel_range_z_m: f64,
    /// Contact force after `settle_s`, N.
    pub contact_force_after_settle_n: ForceStats,
    /// First time the bumper left the platform after touching it, s.
    pub first_contact_loss_t_s: Option<f64>,
    /// Every alarm raised: when first, and for how long in all.
    pub alarms: BTreeMap<String, AlarmStat>,
    /// Mode requests the controller refused, with the time and the reason.
    pub refusals: Vec<String>,
}

#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct ForceStats {
    pub min: f64,
    pub mean: f64,
    pub max: f64,
}

#[derive(Debug, Clone, Copy, Serialize, PartialEq)]
pub struct AlarmStat {
    pub first_t_s: f64,
    pub active_s: f64,
}

/// The window the compensation figures skip (spec §8: after the first 3 s), s.
pub const SETTLE_S: f64 = 3.0;

/// Runs a scenario and writes its outputs into `opts.out_dir`.
pub fn run(scenario: &Scenario, opts: &RunOptions, interrupt: &AtomicBool) -> Result<Summary, RunError> {
    let scene = opts.scene.load(&scenario.vessel)?;
    let dt = opts.dt_s.unwrap_or(scene.params.simulation.dt_s);
    let duration = opts.duration_s.unwrap_or(scenario.duration_s);
    if !(dt.is_finite() && dt > 0.0 && dt <= 0.01) {
        return Err(RunError::Option(format!("--dt {dt}: the step must be in (0, 0.01] s")));
    }
    if !(duration.is_finite() && duration > 0.0) {
        return Err(RunError::Option(format!(
            "--duration {duration}: must be a positive number of seconds"
        )));
    }
    if !(opts.sample_hz.is_finite() && opts.sample_hz > 0.0 && opts.sample_hz <= 1.0 / dt + 1e-9) {
        return Err(RunError::Option(format!(
            "--sample-hz {}: must be positive and at most the step rate {:.0} Hz",
            opts.sample_hz,
            1.0 / dt
        )));
    }
    let out = &opts.out_dir;
    let out_err = |p: &Path, e: &dyn std::fmt::Display| RunError::Output {
        path: p.display().to_string(),
        error: e.to_string(),
    };
    std::fs::create_dir_all(out).map_err(|e| out_err(out, &e))?;
    let trace_path = out.join("trace.csv");
    let file = std::fs::File::create(&trace_path).map_err(|e| out_err(&trace_path, &e))?;
    let mut csv = csv::Writer::from_writer(std::io::BufWriter::new(file));
    csv.write_record(COLUMNS).map_err(|e| out_err(&trace_path, &e))?;

    let mut sim = rig_for(scenario, scene, dt, opts.controller.as_deref())?;
    let steps = (duration / dt).round() as u64;
    let every = ((1.0 / dt) / opts.sample_hz).round().max(1.0) as u64;
    let mut samples: Vec<Sample> = Vec::with_capacity((steps / every + 2) as usize);
    let mut next_event = 0;
    let start = Instant::now();
    let mut bar: Option<indicatif::ProgressBar> = None;
    let mut outcome: Result<(), RunError> = Ok(());
    let record = |s: Sample,
                  csv: &mut csv::Writer<std::io::BufWriter<std::fs::File>>,
                  samples: &mut Vec<Sample>|
     -> Result<(), RunError> {
        csv.write_record(row(&s)).map_err(|e| out_err(&trace_path, &e))?;
        samples.push(s);
        Ok(())
    };
    // one sample per step serves the extremes and, every `every` steps, the trace
    let mut peaks = Peaks::new();
    let mut refusals = Vec::new();
    apply_events(scenario, &mut sim, &mut next_event, &mut refusals);
    let first = sim.sample();
    peaks.add(&first);
    record(first, &mut csv, &mut samples)?;
    for k in 1..=steps {
        if let Err(e) = sim.step() {
            outcome = Err(e.into());
            break;
        }
        apply_events(scenario, &mut sim, &mut next_event, &mut refusals);
        let sample = sim.sample();
        peaks.add(&sample);
        if k % every == 0 || k == steps {
            if let Err(e) = record(sample, &mut csv, &mut samples) {
                outcome = Err(e);
                break;
            }
        }
        if interrupt.load(Ordering::Relaxed) {
            outcome = Err(RunError::Interrupted(sim.t_s()));
            break;
        }
        if opts.progress && k % 500 == 0 {
            if bar.is_none()
                && start.elapsed().as_secs_f64() > 1.0
                && std::io::IsTerminal::is_terminal(&std::io::stderr())
            {
                let b = indicatif::ProgressBar::new(steps);
                b.set_style(
                    indicatif::ProgressStyle::with_template("{bar:40} {percent}% simulated, eta {eta}")
                        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
                );
                bar = Some(b);
            }
            if let Some(b) = &bar {
                b.set_position(k);
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let wall = start.elapsed().as_secs_f64();
    csv.flush().map_err(|e| out_err(&trace_path, &e))?;
    drop(csv);
    let status = match &outcome {
        Ok(()) => "completed".to_string(),
        Err(RunError::Interrupted(_)) => "interrupted".to_string(),
        Err(e) => format!("error: {e}"),
    };
    let summary = summarise(&scenario.name, status, &sim, &peaks, dt, wall, refusals);
    let summary_path = out.join("summary.json");
    let json = serde_json::to_string_pretty(&summary).map_err(|e| out_err(&summary_path, &e))?;
    std::fs::File::create(&summary_path)
        .and_then(|mut f| f.write_all(json.as_bytes()))
        .map_err(|e| out_err(&summary_path, &e))?;
    write_plots(out, &scenario.name, &samples)?;
    outcome.map(|_| summary)
}

/// The rig a scenario starts from: initial joints, load, platform, the
/// scenario's control settings and the preset (`controller` overrides the
/// scenario's, which overrides the parameter file's default).
pub fn rig_for(scenario: &Scenario, scene: Scene, dt: f64, controller: Option<&str>) -> Result<Rig, RunError> {
    let i = &scenario.initial;
    let q0 = Vector3::new(i.slew_deg.to_radians(), i.luff_deg.to_radians(), i.telescope_m);
    let options = SimOptions {
        dt_s: dt,
        tip_load_kg: scenario.load.tip_mass_kg,
        platform_face_x_m: scenario.platform.face_x_m,
        contact_enabled: scenario.platform.contact,
    };
    let mut scene = scene;
    let control = &mut scene.params.control;
    if let Some(t) = scenario.control.joystick_tau_s {
        control.joystick_tau_s = t;
    }
    if let Some(f) = scenario.control.force_target_n {
        control.force_target_n = f;
    }
    let preset = controller
        .map(str::to_string)
        .or_else(|| scenario.control.preset.clone())
        .unwrap_or_else(|| control.default_preset.clone());
    Rig::new(scene, q0, options, &preset, scenario.mru.clone()).map_err(|e| match e {
        RigError::Sim(e) => RunError::Sim(e),
        RigError::Control(e) => RunError::Control(format!("scenario '{}': control.preset: {e}", scenario.name)),
    })
}

/// Applies the scenario's events that are due at the rig's time; `next` is the
/// first event not yet applied. Refused mode requests are appended to `refusals`.
pub fn apply_events(scenario: &Scenario, rig: &mut Rig, next: &mut usize, refusals: &mut Vec<String>) {
    while let Some(e) = scenario.events.get(*next) {
        if e.t_s > rig.t_s() + 1e-9 {
            break;
        }
        for (k, v) in [e.u_slew, e.u_luff, e.u_tele].into_iter().enumerate() {
            if let Some(v) = v {
                rig.controller.joystick[k] = v;
            }
        }
        if let Some(v) = e.tip_vel_m_s {
            let max = rig.controller.params().tip_speed_max_m_s;
            rig.controller.joystick = v.map(|c| c / max);
        }
        if let Some(mode) = e.mode() {
            if let Err(reason) = rig.request_mode(mode) {
                refusals.push(format!("t = {:.3} s: {reason}", rig.t_s()));
            }
        }
        *next += 1;
    }
}

/// Extremes of the summary's signals over every step (not only the trace rows,
/// which would alias fast transients).
struct Peaks {
    r: [Range; 12],
    min_p: f64,
    /// After the settling window: tip x, tip z, ship x, ship z, force.
    settled: [Range; 5],
    force_sum: f64,
    settled_steps: u64,
    last_t_s: f64,
    was_in_contact: bool,
    first_loss_t_s: Option<f64>,
    alarms: BTreeMap<String, AlarmStat>,
}

impl Peaks {
    fn new() -> Self {
        Self {
            r: [Range::new(); 12],
            min_p: f64::INFINITY,
            settled: [Range::new(); 5],
            force_sum: 0.0,
            settled_steps: 0,
            last_t_s: 0.0,
            was_in_contact: false,
            first_loss_t_s: None,
            alarms: BTreeMap::new(),
        }
    }
    fn add(&mut self, s: &Sample) {
        let dt = s.t_s - self.last_t_s;
        self.last_t_s = s.t_s;
        if s.t_s >= SETTLE_S - 1e-9 {
            let vals = [
                s.tip_in_world.x,
                s.tip_in_world.z,
                s.ship[0],
                s.ship[2],
                s.contact_force_n,
            ];
            for (r, v) in self.settled.iter_mut().zip(vals) {
                r.add(v);
            }
            self.force_sum += s.contact_force_n;
            self.settled_steps += 1;
        }
        let in_contact = s.contact_force_n > 0.0;
        if self.was_in_contact && !in_contact && self.first_loss_t_s.is_none() {
            self.first_loss_t_s = Some(s.t_s);
        }
        self.was_in_contact = in_contact;
        for a in s.alarms.iter() {
            let stat = self.alarms.entry(a.name().to_string()).or_insert(AlarmStat {
                first_t_s: s.t_s,
                active_s: 0.0,
            });
            stat.active_s += dt;
        }
        let vals = [
            s.motor_speed_rad_s,
            s.qd[0] * 60.0 / std::f64::consts::TAU,
            s.luff_cyl_vel_m_s,
            s.tele_cyl_vel_m_s,
            s.p_pump_pa / 1e5,
            s.p_slew_a_pa / 1e5,
            s.p_slew_b_pa / 1e5,
            s.p_luff_a_pa / 1e5,
            s.p_luff_b_pa / 1e5,
            s.p_tele_a_pa / 1e5,
            s.p_tele_b_pa / 1e5,
            s.contact_force_n,
        ];
        for (k, v) in vals.iter().enumerate() {
            self.r[k].add(*v);
        }
        self.min_p = self.min_p.min(s.min_pressure_pa);
    }
}

fn summarise(
    name: &str,
    status: String,
    rig: &Rig,
    peaks: &Peaks,
    dt: f64,
    wall: f64,
    refusals: Vec<String>,
) -> Summary {
    let sim = &rig.plant;
    let r = &peaks.r;
    let st = &peaks.settled;
    let ptp = |r: &Range| if r.max >= r.min { r.max - r.min } else { f64::NAN };
    let ratio = |tip: &Range, ship: &Range| {
        let s = ptp(ship);
        (s > 1e-9).then(|| 1.0 - ptp(tip) / s)
    };
    let n = peaks.settled_steps.max(1) as f64;
    let steps = (sim.t_s / dt).round() as u64;
    Summary {
        scenario: name.to_string(),
        status,
        simulated_s: sim.t_s,
        dt_s: dt,
        steps,
        wall_time_s: wall,
        real_time_factor: if wall > 0.0 { sim.t_s / wall } else { f64::INFINITY },
        motor_speed_rad_s: r[0],
        slew_rate_rpm: r[1],
        luff_cyl_vel_m_s: r[2],
        tele_cyl_vel_m_s: r[3],
        p_pump_bar: r[4],
        p_slew_a_bar: r[5],
        p_slew_b_bar: r[6],
        p_luff_a_bar: r[7],
        p_luff_b_bar: r[8],
        p_tele_a_bar: r[9],
        p_tele_b_bar: r[10],
        min_pressure_pa: peaks.min_p,
        contact_force_n: r[11],
        newton_iterations_per_step: sim.net.newton_iterations as f64 / steps.max(1) as f64,
        unconverged_steps: sim.net.unconverged_steps,
        controller: rig.controller.preset_name().to_string(),
        settle_s: SETTLE_S,
        compensation_x: ratio(&st[0], &st[2]),
        compensation_z: ratio(&st[1], &st[3]),
        residual_tip_range_x_m: ptp(&st[0]),
        residual_tip_range_z_m: ptp(&st[1]),
        vessel_range_x_m: ptp(&st[2]),
        vessel_range_z_m: ptp(&st[3]),
        contact_force_after_settle_n: ForceStats {
            min: st[4].min,
            mean: peaks.force_sum / n,
            max: st[4].max,
        },
        first_contact_loss_t_s: peaks.first_loss_t_s,
        alarms: peaks.alarms.clone(),
        refusals,
    }
}

fn write_plots(out: &Path, name: &str, samples: &[Sample]) -> Result<(), RunError> {
    let series = |label: &str, f: &dyn Fn(&Sample) -> f64| {
        (
            label.to_string(),
            samples.iter().map(|s| (s.t_s, f(s))).collect::<Vec<_>>(),
        )
    };
    let panel = |title: &str, series: Vec<(String, Vec<(f64, f64)>)>| Panel {
        title: title.into(),
        series,
    };
    let plots = [
        (
            "actuators.png",
            vec![
                panel(
                    "slew rate (rpm) and valve signals",
                    vec![
                        series("slew rpm", &|s| s.qd[0] * 60.0 / std::f64::consts::TAU),
                        series("u_slew", &|s| s.u[0]),
                        series("u_luff", &|s| s.u[1]),
                        series("u_tele", &|s| s.u[2]),
                    ],
                ),
                panel(
                    "cylinder velocities (m/s)",
                    vec![
                        series("luff cylinder", &|s| s.luff_cyl_vel_m_s),
                        series("telescopic cylinder", &|s| s.tele_cyl_vel_m_s),
                    ],
                ),
                panel(
                    "joints (rad, m)",
                    vec![
                        series("slew rad", &|s| s.q[0]),
                        series("luff rad", &|s| s.q[1]),
                        series("telescope m", &|s| s.q[2]),
                    ],
                ),
            ],
        ),
        (
            "pressures.png",
            vec![
                panel(
                    "pump and slew lines (bar)",
                    vec![
                        series("pump", &|s| s.p_pump_pa / 1e5),
                        series("slew A", &|s| s.p_slew_a_pa / 1e5),
                        series("slew B", &|s| s.p_slew_b_pa / 1e5),
                    ],
                ),
                panel(
                    "luffing cylinder (bar)",
                    vec![
                        series("piston side", &|s| s.p_luff_a_pa / 1e5),
                        series("rod side", &|s| s.p_luff_b_pa / 1e5),
                    ],
                ),
                panel(
                    "telescopic cylinder (bar)",
                    vec![
                        series("piston side", &|s| s.p_tele_a_pa / 1e5),
                        series("rod side", &|s| s.p_tele_b_pa / 1e5),
                    ],
                ),
            ],
        ),
        (
            "tip.png",
            vec![
                panel(
                    "tip and ship, world x (m)",
                    vec![series("tip x", &|s| s.tip_in_world.x), series("ship x", &|s| s.ship[0])],
                ),
                panel(
                    "tip and ship, world z (m)",
                    vec![series("tip z", &|s| s.tip_in_world.z), series("ship z", &|s| s.ship[2])],
                ),
                panel("contact force (N)", vec![series("contact", &|s| s.contact_force_n)]),
            ],
        ),
    ];
    for (file, panels) in plots {
        let path = out.join(file);
        plot_panels(&path, &format!("{name}: {file}"), &panels).map_err(|e| RunError::Output {
            path: path.display().to_string(),
            error: e,
        })?;
    }
    Ok(())
}
