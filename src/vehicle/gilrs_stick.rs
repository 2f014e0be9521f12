//! The gamepad behind [`StickSource`], read with gilrs (cargo feature `gamepad`).
//!
//! A thread owns the `gilrs::Gilrs` context (it need not be `Send`), drains its events every
//! ≤ 5 ms and publishes the four stick axes; [`GilrsStick::poll`] only reads the latest values,
//! so the vehicle step never blocks on the device. gilrs applies its own small dead-zone filter
//! before the [`StickMapping`](super::StickMapping) one.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{mpsc, Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use gilrs::{Axis, Gilrs};

use super::stick_source::StickSource;
use super::vehicle_error::VehicleError;

/// The axes read, in [`StickAxis`](super::StickAxis) order.
const AXES: [Axis; 4] = [
    Axis::LeftStickX,
    Axis::LeftStickY,
    Axis::RightStickX,
    Axis::RightStickY,
];

/// A connected gamepad as a [`StickSource`].
pub struct GilrsStick {
    name: String,
    latest: Arc<Mutex<Option<[f64; 4]>>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl GilrsStick {
    /// Opens the `device`-th connected gamepad (0 = the first). Errors name the device when
    /// none (or too few) is connected, or when gilrs cannot start (e.g. no udev access).
    pub fn open(device: usize) -> Result<GilrsStick, VehicleError> {
        let latest = Arc::new(Mutex::new(None));
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, rx) = mpsc::channel::<Result<String, String>>();
        let (l, s) = (Arc::clone(&latest), Arc::clone(&stop));
        let thread = std::thread::Builder::new()
            .name("gamepad".into())
            .spawn(move || run(device, &tx, &l, &s))
            .map_err(|e| VehicleError::Invalid(format!("gamepad: cannot start thread: {e}")))?;
        let opened = rx
            .recv_timeout(Duration::from_secs(5))
            .map_err(|_| "gilrs did not answer within 5 s".to_string())
            .and_then(|r| r);
        match opened {
            Ok(name) => Ok(GilrsStick {
                name,
                latest,
                stop,
                thread: Some(thread),
            }),
            Err(message) => {
                stop.store(true, Ordering::Relaxed);
                let _ = thread.join();
                Err(VehicleError::Invalid(format!(
                    "vehicle.gamepad.device = {device}: {message}"
                )))
            }
        }
    }

    /// The device name gilrs reports.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// The thread: opens gilrs, reports the device (or why not), then publishes the axes.
fn run(
    device: usize,
    tx: &mpsc::Sender<Result<String, String>>,
    latest: &Mutex<Option<[f64; 4]>>,
    stop: &AtomicBool,
) {
    let mut gilrs = match Gilrs::new() {
        Ok(g) => g,
        Err(e) => {
            let _ = tx.send(Err(format!("cannot start gilrs: {e}")));
            return;
        }
    };
    let connected: Vec<_> = gilrs
        .gamepads()
        .map(|(id, g)| (id, g.name().to_string()))
        .collect();
    let Some((id, name)) = connected.get(device).cloned() else {
        let listed = if connected.is_empty() {
            "no gamepad is connected".to_string()
        } else {
            format!(
                "only {} gamepad(s) connected: {}",
                connected.len(),
                connected
                    .iter()
                    .map(|(_, n)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        let _ = tx.send(Err(format!(
            "{listed}; plug one in (check permissions on /dev/input/event*)"
        )));
        return;
    };
    let _ = tx.send(Ok(name));
    while !stop.load(Ordering::Relaxed) {
        if gilrs
            .next_event_blocking(Some(Duration::from_millis(5)))
            .is_some()
        {
            while gilrs.next_event().is_some() {}
        }
        let pad = gilrs.gamepad(id);
        let value = pad
            .is_connected()
            .then(|| AXES.map(|a| f64::from(pad.value(a))));
        if let Ok(mut l) = latest.lock() {
            *l = value;
        }
    }
}

impl StickSource for GilrsStick {
    fn poll(&mut self) -> Option<[f64; 4]> {
        self.latest.lock().ok().and_then(|l| *l)
    }
}

impl Drop for GilrsStick {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
