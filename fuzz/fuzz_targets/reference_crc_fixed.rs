//! Fuzz the reference-channel decoder past its checksum: the trailing CRC-32 is recomputed over
//! the mutated bytes before decoding, so the fuzzer explores the header, length and body
//! checks instead of stopping at the checksum (where almost every mutation of `reference`
//! ends). Same properties: never panic, never grow the buffer, accepted input re-encodes to
//! the same bytes. Seed with `fixtures/protocol/{reference_n3,pull}.bin`.
#![no_main]

use hil::reference::crc32::crc32;
use hil::reference::{decode_datagram, encode_reference, Reference, ReferenceDatagram, MAX_HORIZON};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut bytes = data.to_vec();
    if bytes.len() >= 4 {
        let n = bytes.len() - 4;
        let crc = crc32(&bytes[..n]);
        bytes[n..].copy_from_slice(&crc.to_le_bytes());
    }
    let mut out = Reference::with_capacity(MAX_HORIZON);
    let capacity = out.prediction.capacity();
    if let Ok(ReferenceDatagram::Reference) = decode_datagram(&bytes, &mut out) {
        let mut again = Vec::new();
        encode_reference(&out, out.sequence, &mut again).expect("a decoded reference encodes");
        assert_eq!(again, bytes);
    }
    assert_eq!(out.prediction.capacity(), capacity);
});
