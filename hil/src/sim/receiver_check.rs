//! A search for wedges of the reference receiver ([`ReferenceReceiver`]): a byte string is read
//! as a script of driver actions (genuine frames of a vehicle, crafted frames with any
//! sequence, time, dt, N and values and a valid checksum, raw bytes, replays, foreign frames,
//! pulls, time passing in real time or in lockstep), and the receiver's state is checked after
//! every action and once more at the end. Shared by the cargo-fuzz target
//! `fuzz/fuzz_targets/reference_receiver.rs` and the deterministic driver
//! `hil/examples/fuzz_reference_receiver.rs`.
//!
//! Invariants (a violation is an `Err` naming it):
//!
//! 1. **In range.** The latest reference has a time in [0, 10^6] s, dt in [10^-4, 1] s, at most
//!    [`MAX_HORIZON`] rows and every entry finite with magnitude ≤ 1000; its time never exceeds
//!    the receiver's [`ReferenceReceiver::time_ceiling`].
//! 2. **In order is accepted.** A frame numbered one past the latest with a time between the
//!    latest's and the ceiling is always taken (checked with such a frame whenever the script
//!    asks).
//! 3. **No wedge.** After the script the genuine vehicle goes on sending, one frame every
//!    20 ms, for [`RECOVERY`]; then its last frame must be the latest reference and cover its
//!    time.

use crate::reference::crc32::crc32;
use crate::reference::{
    encode_pull, encode_reference, ReceiverSettings, Reference, ReferenceReceiver, MAX_HORIZON,
    REFERENCE_DT_MAX_S, REFERENCE_DT_MIN_S, REFERENCE_TIME_MAX_S, REFERENCE_VALUE_MAX,
};
use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::time::Duration;

const VEHICLE: SocketAddr = SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), 7000);
const OTHER: SocketAddr = SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), 7002);
const ROWS: usize = 3;
const RECOVERY_TICK: Duration = Duration::from_millis(20);

/// How long the genuine vehicle sends after the script before invariant 3 is checked, with the
/// default [`ReceiverSettings`]: two re-synchronisation periods (one to leave a bad frame taken
/// in order or by a re-synchronisation, one to spare) plus twice `max_lead` (a bad frame ahead
/// of the session clock): 2 × 0.5 + 2 × 0.25 = 1.5 s.
pub const RECOVERY: Duration = Duration::from_millis(1500);

struct Script<'a> {
    data: &'a [u8],
    at: usize,
}

impl Script<'_> {
    fn u8(&mut self) -> Option<u8> {
        let b = self.data.get(self.at).copied();
        self.at += 1;
        b
    }
    fn byte(&mut self) -> u8 {
        self.u8().unwrap_or(0)
    }
    fn u64(&mut self) -> u64 {
        let mut a = [0u8; 8];
        for b in &mut a {
            *b = self.byte();
        }
        u64::from_le_bytes(a)
    }
    fn take(&mut self, n: usize) -> &[u8] {
        let from = self.at.min(self.data.len());
        let to = (self.at + n).min(self.data.len());
        self.at += n;
        &self.data[from..to]
    }
}

/// A reference datagram with any field values and a valid checksum (the codec's own encoder
/// refuses what is out of range, so this writes the layout of `reference_codec.rs` directly).
pub fn crafted_reference(sequence: u64, time: f64, dt: f64, n: usize, value: f64) -> Vec<u8> {
    let mut out = Vec::with_capacity(92 + 48 * n);
    out.extend_from_slice(b"CBRF");
    out.extend_from_slice(&[1, 1, 0, 0]);
    out.extend_from_slice(&sequence.to_le_bytes());
    out.extend_from_slice(&time.to_le_bytes());
    out.extend_from_slice(&dt.to_le_bytes());
    out.extend_from_slice(&(n as u32).to_le_bytes());
    out.extend_from_slice(&[0; 4]);
    for k in 0..6 + 6 * n {
        let v = if k == 2 { 9.81 } else { value };
        out.extend_from_slice(&v.to_le_bytes());
    }
    let crc = crc32(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

struct Bed {
    rx: ReferenceReceiver,
    now: Duration,
    vehicle_sequence: u64,
    vehicle_time: f64,
    genuine: Reference,
    buf: Vec<u8>,
    sent: Vec<Vec<u8>>,
}

impl Bed {
    fn deliver(&mut self, from: SocketAddr, bytes: &[u8]) {
        self.rx.handle_datagram(self.now, from, bytes);
        if self.sent.len() < 16 {
            self.sent.push(bytes.to_vec());
        } else {
            let k = (self.now.as_micros() % 16) as usize;
            self.sent[k] = bytes.to_vec();
        }
        self.drain();
    }

    fn drain(&mut self) {
        while self.rx.poll_event().is_some() {}
        while self.rx.poll_transmit().is_some() {}
    }

    fn genuine_frame(&mut self) -> Result<(), String> {
        self.vehicle_sequence = self.vehicle_sequence.wrapping_add(1);
        self.genuine.time = self.vehicle_time;
        self.genuine.prediction[0][0] = self.vehicle_time.min(REFERENCE_VALUE_MAX);
        encode_reference(&self.genuine, self.vehicle_sequence, &mut self.buf)
            .map_err(|e| format!("genuine frame does not encode: {e}"))?;
        let bytes = std::mem::take(&mut self.buf);
        self.deliver(VEHICLE, &bytes);
        self.buf = bytes;
        Ok(())
    }

    fn advance(&mut self, by: Duration) {
        self.now += by;
        self.vehicle_time = (self.vehicle_time + by.as_secs_f64()).min(REFERENCE_TIME_MAX_S);
        self.rx.handle_timeout(self.now);
        self.drain();
    }

    fn check_in_range(&self) -> Result<(), String> {
        let Some(l) = self.rx.latest() else {
            return Ok(());
        };
        if !(0.0..=REFERENCE_TIME_MAX_S).contains(&l.time) {
            return Err(format!("invariant 1: latest time {} out of range", l.time));
        }
        if !(REFERENCE_DT_MIN_S..=REFERENCE_DT_MAX_S).contains(&l.dt) {
            return Err(format!("invariant 1: latest dt {} out of range", l.dt));
        }
        if l.prediction.len() > MAX_HORIZON {
            return Err(format!("invariant 1: {} rows", l.prediction.len()));
        }
        let values = l.current.iter().chain(l.prediction.iter().flatten());
        if let Some(v) = values
            .into_iter()
            .find(|v| v.abs() > REFERENCE_VALUE_MAX || v.is_nan())
        {
            return Err(format!("invariant 1: latest holds {v}"));
        }
        let ceiling = self.rx.time_ceiling(self.now).unwrap_or(f64::INFINITY);
        if l.time > ceiling + 1e-9 {
            return Err(format!(
                "invariant 1: latest time {} above the ceiling {ceiling}",
                l.time
            ));
        }
        Ok(())
    }

    fn check_in_order_is_accepted(&mut self, fraction: f64) -> Result<(), String> {
        let Some(l) = self.rx.latest() else {
            return Ok(());
        };
        let ceiling = self.rx.time_ceiling(self.now).unwrap_or(l.time);
        let time = (l.time + fraction * (ceiling - l.time).max(0.0))
            .min(ceiling)
            .max(l.time)
            .min(REFERENCE_TIME_MAX_S);
        let sequence = l.sequence.wrapping_add(1);
        let bytes = crafted_reference(sequence, time, 0.012, ROWS, 0.5);
        self.deliver(VEHICLE, &bytes);
        match self.rx.latest() {
            Some(n) if n.sequence == sequence && n.time == time => Ok(()),
            _ => Err(format!(
                "invariant 2: in-order frame (sequence {sequence}, time {time}, ceiling \
                 {ceiling}) refused; stats {:?}",
                self.rx.stats()
            )),
        }
    }
}

/// Runs the script `data` against a fresh receiver with default settings; `Err` names the
/// first violated invariant.
pub fn check_receiver_script(data: &[u8]) -> Result<(), String> {
    let mut genuine = Reference::with_capacity(ROWS);
    genuine.dt = 0.012;
    genuine.prediction = vec![[0.0, 0.0, 9.81, 0.0, 0.0, 0.0]; ROWS];
    let mut bed = Bed {
        rx: ReferenceReceiver::new(ReceiverSettings::default()),
        now: Duration::ZERO,
        vehicle_sequence: 0,
        vehicle_time: 0.0,
        genuine,
        buf: Vec::with_capacity(1024),
        sent: Vec::new(),
    };
    // The vehicle opens the session (a first frame from anyone else would bind the session to
    // it: that is the session rule, not a wedge).
    bed.genuine_frame()?;
    let mut s = Script { data, at: 0 };
    while let Some(op) = s.u8() {
        match op % 10 {
            0 => bed.genuine_frame()?,
            1 => {
                let last = bed.rx.latest().map_or(0, |l| l.sequence);
                let last_time = bed.rx.latest().map_or(0.0, |l| l.time);
                let k = u64::from(s.byte());
                let sequence = match s.byte() % 6 {
                    0 => last.wrapping_add(k),
                    1 => u64::MAX - k,
                    2 => s.u64(),
                    3 => bed.vehicle_sequence.wrapping_add(k),
                    4 => last,
                    _ => k,
                };
                let x = f64::from(s.byte());
                let time = match s.byte() % 7 {
                    0 => last_time + x / 10.0,
                    1 => bed.vehicle_time + x / 100.0,
                    2 => (bed.vehicle_time - x / 10.0).max(0.0),
                    3 => f64::from_bits(s.u64()),
                    4 => 1e300,
                    5 => x * 4000.0,
                    _ => 0.0,
                };
                let dt = match s.byte() % 5 {
                    0 => 1e300,
                    1 => 1e-300,
                    2 => f64::from_bits(s.u64()),
                    _ => 0.012,
                };
                let n = usize::from(s.byte() % 4);
                let value = match s.byte() % 4 {
                    0 => f64::from_bits(s.u64()),
                    1 => 1e300,
                    _ => x,
                };
                let bytes = crafted_reference(sequence, time, dt, n, value);
                bed.deliver(VEHICLE, &bytes);
            }
            2 => {
                let n = usize::from(s.byte());
                let fix_crc = s.byte().is_multiple_of(2);
                let mut bytes = s.take(n).to_vec();
                if fix_crc && bytes.len() >= 8 {
                    let len = bytes.len();
                    let crc = crc32(&bytes[..len - 4]);
                    bytes[len - 4..].copy_from_slice(&crc.to_le_bytes());
                }
                bed.deliver(VEHICLE, &bytes);
            }
            3 => {
                let ms = u64::from(s.byte());
                bed.advance(Duration::from_millis(ms));
            }
            4 => {
                // Lockstep: the session needs the next 12 ms, the vehicle is pulled there.
                bed.vehicle_time = (bed.vehicle_time + 0.012).min(REFERENCE_TIME_MAX_S);
                bed.rx.pull(bed.now, bed.vehicle_time);
                bed.now += Duration::from_micros(u64::from(s.byte()) * 20);
                bed.drain();
            }
            5 => {
                bed.rx.handle_timeout(bed.now);
                bed.drain();
            }
            6 => {
                let bytes = crafted_reference(
                    bed.vehicle_sequence.wrapping_add(1),
                    bed.vehicle_time,
                    0.012,
                    ROWS,
                    1.0,
                );
                bed.deliver(OTHER, &bytes);
            }
            7 => {
                let fraction = f64::from(s.byte()) / 255.0;
                bed.check_in_order_is_accepted(fraction)?;
            }
            8 => {
                if !bed.sent.is_empty() {
                    let k = usize::from(s.byte()) % bed.sent.len();
                    let bytes = bed.sent[k].clone();
                    bed.deliver(VEHICLE, &bytes);
                }
            }
            _ => {
                let sequence = s.u64();
                if let Ok(p) = encode_pull(sequence, bed.vehicle_time) {
                    bed.deliver(VEHICLE, &p);
                }
            }
        }
        bed.check_in_range()?;
    }
    // Invariant 3: the genuine vehicle goes on; it must be heard again.
    let ticks = RECOVERY.as_micros() / RECOVERY_TICK.as_micros();
    for _ in 0..ticks {
        bed.advance(RECOVERY_TICK);
        bed.rx.pull(bed.now, bed.vehicle_time);
        bed.drain();
        bed.genuine_frame()?;
        bed.check_in_range()?;
    }
    match bed.rx.latest() {
        Some(l)
            if l.sequence == bed.vehicle_sequence
                && l.time == bed.vehicle_time
                && bed.rx.covers(bed.vehicle_time) =>
        {
            Ok(())
        }
        l => Err(format!(
            "invariant 3 (wedge): {} s after the script the genuine frame (sequence {}, time {}) \
             is not the latest (latest: {:?}); stats {:?}",
            RECOVERY.as_secs_f64(),
            bed.vehicle_sequence,
            bed.vehicle_time,
            l.map(|l| (l.sequence, l.time)),
            bed.rx.stats()
        )),
    }
}

/// Fills `out` with a random script (0–255 bytes, op bytes biased toward crafted frames and
/// time passing), for drivers without libFuzzer.
pub fn random_script(rng: &mut crate::sim::SeededRng, out: &mut Vec<u8>) {
    out.clear();
    let len = rng.below(256) as usize;
    for _ in 0..len {
        let b = if rng.chance(0.5) {
            (rng.below(256)) as u8
        } else {
            // Small values: op codes, short lengths, small offsets.
            rng.below(16) as u8
        };
        out.push(b);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::SeededRng;

    #[test]
    fn the_issue_21_wedges_are_gone() {
        // Op 1 with sequence = last + 1 (k = 1, choice 0), time = vehicle time + 1000 s
        // (x = 250, choice 5 → 250 × 4000 = 10^6 s), dt 0.012, N = 3: a far-future frame.
        let far_future = [1, 1, 0, 250, 5, 3, 3, 2];
        check_receiver_script(&far_future).unwrap();
        // sequence = u64::MAX (k = 0, choice 1), time = vehicle time (x = 0, choice 1).
        let wrapped = [1, 0, 1, 0, 1, 3, 3, 2];
        check_receiver_script(&wrapped).unwrap();
    }

    #[test]
    fn four_thousand_random_scripts_find_no_wedge() {
        // The short CI version of `examples/fuzz_reference_receiver.rs` (same generator).
        let mut rng = SeededRng::new(21);
        let mut script = Vec::new();
        for i in 0..4000 {
            random_script(&mut rng, &mut script);
            if let Err(e) = check_receiver_script(&script) {
                panic!("script {i} {script:?}: {e}");
            }
        }
    }
}
