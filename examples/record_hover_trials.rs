//! Writes the five recorded hover trials of Experiment II: the default synthetic pilot with
//! seeds 1..5 flying the default 60 s hover, into fixtures/pilot/hover_trial_{seed}.csv
//! (`tests/prediction_experiment.rs` checks that the committed files are reproduced).
//!
//!     cargo run --example record_hover_trials -- [OUT_DIR]

use cuebench::closed_loop_experiments::{hover_trial_csv, hover_trial_path, TRIAL_DURATION_S};

fn main() -> anyhow::Result<()> {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "fixtures/pilot".to_string());
    let dir = std::path::Path::new(&dir);
    std::fs::create_dir_all(dir)?;
    for seed in 1..=5u32 {
        let text = hover_trial_csv(u64::from(seed), TRIAL_DURATION_S)?;
        let path = hover_trial_path(dir, seed);
        std::fs::write(&path, &text)?;
        println!("wrote {} ({} bytes)", path.display(), text.len());
    }
    Ok(())
}
