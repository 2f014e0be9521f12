//! Motion channel on the virtual clock: impaired links, a silent controller, foreign traffic.

use hil::rsi::{Correction, RsiDecodeCounters, SenMessage, ServerSettings, StopReason};
use hil::runtime::Pacing;
use hil::sim::{
    DummyController, DummyPlant, Impairments, Intruder, MotionPair, PairReport, PairSettings,
};
use std::time::Duration;

fn ms(v: u64) -> Duration {
    Duration::from_millis(v)
}

fn run(settings: PairSettings, controller: &mut DummyController) -> (PairReport, DummyPlant) {
    let mut plant = DummyPlant::new(settings.max_cycles);
    let report = MotionPair::new(settings)
        .run(&mut plant, controller)
        .unwrap();
    (report, plant)
}

fn lossy(loss: f64) -> Impairments {
    Impairments {
        latency: ms(1),
        jitter: ms(2),
        loss,
        ..Impairments::default()
    }
}

#[test]
fn five_percent_loss_and_2ms_jitter_keep_the_session_running_with_exact_counts() {
    let settings = PairSettings {
        to_controller: lossy(0.05),
        to_plant: lossy(0.05),
        max_cycles: 5000,
        seed: 7,
        ..PairSettings::default()
    };
    let (r, plant) = run(settings, &mut DummyController::default());
    assert_eq!(r.cycles, 5000);
    assert_eq!(plant.applied, 5000);
    assert_eq!(
        r.stop, None,
        "no 5 consecutive losses expected: {:?}",
        r.stop
    );
    // Every cycle is either fresh or late.
    assert_eq!(r.server.fresh + r.server.late, 5000);
    assert_eq!(plant.fresh, r.server.fresh);
    // One-way delay ≤ 1 + 2 ms, compute 1 ms: a delivered reply is never past the 12 ms
    // deadline, so each late cycle is exactly one lost state or lost reply. Robot-initiated:
    // the plant sends first, the controller never says hello.
    assert_eq!(r.client.hellos, 0);
    assert_eq!(r.server.late, r.network.lost);
    // Expected late share 1 − 0.95² = 9.75 % → 487.5 ± 21 (binomial σ); allow ±5σ.
    assert!(
        (380..=600).contains(&r.server.late),
        "late = {}",
        r.server.late
    );
    assert_eq!(r.server.stale, 0);
    assert_eq!(r.client.out_of_order, 0);
    assert_eq!(r.server.foreign + r.client.foreign, 0);
    // Delay D counts late cycles: the last outcome's total equals the late counter.
    assert_eq!(r.outcomes.last().unwrap().total_late, r.server.late);
    // Held corrections: a late cycle after the first reply still carries a correction.
    assert!(r
        .outcomes
        .iter()
        .skip(1)
        .all(|o| o.correction.is_some() || o.cycle == 0));
}

#[test]
fn a_controller_that_stops_replying_triggers_the_stop_after_the_late_limit() {
    let settings = PairSettings {
        server: ServerSettings {
            late_limit: 5,
            ..ServerSettings::default()
        },
        max_cycles: 300,
        ..PairSettings::default()
    };
    let mut controller = DummyController {
        reply_limit: Some(100),
        ..DummyController::default()
    };
    let (r, plant) = run(settings, &mut controller);
    // Cycles 0..=99 are answered; 100, 101, 102, 103, 104 are late; the 5th (cycle 104)
    // reaches the limit.
    assert_eq!(
        r.stop,
        Some((104, StopReason::LateReplies { consecutive: 5 }))
    );
    assert!(plant.stopping);
    assert_eq!(r.server.fresh, 100);
    assert_eq!(r.server.late, 200);
    let o = r.outcomes[104];
    assert!(!o.fresh);
    assert_eq!(o.consecutive_late, 5);
    // The held correction is the reply of cycle 99.
    assert_eq!(o.correction, r.outcomes[99].correction);
    // The stop is emitted once only.
    assert_eq!(r.outcomes.iter().filter(|o| o.stop.is_some()).count(), 1);
}

#[test]
fn garbage_and_valid_looking_datagrams_from_a_third_port_are_dropped_and_counted() {
    // Every 5 ms the intruder sends a well-formed <Sen> echoing a plausible IPOC to both nodes.
    let mut buf = [0u8; 4096];
    let fake = SenMessage {
        ipoc: 24,
        correction: Correction {
            position: [1.0; 8],
            ..Correction::default()
        },
        stop: false,
    };
    let n = fake.encode(&mut buf).unwrap();
    let settings = PairSettings {
        max_cycles: 1000,
        intruder: Some(Intruder {
            every: ms(5),
            payload: buf[..n].to_vec(),
        }),
        ..PairSettings::default()
    };
    let (r, plant) = run(settings, &mut DummyController::default());
    assert_eq!(r.cycles, 1000);
    assert_eq!(r.server.fresh, 1000, "the session is unaffected");
    // Injected datagrams are delivered unimpaired: every one reaching a node is counted
    // there as foreign. 1000 cycles at 12 ms ≈ 12 s → about 2400 intrusions per node.
    assert_eq!(r.server.foreign, r.client.foreign);
    assert!(
        (2390..=2410).contains(&r.server.foreign),
        "{}",
        r.server.foreign
    );
    // Dropped before decoding: no decode errors, and never a correction of 1.0.
    assert_eq!(r.server_decode_errors, RsiDecodeCounters::default());
    assert!(plant
        .position
        .iter()
        .zip(plant.start)
        .all(|(q, s)| (q - s).abs() < 0.011));
}

#[test]
fn duplicated_reordered_and_corrupted_datagrams_are_counted_never_applied_twice() {
    let bad = Impairments {
        latency: ms(1),
        jitter: ms(1),
        duplication: 0.1,
        reorder: 0.05,
        reorder_delay: ms(15),
        corruption: 0.05,
        ..Impairments::default()
    };
    let settings = PairSettings {
        to_controller: bad.clone(),
        to_plant: bad,
        max_cycles: 3000,
        server: ServerSettings {
            late_limit: 50,
            ..ServerSettings::default()
        },
        seed: 3,
        ..PairSettings::default()
    };
    let (r, _) = run(settings, &mut DummyController::default());
    assert_eq!(r.cycles, 3000);
    assert_eq!(r.server.fresh + r.server.late, 3000);
    // Duplicates of states reach the client as equal IPOCs; reordered states as older ones.
    assert!(r.client.duplicates > 100, "{:?}", r.client);
    assert!(r.client.out_of_order > 0, "{:?}", r.client);
    // Duplicated or delayed replies arrive after their cycle resolved: stale.
    assert!(r.server.stale > 100, "{:?}", r.server);
    // Each fresh cycle consumed exactly one reply; the rest were counted somewhere.
    let decode = r.server_decode_errors.total() + r.client_decode_errors.total();
    assert!(
        decode > 0 && decode <= r.network.corrupted,
        "{decode} vs {}",
        r.network.corrupted
    );
}

#[test]
fn lockstep_on_the_virtual_clock_is_bit_reproducible_and_never_late() {
    let settings = || PairSettings {
        pacing: Pacing::Lockstep {
            reply_timeout: Duration::from_secs(2),
        },
        to_controller: Impairments {
            latency: ms(3),
            jitter: ms(20),
            ..Impairments::default()
        },
        max_cycles: 2000,
        seed: 11,
        ..PairSettings::default()
    };
    let (a, pa) = run(settings(), &mut DummyController::default());
    let (b, pb) = run(settings(), &mut DummyController::default());
    assert_eq!(a.outcomes, b.outcomes);
    assert_eq!(pa.position.map(f64::to_bits), pb.position.map(f64::to_bits));
    // Jitter far above a cycle costs time, not cycles: lockstep waits.
    assert_eq!(a.server.late, 0);
    assert_eq!(a.server.fresh, 2000);
    assert!(a.elapsed > Duration::from_secs(2000 * 4 / 1000));
}

fn frozen_controller(late_limit: u32) -> PairSettings {
    // The controller's process stalls from 1.0 s to 1.1 s: states due meanwhile wait in its
    // socket buffer. With 1 ms latency, states of cycles 84..=91 (sent at 1.008 … 1.092 s)
    // arrive at 1.1 s; only the newest (91) is answered, at 1.101 s, before its deadline
    // 1.104 s. So cycles 84..=90 are late: 7 in a row.
    PairSettings {
        server: ServerSettings {
            late_limit,
            ..ServerSettings::default()
        },
        to_controller: Impairments {
            latency: ms(1),
            receiver_stalls: vec![(ms(1000), ms(1100))],
            ..Impairments::default()
        },
        to_plant: Impairments {
            latency: ms(1),
            ..Impairments::default()
        },
        max_cycles: 200,
        ..PairSettings::default()
    }
}

#[test]
fn a_100ms_controller_freeze_costs_seven_cycles_and_stops_only_below_that_limit() {
    let (r, plant) = run(frozen_controller(10), &mut DummyController::default());
    assert_eq!(r.server.late, 7);
    assert_eq!(r.stop, None);
    assert!(!plant.stopping);
    assert!((84..=90).all(|k| !r.outcomes[k].fresh));
    assert!(r.outcomes[91].fresh);
    assert_eq!(r.client.unanswered, 7);

    let (r, plant) = run(frozen_controller(5), &mut DummyController::default());
    // The 5th consecutive late cycle is 84 + 4.
    assert_eq!(
        r.stop,
        Some((88, StopReason::LateReplies { consecutive: 5 }))
    );
    assert!(plant.stopping);
}

/// A controller whose corrections turn NaN after `after` states.
struct NanController {
    after: u64,
    states: u64,
}

impl hil::MotionClient for NanController {
    fn on_state(
        &mut self,
        _m: &hil::rsi::RobMessage,
        _r: Option<&hil::reference::Reference>,
    ) -> Option<Correction> {
        self.states += 1;
        let v = if self.states > self.after {
            f64::NAN
        } else {
            0.001
        };
        Some(Correction {
            position: [v; 8],
            ..Correction::default()
        })
    }
}

#[test]
fn a_controller_producing_nan_is_never_put_on_the_wire_and_the_plant_stops() {
    let settings = PairSettings {
        max_cycles: 100,
        ..PairSettings::default()
    };
    let mut plant = DummyPlant::new(100);
    let mut c = NanController {
        after: 20,
        states: 0,
    };
    let r = MotionPair::new(settings).run(&mut plant, &mut c).unwrap();
    // The encoder refuses NaN, so no reply leaves: cycles 20..=24 late → stop at 24.
    assert_eq!(
        r.stop,
        Some((24, StopReason::LateReplies { consecutive: 5 }))
    );
    assert_eq!(r.server_decode_errors.total(), 0);
    // The held correction stays the last finite one.
    assert_eq!(r.outcomes[99].correction.unwrap().position, [0.001; 8]);
}

#[test]
fn the_pair_feeds_the_reference_of_each_cycle_time_from_a_vehicle() {
    let settings = PairSettings {
        max_cycles: 500,
        ..PairSettings::default()
    };
    let mut plant = DummyPlant::new(500);
    let mut c = DummyController::default();
    let mut v = hil::sim::DummyVehicle::new(ms(6), 1_000_000, 409);
    let r = MotionPair::new(settings)
        .run_with_reference(&mut plant, &mut c, &mut v)
        .unwrap();
    assert_eq!(r.server.fresh, 500);
    // State k is at t = 12k ms: Σ_{k=0}^{499} 0.012 k = 0.012 × 499 × 500 / 2 = 1497 s.
    assert!(
        (c.reference_time_sum - 1497.0).abs() < 1e-9,
        "{}",
        c.reference_time_sum
    );
}
