//! The keyboard as the window reads it: one-shot keys through the key map
//! ([`crate::gui::ui::keys`]) and the held keys as the joystick's axes.

use super::Running;
use crate::gui::ui::{self, Command};
use crate::plant::control::Mode;
use winit::keyboard::KeyCode;

impl Running {
    /// One-shot keys (the key map, [`ui::keys`]); returns true to quit.
    pub(super) fn key_pressed(&mut self, code: KeyCode) -> bool {
        use ui::keys::KeyAction;
        let Some(action) = key_name(code).and_then(ui::keys::action) else {
            return false;
        };
        let latest = self.sim.latest();
        let status = &latest.status;
        match action {
            KeyAction::Quit => return true,
            KeyAction::Reset => self.send(Command::Reset {
                scenario: self.ui_state.scenario.clone(),
                vessel: self.ui_state.vessel,
            }),
            KeyAction::Help => self.ui_state.show_help = !self.ui_state.show_help,
            KeyAction::Instructor => self.ui_state.instructor.open = !self.ui_state.instructor.open,
            KeyAction::Camera(i) => {
                self.ui_state.camera = Some(ui::keys::camera(i));
                self.orbit = None;
            }
            other => {
                if let Some(c) = ui::keys::command(other, status.paused, status.speed) {
                    self.send(c);
                }
            }
        }
        false
    }

    /// Joystick axes from the held keys (or the operator's joystick, or the
    /// gamepad's sticks).
    pub(super) fn joystick_axes(&mut self, mode: Mode) -> [f64; 3] {
        let k = |a: KeyCode, b: KeyCode| (self.keys.contains(&b) as i32 - self.keys.contains(&a) as i32) as f64;
        let scale = if self.modifiers.shift_key() { 0.5 } else { 1.0 };
        let (ad, ws, qe) = (
            k(KeyCode::KeyA, KeyCode::KeyD),
            k(KeyCode::KeyS, KeyCode::KeyW),
            k(KeyCode::KeyQ, KeyCode::KeyE),
        );
        // the stick's slew, luff and telescope axes stand where the keys are idle
        let (ad, ws, qe) = match self.stick_axes {
            Some([slew, luff, tele]) if ad == 0.0 && ws == 0.0 && qe == 0.0 => (slew, luff, tele),
            _ => (ad * scale, ws * scale, qe * scale),
        };
        #[allow(unused_mut)]
        let mut axes = match mode {
            Mode::Joint => [ad, ws, qe],
            // AMC / bumper: world x (E/Q), y (A/D: −y/+y), z (W/S)
            _ => [qe, -ad, ws],
        };
        #[cfg(feature = "gamepad")]
        if let Some(g) = self.gamepad.as_mut() {
            while g.next_event().is_some() {}
            if let Some((_, pad)) = g.gamepads().next() {
                let ax = |a: gilrs::Axis| pad.value(a) as f64;
                let dz = |v: f64| if v.abs() < 0.15 { 0.0 } else { v };
                let pad_axes = [
                    dz(ax(gilrs::Axis::LeftStickX)),
                    dz(ax(gilrs::Axis::LeftStickY)),
                    dz(ax(gilrs::Axis::RightStickY)),
                ];
                for k in 0..3 {
                    if pad_axes[k] != 0.0 {
                        axes[k] = pad_axes[k];
                    }
                }
            }
        }
        axes
    }
}

/// A key's name in the key map ([`ui::keys::BINDINGS`]).
fn key_name(code: KeyCode) -> Option<&'static str> {
    use KeyCode::*;
    Some(match code {
        Digit1 | Numpad1 => "1",
        Digit2 | Numpad2 => "2",
        Digit3 | Numpad3 => "3",
        KeyH => "H",
        KeyI => "I",
        KeyJ => "J",
        KeyC => "C",
        KeyK => "K",
        KeyL => "L",
        KeyN => "N",
        KeyP => "P",
        KeyR => "R",
        Space => "Space",
        Escape => "Esc",
        Backspace => "Backspace",
        Equal | NumpadAdd => "+",
        Minus | NumpadSubtract => "−",
        F1 => "F1",
        F2 => "F2",
        F3 => "F3",
        F4 => "F4",
        F5 => "F5",
        F6 => "F6",
        F7 => "F7",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    /// Every key of the key map is a key the window reads.
    #[test]
    fn every_bound_key_has_a_key_code() {
        use winit::keyboard::KeyCode::*;
        let codes = [
            Digit1, Digit2, Digit3, KeyC, KeyH, KeyI, KeyJ, KeyK, KeyL, KeyN, KeyP, KeyR, Space, Escape, Backspace,
            Equal, Minus, F1, F2, F3, F4, F5, F6, F7,
        ];
        let names: Vec<&str> = codes.iter().filter_map(|c| super::key_name(*c)).collect();
        for b in crate::gui::ui::keys::BINDINGS {
            for k in b.keys {
                assert!(names.contains(k), "no key code reads {k}");
            }
        }
    }
}
