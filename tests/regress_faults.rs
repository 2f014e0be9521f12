//! Motion-channel fault scenarios of `cuebench regress` (issue 9), one test per fault: the
//! common criteria (inside limits, stop in time, at rest, recordings whole) plus what the
//! fault itself implies. Scenario definitions: `src/regress/registry.rs`.

mod regress_common;
use regress_common::{assert_common_criteria, figure, plant_recording, run, run_for};

/// `[plant.safety] missing_cycles_max` of the embedded default scenario.
const MISSING_CYCLES_MAX: f64 = 3.0;

#[test]
fn datagram_loss_1_percent_loses_replies_without_stopping() {
    let r = run("fault-loss-1");
    assert_common_criteria(&r);
    assert!(figure(&r, "datagrams_lost") > 0.0, "1 % of ~420 datagrams");
    assert!(
        figure(&r, "cycles_late") > 0.0,
        "a lost state or reply makes its cycle late"
    );
    // A stop needs 4 late cycles in a row; at ≈2 % late per cycle that is ≈1.6e-7 per cycle.
    assert_eq!(figure(&r, "stopped"), 0.0);
}

#[test]
fn datagram_loss_5_percent_stays_inside_limits() {
    let r = run("fault-loss-5");
    assert_common_criteria(&r);
    assert!(figure(&r, "datagrams_lost") > 0.0);
    assert!(figure(&r, "cycles_late") > 0.0);
}

#[test]
fn datagram_loss_20_percent_stops_under_control() {
    let r = run("fault-loss-20");
    assert_common_criteria(&r);
    // 36 % of cycles late: 4 in a row within 2.5 s is near certain (and this seed stops).
    assert_eq!(figure(&r, "stopped"), 1.0);
    assert!(figure(&r, "time_to_stop") >= 0.0);
}

#[test]
fn jitter_2ms_is_never_late() {
    let r = run("fault-jitter-2ms");
    assert_common_criteria(&r);
    // Worst round trip 0.5 + 2 + 2 (compute) + 0.5 + 2 = 7 ms < the 12 ms reply deadline.
    assert_eq!(figure(&r, "cycles_late"), 0.0);
    assert_eq!(figure(&r, "stopped"), 0.0);
}

#[test]
fn jitter_10ms_makes_cycles_late_and_the_plant_stops_in_time() {
    let r = run("fault-jitter-10ms");
    assert_common_criteria(&r);
    // Round trips up to 0.5 + 10 + 2 + 0.5 + 10 = 23 ms: about half the replies miss 12 ms.
    assert!(figure(&r, "cycles_late") > MISSING_CYCLES_MAX);
    assert!(r
        .check("stop within missing_cycles_max of link loss")
        .is_some_and(|c| c.passed));
}

#[test]
fn duplicated_datagrams_change_nothing() {
    let test = "duplicated_datagrams_change_nothing";
    let r = run_for(test, "fault-duplicate");
    assert_common_criteria(&r);
    assert!(figure(&r, "datagrams_duplicated") > 0.0);
    // A copy of a reply arrives after its cycle was resolved: counted stale, never applied.
    assert!(figure(&r, "replies_stale") > 0.0);
    assert_eq!(figure(&r, "cycles_late"), 0.0);
    run_for(test, "nominal-cwa");
    assert_eq!(
        plant_recording(test, "fault-duplicate"),
        plant_recording(test, "nominal-cwa"),
        "the plant's recording must be byte-identical to the perfect link's"
    );
}

#[test]
fn reordered_datagrams_are_late_not_applied_out_of_order() {
    let r = run("fault-reorder");
    assert_common_criteria(&r);
    assert!(figure(&r, "datagrams_reordered") > 0.0);
    // Held 15 ms > the 12 ms deadline: a held reply is late; a held state is overtaken.
    assert!(figure(&r, "cycles_late") > 0.0);
}

#[test]
fn corrupted_bytes_never_drive_an_axis_out_of_its_limits() {
    let r = run("fault-corrupt");
    assert_common_criteria(&r);
    assert!(figure(&r, "datagrams_corrupted") > 0.0);
    // A flipped bit either breaks the XML (a decode error) or changes a number the plant's
    // supervisor then judges; either way the limits hold (checked above).
    assert!(figure(&r, "decode_errors") + figure(&r, "stopped") > 0.0);
}

#[test]
fn controller_freezing_100ms_stops_the_plant_within_missing_cycles_max() {
    let r = run("fault-freeze-100ms");
    assert_common_criteria(&r);
    // The freeze starts at 1.0 s of virtual time (the session opens a few ms after 0); 100 ms
    // is 8 cycles, so the 4th missing command falls at ≈ 1.0 s + 4 × 12 ms.
    assert_eq!(figure(&r, "stopped"), 1.0);
    let stop_s = figure(&r, "stop_cycle") * 0.012;
    assert!((1.0..1.1).contains(&stop_s), "stop at {stop_s} s");
    let reason = r.check("stop reason as expected").expect("checked");
    assert!(
        reason.passed && reason.detail.starts_with("missing_commands"),
        "{}",
        reason.detail
    );
}

#[test]
fn controller_killed_with_sigkill_stops_the_plant_and_leaves_whole_recordings() {
    let r = run("fault-kill");
    assert_common_criteria(&r);
    let killed = r
        .check("controller process killed by SIGKILL")
        .expect("checked");
    assert!(killed.passed, "{}", killed.detail);
    // Killed after answering state 100: commands missing from cycle 101; the plant tolerates
    // missing_cycles_max = 3 and starts the stop at the 4th, cycle 104.
    assert_eq!(figure(&r, "stop_cycle"), 100.0 + 1.0 + MISSING_CYCLES_MAX);
    // The child wrote states 0..=100 (flushed per row before each reply) and nothing torn.
    assert_eq!(figure(&r, "controller_rows"), 101.0);
    assert_eq!(figure(&r, "replies_fresh"), 101.0);
}

#[test]
fn controller_sending_nan_is_treated_as_missing_and_stops_the_plant() {
    let r = run("fault-nan");
    assert_common_criteria(&r);
    // NaN does not encode, so nothing is sent from state 100 on: missing 100..=103, stop at
    // the 4th.
    assert_eq!(figure(&r, "stop_cycle"), 100.0 + MISSING_CYCLES_MAX);
    assert!(figure(&r, "replies_corrupted_by_controller") >= 4.0);
}

#[test]
fn controller_jumping_outside_the_limits_is_rejected_in_the_same_cycle() {
    let r = run("fault-jump");
    assert_common_criteria(&r);
    // The supervisor checks a set-point before it enters the 48 ms transport delay, so the
    // stop starts in the jump's own cycle and the jump is never executed.
    assert_eq!(figure(&r, "stop_cycle"), 100.0);
    assert_eq!(figure(&r, "position_excess_max"), 0.0);
    let reason = r.check("stop reason as expected").expect("checked");
    assert!(reason.passed, "{}", reason.detail);
}

#[test]
fn garbage_from_a_third_address_is_counted_and_changes_nothing() {
    let test = "garbage_from_a_third_address";
    let r = run_for(test, "fault-intruder");
    assert_common_criteria(&r);
    // One datagram every 5 ms for ≈2.5 s ≈ 500 at the plant.
    assert!(figure(&r, "datagrams_foreign") >= 400.0);
    assert_eq!(figure(&r, "stopped"), 0.0);
    run_for(test, "nominal-cwa");
    assert_eq!(
        plant_recording(test, "fault-intruder"),
        plant_recording(test, "nominal-cwa"),
        "foreign datagrams must not change a single recorded value"
    );
}

/// Largest |q̈| / limit the controller planned (its recorded acceleration set-points), over
/// every axis and cycle of the run `test` made of scenario `name`.
fn planned_acceleration_ratio(test: &str, name: &str) -> f64 {
    let path = regress_common::context(test)
        .out_dir
        .join(name)
        .join("controller.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let columns: Vec<usize> = (0..header.len())
        .filter(|&c| header[c].starts_with("acceleration_setpoint_"))
        .collect();
    assert_eq!(columns.len(), 8, "{header:?}");
    // The plant's CMS: the default fixture (limits from fixtures/cms_limits.toml, DESIGN.md §4).
    let limit = models::cms::Cms::default_fixture()
        .limits()
        .acceleration_max;
    let mut peak = 0.0f64;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        for (axis, &c) in columns.iter().enumerate() {
            let a: f64 = cells[c].parse().unwrap_or_else(|e| panic!("{line}: {e}"));
            peak = peak.max(a.abs() / limit[axis]);
        }
    }
    peak
}

#[test]
fn late_replies_during_a_hover_rejoin_the_plant_inside_the_limits() {
    // The MPMCA on a gusty hover; the plant's receiver stalls five times (1–3 replies late in
    // a row, arriving after the deadline) and the controller freezes once (2 states skipped).
    // Each late cycle the plant extrapolates its last set-point at constant velocity; the
    // controller must plan the next cycle from that extrapolation (it reads `Delay` and the
    // reported set-point), so the rejoining segment needs no more than the planned step.
    let test = "late_replies_during_a_hover";
    let name = "late-replies-hover";
    let r = run_for(test, name);
    // Without that (planning on from its own unused set-point) the rejoin needed several
    // times the planned acceleration and the supervisor stopped the plant on it.
    assert_eq!(figure(&r, "stopped"), 0.0, "{:?}", r.checks);
    assert_common_criteria(&r);
    // 5 stalls × 1–3 late cycles + 2 skipped states; every reply held in a stall arrives late
    // and is discarded as stale, never applied.
    let late = figure(&r, "cycles_late");
    assert!((10.0..=20.0).contains(&late), "{late} late cycles");
    assert!(figure(&r, "replies_stale") >= 5.0);
    // Within the limits (plant's CMS: fixtures/cms_limits.toml), and no more than the servo's
    // tracking of the planned accelerations: the late cycles add no acceleration of their own.
    let measured = figure(&r, "peak_acceleration_ratio");
    let planned = planned_acceleration_ratio(test, name);
    assert!(measured <= 1.0, "peak |q̈|/limit {measured}");
    assert!(
        measured <= 1.05 * planned + 0.01,
        "measured peak |q̈|/limit {measured} against {planned} planned"
    );
}
