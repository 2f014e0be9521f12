//! Benchmarks the `cuebench bench` subcommands run: wall-clock timing loops, which belong here
//! and not in `controller` (the controller never reads a clock; these give it the one wall
//! clock, `nodes::cueing_client::InstantClock`). Speed is measured here, never in tests.

pub mod mpc;
pub mod mpc_reference;
pub mod plant;
pub mod rsi;
pub mod vehicle;

pub use mpc::{run_mpc_bench, MpcBench, MpcBenchModel, MpcBenchSummary, TimePercentilesMs};
pub use plant::{run_plant_bench, PlantBench, PlantBenchMount, PlantBenchReport};
pub use rsi::{run_rsi_bench, RsiBenchCase};
pub use vehicle::{check_vehicle_bench_cycles, run_vehicle_bench, VehicleBenchCase};
