//! Hydraulics (model equations §6): one power unit feeding three circuits (slew, luff,
//! telescope), each PCV → 4/3 DCV → actuator with CBVs and relief valves.
//! Pressures are absolute (Pa); the tank is 1 bar.

mod accumulator;
mod build;
mod cylinder;
mod motor;
mod network;
mod pipe;
mod pump;
mod solve;
mod valves;

pub use crate::config::params::hydraulics::{
    AccumulatorParams, CbvSides, CylinderCircuitParams, FluidParams, HydraulicParams, PipeParams, PumpParams,
    SlewParams,
};
pub use accumulator::Accumulator;
pub use cylinder::Cylinder;
pub use motor::Motor;
pub use network::{
    node_circuit, node_name, ActuatorMotion, CylinderCircuit, HydraulicError, HydraulicFaults, Network, PowerUnit,
    SlewCircuit, SolverSettings, State, ACC, LUFF_NODES, N, P1, P2, QP, QR, R, SLEW_NODES, TELE_NODES,
};
pub use pipe::Pipe;
pub use pump::Pump;
pub use valves::{series, signed_root, Cbv, Dcv, Orifice, Pcv, ReliefValve, BAR, L_MIN};
