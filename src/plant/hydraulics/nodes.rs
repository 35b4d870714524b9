//! The hydraulic network's states: the pressure nodes and flows of the
//! power unit, the three circuits and the accumulator, with their names.

/// Number of implicit hydraulic states.
pub const N: usize = 19;
/// Pressure-pipe pump end, valve end, its flow; return-line valve end, its flow.
pub const P1: usize = 0;
pub const P2: usize = 1;
pub const QP: usize = 2;
pub const R: usize = 3;
pub const QR: usize = 4;
/// Slew circuit: PCV–DCV node, motor line A, line B.
pub const SLEW_NODES: [usize; 3] = [5, 6, 7];
/// Luff circuit: node, line A, chamber A (piston side), line B, chamber B (rod side).
pub const LUFF_NODES: [usize; 5] = [8, 9, 10, 11, 12];
/// Telescope circuit: as the luff circuit.
pub const TELE_NODES: [usize; 5] = [13, 14, 15, 16, 17];
/// The emergency accumulator's gas-side pressure (its oil port).
pub const ACC: usize = 18;

/// What a state of the network is, for messages.
pub fn node_name(i: usize) -> &'static str {
    const NAMES: [&str; N] = [
        "pressure pipe, pump end",
        "pressure pipe, valve end",
        "pressure pipe flow",
        "return line, valve end",
        "return line flow",
        "slew PCV-DCV node",
        "slew motor line A",
        "slew motor line B",
        "luff PCV-DCV node",
        "luff line A",
        "luff chamber A (piston side)",
        "luff line B",
        "luff chamber B (rod side)",
        "telescope PCV-DCV node",
        "telescope line A",
        "telescope chamber A (piston side)",
        "telescope line B",
        "telescope chamber B (rod side)",
        "emergency accumulator",
    ];
    NAMES.get(i).copied().unwrap_or("unknown")
}

/// The circuit a state belongs to (`pump`, `slew`, `luff`, `telescope`, `accumulator`).
pub fn node_circuit(i: usize) -> &'static str {
    match i {
        0..=4 => "pump",
        5..=7 => "slew",
        8..=12 => "luff",
        13..=17 => "telescope",
        _ => "accumulator",
    }
}
