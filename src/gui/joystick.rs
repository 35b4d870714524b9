//! The operator's joystick on Linux, read through the kernel's evdev
//! interface (`/dev/input/event*`) with no libudev. Hot-pluggable: the
//! folder is scanned for a stick while none is open; an unplugged stick
//! centres its axes at once and is reported as lost, which the window turns
//! into the session's operator-input alarm.

use crate::config::joystick::JoystickParams;
use crate::drive::session::Action;
use crate::plant::control::Mode;
use evdev::{AbsoluteAxisCode, Device, EventSummary, KeyCode};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::time::{Duration, Instant};

/// How often the folder is scanned for a stick while none is open.
const SCAN_EVERY: Duration = Duration::from_secs(1);

/// What a poll found besides the axes.
#[derive(Debug, Clone, PartialEq)]
pub enum StickEvent {
    /// A stick was opened (its name).
    Connected(String),
    /// The open stick went (unplugged, or its device failed): its axes are
    /// centred.
    Lost(String),
    /// A mapped button was pressed.
    Action(Action),
}

struct Open {
    device: Device,
    name: String,
    /// Each axis's raw range and value.
    ranges: [(i32, i32); 3],
    raw: [i32; 3],
}

pub struct Joystick {
    params: JoystickParams,
    axes: [AbsoluteAxisCode; 3],
    buttons: Vec<(KeyCode, Action)>,
    folder: PathBuf,
    open: Option<Open>,
    next_scan: Instant,
}

/// A `[joystick]` name that is not an evdev code.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MappingError {
    #[error("{key}: '{name}' is not an evdev absolute axis (ABS_X, ABS_Y, ABS_RY, …)")]
    Axis { key: String, name: String },
    #[error("{key}: '{name}' is not an evdev button (BTN_SOUTH, …)")]
    Button { key: String, name: String },
}

impl Joystick {
    /// The mapping of `params` (each evdev name checked), reading the
    /// sticks under `/dev/input`.
    pub fn new(params: &JoystickParams) -> Result<Self, MappingError> {
        Self::in_folder(params, Path::new("/dev/input"))
    }

    /// As [`Self::new`], reading the sticks under `folder`.
    pub fn in_folder(params: &JoystickParams, folder: &Path) -> Result<Self, MappingError> {
        let axis = |key: &str, name: &str| {
            AbsoluteAxisCode::from_str(name).map_err(|_| MappingError::Axis {
                key: key.to_string(),
                name: name.to_string(),
            })
        };
        let button = |key: &str, name: &str| {
            KeyCode::from_str(name).map_err(|_| MappingError::Button {
                key: key.to_string(),
                name: name.to_string(),
            })
        };
        let axes = [
            axis("joystick.axes[0]", &params.axes[0])?,
            axis("joystick.axes[1]", &params.axes[1])?,
            axis("joystick.axes[2]", &params.axes[2])?,
        ];
        let b = &params.buttons;
        let buttons = vec![
            (
                button("joystick.buttons.joint", &b.joint)?,
                Action::RequestMode(Mode::Joint),
            ),
            (button("joystick.buttons.amc", &b.amc)?, Action::RequestMode(Mode::Amc)),
            (
                button("joystick.buttons.bumper", &b.bumper)?,
                Action::RequestMode(Mode::Bumper),
            ),
            (
                button("joystick.buttons.acknowledge", &b.acknowledge)?,
                Action::Acknowledge,
            ),
            (button("joystick.buttons.lift_off", &b.lift_off)?, Action::LiftOff),
            (button("joystick.buttons.estop", &b.estop)?, Action::EStop),
        ];
        Ok(Self {
            params: params.clone(),
            axes,
            buttons,
            folder: folder.to_path_buf(),
            open: None,
            next_scan: Instant::now(),
        })
    }

    /// The open stick's name.
    pub fn name(&self) -> Option<&str> {
        self.open.as_ref().map(|o| o.name.as_str())
    }

    /// The stick's axes as commands (slew, luff, telescope in [−1, 1];
    /// `None` with no stick), and what happened since the last poll.
    pub fn poll(&mut self) -> (Option<[f64; 3]>, Vec<StickEvent>) {
        let mut events = Vec::new();
        if self.open.is_none() && Instant::now() >= self.next_scan {
            self.next_scan = Instant::now() + SCAN_EVERY;
            if let Some(o) = self.scan() {
                events.push(StickEvent::Connected(o.name.clone()));
                self.open = Some(o);
            }
        }
        let mut lost = false;
        if let Some(o) = self.open.as_mut() {
            match o.device.fetch_events() {
                Ok(batch) => {
                    for ev in batch {
                        match ev.destructure() {
                            EventSummary::AbsoluteAxis(_, code, value) => {
                                if let Some(k) = self.axes.iter().position(|a| *a == code) {
                                    o.raw[k] = value;
                                }
                            }
                            EventSummary::Key(_, code, 1) => {
                                if let Some((_, a)) = self.buttons.iter().find(|(b, _)| *b == code) {
                                    events.push(StickEvent::Action(a.clone()));
                                }
                            }
                            _ => {}
                        }
                    }
                }
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                // ENODEV once unplugged, or any other failure of the device
                Err(_) => lost = true,
            }
        }
        if lost {
            if let Some(o) = self.open.take() {
                events.push(StickEvent::Lost(o.name));
            }
            self.next_scan = Instant::now() + SCAN_EVERY;
        }
        let axes = self.open.as_ref().map(|o| {
            std::array::from_fn(|k| {
                let (min, max) = o.ranges[k];
                self.params.command(o.raw[k], min, max, self.params.invert[k])
            })
        });
        (axes, events)
    }

    /// The first device under the folder that has the slew and luff axes
    /// and is not a touchpad, opened without blocking.
    fn scan(&self) -> Option<Open> {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(&self.folder)
            .ok()?
            .flatten()
            .map(|e| e.path())
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("event"))
            })
            .collect();
        paths.sort();
        paths.into_iter().find_map(|p| self.open_stick(&p))
    }

    fn open_stick(&self, path: &Path) -> Option<Open> {
        let device = Device::open(path).ok()?;
        let abs = device.supported_absolute_axes()?;
        if !(abs.contains(self.axes[0]) && abs.contains(self.axes[1])) {
            return None;
        }
        if device.supported_keys().is_some_and(|k| k.contains(KeyCode::BTN_TOUCH)) {
            return None;
        }
        let mut ranges = [(0, 0); 3];
        let mut raw = [0; 3];
        for (code, info) in device.get_absinfo().ok()? {
            if let Some(k) = self.axes.iter().position(|a| *a == code) {
                ranges[k] = (info.minimum(), info.maximum());
                raw[k] = info.value();
            }
        }
        // an axis the stick lacks reads its centre
        for k in 0..3 {
            if ranges[k] == (0, 0) {
                ranges[k] = (-1, 1);
                raw[k] = 0;
            }
        }
        device.set_nonblocking(true).ok()?;
        let name = device.name().unwrap_or("a joystick").to_string();
        Some(Open {
            device,
            name,
            ranges,
            raw,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_built_in_name_is_an_evdev_name_and_a_bad_one_is_named() {
        let mut p = crate::config::params::Params::builtin().joystick;
        assert!(Joystick::new(&p).is_ok());
        p.axes[2] = "ABS_Q".into();
        let e = Joystick::new(&p).err().expect("refused").to_string();
        assert!(e.contains("joystick.axes[2]") && e.contains("ABS_Q"), "{e}");
    }

    #[test]
    fn no_stick_reads_no_axes_and_no_event() {
        let dir = std::env::temp_dir().join(format!("gangway-no-sticks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("a folder");
        let mut j = Joystick::in_folder(&crate::config::params::Params::builtin().joystick, &dir).expect("the mapping");
        assert_eq!(j.poll(), (None, vec![]));
        assert_eq!(j.name(), None);
        let _ = std::fs::remove_dir(&dir);
    }
}
