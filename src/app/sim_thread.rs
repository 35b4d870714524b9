//! The simulation thread: steps the rig at its fixed step, paced to wall time ×
//! speed, applies the UI's commands, and publishes the latest status without
//! ever waiting for the renderer (a slow frame never slows the simulation).

use crate::runner::{apply_events, rig_for};
use crate::scenario::Scenario;
use crate::scene::SceneSource;
use crate::sim::{Rig, Sample};
use crate::ui::{Command, Status, VesselChoice};
use crate::vessel::{RegularConfig, VesselConfig};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// What the simulation thread publishes (the latest wins).
#[derive(Debug, Clone)]
pub struct Published {
    pub status: Status,
    /// The vessel motion in use (the renderer draws the same sea).
    pub vessel: VesselConfig,
    /// Counts resets, so the renderer knows when to rebuild its sea.
    pub epoch: u64,
}

pub struct SimHandle {
    pub commands: Sender<Command>,
    pub latest: Arc<Mutex<Arc<Published>>>,
    /// Samples at 50 Hz of simulated time, for the plots.
    pub samples: Receiver<Sample>,
    stop: Arc<AtomicBool>,
    join: Option<JoinHandle<()>>,
}

impl SimHandle {
    /// The latest status (a pointer copy under a lock held for nanoseconds).
    pub fn latest(&self) -> Arc<Published> {
        match self.latest.lock() {
            Ok(g) => g.clone(),
            Err(p) => p.into_inner().clone(),
        }
    }
}

impl Drop for SimHandle {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(j) = self.join.take() {
            let _ = j.join();
        }
    }
}

/// The vessel configuration a panel choice stands for.
pub fn vessel_config(choice: VesselChoice, scenario: &VesselConfig) -> VesselConfig {
    match choice {
        VesselChoice::Scenario => scenario.clone(),
        VesselChoice::Still => VesselConfig::Still,
        VesselChoice::Regular => VesselConfig::Regular(RegularConfig::reference()),
        VesselChoice::Irregular { hs_m, tp_s } => toml::from_str(&format!(
            "kind = \"irregular\"\nhs_m = {hs_m}\ntp_s = {tp_s}\nseed = 1\n"
        ))
        .unwrap_or(VesselConfig::Still),
    }
}

struct Session {
    rig: Rig,
    scenario: Scenario,
    choice: VesselChoice,
    next_event: usize,
    refusals: Vec<String>,
    refusal: Option<String>,
    epoch: u64,
}

fn start_session(
    source: &SceneSource,
    scenario: Scenario,
    choice: VesselChoice,
    controller: Option<&str>,
    epoch: u64,
) -> Result<Session, String> {
    let mut scenario = scenario;
    scenario.vessel = vessel_config(choice, &scenario.vessel);
    let scene = source.load(&scenario.vessel).map_err(|e| e.to_string())?;
    let dt = scene.params.simulation.dt_s;
    let mut rig = rig_for(&scenario, scene, dt, controller).map_err(|e| e.to_string())?;
    let mut next_event = 0;
    let mut refusals = Vec::new();
    apply_events(&scenario, &mut rig, &mut next_event, &mut refusals);
    Ok(Session {
        rig,
        scenario,
        choice,
        next_event,
        refusal: refusals.last().cloned(),
        refusals,
        epoch,
    })
}

/// Starts the thread on `scenario` with the scene from `source`; fails (with the
/// reason) if the rig cannot be built.
pub fn spawn(source: SceneSource, scenario: Scenario, controller: Option<String>) -> Result<SimHandle, String> {
    let (cmd_tx, cmd_rx) = channel::<Command>();
    let (sample_tx, sample_rx) = channel::<Sample>();
    type Latest = Arc<Mutex<Arc<Published>>>;
    let (ready_tx, ready_rx) = channel::<Result<Latest, String>>();
    let stop = Arc::new(AtomicBool::new(false));
    let stop_flag = stop.clone();
    let join = std::thread::Builder::new()
        .name("simulation".into())
        .spawn(move || {
            // the scenario the window opened on (it may be a file: a reset by its name reuses it)
            let original = scenario.clone();
            let mut s = match start_session(&source, scenario, VesselChoice::Scenario, controller.as_deref(), 0) {
                Ok(s) => s,
                Err(e) => {
                    let _ = ready_tx.send(Err(e));
                    return;
                }
            };
            let publish = |s: &Session, paused: bool, speed: f64, drift: f64| {
                let mut status = Status::from_rig(&s.rig, &s.scenario.name, s.choice);
                if !status.scenarios.contains(&original.name) {
                    status.scenarios.insert(0, original.name.clone());
                }
                status.refusal = s.refusal.clone();
                status.paused = paused;
                status.speed = speed;
                status.drift_pct = drift;
                Arc::new(Published {
                    status,
                    vessel: s.scenario.vessel.clone(),
                    epoch: s.epoch,
                })
            };
            let latest = Arc::new(Mutex::new(publish(&s, false, 1.0, 0.0)));
            let _ = ready_tx.send(Ok(latest.clone()));
            let dt = s.rig.plant.options.dt_s;
            let sample_every = (0.02 / dt).round().max(1.0) as u64;
            let mut steps: u64 = 0;
            let (mut paused, mut speed) = (false, 1.0f64);
            // pacing anchor: wall time and simulated time when the pace last changed
            let (mut wall0, mut sim0) = (Instant::now(), s.rig.t_s());
            let mut failed = false;
            while !stop_flag.load(Ordering::Relaxed) {
                let mut single_step = false;
                while let Ok(cmd) = cmd_rx.try_recv() {
                    match cmd {
                        Command::SetMode(m) => s.refusal = s.rig.request_mode(m).err(),
                        Command::Joystick(axes) => s.rig.controller.joystick = axes,
                        Command::SetPreset(p) => {
                            s.refusal = s.rig.controller.set_preset(&p).err().map(|e| e.to_string());
                        }
                        Command::SetGains(g) => s.rig.controller.gains = *g,
                        Command::SetForceTarget(f) => s.rig.controller.force_target_n = f.clamp(100.0, 50_000.0),
                        Command::Pause(p) => paused = p,
                        Command::SingleStep => single_step = true,
                        Command::Speed(v) => speed = v.clamp(0.25, 4.0),
                        Command::Reset { scenario, vessel } => {
                            let loaded = if scenario == original.name {
                                Ok(original.clone())
                            } else {
                                Scenario::load(&scenario).map_err(|e| e.to_string())
                            };
                            let next = loaded.and_then(|sc| {
                                start_session(&source, sc, vessel, Some(s.rig.controller.preset_name()), s.epoch + 1)
                            });
                            match next {
                                Ok(n) => {
                                    s = n;
                                    failed = false;
                                }
                                Err(e) => s.refusal = Some(format!("reset failed: {e}")),
                            }
                        }
                    }
                    (wall0, sim0) = (Instant::now(), s.rig.t_s());
                }
                let mut stepped = 0u32;
                let mut advance = |s: &mut Session, failed: &mut bool| {
                    if *failed {
                        return;
                    }
                    if let Err(e) = s.rig.step() {
                        s.refusal = Some(format!("the simulation stopped: {e}"));
                        *failed = true;
                        return;
                    }
                    apply_events(&s.scenario, &mut s.rig, &mut s.next_event, &mut s.refusals);
                    steps += 1;
                    if steps.is_multiple_of(sample_every) {
                        let _ = sample_tx.send(s.rig.sample());
                    }
                };
                if paused {
                    if single_step {
                        advance(&mut s, &mut failed);
                    }
                    (wall0, sim0) = (Instant::now(), s.rig.t_s());
                } else {
                    let target = sim0 + wall0.elapsed().as_secs_f64() * speed;
                    // catch up, but at most 0.25 s of simulation per pass
                    while s.rig.t_s() + 0.5 * dt < target && stepped < (0.25 / dt) as u32 && !failed {
                        advance(&mut s, &mut failed);
                        stepped += 1;
                    }
                }
                let wall = wall0.elapsed().as_secs_f64();
                let drift = if wall > 0.5 && !paused {
                    100.0 * ((sim0 + wall * speed) - s.rig.t_s()) / (wall * speed)
                } else {
                    0.0
                };
                let p = publish(&s, paused, speed, drift);
                match latest.lock() {
                    Ok(mut g) => *g = p,
                    Err(poisoned) => *poisoned.into_inner() = p,
                }
                std::thread::sleep(Duration::from_millis(if paused || failed { 10 } else { 2 }));
            }
        })
        .map_err(|e| format!("cannot start the simulation thread: {e}"))?;
    let latest = ready_rx
        .recv()
        .map_err(|_| "the simulation thread ended before it started".to_string())??;
    Ok(SimHandle {
        commands: cmd_tx,
        latest,
        samples: sample_rx,
        stop,
        join: Some(join),
    })
}
