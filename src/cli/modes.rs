//! `modes`: the closed loop's linear modes at an instant of a scenario.

use super::Cli;
use anyhow::{Context, Result};
use gangway_sim::plant::sim::modes::{self, LoopMode};

#[derive(clap::Args, Debug, Clone)]
pub(crate) struct ModesArgs {
    /// A built-in scenario or a path to a TOML file
    scenario: String,
    /// The instant to linearise about, s (run there at the scenario's step)
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    at: f64,
    /// Controller preset, overriding the scenario's
    #[arg(long)]
    controller: Option<String>,
    /// Fixed step of the run and of the scheme's map, s (default: the parameter file's)
    #[arg(long, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Controller rates to sample the loop at, Hz (comma-separated)
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "500,4000",
        allow_negative_numbers = true
    )]
    rates: Vec<f64>,
    /// Show modes up to this frequency, Hz
    #[arg(long, default_value_t = 250.0)]
    max_hz: f64,
    /// The part of the loop: slew, luff or telescope (that axis, with the power
    /// unit's supply and return held), or whole
    #[arg(long, default_value = "telescope")]
    part: String,
    /// Print JSON instead of tables
    #[arg(long)]
    json: bool,
}

pub(crate) fn run(cli: &Cli, a: &ModesArgs) -> Result<()> {
    let scenario = gangway_sim::drive::scenario::Scenario::load(&a.scenario)?;
    if !(a.at >= 0.0 && a.at.is_finite()) {
        anyhow::bail!("--at {}: must be a time of the run, s ≥ 0", a.at);
    }
    let opts = gangway_sim::drive::session::SessionOptions {
        dt_s: a.dt,
        controller: a.controller.clone(),
    };
    let mut session = gangway_sim::drive::session::Session::load(scenario, &super::headless::source(cli), &opts)?;
    // to the first control update at or after the time asked for
    let period_steps = session.step_at(session.rig().control_period_s()).max(1);
    let until = session.step_at(a.at).div_ceil(period_steps) * period_steps;
    session
        .run(until, &mut [])
        .with_context(|| format!("running to t = {} s", a.at))?;
    let part = match a.part.as_str() {
        "whole" => modes::Part::Whole,
        name => modes::Part::Axis(
            gangway_sim::plant::control::Axis::parse(name)
                .with_context(|| format!("--part {name}: it is one of slew, luff, telescope, whole"))?,
        ),
    };
    let r = modes::report(session.rig(), part, &a.rates)?;
    if a.json {
        outln!("{}", gangway_sim::output::trace::to_json_pretty(&r)?);
        return Ok(());
    }
    let show = |title: &str, m: &[LoopMode]| {
        outln!("{title}");
        outln!("  {:>9}  {:>7}  part", "f (Hz)", "zeta");
        for m in m.iter().filter(|m| m.frequency_hz <= a.max_hz) {
            outln!("  {:>9.2}  {:>7.3}  {}", m.frequency_hz, m.damping_ratio, m.part);
        }
    };
    outln!(
        "{} at t = {:.3} s, {}, controller {}",
        session.scenario().name,
        r.t_s,
        a.part,
        session.rig().controller.preset_name()
    );
    show("controller in continuous time:", &r.continuous);
    for (rate, m) in &r.sampled {
        show(&format!("sampled at {rate} Hz, plant exact:"), m);
    }
    let (step, rate, m) = &r.scheme;
    show(
        &format!(
            "as the fixed step integrates it (step {} ms, control {rate} Hz):",
            step * 1e3
        ),
        m,
    );
    Ok(())
}
