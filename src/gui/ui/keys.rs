//! The keyboard: one table of the one-shot keys and what each does. The window
//! dispatches a key press through [`action`], the help lists [`BINDINGS`], and
//! a test checks every key that a briefing or a panel names against it.

use super::Command;
use crate::drive::session::Action;
use crate::gui::render::CameraPreset;
use crate::plant::control::Mode;

/// What a one-shot key does.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KeyAction {
    Mode(Mode),
    Pause,
    SingleStep,
    Faster,
    Slower,
    Reset,
    Help,
    Instructor,
    /// The camera preset with this index in [`CameraPreset::ALL`].
    Camera(usize),
    Acknowledge,
    ExtendCountdown,
    ClearToLand,
    LiftOff,
    EStop,
    Quit,
}

/// A row of the help: the keys (by the names a briefing gives them) and what
/// each one does, in the same order.
#[derive(Debug, Clone, Copy)]
pub struct Binding {
    pub keys: &'static [&'static str],
    pub actions: &'static [KeyAction],
    pub help: &'static str,
}

/// Every one-shot key. `E-stop` has its own key, away from the joystick's
/// letters, so that no slip of the fingers presses it.
pub const BINDINGS: &[Binding] = &[
    Binding {
        keys: &["1", "2", "3"],
        actions: &[
            KeyAction::Mode(Mode::Joint),
            KeyAction::Mode(Mode::Amc),
            KeyAction::Mode(Mode::Bumper),
        ],
        help: "joint mode / AMC / bumper mode",
    },
    Binding {
        keys: &["K"],
        actions: &[KeyAction::Acknowledge],
        help: "acknowledge the alarms (the horn stops)",
    },
    Binding {
        keys: &["J"],
        actions: &[KeyAction::ExtendCountdown],
        help: "extend the lift-off countdown (once)",
    },
    Binding {
        keys: &["C"],
        actions: &[KeyAction::ClearToLand],
        help: "the deck crew's clear to land (a team exercise's deck seat)",
    },
    Binding {
        keys: &["L"],
        actions: &[KeyAction::LiftOff],
        help: "lift off now",
    },
    Binding {
        keys: &["Backspace"],
        actions: &[KeyAction::EStop],
        help: "E-stop",
    },
    Binding {
        keys: &["P", "Space"],
        actions: &[KeyAction::Pause, KeyAction::Pause],
        help: "pause / resume",
    },
    Binding {
        keys: &["N"],
        actions: &[KeyAction::SingleStep],
        help: "one step while paused",
    },
    Binding {
        keys: &["+", "−"],
        actions: &[KeyAction::Faster, KeyAction::Slower],
        help: "simulation speed ×2 / ÷2 (0.25–4×)",
    },
    Binding {
        keys: &["R"],
        actions: &[KeyAction::Reset],
        help: "reset the scenario",
    },
    Binding {
        keys: &["F1", "F2", "F3", "F4", "F5", "F6", "F7"],
        actions: &[
            KeyAction::Camera(0),
            KeyAction::Camera(1),
            KeyAction::Camera(2),
            KeyAction::Camera(3),
            KeyAction::Camera(4),
            KeyAction::Camera(5),
            KeyAction::Camera(6),
        ],
        help: "camera: overview, operator, side, tip, platform, console, cctv",
    },
    Binding {
        keys: &["I"],
        actions: &[KeyAction::Instructor],
        help: "instructor station (faults, sea state, alarm log)",
    },
    Binding {
        keys: &["H"],
        actions: &[KeyAction::Help],
        help: "this help",
    },
    Binding {
        keys: &["Esc"],
        actions: &[KeyAction::Quit],
        help: "quit",
    },
];

/// The keys held down as the joystick, and the mouse (not one-shot: the
/// window reads them every frame).
pub const HELD: &[(&str, &str)] = &[
    ("A / D", "joint: slew −/+ · AMC: target −y/+y"),
    ("W / S", "joint: luff up/down · AMC: target +z/−z"),
    ("E / Q", "joint: telescope out/in · AMC: target +x/−x"),
    ("Shift", "half speed (fine control)"),
    ("mouse", "left drag: orbit · right drag: pan · wheel: zoom"),
];

/// The letters the joystick holds (a one-shot key must not be one of them).
pub const JOYSTICK_LETTERS: &[&str] = &["A", "D", "W", "S", "E", "Q"];

/// What the key named `name` does, if anything.
pub fn action(name: &str) -> Option<KeyAction> {
    BINDINGS
        .iter()
        .find_map(|b| b.keys.iter().position(|k| *k == name).map(|i| b.actions[i]))
}

/// Whether the key named `name` does anything: a one-shot key, or one the
/// joystick holds.
pub fn is_bound(name: &str) -> bool {
    action(name).is_some() || JOYSTICK_LETTERS.contains(&name) || name == "Shift"
}

/// The help's rows: the one-shot keys, then the held ones.
pub fn help_rows() -> Vec<(String, &'static str)> {
    let mut rows: Vec<(String, &'static str)> = Vec::new();
    for b in BINDINGS {
        let keys = match b.keys {
            [first, .., last] if b.keys.len() > 3 => format!("{first} … {last}"),
            ks => ks.join(" / "),
        };
        rows.push((keys, b.help));
    }
    // the joystick after the modes, as an operator learns them
    for (i, (k, v)) in HELD.iter().enumerate() {
        rows.insert(1 + i, (k.to_string(), v));
    }
    rows
}

/// The command a key's action sends to the simulation, given the state the
/// window shows (`None`: the action is the window's own, or does nothing now).
pub fn command(action: KeyAction, paused: bool, speed: f64) -> Option<Command> {
    Some(match action {
        KeyAction::Mode(m) => Command::Session(Action::RequestMode(m)),
        KeyAction::Pause => Command::Pause(!paused),
        KeyAction::SingleStep => Command::SingleStep,
        KeyAction::Faster => Command::Speed((speed * 2.0).min(super::SPEED_RANGE.1)),
        KeyAction::Slower => Command::Speed((speed / 2.0).max(super::SPEED_RANGE.0)),
        KeyAction::Acknowledge => Command::Session(Action::Acknowledge),
        KeyAction::ExtendCountdown => Command::Session(Action::ExtendCountdown),
        KeyAction::ClearToLand => Command::Session(Action::ClearToLand),
        KeyAction::LiftOff => Command::Session(Action::LiftOff),
        KeyAction::EStop => Command::Session(Action::EStop),
        KeyAction::Reset | KeyAction::Help | KeyAction::Instructor | KeyAction::Camera(_) | KeyAction::Quit => {
            return None
        }
    })
}

/// The keys that a text names in parentheses, as in "acknowledge it (K)",
/// "Pause (P)" or "Camera (F1–F7, drag to orbit)": each a single capital
/// letter or digit, an F key, or a named key (a range `F1–F7` gives each key).
pub fn keys_named_in(text: &str) -> Vec<String> {
    let named = |t: &str| {
        (t.len() == 1 && t.chars().all(|c| c.is_ascii_uppercase() || c.is_ascii_digit()))
            || (t.len() >= 2 && t.starts_with('F') && t[1..].chars().all(|c| c.is_ascii_digit()))
            || ["Space", "Esc", "Backspace"].contains(&t)
    };
    let mut keys = Vec::new();
    for group in text
        .split('(')
        .skip(1)
        .filter_map(|g| g.split_once(')').map(|(k, _)| k))
    {
        let first = group.split(',').next().unwrap_or("").trim();
        let range: Vec<&str> = first.split(['–', '…']).map(str::trim).collect();
        match range.as_slice() {
            [a, b] if named(a) && named(b) && a.starts_with('F') && b.starts_with('F') => {
                let (lo, hi) = (a[1..].parse::<u32>(), b[1..].parse::<u32>());
                if let (Ok(lo), Ok(hi)) = (lo, hi) {
                    keys.extend((lo..=hi).map(|n| format!("F{n}")));
                }
            }
            [k] if named(k) => keys.push(k.to_string()),
            _ => {}
        }
    }
    keys
}

/// The camera preset a [`KeyAction::Camera`] index stands for.
pub fn camera(i: usize) -> CameraPreset {
    CameraPreset::ALL[i.min(CameraPreset::ALL.len() - 1)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_read_from_a_text() {
        assert_eq!(keys_named_in("acknowledge it (K), and lift off (L)"), ["K", "L"]);
        assert_eq!(keys_named_in("Camera (F1–F7, drag to orbit)").len(), 7);
        assert_eq!(
            keys_named_in("Pause (P) · Joint (1) · stroke (m) · alarm (red)"),
            ["P", "1"]
        );
    }

    #[test]
    fn every_key_does_one_thing_and_none_is_a_joystick_letter() {
        let mut seen = std::collections::HashSet::new();
        for b in BINDINGS {
            assert_eq!(b.keys.len(), b.actions.len(), "{:?}", b.keys);
            for k in b.keys {
                assert!(seen.insert(*k), "{k} is bound twice");
                assert!(!JOYSTICK_LETTERS.contains(k), "{k} is the joystick's");
            }
        }
        let cameras = BINDINGS
            .iter()
            .flat_map(|b| b.actions)
            .filter(|a| matches!(a, KeyAction::Camera(_)))
            .count();
        assert_eq!(cameras, CameraPreset::ALL.len(), "an F key per camera preset");
    }

    #[test]
    fn the_help_names_every_camera_preset_in_order() {
        let row = BINDINGS
            .iter()
            .find(|b| b.actions.contains(&KeyAction::Camera(0)))
            .expect("cameras");
        let names: Vec<&str> = CameraPreset::ALL.iter().map(|p| p.name()).collect();
        assert!(row.help.ends_with(&names.join(", ")), "{}", row.help);
    }
}
