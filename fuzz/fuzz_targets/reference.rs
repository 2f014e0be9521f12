//! Fuzz the reference-channel decoder: never panic, never grow the preallocated buffer, and an
//! accepted reference re-encodes to the same bytes.
#![no_main]

use hil::reference::{decode_datagram, encode_reference, Reference, ReferenceDatagram, MAX_HORIZON};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut out = Reference::with_capacity(MAX_HORIZON);
    let capacity = out.prediction.capacity();
    if let Ok(ReferenceDatagram::Reference) = decode_datagram(data, &mut out) {
        let mut again = Vec::new();
        encode_reference(&out, out.sequence, &mut again).expect("a decoded reference encodes");
        assert_eq!(&again[..], data);
    }
    assert_eq!(out.prediction.capacity(), capacity);
});
