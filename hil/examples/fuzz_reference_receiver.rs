//! Deterministic randomized search for wedges of the reference receiver, the equivalent of
//! `cargo +nightly fuzz run reference_receiver` without libFuzzer: `COUNT` random scripts
//! (`hil::sim::receiver_check::random_script`, SplitMix64 from `SEED`) through
//! `check_receiver_script`, which checks the receiver's state invariants after every action
//! and that the genuine vehicle is heard again afterwards (no wedge).
//!
//! `cargo run --release -p hil --example fuzz_reference_receiver -- [COUNT] [SEED]`
//! (default 10^7 scripts, seed 1). Prints progress every 10^6 and exits non-zero on the first
//! violation, printing the script.

use hil::sim::receiver_check::{check_receiver_script, random_script};
use hil::sim::SeededRng;
use std::time::Instant;

fn main() {
    let mut args = std::env::args().skip(1);
    let count: u64 = match args.next().map(|a| a.parse()) {
        None => 10_000_000,
        Some(Ok(n)) => n,
        Some(Err(e)) => {
            eprintln!("COUNT must be a whole number: {e}");
            std::process::exit(2);
        }
    };
    let seed: u64 = match args.next().map(|a| a.parse()) {
        None => 1,
        Some(Ok(n)) => n,
        Some(Err(e)) => {
            eprintln!("SEED must be a whole number: {e}");
            std::process::exit(2);
        }
    };
    let mut rng = SeededRng::new(seed);
    let mut script = Vec::with_capacity(256);
    let t0 = Instant::now();
    let mut bytes = 0u64;
    for i in 0..count {
        random_script(&mut rng, &mut script);
        bytes += script.len() as u64;
        if let Err(e) = check_receiver_script(&script) {
            eprintln!("script {i} (seed {seed}) violates an invariant: {e}\nscript: {script:?}");
            std::process::exit(1);
        }
        if (i + 1) % 1_000_000 == 0 {
            eprintln!("{} scripts, {:.0} s", i + 1, t0.elapsed().as_secs_f64());
        }
    }
    println!(
        "{count} scripts ({bytes} bytes of actions, seed {seed}) in {:.0} s: no panic, no \
         invariant violated, no wedge",
        t0.elapsed().as_secs_f64()
    );
}
