//! A run's summary as a person reads it at the end of a run: first what the
//! safety system did (the first warning, each change of the light with its
//! cause, the state at the end), then the compensation over the part of the
//! run that compensated, the contact force and every condition raised.

use super::summary::Summary;
use crate::plant::safety::{LogEntry, LogEvent, LogSubject};

/// State changes listed at most; the rest are counted (all are in
/// `summary.json`'s `alarm_log`).
pub const STATE_CHANGES_LISTED: usize = 20;

/// A compensation ratio below this (the tip moved more than twice as far as
/// the vessel) is not a compensation to quote: it is printed as the
/// ratio of the two ranges.
const COMPENSATION_FLOOR: f64 = -1.0;

/// The lines printed after a run's first line, in order.
pub fn readout(s: &Summary) -> Vec<String> {
    let mut out = safety(s);
    if let Some(t) = s.first_contact_loss_t_s {
        out.push(format!("contact lost at {t:.2} s"));
    }
    out.extend(compensation(s));
    let f = &s.contact_force_after_settle_n;
    if f.max > 0.0 {
        out.push(format!(
            "contact force {}: min {:.0} N, mean {:.0} N, max {:.0} N",
            window(s),
            f.min,
            f.mean,
            f.max
        ));
    }
    if !s.conditions.is_empty() {
        let names: Vec<String> = s
            .conditions
            .iter()
            .map(|(k, v)| {
                format!(
                    "{k} ({}, first at {:.2} s, {:.2} s in all)",
                    v.severity.name(),
                    v.first_t_s,
                    v.active_s
                )
            })
            .collect();
        out.push(format!("conditions raised: {}", names.join(", ")));
    }
    out
}

/// The part of the run the compensation's figures cover, as it reads.
fn window(s: &Summary) -> String {
    match s.compensating_until_s {
        Some(t) => format!(
            "from {:.0} s to {t:.2} s (the safety system then held the valves)",
            s.settle_s
        ),
        None => format!("after {:.0} s", s.settle_s),
    }
}

/// What the safety system did: the first warning, each state change with
/// its cause and the conditions raised with it, and the state at the end.
fn safety(s: &Summary) -> Vec<String> {
    let log = &s.alarm_log;
    let changes: Vec<&LogEntry> = log.iter().filter(|e| e.event == LogEvent::State).collect();
    let first = log.iter().find(|e| e.event == LogEvent::Raise);
    let mut out = Vec::new();
    match first {
        None if changes.is_empty() => {
            out.push(format!(
                "safety: {} throughout, nothing raised",
                state_light(&s.safety_state)
            ));
            return out;
        }
        None => {}
        Some(e) => out.push(format!(
            "safety: first warning at {:.2} s: {} {} ({})",
            e.t_s, e.name, e.severity, e.text
        )),
    }
    for e in changes.iter().take(STATE_CHANGES_LISTED) {
        // the conditions that changed at the same cycle, which caused it
        let why: Vec<String> = log
            .iter()
            .filter(|c| c.t_s == e.t_s && matches!(c.event, LogEvent::Raise | LogEvent::Escalate))
            .filter(|c| matches!(c.name, LogSubject::Cond(_)))
            .map(|c| format!("{} {}", c.name, c.severity))
            .collect();
        let why = if why.is_empty() {
            String::new()
        } else {
            format!("; {}", why.join(", "))
        };
        out.push(format!("safety: {:>9.2} s  {}{why}", e.t_s, e.text));
    }
    if changes.len() > STATE_CHANGES_LISTED {
        out.push(format!(
            "safety: … and {} more state changes (summary.json, alarm_log)",
            changes.len() - STATE_CHANGES_LISTED
        ));
    }
    if s.alarm_log_dropped > 0 {
        out.push(format!(
            "safety: the log kept its first {} entries; {} more were counted",
            log.len(),
            s.alarm_log_dropped
        ));
    }
    let times: Vec<String> = s
        .safety_state_s
        .iter()
        .filter(|(_, v)| **v > 0.0)
        .map(|(k, v)| format!("{k} {v:.1} s"))
        .collect();
    out.push(format!(
        "safety: at the end {} ({})",
        state_light(&s.safety_state),
        times.join(", ")
    ));
    out
}

/// `lift_off (red)`.
fn state_light(state: &str) -> String {
    let light = crate::plant::safety::SafetyState::ALL
        .iter()
        .find(|st| st.name() == state)
        .map_or("?", |st| st.light().name());
    format!("{state} ({light})")
}

/// The compensation ratios over the compensating part, or why there are none.
fn compensation(s: &Summary) -> Vec<String> {
    if s.simulated_s < s.settle_s {
        return vec![format!(
            "compensation: none measured (the run is shorter than the {:.0} s settling time)",
            s.settle_s
        )];
    }
    if s.compensation_x.is_none() && s.compensation_z.is_none() {
        return Vec::new();
    }
    let ratio = |v: Option<f64>, tip_m: f64, ship_m: f64| match v {
        None => "-".to_string(),
        Some(v) if v >= COMPENSATION_FLOOR => format!("{:.2} %", 100.0 * v),
        Some(_) => format!("none (the tip moved {:.1}× as far as the vessel)", tip_m / ship_m),
    };
    vec![format!(
        "compensation {}: x {}, z {}; residual tip range x {:.1} mm, z {:.1} mm",
        window(s),
        ratio(s.compensation_x, s.residual_tip_range_x_m, s.vessel_range_x_m),
        ratio(s.compensation_z, s.residual_tip_range_z_m, s.vessel_range_z_m),
        s.residual_tip_range_x_m * 1e3,
        s.residual_tip_range_z_m * 1e3
    )]
}
