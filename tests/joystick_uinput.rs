//! A real joystick through the kernel: a virtual one made with uinput is
//! found under /dev/input, its stick moves the slew, its button changes the
//! mode, and unplugging it centres the valves and raises the operator-input
//! alarm. It needs /dev/uinput (and the right to write it); where that is
//! missing, scripts/test.sh reports the test as skipped.

#![cfg(all(target_os = "linux", feature = "gui"))]

use evdev::uinput::VirtualDevice;
use evdev::{AbsInfo, AbsoluteAxisCode, AttributeSet, InputEvent, KeyCode, UinputAbsSetup};
use gangway_sim::gui::joystick::{Joystick, StickEvent};
use gangway_sim::plant::control::{Alarm, Mode};
use gangway_sim::{drive::scenario::Scenario, drive::session::Action, drive::session::Session};
use std::time::{Duration, Instant};

fn stick() -> VirtualDevice {
    let axis = |code| UinputAbsSetup::new(code, AbsInfo::new(0, -32768, 32767, 16, 128, 1));
    let mut keys = AttributeSet::<KeyCode>::new();
    for k in [
        KeyCode::BTN_SOUTH,
        KeyCode::BTN_WEST,
        KeyCode::BTN_NORTH,
        KeyCode::BTN_EAST,
    ] {
        keys.insert(k);
    }
    VirtualDevice::builder()
        .expect("/dev/uinput opens")
        .name("gangway-sim test stick")
        .with_keys(&keys)
        .unwrap()
        .with_absolute_axis(&axis(AbsoluteAxisCode::ABS_X))
        .unwrap()
        .with_absolute_axis(&axis(AbsoluteAxisCode::ABS_Y))
        .unwrap()
        .with_absolute_axis(&axis(AbsoluteAxisCode::ABS_RY))
        .unwrap()
        .build()
        .expect("the virtual stick is made")
}

/// Polls until `want` says yes, for at most 5 s.
fn poll_until(
    j: &mut Joystick,
    mut want: impl FnMut(Option<[f64; 3]>, &[StickEvent]) -> bool,
) -> (Option<[f64; 3]>, Vec<StickEvent>) {
    let until = Instant::now() + Duration::from_secs(5);
    let mut seen = Vec::new();
    loop {
        let (axes, events) = j.poll();
        seen.extend(events);
        if want(axes, &seen) {
            return (axes, seen);
        }
        assert!(Instant::now() < until, "not within 5 s: {axes:?} {seen:?}");
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
#[ignore = "needs /dev/uinput: scripts/test.sh runs it where it is and reports it skipped where it is not"]
fn a_virtual_joystick_slews_the_gangway_and_its_unplugging_centres_the_valves() {
    assert!(
        std::fs::OpenOptions::new().write(true).open("/dev/uinput").is_ok(),
        "/dev/uinput is not writable here"
    );
    let params = gangway_sim::config::params::Params::builtin().joystick;
    let mut j = Joystick::new(&params).expect("the built-in mapping");
    let mut device = stick();
    poll_until(&mut j, |_, ev| {
        ev.iter()
            .any(|e| matches!(e, StickEvent::Connected(n) if n.contains("test stick")))
    });
    // full right on the slew axis
    let full = InputEvent::new(evdev::EventType::ABSOLUTE.0, AbsoluteAxisCode::ABS_X.0, 32767);
    device.emit(&[full]).expect("emitted");
    let (axes, _) = poll_until(&mut j, |a, _| a.is_some_and(|a| a[0] > 0.99));
    let axes = axes.expect("axes");
    assert_eq!(axes[1], 0.0, "a centred axis reads 0 (inside the dead band)");
    // the mode button
    let press = InputEvent::new(evdev::EventType::KEY.0, KeyCode::BTN_WEST.0, 1);
    let release = InputEvent::new(evdev::EventType::KEY.0, KeyCode::BTN_WEST.0, 0);
    device.emit(&[press, release]).expect("emitted");
    let (_, events) = poll_until(&mut j, |_, ev| ev.iter().any(|e| matches!(e, StickEvent::Action(_))));
    assert!(
        events.contains(&StickEvent::Action(Action::RequestMode(Mode::Joint))),
        "{events:?}"
    );
    // the stick drives a session: the slew moves
    let mut s = Session::load(Scenario::load("amc").unwrap(), &Default::default(), &Default::default()).unwrap();
    s.apply(Action::RequestMode(Mode::Joint)).expect("joint mode");
    s.apply(Action::Joystick(axes)).expect("the stick's axes");
    s.run(s.step_at(2.0), &mut []).unwrap();
    assert!(
        s.sample().joints.rate[0] > 1e-3,
        "the slew moves: {}",
        s.sample().joints.rate[0]
    );
    // unplugged: lost, and the session's valves close under the alarm
    drop(device);
    let (axes, events) = poll_until(&mut j, |_, ev| ev.iter().any(|e| matches!(e, StickEvent::Lost(_))));
    assert_eq!(axes, None, "no stick, no axes");
    let name = events
        .iter()
        .find_map(|e| match e {
            StickEvent::Lost(n) => Some(n.clone()),
            _ => None,
        })
        .expect("lost");
    s.apply(Action::OperatorInput {
        connected: false,
        device: name,
    })
    .unwrap();
    s.run(s.step_at(4.0), &mut []).unwrap();
    assert!(s.sample().control.alarms.contains(Alarm::OperatorInputLost));
    assert!(s.sample().valve_signals[0].abs() < 1e-3, "no valve left open");
}
