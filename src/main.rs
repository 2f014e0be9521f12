//! `cuebench`: the command-line entry point. It only parses arguments and dispatches to
//! `cli::*`; each subcommand lives in its own file there.

use clap::{Parser, Subcommand};

mod cli;

/// Hardware-in-the-loop bench for model predictive motion cueing on an 8-axis serial-robot
/// motion simulator (rail + six-axis robot + cabin axis).
#[derive(Parser)]
#[command(name = "cuebench", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The main job: vehicle, MPMCA and emulated plant in closed loop; writes a run folder.
    Run(cli::run::Args),
    /// The CMS emulator as its own process (RSI motion channel server).
    Plant(cli::node_plant::Args),
    /// The motion-cueing controller as its own process (RSI client, reference receiver).
    Mpmca(cli::node_mpmca::Args),
    /// The vehicle simulation as its own process (reference channel sender).
    Vehicle(cli::node_vehicle::Args),
    /// Inspect the models (pilot loops, oscillation model, CMS kinematics).
    #[command(subcommand)]
    Analyze(Analyze),
    /// Identify the oscillation model per axis from a multisine recording (paper section 4.1,
    /// eq. 9–11, Table 2, Fig. 3).
    Identify(cli::identify::Args),
    /// Benchmarks: medians and percentiles of the real-time parts.
    #[command(subcommand)]
    Bench(Bench),
    /// The paper's experiments on the bench (run folders with JSON, CSV and PNG).
    #[command(subcommand)]
    Experiment(Experiment),
    /// Emulated-hardware regression suite: scenarios and fault injection against golden
    /// figures (`fixtures/golden`), pass/fail table, nonzero exit on failure.
    Regress(cli::regress::Args),
    /// Sweeps of sessions as jobs: plan points, run them (locally or as a Slurm array), merge
    /// the complete ones into the experiment's report.
    #[command(subcommand)]
    Sweep(cli::sweep::Command),
}

#[derive(Subcommand)]
enum Experiment {
    /// Experiment II: EDP over 13 α in 0.1–10 against PMP on recorded hover trials (Fig. 18).
    Prediction(cli::experiment_prediction::Args),
    /// Experiment III: hover score D (29) with the MPMCA and the CWA for synthetic pilots.
    Cwa(cli::experiment_cwa::Args),
    /// Experiment I: doublets with and without the OM, RMS(f^e − f^m) (Table 3, Fig. 2/4/5).
    Oscillation(cli::experiment_oscillation::Args),
}

#[derive(Subcommand)]
enum Analyze {
    /// Pilot-model loops: crossover, margins, stability, Bode plots (paper Fig. 9, 10, 12).
    Pilot(cli::analyze_pilot::Args),
    /// Oscillation model per axis (paper Table 2): poles, zeros, DC gain, discretisation.
    Om(cli::analyze_om::Args),
    /// CMS kinematics: head pose, y at rest, axis limits, output Jacobians at a pose.
    Cms(cli::analyze_cms::Args),
}

#[derive(Subcommand)]
enum Bench {
    /// MPMCA cycle time: structured solver and Clarabel on the same QPs.
    Mpc(Box<cli::bench_mpc::Args>),
    /// Plant emulator: real-time factor and µs per physics step.
    Plant(cli::bench_plant::Args),
    /// RSI and reference-channel encode/decode time.
    Rsi(cli::bench_rsi::Args),
    /// Vehicle node cycle (helicopter, synthetic pilot, PMP/EDP) and CWA cycle time.
    Vehicle(cli::bench_vehicle::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => cli::run::run(a),
        Command::Plant(a) => cli::node_plant::run(a),
        Command::Mpmca(a) => cli::node_mpmca::run(a),
        Command::Vehicle(a) => cli::node_vehicle::run(a),
        Command::Analyze(Analyze::Pilot(a)) => cli::analyze_pilot::run(a),
        Command::Analyze(Analyze::Om(a)) => cli::analyze_om::run(a),
        Command::Analyze(Analyze::Cms(a)) => cli::analyze_cms::run(a),
        Command::Identify(a) => cli::identify::run(a),
        Command::Bench(Bench::Mpc(a)) => cli::bench_mpc::run(*a),
        Command::Bench(Bench::Plant(a)) => cli::bench_plant::run(a),
        Command::Bench(Bench::Rsi(a)) => cli::bench_rsi::run(a),
        Command::Bench(Bench::Vehicle(a)) => cli::bench_vehicle::run(a),
        Command::Experiment(Experiment::Prediction(a)) => cli::experiment_prediction::run(a),
        Command::Experiment(Experiment::Cwa(a)) => cli::experiment_cwa::run(a),
        Command::Experiment(Experiment::Oscillation(a)) => cli::experiment_oscillation::run(a),
        Command::Regress(a) => cli::regress::run(a),
        Command::Sweep(c) => cli::sweep::run(c),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
