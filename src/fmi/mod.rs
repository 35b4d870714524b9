//! The simulator as FMI 2.0 co-simulation FMUs: the gangway (a [`Session`]
//! stepped by the one driver, its outputs the trace schema's columns) and
//! the vessel (a sea state through the RAO table to the 6-DOF motion).
//!
//! This module is the FMUs' safe core: the variables, an [`Instance`] with
//! FMI's phases, getters, setters, step and state, the model description,
//! and the package. The C entry points (`fmi2…`) are a thin layer over it in
//! the `gangway-fmu` library (`fmu/`), which catches every panic.
//!
//! [`Session`]: crate::drive::session::Session

pub mod description;
mod gangway;
pub mod instance;
mod message;
pub mod package;
pub mod tables;
pub mod variables;
mod vessel;

pub use instance::{Instance, Snapshot};
pub use message::{Category, FmuError, Message};

/// The two models a package can hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    Gangway,
    Vessel,
}

impl ModelKind {
    /// The model identifier: the shared library's name in the package.
    pub fn identifier(self) -> &'static str {
        match self {
            ModelKind::Gangway => "gangway",
            ModelKind::Vessel => "vessel",
        }
    }

    pub fn parse(name: &str) -> Option<Self> {
        [ModelKind::Gangway, ModelKind::Vessel]
            .into_iter()
            .find(|m| m.identifier() == name)
    }

    /// The variables of the model.
    pub fn variables(self) -> &'static [variables::Variable] {
        match self {
            ModelKind::Gangway => variables::gangway(),
            ModelKind::Vessel => variables::vessel(),
        }
    }

    /// The model's GUID: a hash of its identifier, its variables and this
    /// build's version, so that a master cannot pair a model description
    /// with another build's library. Written as a UUID.
    pub fn guid(self) -> String {
        fn fnv(mut h: u64, bytes: &[u8]) -> u64 {
            for b in bytes {
                h ^= *b as u64;
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
            h
        }
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        h = fnv(h, self.identifier().as_bytes());
        h = fnv(h, env!("CARGO_PKG_VERSION").as_bytes());
        for v in self.variables() {
            h = fnv(h, v.name.as_bytes());
            h = fnv(h, v.ty.base().name().as_bytes());
            h = fnv(h, v.causality.name().as_bytes());
        }
        let a = h;
        let b = fnv(h, b"second half");
        format!(
            "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
            a >> 32,
            (a >> 16) & 0xffff,
            a & 0xffff,
            b >> 48,
            b & 0xffff_ffff_ffff
        )
    }
}

/// The library's file name in a package (`binaries/linux64/NAME.so`).
pub fn library_file(kind: ModelKind) -> String {
    format!("{}.so", kind.identifier())
}
