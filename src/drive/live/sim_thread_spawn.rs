//! Starting the simulation thread: on a scenario, or from a recording to
//! take over or to play back.

use super::*;

pub(super) fn start(
    source: &SceneSource,
    scenario: Scenario,
    choice: VesselChoice,
    controller: Option<String>,
) -> Result<Session, SimThreadError> {
    let vessel = vessel_config(choice, &scenario.vessel);
    let scenario = scenario.with_vessel(vessel)?;
    Ok(Session::load(
        scenario,
        source,
        &SessionOptions { dt_s: None, controller },
    )?)
}

/// A window session that starts from a recording.
pub enum FromRecording {
    /// Goes on live from the recorded state at `step`.
    TakeOver {
        recording: crate::drive::record::Recording,
        /// The recording's path (the new recording references it).
        path: String,
        step: u64,
    },
    /// Plays the recording back, with a timeline (a take-over on request).
    Replay {
        recording: crate::drive::record::Recording,
        path: String,
    },
}

/// Starts the thread on `scenario` with the scene from `source`; fails (with the
/// reason) if the session cannot be built.
/// `record_dir`: where the sessions are recorded (`None`: not recorded);
/// `trainee`: who trains in an exercise session, and the record it goes into.
pub fn spawn(
    source: SceneSource,
    scenario: Scenario,
    controller: Option<String>,
    record_dir: Option<std::path::PathBuf>,
    exercise: Option<crate::drive::exercise::Exercise>,
    trainee: Option<Trainee>,
    from_recording: Option<FromRecording>,
) -> Result<SimHandle, SimThreadError> {
    let (cmd_tx, cmd_rx) = channel::<Command>();
    let (sample_tx, sample_rx) = channel::<Sample>();
    let (ready_tx, ready_rx) = channel::<Result<Latest, SimThreadError>>();
    let stop = Arc::new(AtomicBool::new(false));
    let stop_flag = stop.clone();
    let join = std::thread::Builder::new()
        .name("simulation".into())
        .spawn(move || {
            let mut t = match SimThread::new(source, scenario, controller, sample_tx) {
                Ok(t) => t,
                Err(e) => {
                    let _ = ready_tx.send(Err(e));
                    return;
                }
            };
            if exercise.is_some() {
                // the session waits, paused, until the trainee has read the briefing
                t.paused = true;
            }
            t.set_exercise(exercise);
            t.trainee = trainee;
            t.record_dir = record_dir;
            let started = match from_recording {
                Some(FromRecording::TakeOver { recording, path, step }) => t.take_over(&recording, &path, step),
                Some(FromRecording::Replay { recording, path }) => t.open_replay(recording, &path),
                None => {
                    t.start_recording();
                    Ok(())
                }
            };
            if let Err(e) = started {
                let _ = ready_tx.send(Err(e));
                return;
            }
            let latest = Arc::new(Mutex::new(t.publish()));
            let _ = ready_tx.send(Ok(latest.clone()));
            while !stop_flag.load(Ordering::Relaxed) {
                while let Ok(cmd) = cmd_rx.try_recv() {
                    t.handle(cmd);
                }
                t.advance();
                let p = t.publish();
                match latest.lock() {
                    Ok(mut g) => *g = p,
                    Err(poisoned) => *poisoned.into_inner() = p,
                }
                std::thread::sleep(t.nap());
            }
            t.stop_recording();
        })
        .map_err(SimThreadError::Spawn)?;
    let latest = ready_rx.recv().map_err(|_| SimThreadError::Ended)??;
    Ok(SimHandle {
        commands: cmd_tx,
        latest,
        samples: sample_rx,
        stop,
        join: Some(join),
    })
}
