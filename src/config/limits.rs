//! The one table of ranges that a number entering the simulator is held to,
//! whichever door it comes through: a scenario file, a sweep file, the
//! instructor console or the FMU (whose `min` and `max` attributes are
//! these). The book's scenario reference quotes them, and a test holds every
//! door to them.

use crate::config::validate::Checker;

/// The closed range `[lo, hi]` of one input, in `unit`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InputRange {
    pub lo: f64,
    pub hi: f64,
    /// The unit as the book writes it ("" for a pure number).
    pub unit: &'static str,
}

impl InputRange {
    pub const fn new(lo: f64, hi: f64, unit: &'static str) -> Self {
        Self { lo, hi, unit }
    }

    /// Whether `v` is a number within the range.
    pub fn contains(&self, v: f64) -> bool {
        (self.lo..=self.hi).contains(&v)
    }

    /// Checks `v` under `key`: "must be in [lo, hi] unit".
    pub fn check(&self, c: &mut Checker, key: &str, v: f64) {
        c.within(key, v, self.lo, self.hi, self.unit);
    }

    /// `[0, 360] deg`, as the book and the messages write it.
    pub fn text(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("[{}, {}]{unit}", self.lo, self.hi)
    }
}

/// Live load at the tip: up to the gangway's rated 1000 kg.
pub const TIP_MASS_KG: InputRange = InputRange::new(0.0, 1000.0, "kg");
/// Bumper mode's force target F_d: the load cell's useful range.
pub const FORCE_TARGET_N: InputRange = InputRange::new(100.0, 50_000.0, "N");
/// The tip target's world velocity, each component. The controller caps
/// the speed further at its parameter file's limit (0.25 m/s built in).
pub const TIP_VELOCITY_M_S: InputRange = InputRange::new(-1.0, 1.0, "m/s");
/// A joystick axis or a spool command.
pub const JOYSTICK: InputRange = InputRange::new(-1.0, 1.0, "");
/// The direction the waves travel towards, from the vessel's +x axis
/// (180 = head seas), once round.
pub const HEADING_DEG: InputRange = InputRange::new(0.0, 360.0, "deg");
/// Significant wave height: the RAO table and the spectrum hold to 20 m.
pub const HS_M: InputRange = InputRange::new(0.0, 20.0, "m");
/// Peak period: the RAO table's frequencies cover 2–30 s.
pub const TP_S: InputRange = InputRange::new(2.0, 30.0, "s");
/// JONSWAP peak enhancement: DNV-RP-C205's 1–7 for fetch-limited seas,
/// with room above.
pub const GAMMA: InputRange = InputRange::new(1.0, 10.0, "");
/// An MRU's heave drift: a metre a second drifts off the stroke in seconds.
pub const MRU_DRIFT_RATE_M_S: InputRange = InputRange::new(-1.0, 1.0, "m/s");
/// A load cell's drift.
pub const LOAD_CELL_DRIFT_RATE_N_S: InputRange = InputRange::new(-1e5, 1e5, "N/s");
/// A regular motion's translation amplitude (surge, sway, heave).
pub const REGULAR_TRANSLATION_M: InputRange = InputRange::new(0.0, 10.0, "m");
/// A regular motion's rotation amplitude (roll, pitch, yaw): 20°, past any
/// working sea's response.
pub const REGULAR_ROTATION_RAD: InputRange = InputRange::new(0.0, 0.35, "rad");
