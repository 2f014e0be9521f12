//! Issue 20: the session's timing is derived once from the scenario (`Scenario::timing`), and
//! everything that depends on the clock mode follows the one key `[clock] mode`: the plant's
//! pacing, the reference channel's mode at both ends, the MPMCA node's patience and the MPMCA
//! step's budget. Before, `cuebench mpmca` took its budget from the scenario and its pacing from
//! `--realtime`, so a real-time scenario run without the flag had a budget and pulled
//! references.

use std::net::SocketAddr;
use std::time::Duration;

use cuebench::run::{resolve_with_realtime_flag, with_command_line, CommandLineOverrides};
use cuebench::scenario::{from_overlay_str, ClockMode, Scenario};
use cuebench::session::{
    mpmca_node_settings, plant_node_settings, vehicle_node_settings, SessionParts,
    LOCKSTEP_PATIENCE,
};
use hil::runtime::{Pacing, ReferenceMode};

#[test]
fn the_default_timing_is_table_1s() {
    let t = Scenario::default_embedded().timing();
    // Table 1: N = 409 at 12 ms; 60 s = 5000 cycles; 48 ms transport delay = 4 cycles;
    // default.toml's washout of 3 s = 250 cycles; lockstep, so no budget.
    assert_eq!(t.horizon_steps, 409);
    assert_eq!(t.cycle_s, 0.012);
    assert_eq!(t.cycles, 5000);
    assert_eq!(t.measurement_lag_cycles, 4);
    assert_eq!(t.washout_cycles, 250);
    assert_eq!(t.clock, ClockMode::Lockstep);
    assert_eq!(t.step_budget, None);
    // Another cycle and delay: 6 ms cycles (6 physics steps) and 0.036 s = 6 cycles, N = 200,
    // 1.5 s = 250 cycles.
    let t = from_overlay_str(
        "duration = 1.5\n[prediction]\ndt = 0.006\nhorizon_steps = 200\n\
         [controller.mpmca]\ncycle_time = 0.006\nhorizon_steps = 200\n\
         [plant]\ncycle_steps = 6\ntransport_delay_s = 0.036\n",
        "timing test",
    )
    .unwrap()
    .timing();
    assert_eq!(
        (t.horizon_steps, t.cycles, t.measurement_lag_cycles),
        (200, 250, 6)
    );
}

/// Every clock-dependent setting of a session of `scenario`, as the session builds it.
fn clock_settings(
    scenario: &Scenario,
) -> (
    Option<Duration>,
    Pacing,
    ReferenceMode,
    ReferenceMode,
    Duration,
) {
    let parts = SessionParts::from_scenario(scenario).unwrap();
    let t = parts.timing;
    let any = SocketAddr::from(([127, 0, 0, 1], 0));
    let plant = plant_node_settings(any, None, t.cycle_s, t.cycles, t.clock);
    let mpmca = mpmca_node_settings(any, None, any, t.clock);
    let vehicle = vehicle_node_settings(any, t.cycles, t.clock);
    (
        parts.step_budget(),
        plant.pacing,
        mpmca.reference.expect("a reference link").mode,
        vehicle.mode,
        mpmca.client.idle_timeout,
    )
}

#[test]
fn budget_pacing_and_reference_mode_follow_the_one_clock_key() {
    let lockstep = Scenario::default_embedded();
    let (budget, pacing, pulls, vehicle, patience) = clock_settings(&lockstep);
    assert_eq!(budget, None);
    assert_eq!(
        pacing,
        Pacing::Lockstep {
            reply_timeout: LOCKSTEP_PATIENCE
        }
    );
    assert_eq!((pulls, vehicle), (ReferenceMode::Pull, ReferenceMode::Pull));
    assert_eq!(patience, LOCKSTEP_PATIENCE);

    // Real time by the scenario's key, and by the command line's override: the same settings.
    let by_key = from_overlay_str("[clock]\nmode = \"realtime\"\n", "realtime.toml").unwrap();
    let by_flag = with_command_line(
        lockstep,
        CommandLineOverrides {
            clock: Some(ClockMode::Realtime),
            ..CommandLineOverrides::default()
        },
    )
    .unwrap();
    // As `cuebench mpmca`, `plant` and `vehicle` read theirs.
    let by_node_flag = resolve_with_realtime_flag("default", true).unwrap();
    assert_eq!(
        resolve_with_realtime_flag("default", false)
            .unwrap()
            .timing()
            .clock,
        ClockMode::Lockstep
    );
    for s in [&by_key, &by_flag, &by_node_flag] {
        let (budget, pacing, pulls, vehicle, patience) = clock_settings(s);
        // 0.8 of the 12 ms cycle.
        assert_eq!(budget, Some(Duration::from_secs_f64(0.012 * 0.8)));
        assert_eq!(pacing, Pacing::RealTime);
        assert_eq!((pulls, vehicle), (ReferenceMode::Push, ReferenceMode::Push));
        assert!(patience < LOCKSTEP_PATIENCE, "{patience:?}");
    }
    // The override is a layer: the saved scenario records it.
    let saved: toml::Table = by_flag.merged_toml().parse().unwrap();
    assert_eq!(saved["clock"]["mode"].as_str(), Some("realtime"));
}
