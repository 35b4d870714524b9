//! The physical range of every number in the parameter file, with its reason.
//! `Params::from_toml` checks each number against the first pattern that
//! matches its key (`*` matches one key segment) before the per-table checks
//! and the cross-field rules; a test walks every key of `assets/params.toml`
//! and sets it just outside both ends of its range and to `nan`.

use crate::config::validate::{Checker, Invalid};

/// One key pattern's range: `lo ≤ v ≤ hi`, or strict where `open` says so.
#[derive(Debug, Clone, Copy)]
pub struct KeyRange {
    pub pattern: &'static str,
    pub lo: f64,
    pub hi: f64,
    /// (lower strict, upper strict).
    pub open: (bool, bool),
    pub unit: &'static str,
    pub reason: &'static str,
}

/// `lo ≤ v ≤ hi`.
const fn closed(pattern: &'static str, lo: f64, hi: f64, unit: &'static str, reason: &'static str) -> KeyRange {
    KeyRange {
        pattern,
        lo,
        hi,
        open: (false, false),
        unit,
        reason,
    }
}

/// `lo < v ≤ hi`: a quantity that must be positive.
const fn pos(pattern: &'static str, lo: f64, hi: f64, unit: &'static str, reason: &'static str) -> KeyRange {
    KeyRange {
        pattern,
        lo,
        hi,
        open: (true, false),
        unit,
        reason,
    }
}

mod table;
mod table_control;

/// Every key's range, in file order (the two parts of the table); the first
/// matching pattern applies.
pub fn ranges() -> impl Iterator<Item = &'static KeyRange> {
    table::PLANT.iter().chain(table_control::CONTROL)
}

/// Whether `key` (dot-separated) matches `pattern` (`*` a whole segment, or a
/// segment's prefix before `*`, as in `*_usage`).
pub fn matches(pattern: &str, key: &str) -> bool {
    // segment by segment, allocating nothing: every key of a parameter file
    // is tried against every pattern at start-up
    let (mut p, mut k) = (pattern.split('.'), key.split('.'));
    loop {
        match (p.next(), k.next()) {
            (None, None) => return true,
            (Some(p), Some(k)) => {
                let ok = match p.strip_prefix('*') {
                    Some("") => true,
                    Some(suffix) => k.ends_with(suffix),
                    None => p == k,
                };
                if !ok {
                    return false;
                }
            }
            _ => return false,
        }
    }
}

/// The range that applies to `key`.
pub fn range_of(key: &str) -> Option<&'static KeyRange> {
    ranges().find(|r| matches(r.pattern, key))
}

impl KeyRange {
    pub fn contains(&self, v: f64) -> bool {
        let above = if self.open.0 { v > self.lo } else { v >= self.lo };
        let below = if self.open.1 { v < self.hi } else { v <= self.hi };
        above && below
    }

    /// The interval as a reader writes it: `(0, 50] bar`.
    pub fn interval(&self) -> String {
        let l = if self.open.0 { '(' } else { '[' };
        let r = if self.open.1 { ')' } else { ']' };
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("{l}{}, {}{r}{unit}", self.lo, self.hi)
    }
}

/// Checks every number of a parsed parameter file against its range; a
/// number no pattern covers is refused too (each key has a range).
pub fn check(doc: &toml::Table) -> Result<(), Invalid> {
    let mut c = Checker::new("");
    walk(doc, "", &mut c);
    c.finish()
}

/// Checks a preset's gains as set live (the panel, a recording, a scenario)
/// against the same ranges as the parameter file's
/// `control.presets.NAME.…` keys; a gain that cannot be written as a number
/// (a non-finite one serialises as `nan`/`inf` and is refused by its range).
pub fn check_gains(gains: &crate::config::params::control::PresetParams) -> Result<(), Invalid> {
    let table = toml::Table::try_from(gains).map_err(|e| Invalid {
        key: "control.presets.live".into(),
        value: String::new(),
        reason: format!("cannot be read as gains: {e}"),
    })?;
    let mut c = Checker::new("");
    walk(&table, "control.presets.live", &mut c);
    c.finish()
}

fn walk(t: &toml::Table, prefix: &str, c: &mut Checker) {
    for (k, v) in t {
        let key = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        let number = match v {
            toml::Value::Table(t) => {
                walk(t, &key, c);
                continue;
            }
            toml::Value::Float(f) => *f,
            toml::Value::Integer(i) => *i as f64,
            _ => continue,
        };
        match range_of(&key) {
            Some(r) => c.check(
                &key,
                number,
                r.contains(number),
                format!("must be in {}: {}", r.interval(), r.reason),
            ),
            None => c.check_shown(&key, number, false, "no range is known for this key"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::matches;

    #[test]
    fn a_pattern_matches_segment_by_segment() {
        assert!(matches("hydraulics.pump.flow_m3_s", "hydraulics.pump.flow_m3_s"));
        assert!(matches("hydraulics.*.flow_m3_s", "hydraulics.pump.flow_m3_s"));
        assert!(matches("hydraulics.*_pa", "hydraulics.tank_pa"));
        assert!(!matches("hydraulics.*_pa", "hydraulics.tank_bar"));
        assert!(
            !matches("hydraulics.*", "hydraulics.pump.flow_m3_s"),
            "one segment, not two"
        );
        assert!(
            !matches("hydraulics.pump.flow_m3_s", "hydraulics.pump"),
            "a shorter key"
        );
        assert!(!matches("a.b", "a.c"));
    }
}
