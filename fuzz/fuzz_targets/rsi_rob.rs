//! Fuzz the `<Rob>` decoder: never panic; an accepted message holds finite values and
//! re-encodes without panicking.
#![no_main]

use hil::rsi::{RobMessage, RSI_MAX_DATAGRAM};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(m) = RobMessage::decode(data) {
        let s = m.state;
        assert!(s.position_actual.iter().chain(&s.position_setpoint).all(|v| v.is_finite()));
        let mut buf = [0u8; RSI_MAX_DATAGRAM];
        let _ = m.encode(&mut buf);
    }
});
