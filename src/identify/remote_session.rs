//! `cuebench identify --rsi-listen ADDR` (or the legacy `--cms ADDR`): the axis's experiment
//! (`crate::identify::experiment`) against a remote RSI endpoint (`cuebench plant --sensor ADDR`,
//! or the real machine) instead of the in-process plant. This process is the endpoint's
//! controller: the MPMCA node (`hil::runtime::MpmcaNode` with `crate::nodes::CueingClient`,
//! as `cuebench mpmca`) binds ADDR and waits for the robot's first `<Rob>` (robot-initiated,
//! as on the real machine; with `--cms` it says hello to ADDR instead) and answers its states,
//! and pulls its references from the vehicle node in a thread of this process on loopback, so
//! the references follow the endpoint's clock (IPOC).
//!
//! Alignment: the IMU sample of the motion commanded in cycle k arrives with the state of cycle
//! k + d/dt, where d is the endpoint's transport delay (it reaches a set-point d after the
//! set-point arrives; the emulator's `[plant] transport_delay_s`), as
//! `session::measurement_lag_cycles` derives. The record is shifted by those whole cycles with
//! the session's `align_measurements`, exactly as `run_session` does in process, and a
//! fractional rest of d is removed in the frequency domain before the fit.

use std::net::{SocketAddr, ToSocketAddrs};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::nodes::cueing_client::RecordSink;
use crate::run_folder::CycleRecord;
use crate::scenario::ClockMode;
use crate::session::{
    align_measurements, build_controller, build_vehicle_source, measurement_lag_cycles,
    measurement_residual_delay_s, motion_bind_address, mpmca_node_settings, neutral_position,
    vehicle_node_settings, SessionParts,
};
use anyhow::{bail, Context};
use hil::rsi::ClientSettings;
use hil::runtime::{MpmcaNode, NodeError, VehicleNode};

use super::{AxisExperiment, ClosedLoopSettings};
use super::{ClosedLoopAxis, MeasuredAlignment};

/// Who paces the cycles of the remote session.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndpointClock {
    /// The endpoint waits for every reply (`cuebench plant` without `--realtime`): each solve
    /// takes the time it needs (no budget) and the run is deterministic.
    Lockstep,
    /// The endpoint sends a state every cycle on its own clock (the real machine,
    /// `cuebench plant --realtime`): each solve gets 0.8 of a cycle, and the session is lost
    /// after 1 s without a state.
    RealTime,
}

/// How the motion channel meets the endpoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Handshake {
    /// `--rsi-listen ADDR`: bind ADDR and wait for the robot's first `<Rob>`, as facing a real
    /// KRC (whose RSI configuration names ADDR; our emulator: `cuebench plant --sensor ADDR`).
    RsiListen,
    /// `--cms ADDR`: the legacy hello mode, towards `cuebench plant --listen ADDR`.
    Hello,
}

impl Handshake {
    /// The command-line flag, for messages.
    pub fn flag(self) -> &'static str {
        match self {
            Handshake::RsiListen => "--rsi-listen",
            Handshake::Hello => "--cms",
        }
    }
}

/// How to reach the remote endpoint and what is known about it.
#[derive(Debug, Clone, PartialEq)]
pub struct RemoteSettings {
    /// The RSI address as given (`host:port`): where to listen, or (hello) the endpoint's.
    pub address: String,
    /// Listen for the robot (default) or say hello to it.
    pub handshake: Handshake,
    /// Longest wait for the endpoint's first state. CLI default 60 s listening, 5 s after the
    /// first hello.
    pub connect_timeout: Duration,
    /// The endpoint's transport delay, s (≥ 0): it reaches a set-point this long after the set-point
    /// arrives (`session::measurement_lag_cycles` turns it into the alignment of f^m). `None`: the scenario's `[plant] transport_delay_s` (0.048 s by default), which
    /// is what `cuebench plant` emulates with the same scenario.
    pub measured_delay_s: Option<f64>,
    /// Lockstep (default) or real time.
    pub clock: EndpointClock,
}

/// The first resolved address of `address` given with `flag`, or an error naming both and
/// the reason.
pub fn resolve_endpoint(flag: &str, address: &str) -> anyhow::Result<SocketAddr> {
    let mut found = address
        .to_socket_addrs()
        .with_context(|| format!("{flag} {address}: not an RSI address (host:port)"))?;
    found
        .next()
        .with_context(|| format!("{flag} {address}: the name resolves to no address"))
}

/// The cycles the remote session of `experiment` needs with f^m `lag_cycles` behind: the
/// in-process session's count, or more when the lag does not fit its margin.
pub fn remote_cycles(experiment: &AxisExperiment, lag_cycles: usize) -> u64 {
    experiment
        .cycles()
        .max((experiment.samples() + lag_cycles) as u64)
}

/// f^m's whole-cycle lag and the rest of the delay, s, for an endpoint that reaches each
/// set-point `delay_s` after it arrives (as the emulator does), at cycles of `dt` s; both from
/// `session` (their one owner).
pub fn alignment_for(delay_s: f64, dt: f64) -> anyhow::Result<MeasuredAlignment> {
    if !(delay_s.is_finite() && delay_s >= 0.0) {
        bail!("--measured-delay-s must be a finite delay ≥ 0 s, got {delay_s}");
    }
    Ok(MeasuredAlignment {
        lag_cycles: measurement_lag_cycles(delay_s, dt),
        residual_delay_s: measurement_residual_delay_s(delay_s, dt),
    })
}

/// Everything a remote run of one axis needs, checked before any socket opens.
struct RemotePlan {
    peer: SocketAddr,
    experiment: AxisExperiment,
    parts: SessionParts,
    alignment: MeasuredAlignment,
    cycles: u64,
}

fn plan(
    axis: char,
    settings: &ClosedLoopSettings,
    remote: &RemoteSettings,
) -> anyhow::Result<RemotePlan> {
    let peer = resolve_endpoint(remote.handshake.flag(), &remote.address)?;
    let mut experiment = AxisExperiment::new(axis, settings)?;
    if remote.clock == EndpointClock::RealTime {
        // The controller's solve budget (0.8 cycle) follows the scenario's clock.
        experiment.scenario.clock.mode = ClockMode::Realtime;
    }
    let parts = SessionParts::from_scenario(&experiment.scenario)?;
    let delay = remote
        .measured_delay_s
        .unwrap_or(parts.plant.transport_delay_s);
    let alignment = alignment_for(delay, experiment.sample_time_s())?;
    let cycles = remote_cycles(&experiment, alignment.lag_cycles);
    Ok(RemotePlan {
        peer,
        experiment,
        parts,
        alignment,
        cycles,
    })
}

/// The cycles the remote run of `axis` will ask the endpoint for (a lockstep `cuebench plant`
/// should run exactly this many: `--cycles`).
pub fn planned_cycles(
    axis: char,
    settings: &ClosedLoopSettings,
    remote: &RemoteSettings,
) -> anyhow::Result<u64> {
    Ok(plan(axis, settings, remote)?.cycles)
}

/// Runs the sum-of-sines excitation of `axis` against the endpoint of `remote` and identifies
/// its OM (mount unknown: `mount` is `None`); `progress` gets the cycles done and the total.
pub fn identify_remote(
    axis: char,
    settings: &ClosedLoopSettings,
    remote: &RemoteSettings,
    progress: Box<dyn Fn(u64, u64) + Send>,
) -> anyhow::Result<ClosedLoopAxis> {
    let address = &remote.address;
    let flag = remote.handshake.flag();
    let RemotePlan {
        peer,
        experiment,
        parts,
        alignment,
        cycles,
    } = plan(axis, settings, remote)?;
    let realtime = remote.clock == EndpointClock::RealTime;
    let scenario = &experiment.scenario;
    let dt = experiment.sample_time_s();

    let records: Arc<Mutex<Vec<CycleRecord>>> =
        Arc::new(Mutex::new(Vec::with_capacity(cycles as usize)));
    let sink_records = Arc::clone(&records);
    let sink: RecordSink = Box::new(move |r: &CycleRecord| {
        if let Ok(mut v) = sink_records.lock() {
            v.push(*r);
            progress(v.len() as u64, cycles);
        }
    });
    // The controller starts from the neutral pose; the first state resets it to the
    // endpoint's measured position (as `cuebench mpmca`).
    let mut client = build_controller(scenario, &parts, neutral_position(&parts.mpc), sink)?;
    let loopback = SocketAddr::from(([127, 0, 0, 1], 0));
    // References are always pulled by plant time from the vehicle here, in either clock.
    let mut node_settings = match remote.handshake {
        Handshake::RsiListen => mpmca_node_settings(peer, None, loopback, ClockMode::Lockstep),
        Handshake::Hello => mpmca_node_settings(
            motion_bind_address(peer),
            Some(peer),
            loopback,
            ClockMode::Lockstep,
        ),
    };
    if realtime {
        node_settings.client.idle_timeout = ClientSettings::default().idle_timeout;
    }
    node_settings.connect_timeout = Some(remote.connect_timeout);
    node_settings.max_cycles = Some(cycles);
    let node = MpmcaNode::bind(node_settings)
        .with_context(|| format!("{flag} {address}: binding the MPMCA node's sockets"))?;
    let reference_addr = node
        .reference_addr()
        .context("the MPMCA node's reference socket")?
        .context("the MPMCA node has no reference socket")?;
    let mut source = build_vehicle_source(scenario, dt, cycles)?;
    let vehicle = VehicleNode::bind(vehicle_node_settings(
        reference_addr,
        cycles,
        ClockMode::Lockstep,
    ))
    .context("binding the vehicle node")?;
    // Not joined: after the MPMCA node leaves, the vehicle ends by itself (2 s after its last
    // pull, or after its patience when no state ever came); its references are checked
    // through the MPMCA node's pull timeouts below.
    std::thread::spawn(move || vehicle.run(&mut source));

    let t0 = Instant::now();
    let report = node.run(&mut client).map_err(|e| match e {
        NodeError::NoPeer(t) => anyhow::anyhow!(
            "--cms {address} ({peer}): no RSI state from the endpoint within {:.1} s of the \
             first hello (nothing listening there, not an RSI plant, or it serves another \
             controller)",
            t.as_secs_f64()
        ),
        NodeError::NoRobot { listen, waited } => anyhow::anyhow!(
            "--rsi-listen {address} ({listen}): no <Rob> from a robot within {:.1} s (start \
             `cuebench plant --sensor {listen} --scenario {} --cycles {cycles}`, or the \
             robot's RSI program with this address in its configuration)",
            waited.as_secs_f64(),
            scenario.name
        ),
        e => anyhow::anyhow!("{flag} {address} ({peer}): {e}"),
    })?;
    let wall_time_s = t0.elapsed().as_secs_f64();
    drop(client);
    let mut records = Arc::try_unwrap(records)
        .map_err(|_| anyhow::anyhow!("records still shared"))?
        .into_inner()
        .map_err(|_| anyhow::anyhow!("records poisoned"))?;
    if report.reference_timeouts > 0 {
        bail!(
            "{flag} {address}: {} cycles went without their reference from the vehicle node",
            report.reference_timeouts
        );
    }
    let needed = experiment.samples() + alignment.lag_cycles;
    if records.len() < needed {
        let late = records.last().map_or(0, |r| r.late_count);
        let hint = if late > 0 {
            format!(
                "it counted {late} late replies: the controller was too slow for its clock \
                 (real time needs a release build)"
            )
        } else {
            format!("a lockstep `cuebench plant` needs --cycles {cycles} or more")
        };
        bail!(
            "{flag} {address}: the endpoint ended the session after {} of {cycles} cycles \
             ({needed} needed); {hint}",
            records.len()
        );
    }
    if let Some(late) = records[..needed].last().map(|r| r.late_count) {
        if late > 0 {
            eprintln!(
                "  f{axis}: the endpoint counted {late} late replies (it held the previous \
                 command on those cycles)"
            );
        }
    }
    align_measurements(&mut records, alignment.lag_cycles);
    let source = format!("RSI endpoint {address}, {}", scenario.name);
    let om = experiment.identify(&records, alignment.residual_delay_s, &source)?;
    Ok(ClosedLoopAxis {
        axis,
        scenario: scenario.name.clone(),
        layout: experiment.layout,
        sample_time_s: dt,
        samples: experiment.samples(),
        om,
        mount: None,
        alignment,
        wall_time_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alignment_splits_the_delay_into_whole_cycles_and_a_rest() {
        // The emulator's default transport delay, 48 ms = 4 cycles of 12 ms: the session's
        // lag round(0.048 / 0.012) = 4 (session.rs), no rest.
        let a = alignment_for(0.048, 0.012).unwrap();
        assert_eq!(a.lag_cycles, 4);
        assert_eq!(a.residual_delay_s, 0.0);
        // 50 ms: 4 whole cycles; the aligned sample is taken 2 ms before its segment ends.
        let a = alignment_for(0.050, 0.012).unwrap();
        assert_eq!(a.lag_cycles, 4);
        assert!((a.residual_delay_s + 0.002).abs() < 1e-12);
        // 55 ms rounds to 5 cycles; the sample comes 5 ms after its segment's end.
        let a = alignment_for(0.055, 0.012).unwrap();
        assert_eq!(a.lag_cycles, 5);
        assert!((a.residual_delay_s - 0.005).abs() < 1e-12);
        assert!(alignment_for(-0.01, 0.012).is_err());
        assert!(alignment_for(f64::NAN, 0.012).is_err());
    }

    #[test]
    fn a_bad_address_is_an_error_naming_it() {
        let e = resolve_endpoint("--rsi-listen", "no-port-here").unwrap_err();
        assert!(
            format!("{e:#}").contains("--rsi-listen no-port-here"),
            "{e:#}"
        );
        let e = resolve_endpoint("--cms", "127.0.0.1:99999").unwrap_err();
        assert!(format!("{e:#}").contains("--cms 127.0.0.1:99999"), "{e:#}");
        assert_eq!(
            resolve_endpoint("--cms", "127.0.0.1:49152").unwrap(),
            SocketAddr::from(([127, 0, 0, 1], 49152))
        );
    }

    #[test]
    fn remote_sessions_cover_the_lag() {
        // 1.5 s period → 125 cycles; 375 analysed + the in-process margin of 8 = 383 cycles;
        // a lag of 20 cycles needs 395.
        let s = ClosedLoopSettings {
            period_s: Some(1.5),
            periods: 2,
            line_count: Some(8),
        };
        let e = AxisExperiment::new('y', &s).unwrap();
        assert_eq!(remote_cycles(&e, 5), 383);
        assert_eq!(remote_cycles(&e, 20), 395);
    }
}
