//! `cuebench identify` without `--from-csv`: one sum-of-sines session per axis through the
//! MPMCA without OM, against the in-process emulator (`closed_loop.rs`) or a remote RSI
//! endpoint (`remote_session.rs`), then one run folder `identify-<UTC time>/` with the report
//! and the Bode plots (created only once every session succeeded).

use std::path::PathBuf;

use anyhow::Context;

use super::bode_figure::write_bode;
use super::closed_loop::{identify_closed_loop, ClosedLoopAxis};
use super::experiment::ClosedLoopSettings;
use super::identify_report::{
    axis_of, axis_report, load_truth, mount_comparison, EndpointReport, IdentifyReport,
    UNKNOWN_MOUNT,
};
use super::recording_csv::AxisRecord;
use super::remote_session::{
    identify_remote, planned_cycles, EndpointClock, Handshake, RemoteSettings,
};
use crate::run_folder::{utc_timestamp, RunFolder};

/// What a closed-loop identification runs.
#[derive(Clone, Debug)]
pub struct ClosedLoopRun {
    /// Axes, each one session: 'x', 'y' or 'z'.
    pub axes: Vec<char>,
    /// The multisine experiment.
    pub settings: ClosedLoopSettings,
    /// Configured OM to compare with (`default`, Table 2 as corrected, when None).
    pub truth: Option<String>,
    /// Parent of the run folder.
    pub parent: PathBuf,
    /// The remote endpoint (None: the in-process emulator).
    pub remote: Option<RemoteSettings>,
}

/// Runs `run`, telling `log` what it does (one line per message) and `progress` every axis's
/// cycles done of planned; returns the report, which is also written as `identify.json` beside
/// the plots (both listed in `plots`).
pub fn identify_closed_loop_run(
    run: &ClosedLoopRun,
    log: fn(&str),
) -> anyhow::Result<IdentifyReport> {
    if run.axes.is_empty() {
        anyhow::bail!("no axis to identify");
    }
    let truth = Some(load_truth(run.truth.as_deref().unwrap_or("default"))?);
    // The parent is checked now, before the sessions run.
    std::fs::create_dir_all(&run.parent)
        .with_context(|| format!("cannot create run folder parent {}", run.parent.display()))?;
    let started = utc_timestamp(std::time::SystemTime::now());
    let mut results: Vec<ClosedLoopAxis> = Vec::new();
    for &axis in &run.axes {
        let step = std::sync::atomic::AtomicU64::new(0);
        let progress = Box::new(move |k: u64, total: u64| {
            let pct = 10 * k / total.max(1);
            if pct > step.load(std::sync::atomic::Ordering::Relaxed) {
                step.store(pct, std::sync::atomic::Ordering::Relaxed);
                log(&format!("  f{axis}: {k}/{total} cycles"));
            }
        });
        let r = match &run.remote {
            None => {
                log(&format!(
                    "identify f{axis}: sum-of-sines session (MPMCA without OM, emulated plant)"
                ));
                identify_closed_loop(axis, &run.settings, progress)?
            }
            Some(remote) => {
                let cycles = planned_cycles(axis, &run.settings, remote)?;
                let clock = match remote.clock {
                    EndpointClock::Lockstep => "lockstep",
                    EndpointClock::RealTime => "real time",
                };
                let emulator = match remote.handshake {
                    Handshake::RsiListen => format!("--sensor {}", remote.address),
                    Handshake::Hello => format!("--listen {}", remote.address),
                };
                log(&format!(
                    "identify f{axis}: sum-of-sines session, MPMCA without OM against the RSI \
                     endpoint at {} ({clock}), {cycles} cycles (a lockstep emulator: cuebench \
                     plant {emulator} --scenario sum-of-sines-f{axis} --cycles {cycles})",
                    remote.address
                ));
                identify_remote(axis, &run.settings, remote, progress)?
            }
        };
        log(&format!(
            "  f{axis}: done in {:.1} s wall, cost(11) {:.2e}",
            r.wall_time_s, r.om.fit.cost
        ));
        results.push(r);
    }
    // Created once the sessions succeeded: a failed run leaves no empty folder.
    let folder = RunFolder::create(&run.parent, "identify", &started)?;
    let first = &results[0];
    let source = run.remote.as_ref().map_or("emulator".to_string(), |r| {
        format!("RSI endpoint {}", r.address)
    });
    let scenarios: Vec<&str> = results.iter().map(|r| r.scenario.as_str()).collect();
    let mut report = IdentifyReport {
        file: format!("{source}, closed loop ({})", scenarios.join(", ")),
        sample_time_s: first.sample_time_s,
        samples: first.samples,
        samples_per_period: first.layout.samples_per_period,
        lead_in_samples: first.layout.lead_in_samples,
        axes: Vec::new(),
        plots: Vec::new(),
        endpoint: run.remote.as_ref().map(|r| EndpointReport {
            address: r.address.clone(),
            handshake: r.handshake,
            clock: r.clock,
            mount: UNKNOWN_MOUNT,
        }),
    };
    for r in &results {
        let configured = truth.as_ref().map(|t| *axis_of(t, r.axis));
        let rec = AxisRecord {
            axis: r.axis,
            reference: Vec::new(),
            expected: Vec::new(),
            measured: Vec::new(),
        };
        let mut a = axis_report(&rec, &r.om, configured);
        a.mount = r.mount.as_ref().map(|m| mount_comparison(&r.om, m));
        a.alignment = Some(r.alignment);
        report.axes.push(a);
        let p = folder.file(&format!("bode_{}.png", r.axis));
        write_bode(&p, r.axis, &r.om, configured.as_ref(), r.mount.as_ref())?;
        report.plots.push(p.display().to_string());
    }
    let json_path = folder.file("identify.json");
    std::fs::write(&json_path, serde_json::to_string_pretty(&report)?)
        .with_context(|| format!("writing {}", json_path.display()))?;
    report.plots.push(json_path.display().to_string());
    Ok(report)
}
