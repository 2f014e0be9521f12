//! A session without plant or network: the vehicle of a scenario feeding the classic washout
//! algorithm, written to a run folder (y^m = y^e, since nothing is measured). Shows how the
//! pieces fit together; `cuebench run` does the same over the real loop.
//!
//!     cargo run --example cwa_session -- [SCENARIO|FILE] [OUT_DIR]

use controller::washout::Cwa;
use cuebench::run_folder::{
    utc_timestamp, write_run_plots, CycleRecord, RunFolder, RunInfo, Summary,
};
use cuebench::scenario::resolve;
use cuebench::vehicle::Vehicle;
use models::cms::Cms;

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let scenario = resolve(&args.next().unwrap_or_else(|| "hover-cwa".into()))?;
    let out = args.next().unwrap_or_else(|| "runs".into());
    let start = std::time::Instant::now();
    let mut vehicle = Vehicle::from_scenario(&scenario)?;
    let mut cwa = Cwa::new(
        Cms::default_fixture(),
        &scenario.controller.cwa,
        scenario.prediction.dt,
    )?;
    let folder = RunFolder::create(
        std::path::Path::new(&out),
        &format!("{}-offline", scenario.name),
        &utc_timestamp(std::time::SystemTime::now()),
    )?;
    folder.write_scenario(&scenario.merged_toml())?;
    let mut writer = folder.recording()?;
    let cycles = (scenario.duration / scenario.prediction.dt).round() as usize;
    let mut records = Vec::with_capacity(cycles);
    for _ in 0..cycles {
        let f = vehicle.next_cycle();
        let t0 = std::time::Instant::now();
        let step = cwa.step(&f.reference);
        let mut r = CycleRecord::offline_cwa(f, &step);
        r.solver_time = t0.elapsed().as_secs_f64();
        writer.write(&r)?;
        records.push(r);
    }
    writer.finish()?;
    let summary = Summary::from_records(
        &records,
        &RunInfo {
            scenario: scenario.name.clone(),
            controller: "cwa".into(),
            prediction: scenario.prediction_label(),
            cycle_dt: scenario.prediction.dt,
            wall_time: start.elapsed().as_secs_f64(),
            hover_score_start: 5.0,
        },
    );
    folder.write_summary(&summary)?;
    write_run_plots(folder.path(), &records, None)?;
    println!("{}\n{}", folder.path().display(), summary.table());
    Ok(())
}
