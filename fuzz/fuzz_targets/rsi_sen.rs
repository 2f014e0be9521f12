//! Fuzz the `<Sen>` decoder: never panic; an accepted message holds finite values and
//! re-encodes without panicking.
#![no_main]

use hil::rsi::{SenMessage, RSI_MAX_DATAGRAM};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(m) = SenMessage::decode(data) {
        assert!(m.correction.position.iter().all(|v| v.is_finite()));
        let mut buf = [0u8; RSI_MAX_DATAGRAM];
        let _ = m.encode(&mut buf);
    }
});
