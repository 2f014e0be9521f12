//! Issue 21: the reference channel under faults, in sessions of a plant, the MPMCA node and a
//! hand-driven vehicle on UDP loopback.
//!
//! - One valid frame with a far-future time or a sequence of u64::MAX must not wedge the
//!   channel: the MPMCA keeps pulling and sees exactly the references of an undisturbed run.
//! - A vehicle that stops sending is declared dead; the MPMCA washes out on the rest
//!   reference, leaves with the reason, and the plant stops under control, within a stated
//!   number of cycles, in lockstep and in real time.

use hil::reference::{ReceiverSettings, Reference, ReferenceSender, SenderEvent};
use hil::rsi::{ClientSettings, ServerSettings, StopReason};
use hil::runtime::{
    MpmcaEnd, MpmcaNode, MpmcaNodeSettings, MpmcaReport, Pacing, PlantNode, PlantNodeSettings,
    PlantReport, ReferenceLink, ReferenceMode,
};
use hil::sim::receiver_check::crafted_reference;
use hil::sim::{DummyController, DummyPlant};
use std::net::{SocketAddr, UdpSocket};
use std::thread;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, PartialEq)]
enum Forgery {
    None,
    /// A sequence 1000 ahead (within the window) and time t + 1000 s.
    FarFuture,
    /// Sequence u64::MAX, time t.
    WrappedSequence,
}

#[derive(Clone, Copy)]
struct Setup {
    plant_cycles: u64,
    realtime: bool,
    forgery: Forgery,
    /// The vehicle stops (its thread returns) after this many frames.
    vehicle_frames: Option<u64>,
}

struct Outcome {
    plant: PlantReport,
    mpmca: MpmcaReport,
    controller: DummyController,
}

const WASHOUT_CYCLES: u64 = 25;
const CYCLE: Duration = Duration::from_millis(12);

fn reference_at(time: f64) -> Reference {
    let mut r = Reference::with_capacity(3);
    r.time = time;
    r.dt = 0.012;
    r.prediction = vec![[time, 0.0, 9.81, 0.0, 0.0, 0.0]; 3];
    r
}

/// The vehicle: answers pulls (lockstep) or pushes one frame per 12 ms (real time); forges
/// one frame right before its 50th; stops after `vehicle_frames`.
fn vehicle_loop(socket: UdpSocket, mpmca: SocketAddr, setup: Setup) {
    let epoch = Instant::now();
    let mut sender = ReferenceSender::new(mpmca);
    let mut buf = [0u8; 2048];
    let mut frames = 0u64;
    let send = |sender: &mut ReferenceSender, time: f64, frames: &mut u64| {
        *frames += 1;
        if *frames == 50 {
            let forged = match setup.forgery {
                Forgery::None => None,
                Forgery::FarFuture => Some(crafted_reference(
                    sender.stats().sent + 1000,
                    time + 1000.0,
                    0.012,
                    3,
                    0.0,
                )),
                Forgery::WrappedSequence => Some(crafted_reference(u64::MAX, time, 0.012, 3, 0.0)),
            };
            if let Some(f) = forged {
                socket.send_to(&f, mpmca).unwrap();
            }
        }
        sender.send(epoch.elapsed(), &reference_at(time)).unwrap();
        if let Some(t) = sender.poll_transmit() {
            socket.send_to(t.payload, t.destination).unwrap();
        }
    };
    if setup.realtime {
        while setup.vehicle_frames.is_none_or(|n| frames < n) {
            let due = CYCLE * frames as u32;
            if let Some(wait) = due.checked_sub(epoch.elapsed()) {
                thread::sleep(wait);
            }
            if due > Duration::from_secs(10) {
                break;
            }
            send(&mut sender, due.as_secs_f64(), &mut frames);
        }
        return;
    }
    socket
        .set_read_timeout(Some(Duration::from_millis(20)))
        .unwrap();
    let mut last_pull = Instant::now();
    while last_pull.elapsed() < Duration::from_secs(1) {
        let Ok((n, from)) = socket.recv_from(&mut buf) else {
            continue;
        };
        sender.handle_datagram(epoch.elapsed(), from, &buf[..n]);
        while let Some(SenderEvent::Pull { time }) = sender.poll_event() {
            if setup.vehicle_frames.is_some_and(|n| frames >= n) {
                return;
            }
            last_pull = Instant::now();
            send(&mut sender, time, &mut frames);
        }
    }
}

fn run(setup: Setup) -> Outcome {
    let vehicle = UdpSocket::bind("127.0.0.1:0").unwrap();
    let vehicle_addr = vehicle.local_addr().unwrap();
    let plant_node = PlantNode::bind(PlantNodeSettings {
        server: ServerSettings {
            cycle: CYCLE,
            reply_deadline: CYCLE,
            ..ServerSettings::default()
        },
        pacing: if setup.realtime {
            Pacing::RealTime
        } else {
            // The dead-peer guard: how long the lockstep plant waits for a reply.
            Pacing::Lockstep {
                reply_timeout: Duration::from_millis(300),
            }
        },
        max_cycles: setup.plant_cycles,
        ..PlantNodeSettings::default()
    })
    .unwrap();
    let mpmca_node = MpmcaNode::bind(MpmcaNodeSettings {
        client: ClientSettings {
            peer: Some(plant_node.local_addr().unwrap()),
            ..ClientSettings::default()
        },
        reference: Some(ReferenceLink {
            mode: if setup.realtime {
                ReferenceMode::Push
            } else {
                ReferenceMode::Pull
            },
            // Short, so today's main (every later frame stale after u64::MAX) fails quickly.
            wait_timeout: Duration::from_millis(200),
            vehicle_silence: Duration::from_millis(200),
            washout_cycles: WASHOUT_CYCLES,
            receiver: ReceiverSettings {
                peer: Some(vehicle_addr),
                ..ReceiverSettings::default()
            },
            ..ReferenceLink::default()
        }),
        ..MpmcaNodeSettings::default()
    })
    .unwrap();
    let mpmca_reference = mpmca_node.reference_addr().unwrap().unwrap();
    let vehicle_thread = thread::spawn(move || vehicle_loop(vehicle, mpmca_reference, setup));
    let mpmca = thread::spawn(move || {
        let mut c = DummyController::default();
        let report = mpmca_node.run(&mut c).unwrap();
        (report, c)
    });
    let mut plant = DummyPlant::new(setup.plant_cycles);
    let plant_report = plant_node.run(&mut plant).unwrap();
    let (mpmca_report, controller) = mpmca.join().unwrap();
    vehicle_thread.join().unwrap();
    Outcome {
        plant: plant_report,
        mpmca: mpmca_report,
        controller,
    }
}

#[test]
fn far_future_and_wrapped_sequence_frames_leave_the_session_pulling() {
    let setup = Setup {
        plant_cycles: 300,
        realtime: false,
        forgery: Forgery::None,
        vehicle_frames: None,
    };
    let clean = run(setup);
    assert_eq!(clean.mpmca.reference_timeouts, 0);
    // 300 cycles and the plant's final state.
    assert_eq!(clean.controller.states, 301);
    for forgery in [Forgery::FarFuture, Forgery::WrappedSequence] {
        let o = run(Setup { forgery, ..setup });
        let r = o.mpmca.receiver;
        // Still pulling every cycle, never waiting in vain ...
        assert_eq!(o.mpmca.reference_timeouts, 0, "{r:?}");
        assert!(r.pulls >= 299, "{r:?}");
        assert_eq!(o.controller.states, 301);
        // ... and the controller saw exactly the references of the undisturbed run (the sum
        // of their times, 0.012 s × Σk over the pulled cycles, bit for bit).
        assert_eq!(
            o.controller.reference_time_sum, clean.controller.reference_time_sum,
            "{r:?}"
        );
        match forgery {
            Forgery::FarFuture => assert_eq!(r.inconsistent_time, 1, "{r:?}"),
            _ => assert_eq!(r.stale, 1, "{r:?}"),
        }
    }
}

/// The plant's stop: the cycle it began at, which must be the late limit after the MPMCA left.
fn stop_cycle(o: &Outcome) -> u64 {
    match o.plant.stop {
        Some((cycle, StopReason::LateReplies { .. })) => cycle,
        other => panic!("the plant did not stop on the missing replies: {other:?}"),
    }
}

#[test]
fn lockstep_dead_vehicle_is_declared_after_one_wait_and_the_plant_stops() {
    // The vehicle answers 100 pulls (cycles 0..=99) and dies. The 101st state's pull waits
    // `wait_timeout` (200 ms) unanswered: dead at cycle 100, states 100..=125 are the washout
    // on the rest reference (26 states), then the node leaves. The plant's server stops after
    // its late limit (ServerSettings default) past the last answered cycle.
    let o = run(Setup {
        plant_cycles: 200,
        realtime: false,
        forgery: Forgery::None,
        vehicle_frames: Some(100),
    });
    let MpmcaEnd::VehicleDead(d) = o.mpmca.end else {
        panic!("ended {:?}", o.mpmca.end)
    };
    assert_eq!(d.cycle, 100);
    // The pull asked for the 101st cycle's time, 100 × 12 ms.
    assert!((d.waited_for_time.unwrap() - 1.2).abs() < 1e-9, "{d:?}");
    assert!(d.silent_s >= 0.2, "{d:?}");
    assert_eq!(o.controller.states, 100 + 1 + WASHOUT_CYCLES);
    // Σ_{k<100} 0.012 k: every reference before the death, none after.
    let expected: f64 = (0..100).map(|k| k as f64 * 12.0 / 1000.0).sum();
    assert!((o.controller.reference_time_sum - expected).abs() < 1e-9);
    let stop = stop_cycle(&o);
    let late_limit = u64::from(ServerSettings::default().late_limit);
    assert!(
        stop > 125 && stop <= 126 + late_limit,
        "stop at {stop}, limit {late_limit}"
    );
    assert!(o
        .mpmca
        .end
        .to_string()
        .contains("declared dead at cycle 100"));
}

#[test]
fn real_time_dead_vehicle_is_declared_after_the_silence_and_the_plant_stops() {
    // The vehicle pushes 100 frames (1.2 s) and dies. After 200 ms of silence (≈ 17 cycles)
    // the MPMCA declares it dead, washes out 26 states and leaves; the plant stops after its
    // late limit. Stated bound: the stop begins within 100 + 17 + 26 + late limit + 20 cycles
    // (20 cycles of slack for a loaded machine), far before the plant's 400.
    let o = run(Setup {
        plant_cycles: 400,
        realtime: true,
        forgery: Forgery::None,
        vehicle_frames: Some(100),
    });
    let MpmcaEnd::VehicleDead(d) = o.mpmca.end else {
        panic!("ended {:?}", o.mpmca.end)
    };
    assert!(d.silent_s >= 0.2 && d.silent_s < 0.4, "{d:?}");
    assert!(d.cycle >= 100 && d.cycle <= 100 + 17 + 20, "{d:?}");
    let stop = stop_cycle(&o);
    let late_limit = u64::from(ServerSettings::default().late_limit);
    assert!(
        stop > d.cycle + WASHOUT_CYCLES && stop <= 100 + 17 + 26 + late_limit + 20,
        "stop at {stop}, death {d:?}"
    );
}
