//! `serve`, and the `--serve` of `window` and `exercise`: the instructor
//! console beside a session.

use anyhow::{Context, Result};
use gangway_sim::drive::exercise::Exercise;
use gangway_sim::drive::live::sim_thread;
use gangway_sim::drive::scenario::Scenario;
use gangway_sim::serve::{listen_address, Server, SessionLink, Tokens, DEFAULT_ADDR};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The console server's options, as `window` and `exercise` take them.
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct ServeFlags {
    /// Serve the instructor console beside the session, on ADDR (default 127.0.0.1:8765)
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = DEFAULT_ADDR)]
    pub(crate) serve: Option<String>,
    #[command(flatten)]
    pub(crate) access: Access,
}

/// Who may reach the console, and with which tokens.
#[derive(clap::Args, Debug, Clone)]
pub(crate) struct Access {
    /// Listen on an address that answers the network, not only this machine
    /// (put TLS in front: see the book)
    #[arg(long)]
    pub(crate) allow_remote: bool,
    /// Read the three role tokens from FILE (`instructor = "…"`, `operator = "…"`,
    /// `viewer = "…"`) instead of drawing random ones
    #[arg(long, value_name = "FILE")]
    pub(crate) token_file: Option<PathBuf>,
}

impl Access {
    /// The address and the tokens for `asked`.
    pub(crate) fn config(&self, asked: Option<&str>) -> Result<(SocketAddr, Tokens)> {
        let addr = listen_address(asked, self.allow_remote)?;
        let tokens = match &self.token_file {
            Some(f) => Tokens::from_file(f)?,
            None => Tokens::random()?,
        };
        Ok((addr, tokens))
    }
}

impl ServeFlags {
    /// The window's `--serve` flags: where its console listens and who may
    /// connect, or `None` when it serves none.
    #[cfg(feature = "gui")]
    pub(crate) fn config(&self) -> Result<Option<(SocketAddr, Tokens)>> {
        self.serve.as_deref().map(|a| self.access.config(Some(a))).transpose()
    }
}

#[derive(clap::Args, Debug, Clone)]
pub(crate) struct ServeArgs {
    /// A built-in scenario or exercise, or a path to a scenario or exercise TOML file
    pub(crate) name: String,
    /// The address to serve the console on, as `window --serve ADDR` takes it
    // (`alias`: the flag's older name, still read, no longer shown)
    #[arg(long = "serve", alias = "listen", value_name = "ADDR", default_value = DEFAULT_ADDR)]
    pub(crate) addr: String,
    #[command(flatten)]
    pub(crate) access: Access,
    /// Controller preset (reference, enhanced)
    #[arg(long)]
    pub(crate) controller: Option<String>,
    /// Record nothing (by default the session is recorded into recordings/)
    #[arg(long)]
    pub(crate) no_record: bool,
    /// Stop after this many seconds of wall time (default: at Ctrl-C or SIGTERM)
    #[arg(long, value_name = "S")]
    pub(crate) for_s: Option<f64>,
    #[command(flatten)]
    pub(crate) trainee: crate::records::TraineeFlags,
}

/// An exercise where the name is one, else a scenario.
fn session_of(name: &str) -> Result<(Scenario, Option<Exercise>)> {
    if gangway_sim::drive::exercise::BUILTIN.iter().any(|(n, _)| *n == name) {
        let e = Exercise::load(name)?;
        return Ok((e.scenario.clone(), Some(e)));
    }
    // a file is an exercise when it reads as one
    if std::path::Path::new(name).is_file() {
        if let Ok(e) = Exercise::load(name) {
            return Ok((e.scenario.clone(), Some(e)));
        }
    }
    Ok((
        Scenario::load(name).with_context(|| format!("{name}: neither a scenario nor an exercise"))?,
        None,
    ))
}

/// `gangway-sim serve`: the session paced at 1× with no window, and the console.
pub(crate) fn serve(source: gangway_sim::plant::scene::SceneSource, a: &ServeArgs) -> Result<()> {
    if let Some(s) = a.for_s {
        anyhow::ensure!(s.is_finite() && s > 0.0, "--for-s {s}: a time in s, above 0");
    }
    let (addr, tokens) = a.access.config(Some(&a.addr))?;
    let (scenario, exercise) = session_of(&a.name)?;
    let record_dir = (!a.no_record).then(|| PathBuf::from(gangway_sim::drive::record::DEFAULT_DIR));
    let trainee = a.trainee.trainee()?;
    anyhow::ensure!(
        trainee.is_none() || exercise.is_some(),
        "--trainee: {} is a scenario, not an exercise; only an exercise's attempts go into the training record",
        a.name
    );
    let sim = sim_thread::spawn(
        source,
        scenario,
        a.controller.clone(),
        record_dir,
        exercise,
        trainee,
        None,
    )?;
    // the console's records page reads the record an attempt would go into
    let link = SessionLink {
        records: a.trainee.records.path().ok(),
        ..SessionLink::of(&sim)
    };
    let server = Server::start(link, addr, tokens)?;
    outln!("{}", server.banner().trim_end());
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed));
    let started = Instant::now();
    let mut failed = false;
    while !stop.load(Ordering::Relaxed) && a.for_s.is_none_or(|s| started.elapsed().as_secs_f64() < s) {
        std::thread::sleep(Duration::from_millis(50));
        if let (Some(f), false) = (&sim.latest().status.failure, failed) {
            failed = true;
            eprintln!(
                "gangway-sim serve: the simulation stopped (the console can restart it): {}",
                f.lines().next().unwrap_or("")
            );
        }
    }
    let status = sim.latest().status.clone();
    drop(server);
    // the simulation thread stops and closes its recording whole
    drop(sim);
    if let Some(r) = status.recording {
        outln!("{r}");
    }
    Ok(())
}
