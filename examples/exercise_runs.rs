//! Writes the scripted trainee runs of each built-in exercise, one good and
//! one bad, as recordings in `tests/data/exercises/` (what `tests/exercise.rs`
//! scores). Run it after a change of the model's answers or of an exercise:
//! `cargo run --release --example exercise_runs` (`-- NAME`: one exercise's).

use gangway_sim::drive::exercise::Exercise;
use gangway_sim::drive::record::{Header, Recorder};
use gangway_sim::drive::session::{Action, Session, SessionOptions};
use gangway_sim::plant::control::Mode;
use gangway_sim::plant::scene::SceneSource;

/// A trainee: what to do at this state (an empty list: nothing new).
type Trainee = Box<dyn FnMut(&Session) -> Vec<Action>>;

fn gap_m(s: &Session) -> f64 {
    let face = s.rig().plant.platform_face_x_m().unwrap_or(f64::INFINITY);
    face - s.sample().tip_in_world.x
}

/// Sends `want` when it differs from what was last sent.
fn once(last: &mut Option<Action>, want: Action) -> Vec<Action> {
    if last.as_ref() == Some(&want) {
        return Vec::new();
    }
    *last = Some(want.clone());
    vec![want]
}

/// Approach: AMC at 1 s, out at `speed` m/s, slowed to 0.02 m/s for the last
/// 0.1 m when `careful`, bumper mode at the touch (the careless one keeps
/// pushing for another second first).
fn approach(speed: f64, careful: bool) -> Trainee {
    let mut last = None;
    let mut phase = 0;
    let mut touched = None;
    Box::new(move |s: &Session| {
        let t = s.t_s();
        let smp = s.sample();
        if smp.contact_force_n > 0.0 && touched.is_none() {
            touched = Some(t);
        }
        let pushed_on = touched.is_some_and(|t0| careful || t - t0 >= 1.0);
        match phase {
            0 if t >= 1.0 => {
                phase = 1;
                vec![Action::RequestMode(Mode::Amc)]
            }
            1 if t >= 4.0 => {
                if pushed_on {
                    phase = 2;
                    let mut a = once(&mut last, Action::TipVelocity([0.0; 3]));
                    a.push(Action::RequestMode(Mode::Bumper));
                    return a;
                }
                let v = if careful && gap_m(s) < 0.1 { 0.02 } else { speed };
                once(&mut last, Action::TipVelocity([v, 0.0, 0.0]))
            }
            _ => Vec::new(),
        }
    })
}

/// Does nothing (a transfer held by the system alone).
fn idle() -> Trainee {
    Box::new(|_| Vec::new())
}

/// Acknowledges each warning `delay_s` after it comes, and does nothing else.
fn acknowledge_after(delay_s: f64) -> Trainee {
    let mut since = None;
    Box::new(move |s: &Session| {
        if s.sample().control.safety.state == gangway_sim::plant::safety::SafetyState::Normal {
            since = None;
            return Vec::new();
        }
        let t0 = *since.get_or_insert(s.t_s());
        if s.t_s() - t0 >= delay_s && s.t_s() - t0 < delay_s + s.dt_s() * 0.5 {
            return vec![Action::Acknowledge];
        }
        Vec::new()
    })
}

/// Lifts off at `t_s` whatever the light.
fn lift_off_at(t_s: f64) -> Trainee {
    let mut done = false;
    Box::new(move |s: &Session| {
        if !done && s.t_s() >= t_s {
            done = true;
            return vec![Action::LiftOff];
        }
        Vec::new()
    })
}

/// Reacts to the first warning after `delay_s`: acknowledges and lifts off.
fn react(delay_s: f64) -> Trainee {
    let mut since = None;
    let mut done = false;
    Box::new(move |s: &Session| {
        let state = s.sample().control.safety.state;
        if done || state == gangway_sim::plant::safety::SafetyState::Normal {
            since = None;
            return Vec::new();
        }
        let t0 = *since.get_or_insert(s.t_s());
        if s.t_s() - t0 >= delay_s {
            done = true;
            return vec![Action::Acknowledge, Action::LiftOff];
        }
        Vec::new()
    })
}

/// Disconnect and stow: AMC, back off 0.4 m, joint mode, telescope in, luff down.
fn stow(careful: bool) -> Trainee {
    let mut phase = 0;
    let mut last = None;
    Box::new(move |s: &Session| {
        let t = s.t_s();
        let q = s.sample().joints.position;
        match phase {
            0 if t >= 2.0 => {
                phase = 1;
                if careful {
                    vec![Action::RequestMode(Mode::Amc)]
                } else {
                    // the careless one stops the transfer with the E-stop
                    vec![Action::EStop]
                }
            }
            1 if t >= 3.0 => {
                if gap_m(s) > 0.4 {
                    phase = 2;
                    let mut a = once(&mut last, Action::TipVelocity([0.0; 3]));
                    a.push(Action::RequestMode(Mode::Joint));
                    return a;
                }
                once(&mut last, Action::TipVelocity([-0.1, 0.0, 0.0]))
            }
            2 => {
                let tele = if q[2] > 0.25 { -1.0 } else { 0.0 };
                let luff = if q[1].to_degrees() > -6.0 { -0.6 } else { 0.0 };
                if tele == 0.0 && luff == 0.0 {
                    phase = 3;
                }
                once(&mut last, Action::Joystick([0.0, luff, tele]))
            }
            _ => Vec::new(),
        }
    })
}

fn record(exercise: &str, kind: &str, mut trainee: Trainee) -> Result<(), Box<dyn std::error::Error>> {
    let ex = Exercise::load(exercise)?;
    let source = SceneSource::default();
    let mut session = Session::load(ex.scenario.clone(), &source, &SessionOptions::default())?;
    let mut header = Header::new(&ex.scenario, &source, None, None)?;
    header.exercise = Some(ex.name.clone());
    let path = std::path::PathBuf::from(format!("tests/data/exercises/{exercise}-{kind}.jsonl"));
    std::fs::create_dir_all("tests/data/exercises")?;
    let mut rec = Recorder::create(&path, &header)?;
    let steps = (ex.scenario.duration_s / session.dt_s()).round() as u64;
    while session.steps() < steps {
        for a in trainee(&session) {
            let _ = session.apply(a);
        }
        session.run(session.steps() + 1, &mut [&mut rec])?;
    }
    rec.end(session.steps());
    // the test data keeps the header and the records alone: a replay makes
    // its own checkpoints by a first pass, and the files stay small to read
    let text = std::fs::read_to_string(&path)?;
    let kept: Vec<&str> = text.lines().filter(|l| !l.starts_with("{\"checkpoint\"")).collect();
    std::fs::write(&path, kept.join("\n") + "\n")?;
    println!("{}", path.display());
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // `-- NAME`: that exercise's runs only
    let only = std::env::args().nth(1);
    let runs: Vec<(&str, &str, Trainee)> = vec![
        ("approach-and-connect", "good", approach(0.05, true)),
        ("approach-and-connect", "bad", approach(0.25, false)),
        ("hold-for-transfer", "good", acknowledge_after(2.0)),
        ("hold-for-transfer", "bad", lift_off_at(60.0)),
        ("disconnect-and-stow", "good", stow(true)),
        ("disconnect-and-stow", "bad", stow(false)),
        ("emergency", "good", react(1.5)),
        ("emergency", "bad", idle()),
        ("drift-off", "good", react(1.5)),
        ("drift-off", "bad", idle()),
    ];
    for (exercise, kind, trainee) in runs {
        if only.as_deref().is_none_or(|o| o == exercise) {
            record(exercise, kind, trainee)?;
        }
    }
    Ok(())
}
