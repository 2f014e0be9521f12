//! Fuzz the reference receiver's state machine, not only its decoder: the input is a script of
//! driver actions (genuine and crafted frames, raw bytes, replays, pulls, time passing) and
//! `check_receiver_script` checks the receiver's invariants after each and that the genuine
//! vehicle is heard again afterwards (no wedge); a violation panics.
#![no_main]

use hil::sim::receiver_check::check_receiver_script;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Err(e) = check_receiver_script(data) {
        panic!("{e}");
    }
});
