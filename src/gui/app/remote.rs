//! The window on another process's session (`window --connect`): a thread
//! that reads the served view frames and publishes them as the simulation
//! thread would, and, from the operator's seat, sends the operator's
//! commands as actions. It steps nothing: the server is authoritative.

use crate::drive::live::sim_thread::{Published, SimHandle};
use crate::gui::ui::{Command, Status, VesselChoice};
use crate::serve::remote::{RemoteError, RemoteView};
use crate::serve::view::Seat;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::channel;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// Where the window connects, and as whom.
#[derive(Debug, Clone)]
pub struct RemoteOptions {
    pub addr: String,
    pub token: String,
    pub seat: Seat,
}

/// Connects (a refusal is the error, with the server's reason) and starts
/// the thread. `template` is a local status the remote frames fill in.
pub fn connect(opts: &RemoteOptions, template: Status) -> Result<SimHandle, RemoteError> {
    let mut view = RemoteView::connect(&opts.addr, &opts.token, opts.seat)?;
    let first = view.next_frame()?;
    let publish = |frame: &crate::serve::view::ViewFrame, status: &Status| {
        let mut s = status.clone();
        s.sample = frame.sample;
        if let Some(panels) = &frame.panels {
            panels.fill(&mut s);
        }
        Arc::new(Published {
            status: s,
            vessel: frame.vessel(),
            epoch: frame.epoch,
        })
    };
    let mut template = template;
    template.vessel = VesselChoice::Scenario;
    template.scenario = format!("remote {}", opts.addr);
    let latest = Arc::new(Mutex::new(publish(&first, &template)));
    let (cmd_tx, cmd_rx) = channel::<Command>();
    let (sample_tx, sample_rx) = channel();
    let stop = Arc::new(AtomicBool::new(false));
    let (stop_flag, shared) = (stop.clone(), latest.clone());
    let seat = opts.seat;
    let join = std::thread::Builder::new()
        .name("remote view".into())
        .spawn(move || {
            while !stop_flag.load(Ordering::Relaxed) {
                while let Ok(c) = cmd_rx.try_recv() {
                    // a viewer's seat sends nothing; the operator's sends its
                    // session actions (the transport is the instructor's); the
                    // deck's, its clear to land
                    let send = match (seat, c) {
                        (Seat::Operator, Command::Session(a)) => Some(a),
                        (Seat::Deck, Command::Session(a @ crate::drive::session::Action::ClearToLand)) => Some(a),
                        _ => None,
                    };
                    if let Some(a) = send {
                        if view.send_action(&a).is_err() {
                            return;
                        }
                    }
                }
                match view.poll_frame(Duration::from_millis(10)) {
                    Ok(Some(frame)) => {
                        let _ = sample_tx.send(frame.sample);
                        let p = publish(&frame, &template);
                        match shared.lock() {
                            Ok(mut g) => *g = p,
                            Err(poisoned) => *poisoned.into_inner() = p,
                        }
                    }
                    Ok(None) => {}
                    Err(e) => {
                        eprintln!("gangway-sim: {e}");
                        return;
                    }
                }
            }
            view.close();
        })
        .map_err(|e| RemoteError::Protocol(format!("cannot start the remote view's thread: {e}")))?;
    Ok(SimHandle::of_thread(cmd_tx, latest, sample_rx, stop, join))
}
