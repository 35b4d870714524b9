//! An exercise as it runs: the scorer attached to a live session (the
//! window's), fed with every action the session receives, and the view the
//! panels show (the briefing, the objectives with their times, the score at
//! the end).

use super::{Exercise, ScoreReport, Scorer};
use crate::drive::session::{AppliedAction, Flow, Session, Sink};

/// What the panels show of a running exercise.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ExerciseView {
    pub name: String,
    pub title: String,
    pub briefing: String,
    /// Each objective's text and when it was met, s.
    pub objectives: Vec<(String, Option<f64>)>,
    /// Time allowed, s, and time so far.
    pub duration_s: f64,
    pub t_s: f64,
    /// The score as it stands and the most there is, points.
    pub points_now: f64,
    pub points_max: f64,
    /// The final score, once the time is up.
    pub finished: Option<ScoreReport>,
    /// The seats it needs connected before it starts.
    pub seats: Vec<String>,
    /// Who trains, when the session names them (the training record's).
    #[serde(default)]
    pub trainee: Option<crate::drive::records::Person>,
}

/// A scorer following a live session.
pub struct LiveExercise {
    exercise: Exercise,
    scorer: Scorer,
    finished: Option<ScoreReport>,
}

impl LiveExercise {
    /// Starts following `session` (at its start) for `exercise`; it sees
    /// the session's actions and steps as a sink on its driver.
    pub fn attach(exercise: Exercise, session: &Session) -> Self {
        let scorer = Scorer::new(&exercise, session);
        Self {
            exercise,
            scorer,
            finished: None,
        }
    }

    pub fn exercise(&self) -> &Exercise {
        &self.exercise
    }

    /// Ends the exercise now (the instructor's "end"): the score as it
    /// stands is the final one (with the actions the driver has handed
    /// over). Nothing once it has finished.
    pub fn end_now(&mut self) {
        if self.finished.is_none() {
            self.finished = Some(self.scorer.report(&self.exercise));
        }
    }

    /// Whether the time allowed is up.
    pub fn is_finished(&self) -> bool {
        self.finished.is_some()
    }

    pub fn view(&self) -> ExerciseView {
        ExerciseView {
            name: self.exercise.name.clone(),
            title: self.exercise.title.clone(),
            briefing: self.exercise.briefing.clone(),
            seats: self.exercise.seats.clone(),
            objectives: self.scorer.objectives().map(|(o, t)| (o.text.clone(), t)).collect(),
            duration_s: self.exercise.scenario.duration_s,
            t_s: self.scorer.t_s(),
            points_now: self.scorer.report(&self.exercise).total,
            points_max: self.exercise.max_points(),
            finished: self.finished.clone(),
            trainee: None,
        }
    }
}

/// On the driver: each action the session receives, the session's new state
/// after each step, and the score once the time is up (the run stops there,
/// at the step that ends the exercise).
impl Sink for LiveExercise {
    fn action(&mut self, _session: &Session, applied: &AppliedAction) {
        self.scorer.observe_action(applied);
    }

    fn after_step(&mut self, session: &Session) -> Flow {
        self.scorer.observe(session);
        if self.finished.is_none() && session.t_s() >= self.exercise.scenario.duration_s - 0.5 * session.dt_s() {
            self.finished = Some(self.scorer.report(&self.exercise));
            return Flow::Stop;
        }
        Flow::Continue
    }
}
