//! `fmu`: writes an FMI 2.0 co-simulation FMU of the gangway or the vessel.

use super::Cli;
use anyhow::{bail, Context, Result};
use gangway_sim::fmi::{package, variables::Causality, ModelKind};
use std::path::PathBuf;

/// The FMI library's file name as cargo builds it (`fmu/`).
const LIBRARY: &str = "libgangway_fmu.so";

#[derive(clap::Args, Debug, Clone)]
pub(crate) struct FmuArgs {
    /// The package to write (default: MODEL.fmu)
    #[arg(long)]
    out: Option<PathBuf>,
    /// The model: gangway (the whole machine on its vessel) or vessel (a sea
    /// state through the RAO table to the vessel's 6-DOF motion)
    #[arg(long, default_value = "gangway", value_parser = ["gangway", "vessel"])]
    model: String,
    /// The FMI library to package (default: libgangway_fmu.so beside this
    /// program, which `cargo build --release -p gangway-fmu` builds)
    #[arg(long)]
    library: Option<PathBuf>,
}

/// The library to package: the one asked for, or the one beside this program.
fn library(a: &FmuArgs) -> Result<PathBuf> {
    if let Some(p) = &a.library {
        return Ok(p.clone());
    }
    let exe = std::env::current_exe().context("finding this program's folder")?;
    let beside = exe.with_file_name(LIBRARY);
    if beside.is_file() {
        return Ok(beside);
    }
    bail!(
        "no FMI library beside this program ({} is missing): build it with `cargo build --release -p gangway-fmu`, or give --library FILE",
        beside.display()
    )
}

pub(crate) fn run(cli: &Cli, a: &FmuArgs) -> Result<()> {
    let kind = ModelKind::parse(&a.model).context("--model is gangway or vessel")?;
    let lib_path = library(a)?;
    let lib = std::fs::read(&lib_path).with_context(|| format!("reading {}", lib_path.display()))?;
    if !lib.starts_with(b"\x7fELF") || !lib.windows(10).any(|w| w == b"fmi2DoStep") {
        bail!(
            "{}: not an FMI 2.0 library (an ELF shared object exporting fmi2DoStep)",
            lib_path.display()
        );
    }
    let read = |p: &Option<PathBuf>, builtin: &str| -> Result<String> {
        match p {
            Some(p) => std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display())),
            None => Ok(builtin.to_string()),
        }
    };
    let urdf = read(&cli.urdf, gangway_sim::model::DEFAULT_URDF)?;
    let params = read(&cli.params, gangway_sim::config::params::DEFAULT_PARAMS_TOML)?;
    // the files must load as a scene here, not first in the master
    gangway_sim::plant::scene::Scene::load(
        cli.urdf.as_deref(),
        cli.params.as_deref(),
        &gangway_sim::plant::vessel::VesselConfig::Still,
    )
    .context("loading the scene to package")?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.fmu", kind.identifier())));
    package::write(
        &out,
        &package::Contents {
            kind,
            library: &lib,
            urdf: &urdf,
            params: &params,
        },
    )?;
    let vars = kind.variables();
    let count = |c: Causality| vars.iter().filter(|v| v.causality == c).count();
    outln!(
        "wrote {}: the {} model, FMI 2.0 co-simulation, {} parameters, {} inputs, {} outputs, GUID {}",
        out.display(),
        kind.identifier(),
        count(Causality::Parameter),
        count(Causality::Input),
        count(Causality::Output),
        kind.guid()
    );
    Ok(())
}
