//! Whether the graphics device is still usable. wgpu reports a lost device (a
//! driver reset, a removed GPU, `Device::destroy`) through a callback, and by
//! default panics on an uncaptured validation or out-of-memory error. Both are
//! caught here and kept, so that the window stops with a clear message (and
//! its recording ended) instead of freezing or aborting.

use std::sync::{Arc, Mutex};

/// The first problem the device reported, if any.
#[derive(Debug, Clone, Default)]
pub struct DeviceHealth {
    problem: Arc<Mutex<Option<String>>>,
}

impl DeviceHealth {
    /// Watches `device` from now on (replacing wgpu's panicking handler).
    pub fn watch(device: &wgpu::Device) -> Self {
        let health = Self::default();
        let lost = health.problem.clone();
        device.set_device_lost_callback(move |reason, message| {
            let why = match reason {
                wgpu::DeviceLostReason::Destroyed => "it was destroyed",
                wgpu::DeviceLostReason::Unknown => "the driver reset it or the GPU went away",
            };
            keep_first(&lost, format!("the graphics device was lost ({why}): {message}"));
        });
        let failed = health.problem.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let kind = match e {
                wgpu::Error::OutOfMemory { .. } => "ran out of memory",
                wgpu::Error::Validation { .. } => "refused a command",
                wgpu::Error::Internal { .. } => "failed internally",
            };
            keep_first(&failed, format!("the graphics device {kind}: {e}"));
        }));
        health
    }

    /// What went wrong with the device, once something did.
    pub fn problem(&self) -> Option<String> {
        match self.problem.lock() {
            Ok(p) => p.clone(),
            Err(poisoned) => poisoned.into_inner().clone(),
        }
    }
}

fn keep_first(slot: &Mutex<Option<String>>, message: String) {
    let mut p = match slot.lock() {
        Ok(p) => p,
        Err(poisoned) => poisoned.into_inner(),
    };
    if p.is_none() {
        *p = Some(message);
    }
}
