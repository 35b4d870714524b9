//! What crosses the WebSocket: the messages a console sends (each checked
//! against its schema, its size and the same ranges as the files), and the
//! ones the server sends back.

use super::tokens::Role;
use crate::config::limits;
use crate::config::validate::Checker;
use crate::drive::session::Action;
use crate::plant::vessel::SEA_LIMITS;
use serde::Deserialize;

/// The largest message a console may send, bytes.
pub const MESSAGE_MAX_BYTES: usize = 4096;
/// The longest instructor's note, characters.
pub const NOTE_MAX_CHARS: usize = 1000;
/// The longest sea-state ramp, s.
pub const RAMP_MAX_S: f64 = 3600.0;

/// A console's message.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum ClientMessage {
    /// An input to the session, in a recording's form
    /// (`{"action": {"inject_fault": {"kind": "pump_trip", "axis": null, "rate": 0}}}`).
    Action(Action),
    /// The session's transport: `pause`, `resume`, `restart`.
    Control(SessionControl),
}

/// The instructor's hold on the session.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SessionControl {
    /// Stop the clock (an exercise starts paused, on its briefing).
    Pause,
    /// Run on (an exercise's start).
    Resume,
    /// The scenario or the exercise from its start, recorded anew.
    Restart,
    /// The exercise ends now, scored as it stands; the session holds.
    End,
}

/// Why a message was refused (the connection stays open).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Refused {
    #[error("the message is {0} bytes; at most {MESSAGE_MAX_BYTES} are read")]
    TooLarge(usize),
    #[error("not a message the console sends: {0}")]
    Schema(String),
    #[error("a {role} may not send {what}")]
    Role { role: Role, what: String },
    #[error("{0}")]
    Range(String),
    #[error("too many messages: at most {0} a second")]
    Rate(u32),
}

/// Reads and checks one message from a connection of `role`.
pub fn parse(text: &str, role: Role) -> Result<ClientMessage, Refused> {
    if text.len() > MESSAGE_MAX_BYTES {
        return Err(Refused::TooLarge(text.len()));
    }
    let msg: ClientMessage = serde_json::from_str(text).map_err(|e| Refused::Schema(e.to_string()))?;
    match &msg {
        ClientMessage::Action(a) => {
            if !role.allows(a) {
                return Err(Refused::Role {
                    role,
                    what: action_name(a),
                });
            }
            check_action(a).map_err(|e| Refused::Range(e.to_string()))?;
        }
        ClientMessage::Control(c) => {
            if !role.controls_the_session() {
                return Err(Refused::Role {
                    role,
                    what: format!("{c:?}").to_lowercase(),
                });
            }
        }
    }
    Ok(msg)
}

/// The action's name as the console writes it (`inject_fault`).
pub fn action_name(a: &Action) -> String {
    match serde_json::to_value(a) {
        Ok(serde_json::Value::String(s)) => s,
        Ok(serde_json::Value::Object(m)) => m.keys().next().cloned().unwrap_or_default(),
        _ => "an action".into(),
    }
}

/// The ranges a file's values are held to, for an action from the network
/// (checked by the files' own [`Checker`]).
pub fn check_action(a: &Action) -> Result<(), crate::config::validate::Invalid> {
    let mut c = Checker::new("");
    match a {
        Action::Joystick(axes) => axes.iter().for_each(|v| limits::JOYSTICK.check(&mut c, "joystick", *v)),
        Action::JoystickAxis { value, .. } => limits::JOYSTICK.check(&mut c, "joystick_axis.value", *value),
        Action::TipVelocity(v) => v
            .iter()
            .for_each(|x| limits::TIP_VELOCITY_M_S.check(&mut c, "tip_velocity", *x)),
        Action::SetForceTarget(f) => limits::FORCE_TARGET_N.check(&mut c, "set_force_target", *f),
        Action::SetSeaState {
            hs_m,
            tp_s,
            heading_deg,
            ramp_s,
        } => {
            SEA_LIMITS.check_hs(&mut c, "hs_m", *hs_m);
            if let Some(tp) = tp_s {
                SEA_LIMITS.check_tp(&mut c, "tp_s", *tp);
            }
            if let Some(h) = heading_deg {
                limits::HEADING_DEG.check(&mut c, "heading_deg", *h);
            }
            c.within("ramp_s", *ramp_s, 0.0, RAMP_MAX_S, "s");
        }
        Action::InjectFault(f) => {
            let reason = if f.kind.needs_axis() {
                "name the axis (slew, luff or telescope)"
            } else {
                "takes no axis"
            };
            c.check_shown(
                f.kind.name(),
                f.axis.map_or("null", |a| a.name()),
                f.kind.needs_axis() == f.axis.is_some(),
                reason,
            );
            if let Some(range) = f.kind.rate_range() {
                range.check(&mut c, "rate", f.rate);
            } else {
                c.check("rate", f.rate, f.rate == 0.0, "0 for a fault that does not drift");
            }
        }
        Action::InstructorNote(text) => {
            let n = text.chars().count();
            let ok = n > 0 && n <= NOTE_MAX_CHARS && !text.chars().any(|ch| ch.is_control() && ch != '\n');
            c.check_shown(
                "instructor_note",
                format!("{n} characters"),
                ok,
                format!("a note is 1 to {NOTE_MAX_CHARS} characters of text"),
            );
        }
        Action::OperatorInput { device, .. } => c.check_shown(
            "operator_input.device",
            device.len(),
            device.len() <= 128 && !device.chars().any(char::is_control),
            "a device name is at most 128 characters of text",
        ),
        Action::SetPreset(name) => c.check_shown(
            "set_preset",
            name.len(),
            name.len() <= 64,
            "a preset name is at most 64 characters",
        ),
        Action::SetGains(_) => c.check_shown(
            "set_gains",
            "…",
            false,
            "not sent over the network (tune gains in the window)",
        ),
        // the session refuses a fault that is not in effect, with its reason
        Action::ClearFault { .. }
        | Action::RequestMode(_)
        | Action::Acknowledge
        | Action::ExtendCountdown
        | Action::LiftOff
        | Action::EStop
        | Action::SafetyReset
        | Action::ClearToLand => {}
        // the server writes the seats; no message may
        Action::Seat { .. } => c.check_shown("seat", "a seat record", false, "the server records the seats itself"),
    }
    c.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fault_from_the_instructor_reads_and_a_viewers_e_stop_does_not() {
        let m = parse(
            r#"{"action": {"inject_fault": {"kind": "pump_trip", "axis": null, "rate": 0.0}}}"#,
            Role::Instructor,
        )
        .unwrap();
        assert!(matches!(m, ClientMessage::Action(Action::InjectFault(_))));
        let e = parse(r#"{"action": "e_stop"}"#, Role::Viewer).unwrap_err();
        assert_eq!(e.to_string(), "a viewer may not send e_stop");
        assert!(parse(r#"{"action": "e_stop"}"#, Role::Operator).is_ok());
        assert!(parse(r#"{"control": "pause"}"#, Role::Operator).is_err());
    }

    #[test]
    fn bad_messages_are_refused_with_their_reason() {
        let r = Role::Instructor;
        assert!(matches!(parse("{", r), Err(Refused::Schema(_))));
        assert!(matches!(parse(r#"{"action": "fly"}"#, r), Err(Refused::Schema(_))));
        assert!(matches!(
            parse(r#"{"action": "e_stop", "extra": 1}"#, r),
            Err(Refused::Schema(_))
        ));
        let big = format!(r#"{{"action": {{"instructor_note": "{}"}}}}"#, "x".repeat(5000));
        assert!(matches!(parse(&big, r), Err(Refused::TooLarge(_))));
        let sea = r#"{"action": {"set_sea_state": {"hs_m": 25.0, "tp_s": null, "heading_deg": null, "ramp_s": 10.0}}}"#;
        let e = parse(sea, r).unwrap_err().to_string();
        assert!(e.contains("`hs_m` = 25") && e.contains("[0, 20]"), "{e}");
        assert!(parse(r#"{"action": {"joystick": [2.0, 0.0, 0.0]}}"#, r).is_err());
        assert!(parse(r#"{"action": {"set_force_target": 1e9}}"#, r).is_err());
        let stuck = r#"{"action": {"inject_fault": {"kind": "dcv_stuck", "axis": null, "rate": 0.0}}}"#;
        assert!(parse(stuck, r).unwrap_err().to_string().contains("name the axis"));
    }
}
