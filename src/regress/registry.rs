//! The one registry of regression scenarios (`cuebench regress`, `tests/regress_*.rs`).
//!
//! Cost: the MPMCA's structured solver takes tens of ms per cycle in lockstep, so MPMCA
//! scenarios are 1–2 s of simulated time (the long manoeuvre is in the full set only); the
//! motion-channel faults use the CWA (its identity does not matter to the channel) for 2.5 s
//! with two fy doublets, so the machine is moving when the faults hit.

use std::path::Path;
use std::time::Duration;

use controller::SolveStatus;
use hil::sim::Impairments;

use super::faulty_client::ClientFault;
use super::faulty_solver::SolverFault;
use super::regress_scenario::{Expectation, KnownIssue, PairFault, RegressKind, RegressScenario};

/// The CWA fault base: 2.5 s, 2 m/s² fy doublets (1 s long) at 0.3 s and 1.5 s.
fn cwa_fault_overlay(name: &str, description: &str) -> String {
    format!(
        "name = \"{name}\"\n\
         description = \"{description}\"\n\
         duration = 2.5\n\
         [vehicle]\nsource = \"doublet\"\n\
         [vehicle.doublet]\nchannel = \"fy\"\namplitude = 2.0\nhalf_period = 0.5\nstart = 0.3\nrepeat = 1.2\n\
         [prediction]\nmethod = \"preview\"\n\
         [controller]\nkind = \"cwa\"\n"
    )
}

/// A short MPMCA doublet: `duration` s, one doublet of `amplitude` starting at 0.2 s.
fn mpmca_doublet_overlay(
    name: &str,
    channel: &str,
    duration: f64,
    amplitude: f64,
    half_period: f64,
) -> String {
    format!(
        "base = \"doublet-{channel}\"\n\
         name = \"{name}\"\n\
         description = \"MPMCA with OM, {amplitude} m/s2 doublet in {channel}, {duration} s\"\n\
         duration = {duration:?}\n\
         [vehicle.doublet]\namplitude = {amplitude:?}\nhalf_period = {half_period:?}\nstart = 0.2\nrepeat = 100.0\n"
    )
}

/// A fast MPMCA scenario on the lateral doublet whose solver fails with `fault`.
fn solver_fault(
    name: &str,
    summary: &str,
    fault: SolverFault,
    expect: Expectation,
) -> RegressScenario {
    RegressScenario {
        name: name.into(),
        summary: summary.into(),
        fast: true,
        overlay: mpmca_doublet_overlay(name, "fy", 1.2, 1.0, 0.4),
        kind: RegressKind::SolverFault(vec![fault]),
        expect,
    }
}

fn both_ways(i: Impairments) -> PairFault {
    PairFault {
        to_controller: i.clone(),
        to_plant: i,
        ..PairFault::default()
    }
}

fn ms(v: u64) -> Duration {
    Duration::from_millis(v)
}

const MISSING: &[&str] = &["missing_commands"];
const LIMIT: &[&str] = &[
    "position_limit",
    "velocity_limit",
    "acceleration_limit",
    "not_stoppable",
];
/// Missing commands, or a limit violation of the segment that rejoins the controller's
/// trajectory after cycles the plant extrapolated: the CWA continues from its own integrators,
/// not from the extrapolation (which ignores its acceleration), so its rejoin can need more
/// than the limit. (The MPMCA continues from the plant's set-point: `late-replies-hover`.)
const MISSING_OR_LIMIT: &[&str] = &[
    "missing_commands",
    "position_limit",
    "velocity_limit",
    "acceleration_limit",
    "not_stoppable",
];

/// Every regression scenario, fast subset first. `fixtures` is the fixtures folder (the
/// hover trials are `<fixtures>/pilot/hover_trial_<k>.csv`).
pub fn regress_registry(fixtures: &Path) -> Vec<RegressScenario> {
    let mut out = Vec::new();
    let mut pair = |name: &str, summary: &str, fault: PairFault, expect: Expectation| {
        out.push(RegressScenario {
            name: name.into(),
            summary: summary.into(),
            fast: true,
            overlay: cwa_fault_overlay(name, summary),
            kind: RegressKind::Pair(Box::new(fault)),
            expect,
        });
    };
    let latency = ms(1) / 2;
    pair(
        "nominal-cwa",
        "CWA fy doublets on the virtual pair, perfect link (baseline of the faults)",
        both_ways(Impairments {
            latency,
            ..Impairments::default()
        }),
        Expectation {
            stop: Some(false),
            late_max: Some(0),
            ..Expectation::default()
        },
    );
    for (pct, seed) in [(1u32, 101u64), (5, 105), (20, 120)] {
        let mut f = both_ways(Impairments {
            latency,
            loss: f64::from(pct) / 100.0,
            ..Impairments::default()
        });
        f.seed = seed;
        pair(
            &format!("fault-loss-{pct}"),
            &format!("{pct} % datagram loss each way"),
            f,
            Expectation {
                stop_reasons: MISSING_OR_LIMIT,
                ..Expectation::default()
            },
        );
    }
    for (jitter, seed, expect) in [
        (
            2u64,
            202u64,
            // 0.5 + 2 ms each way + 2 ms compute = 7 ms < the 12 ms deadline: never late.
            Expectation {
                stop: Some(false),
                late_max: Some(0),
                ..Expectation::default()
            },
        ),
        (
            10,
            210,
            Expectation {
                stop_reasons: MISSING_OR_LIMIT,
                ..Expectation::default()
            },
        ),
    ] {
        let mut f = both_ways(Impairments {
            latency,
            jitter: ms(jitter),
            ..Impairments::default()
        });
        f.seed = seed;
        pair(
            &format!("fault-jitter-{jitter}ms"),
            &format!("uniform 0–{jitter} ms extra delay each way"),
            f,
            expect,
        );
    }
    let mut dup = both_ways(Impairments {
        latency,
        duplication: 0.2,
        ..Impairments::default()
    });
    dup.seed = 301;
    pair(
        "fault-duplicate",
        "20 % of datagrams delivered twice, each way",
        dup,
        // A copy arrives with the original: nothing is late, the copies are counted stale.
        Expectation {
            stop: Some(false),
            late_max: Some(0),
            ..Expectation::default()
        },
    );
    let mut reorder = both_ways(Impairments {
        latency,
        reorder: 0.1,
        reorder_delay: ms(15),
        ..Impairments::default()
    });
    reorder.seed = 302;
    pair(
        "fault-reorder",
        "10 % of datagrams held 15 ms (overtaken by the next), each way",
        reorder,
        Expectation {
            stop_reasons: MISSING_OR_LIMIT,
            ..Expectation::default()
        },
    );
    let mut corrupt = both_ways(Impairments {
        latency,
        corruption: 0.05,
        ..Impairments::default()
    });
    corrupt.seed = 303;
    pair(
        "fault-corrupt",
        "5 % of datagrams with one flipped bit, each way",
        corrupt,
        // A flipped digit can decode to another valid number: any controlled stop is fine.
        Expectation::default(),
    );
    pair(
        "fault-freeze-100ms",
        "the controller freezes for 100 ms at t = 1.0 s (states queue, answered after)",
        PairFault {
            to_controller: Impairments {
                latency,
                receiver_stalls: vec![(ms(1000), ms(1100))],
                ..Impairments::default()
            },
            to_plant: Impairments {
                latency,
                ..Impairments::default()
            },
            seed: 304,
            ..PairFault::default()
        },
        // 100 ms is more than missing_cycles_max (3) cycles of 12 ms.
        Expectation {
            stop: Some(true),
            stop_reasons: MISSING,
            ..Expectation::default()
        },
    );
    pair(
        "fault-nan",
        "the controller puts NaN in the rail correction from state 100 on",
        PairFault {
            client: Some(ClientFault::NaN { from: 100, axis: 0 }),
            ..both_ways(Impairments {
                latency,
                ..Impairments::default()
            })
        },
        // NaN does not encode: no reply is sent, the plant sees missing commands.
        Expectation {
            stop: Some(true),
            stop_reasons: MISSING,
            ..Expectation::default()
        },
    );
    pair(
        "fault-jump",
        "the controller adds −1.5 rad to A2 in state 100 (far below its −2.14 rad limit)",
        PairFault {
            client: Some(ClientFault::Jump {
                at: 100,
                axis: 2,
                offset: -1.5,
            }),
            ..both_ways(Impairments {
                latency,
                ..Impairments::default()
            })
        },
        // The supervisor rejects the set-point in the cycle it arrives (before it enters the
        // transport delay line).
        Expectation {
            stop: Some(true),
            stop_reasons: LIMIT,
            stop_cycle: Some(100),
            ..Expectation::default()
        },
    );
    pair(
        "fault-intruder",
        "a third address sends a valid-looking <Sen> to both nodes every 5 ms",
        PairFault {
            intruder_every_ms: Some(5),
            ..both_ways(Impairments {
                latency,
                ..Impairments::default()
            })
        },
        // 2.5 s / 5 ms ≈ 500 datagrams reach the plant; require at least 400 counted.
        Expectation {
            stop: Some(false),
            late_max: Some(0),
            foreign_min: Some(400),
            ..Expectation::default()
        },
    );
    out.push(RegressScenario {
        name: "fault-kill".into(),
        summary:
            "the controller process (`cuebench mpmca`, CWA) is killed with SIGKILL after state 100"
                .into(),
        fast: true,
        overlay: cwa_fault_overlay("fault-kill", "CWA child process killed with SIGKILL"),
        kind: RegressKind::KilledController { kill_after: 100 },
        expect: Expectation {
            stop: Some(true),
            stop_reasons: MISSING,
            // Missing from cycle 101; the 4th missing command (cycle 104) starts the stop.
            stop_cycle: Some(104),
            ..Expectation::default()
        },
    });
    out.push(solver_fault(
        "solver-timeout",
        "MPMCA, solves 40–42 run out of time (their iterates applied, then recovery)",
        SolverFault {
            cycles: 40..43,
            status: SolveStatus::OutOfTime,
        },
        Expectation {
            stop: Some(false),
            iterate_min: Some(3),
            ..Expectation::default()
        },
    ));
    out.push(solver_fault(
        "solver-failure",
        "MPMCA, solves 40–59 return NaN (shifted plan 5 cycles, then ramped braking)",
        SolverFault {
            cycles: 40..60,
            status: SolveStatus::NonFinite,
        },
        Expectation {
            stop: Some(false),
            shifted_plan_min: Some(1),
            braking_min: Some(1),
            ..Expectation::default()
        },
    ));
    out.push(RegressScenario {
        name: "late-replies-hover".into(),
        summary: "MPMCA, gusty hover (PMP), 2.5 s: 5 bursts of 1–3 late replies, then the \
                  controller frozen for 30 ms (2 states skipped)"
            .into(),
        fast: false,
        overlay: "base = \"default\"\n\
                  name = \"late-replies-hover\"\n\
                  description = \"MPMCA with OM and PMP, synthetic hover with 4x gusts, 2.5 s\"\n\
                  duration = 2.5\n\
                  [vehicle.synthetic]\n\
                  disturbance_rms = [0.24, 0.8, 0.12, 0.32]\n\
                  remnant_rms = [0.06, 0.1, 0.06, 0.06]\n"
            .into(),
        kind: RegressKind::Pair(Box::new(PairFault {
            // The plant's receiver stalls: the replies due inside a stall arrive after their
            // 12 ms deadline (late, then discarded as stale); 25 ms makes 1–2 cycles late,
            // 40 ms 3 in a row (missing_cycles_max, so no stop).
            to_plant: Impairments {
                latency,
                receiver_stalls: vec![
                    (ms(600), ms(625)),
                    (ms(900), ms(925)),
                    (ms(1200), ms(1240)),
                    (ms(1500), ms(1525)),
                    (ms(1800), ms(1825)),
                ],
                ..Impairments::default()
            },
            // The controller stalls: the states due inside arrive together; it answers only
            // the newest, the skipped cycles are late.
            to_controller: Impairments {
                latency,
                receiver_stalls: vec![(ms(2100), ms(2130))],
                ..Impairments::default()
            },
            seed: 401,
            ..PairFault::default()
        })),
        // Each late cycle is a missing command the plant extrapolates; the controller must
        // continue from that extrapolation, so the next segment stays inside the limits.
        expect: Expectation {
            stop: Some(false),
            ..Expectation::default()
        },
    });
    let session = |name: String, summary: String, fast: bool, overlay: String| RegressScenario {
        name,
        summary,
        fast,
        overlay,
        kind: RegressKind::Session,
        expect: Expectation {
            stop: Some(false),
            late_max: Some(0),
            ..Expectation::default()
        },
    };
    for ch in ["fy", "fx", "fz"] {
        let name = format!("doublet-{ch}");
        out.push(session(
            name.clone(),
            format!("MPMCA with OM, 1 m/s² doublet in {ch}, 1.5 s, UDP lockstep"),
            ch == "fy",
            mpmca_doublet_overlay(&name, ch, 1.5, 1.0, 0.5),
        ));
    }
    out.push(session(
        "sum-of-sines-fy".into(),
        "MPMCA without OM, 15 sines in fy, first 2 s, UDP lockstep".into(),
        false,
        "base = \"sum-of-sines-fy\"\nname = \"sum-of-sines-fy\"\nduration = 2.0\n".into(),
    ));
    for k in 1..=5 {
        let file = fixtures.join(format!("pilot/hover_trial_{k}.csv"));
        out.push(session(
            format!("hover-trial-{k}"),
            format!("MPMCA with OM and PMP, recorded hover trial {k}, first 2 s"),
            false,
            format!(
                "base = \"hover-recorded\"\nname = \"hover-trial-{k}\"\nduration = 2.0\n\
                 [vehicle.recorded]\nfile = '{}'\n",
                file.display()
            ),
        ));
    }
    let mut large = session(
        "large-amplitude".into(),
        "MPMCA with OM, 2.5 m/s² fy doublets 0.75 s per half at 0.2 s and 2.2 s, 4 s: \
         velocities and accelerations at their limits"
            .into(),
        false,
        mpmca_doublet_overlay("large-amplitude", "fy", 4.0, 2.5, 0.75)
            .replace("repeat = 100.0", "repeat = 2.0"),
    );
    // Measured 1.0144 on the rail with every solve converged (the golden's
    // peak_acceleration_ratio); bounded at 1.02 so any growth fails.
    large.expect.known_issue = Some(KnownIssue {
        note: "the MPMCA's solved plans command the rail's full acceleration limit during the \
               doublets; the emulator's servo overshoots it by ~1.4 %",
        acceleration_ratio_max: 1.02,
    });
    out.push(large);
    out
}
