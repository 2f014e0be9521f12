//! The `cuebench` library: what the binary's subcommands, the end-to-end tests and the
//! benchmarks share (scenarios, the vehicle simulation, metrics, run folders).

pub mod analysis;
pub mod bench;
pub mod closed_loop_experiments;
pub mod fixture_path;
pub mod foxglove;
pub mod identify;
pub mod json_output;
pub mod metrics;
pub mod nodes;
pub mod plot;
pub mod regress;
pub mod run;
pub mod run_folder;
pub mod scenario;
pub mod session;
pub mod sweep;
pub mod vehicle;
