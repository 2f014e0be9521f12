//! Issue 21: a vehicle that dies mid-session (its node stops sending) ends a lockstep session
//! of the real emulator, controller and vehicle with a washed-out, controlled stop, within a
//! stated number of cycles, and the MPMCA says why. (The real-time counterpart, and the same
//! rules against dummy nodes, are in `hil/tests/reference_faults.rs`.)

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use cuebench::nodes::plant_server::ReportRetention;
use cuebench::run_folder::CycleRecord;
use cuebench::scenario::{from_overlay_str, ClockMode};
use cuebench::session::{
    build_controller, build_plant_server, build_vehicle_source, mpmca_node_settings,
    plant_node_settings, session_cycles, with_vehicle_liveness, SessionParts,
};
use hil::reference::{Reference, ReferenceSender, SenderEvent, MAX_HORIZON};
use hil::runtime::{MpmcaEnd, MpmcaNode, Pacing, PlantNode, ReferenceSource};
use plant::StopReason;

/// Pulls the vehicle answers before it dies (cycles 1..=60; cycle 0 takes the reference the
/// vehicle sends unasked at its start).
const ALIVE_PULLS: u64 = 60;

#[test]
fn a_dead_vehicle_ends_a_lockstep_session_with_a_washed_out_controlled_stop() {
    // 3 s of the default hover; the vehicle dies after cycle 60 (0.72 s). Lockstep wait
    // 0.3 s, washout 0.5 s = 42 cycles on the rest reference.
    let scenario = from_overlay_str(
        "duration = 3.0\n[clock]\nvehicle_wait = 0.3\nwashout = 0.5\n",
        "vehicle-liveness test",
    )
    .unwrap();
    let parts = SessionParts::from_scenario(&scenario).unwrap();
    let dt = parts.mpc.cycle_time;
    let cycles = session_cycles(&scenario, dt);
    let mut server = build_plant_server(&scenario, &parts, ReportRetention::All).unwrap();
    let start = server.plant().position();
    let mut source = build_vehicle_source(&scenario, dt, cycles).unwrap();
    let mut client =
        build_controller(&scenario, &parts, start, Box::new(|_: &CycleRecord| {})).unwrap();
    let loopback = SocketAddr::from(([127, 0, 0, 1], 0));
    // Robot-initiated, as every session: the MPMCA listens, the plant sends to it.
    let mpmca_node = MpmcaNode::bind(with_vehicle_liveness(
        mpmca_node_settings(loopback, None, loopback, ClockMode::Lockstep),
        &scenario,
    ))
    .unwrap();
    let sensor = mpmca_node.motion_addr().unwrap();
    let mut plant_settings =
        plant_node_settings(loopback, Some(sensor), dt, cycles, ClockMode::Lockstep);
    // The lockstep plant's dead-peer guard (the session default is 60 s).
    plant_settings.pacing = Pacing::Lockstep {
        reply_timeout: Duration::from_secs(1),
    };
    let plant_node = PlantNode::bind(plant_settings).unwrap();
    let mpmca_reference = mpmca_node.reference_addr().unwrap().unwrap();
    let vehicle = UdpSocket::bind(loopback).unwrap();
    vehicle
        .set_read_timeout(Some(Duration::from_millis(100)))
        .unwrap();

    let t0 = Instant::now();
    let (plant_report, mpmca_report) = std::thread::scope(|s| {
        let p = s.spawn(|| plant_node.run(&mut server).unwrap());
        s.spawn(|| {
            // The vehicle node's pull loop, dying after ALIVE_PULLS answers.
            let epoch = Instant::now();
            let mut sender = ReferenceSender::new(mpmca_reference);
            let mut reference = Reference::with_capacity(MAX_HORIZON);
            let half_step = source.step_duration().as_secs_f64() / 2.0;
            let mut buf = vec![0u8; 65_536];
            let mut pulls = 0;
            source.reference(&mut reference);
            loop {
                if pulls == 0 {
                    sender.send(epoch.elapsed(), &reference).unwrap();
                    if let Some(t) = sender.poll_transmit() {
                        vehicle.send_to(t.payload, t.destination).unwrap();
                    }
                }
                let Ok((n, from)) = vehicle.recv_from(&mut buf) else {
                    continue;
                };
                sender.handle_datagram(epoch.elapsed(), from, &buf[..n]);
                while let Some(SenderEvent::Pull { time }) = sender.poll_event() {
                    if pulls == ALIVE_PULLS {
                        return;
                    }
                    pulls += 1;
                    while source.time() + half_step < time && source.advance() {}
                    source.reference(&mut reference);
                    sender.send(epoch.elapsed(), &reference).unwrap();
                    if let Some(t) = sender.poll_transmit() {
                        vehicle.send_to(t.payload, t.destination).unwrap();
                    }
                }
            }
        });
        let m = mpmca_node.run(&mut client).unwrap();
        (p.join().unwrap(), m)
    });
    let took = t0.elapsed();

    // The MPMCA: dead at cycle 61, waiting for the pull of 61 × 12 ms = 0.732 s.
    let MpmcaEnd::VehicleDead(d) = mpmca_report.end else {
        panic!("ended {:?}", mpmca_report.end)
    };
    assert_eq!(d.cycle, ALIVE_PULLS + 1);
    assert!((d.waited_for_time.unwrap() - 0.732).abs() < 1e-9, "{d:?}");
    assert!(d.silent_s >= 0.3, "{d:?}");
    // It answered cycles 0..=103 (61 + 43 washout states); the plant's controlled stop on
    // the missing commands begins within its missing-cycle limit after that.
    let stop = server.summary().stop.clone().expect("the plant stopped");
    assert!(
        matches!(stop.reason, StopReason::MissingCommands { .. }),
        "{stop:?}"
    );
    let missing_max = u64::from(parts.plant.safety.missing_cycles_max);
    assert!(
        stop.cycle >= 104 && stop.cycle <= 104 + missing_max + 1,
        "stop {stop:?}, missing_cycles_max {missing_max}"
    );
    // Washed out and at rest: every axis still at the end, none ever past a velocity limit
    // or out of its position range.
    let last = server.last_report().expect("reports");
    assert!(
        last.velocity_measured.amax() < 1e-3,
        "still moving: {:?}",
        last.velocity_measured
    );
    let summary = server.summary();
    assert!(
        summary.velocity_usage_max.iter().all(|u| *u <= 1.0),
        "{summary:?}"
    );
    assert!(
        summary.position_excess_max.iter().all(|e| *e <= 0.0),
        "{summary:?}"
    );
    assert!(
        plant_report.cycles < cycles,
        "{} of {cycles}",
        plant_report.cycles
    );
    // Stated time: wait 0.3 s + washout + the plant's 1 s guard, plus the computing.
    assert!(took < Duration::from_secs(60), "{took:?}");
}
