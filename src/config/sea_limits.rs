//! The sea states the model represents: the one source of the limits that
//! a scenario's sea, its sea-state events, a sweep's axes, the safety
//! envelope's Hs thresholds and the instructor's sea changes are checked
//! against.

use crate::config::limits;
use crate::config::validate::Checker;

/// Closed ranges `[min, max]` of the sea-state parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaLimits {
    /// Significant wave height, m: from calm (0) to 20 m, past the largest
    /// sea a gangway transfer is ever attempted in.
    pub hs_m: (f64, f64),
    /// Peak period, s: the span of the built-in RAO table's periods.
    pub tp_s: (f64, f64),
    /// JONSWAP peak enhancement: 1 (a Pierson–Moskowitz sea) to 10, past
    /// DNV-RP-C205's 1–7 for fetch-limited seas.
    pub gamma: (f64, f64),
}

/// The limits of every sea state.
pub const SEA_LIMITS: SeaLimits = SeaLimits {
    hs_m: (limits::HS_M.lo, limits::HS_M.hi),
    tp_s: (limits::TP_S.lo, limits::TP_S.hi),
    gamma: (limits::GAMMA.lo, limits::GAMMA.hi),
};

impl SeaLimits {
    /// Checks a significant wave height under `key`.
    pub fn check_hs(&self, c: &mut Checker, key: &str, hs_m: f64) {
        c.within(key, hs_m, self.hs_m.0, self.hs_m.1, "m");
    }
    /// Checks a peak period under `key`.
    pub fn check_tp(&self, c: &mut Checker, key: &str, tp_s: f64) {
        c.within(key, tp_s, self.tp_s.0, self.tp_s.1, "s");
    }
    /// Checks a peak enhancement factor under `key`.
    pub fn check_gamma(&self, c: &mut Checker, key: &str, gamma: f64) {
        c.within(key, gamma, self.gamma.0, self.gamma.1, "");
    }
}
