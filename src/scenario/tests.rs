//! Scenario loading: defaults, overrides, registry, and errors that name key path and file.

use super::*;
use crate::vehicle::{Channel, VehicleSource};

const USER: &str = "my_scenario.toml";

fn key_error(result: Result<Scenario, ScenarioError>) -> (String, String, String) {
    match result {
        Err(ScenarioError::Key {
            file,
            path,
            message,
        }) => (file, path, message),
        other => panic!("expected a key error, got {other:?}"),
    }
}

#[test]
fn embedded_default_is_the_issue_7_session() {
    let s = Scenario::default_embedded();
    // Issue 7 / Table 1: 60 s hover, 6 ms vehicle, N = 409 at 12 ms, synthetic pilot, PMP,
    // MPMCA with OM, lockstep.
    assert_eq!(s.name, "default");
    assert_eq!(s.duration, 60.0);
    assert_eq!(s.vehicle.dt, 0.006);
    assert_eq!(s.vehicle.source, VehicleSource::Synthetic);
    assert_eq!(s.prediction.method, PredictionMethod::Pmp);
    assert_eq!(s.prediction.horizon_steps, 409);
    assert_eq!(s.prediction.dt, 0.012);
    assert_eq!(s.controller.kind, ControllerKind::Mpmca);
    assert_eq!(
        s.controller.mpmca.oscillation_model,
        controller::config::OscillationModelConfig::default()
    );
    assert_eq!(s.clock.mode, ClockMode::Lockstep);
    assert_eq!(
        (s.controller_label(), s.prediction_label().as_str()),
        ("mpmca", "pmp")
    );
    let e = by_name("hover-edp").unwrap();
    assert_eq!(e.prediction_label(), "edp α=2.5");
}

#[test]
fn embedded_settings_equal_the_types_documented_defaults() {
    let s = Scenario::default_embedded();
    // The Default impls document the same numbers as default.toml; keep them in step.
    assert_eq!(
        s.controller.cwa,
        controller::washout::CwaSettings::default()
    );
    assert_eq!(s.prediction.edp, models::prediction::EdpSettings::default());
    assert_eq!(s.prediction.pmp, models::prediction::PmpSettings::default());
}

#[test]
fn every_registered_scenario_loads_and_carries_its_name() {
    let entries = registry();
    assert!(
        entries.len() >= 13,
        "4 hover + 3 × (2 doublets + 1 multisine)"
    );
    for e in entries {
        let s = by_name(&e.name).unwrap_or_else(|err| panic!("{}: {err}", e.name));
        assert_eq!(s.name, e.name);
    }
    let d = by_name("doublet-fz-no-om").unwrap();
    assert_eq!(d.vehicle.source, VehicleSource::Doublet);
    assert_eq!(d.vehicle.doublet.channel, Channel::Fz);
    assert_eq!(
        d.controller.mpmca.oscillation_model,
        controller::config::OscillationModelConfig::Excluded
    );
    assert_eq!(
        by_name("hover-cwa").unwrap().controller.kind,
        ControllerKind::Cwa
    );
}

#[test]
fn a_users_file_overrides_only_what_it_names() {
    let s = from_overlay_str(
        "duration = 5.0\n[vehicle]\nseed = 42\n[vehicle.synthetic]\nremnant_rms = [0.0, 0.1, 0.2, 0.3]\n\
         [prediction]\nmethod = \"edp\"\n[prediction.edp]\nalpha = 0.5\n[clock]\nmode = \"realtime\"\n\
         [plant]\ntransport_delay_s = 0.05\n",
        USER,
    )
    .unwrap();
    assert_eq!(s.duration, 5.0);
    assert_eq!(s.vehicle.seed, 42);
    assert_eq!(s.vehicle.synthetic.remnant_rms, [0.0, 0.1, 0.2, 0.3]);
    assert_eq!(s.prediction.method, PredictionMethod::Edp);
    assert_eq!(s.prediction.edp.alpha, 0.5);
    assert_eq!(s.clock.mode, ClockMode::Realtime);
    assert_eq!(s.plant.transport_delay_s, 0.05);
    // Untouched siblings keep the default file's values.
    assert_eq!(s.vehicle.dt, 0.006);
    assert_eq!(s.vehicle.synthetic.parameter_spread, 0.15);
    assert_eq!(s.prediction.horizon_steps, 409);
    assert_eq!(s.name, "default");
}

#[test]
fn a_users_file_can_start_from_a_registered_scenario() {
    let s = from_overlay_str("base = \"hover-cwa\"\nduration = 2.0\n", USER).unwrap();
    assert_eq!(s.controller.kind, ControllerKind::Cwa);
    assert_eq!(s.duration, 2.0);
    let (file, path, msg) = key_error(from_overlay_str("base = \"nope\"\n", USER));
    assert_eq!((file.as_str(), path.as_str()), (USER, "base"));
    assert!(msg.contains("hover-cwa"), "{msg}");
}

#[test]
fn unknown_key_is_named_with_its_path_and_file() {
    let (file, path, msg) = key_error(from_overlay_str(
        "[vehicle.synthetic]\nremnant_rmz = [0.0, 0.0, 0.0, 0.0]\n",
        USER,
    ));
    assert_eq!(file, USER);
    assert_eq!(path, "vehicle.synthetic.remnant_rmz");
    assert!(msg.contains("unknown field"), "{msg}");
    let (_, path, _) = key_error(from_overlay_str("durashun = 3.0\n", USER));
    assert_eq!(path, "durashun");
}

#[test]
fn wrong_type_is_named_with_its_path_and_file() {
    let (file, path, msg) = key_error(from_overlay_str(
        "[prediction]\nhorizon_steps = \"409\"\n",
        USER,
    ));
    assert_eq!(
        (file.as_str(), path.as_str()),
        (USER, "prediction.horizon_steps")
    );
    assert!(msg.contains("invalid type"), "{msg}");
    let (_, path, _) = key_error(from_overlay_str(
        "[vehicle.synthetic]\nremnant_rms = [0.0, \"x\", 0.0, 0.0]\n",
        USER,
    ));
    assert_eq!(path, "vehicle.synthetic.remnant_rms[1]");
}

#[test]
fn wrong_value_is_named_with_its_path_and_file() {
    let (file, path, msg) = key_error(from_overlay_str("[vehicle]\ndt = -0.006\n", USER));
    assert_eq!((file.as_str(), path.as_str()), (USER, "vehicle.dt"));
    assert!(msg.contains("[0.0001, 1]"), "{msg}");
    let (_, path, msg) = key_error(from_overlay_str("[controller]\nkind = \"lqr\"\n", USER));
    assert_eq!(path, "controller.kind");
    assert!(msg.contains("unknown variant"), "{msg}");
    // 10 ms is not a multiple of 6 ms.
    let (_, path, _) = key_error(from_overlay_str("[prediction]\ndt = 0.010\n", USER));
    assert_eq!(path, "prediction.dt");
    let (_, path, _) = key_error(from_overlay_str(
        "[controller.cwa]\ntilt_angle_max = 2.0\n",
        USER,
    ));
    assert_eq!(path, "controller.cwa.tilt_angle_max");
    // PMP needs a helicopter.
    let (_, path, _) = key_error(from_overlay_str("[vehicle]\nsource = \"doublet\"\n", USER));
    assert_eq!(path, "prediction.method");
    // 15 multiples of 2π/period between 0.3 and 0.5 rad/s do not exist for period = 20 s.
    let (_, path, _) = key_error(from_overlay_str(
        "[vehicle]\nsource = \"sum_of_sines\"\n[prediction]\nmethod = \"preview\"\n\
         [vehicle.sum_of_sines]\nfrequency_max = 0.5\n",
        USER,
    ));
    assert_eq!(path, "vehicle.sum_of_sines.count");
}

#[test]
fn syntax_error_names_the_file_and_line() {
    match from_overlay_str("[vehicle\nseed = 1\n", USER) {
        Err(ScenarioError::Syntax { file, message }) => {
            assert_eq!(file, USER);
            assert!(message.contains("line 1"), "{message}");
        }
        other => panic!("expected a syntax error, got {other:?}"),
    }
}

#[test]
fn the_typed_sections_are_their_owners_types_with_their_defaults() {
    // Issue 20: `[controller.mpmca]` and `[plant]` are typed when the file is read; the
    // embedded file sets only the OM (to its default), so both equal the owners' defaults.
    let s = Scenario::default_embedded();
    assert_eq!(s.controller.mpmca, controller::MpcConfig::default());
    assert_eq!(s.plant, plant::PlantConfig::default());
    let s = from_overlay_str(
        "[controller.mpmca]\noscillation_model = \"excluded\"\n[plant.imu]\nseed = 7\n",
        USER,
    )
    .unwrap();
    assert_eq!(
        s.controller.mpmca.oscillation_model,
        controller::config::OscillationModelConfig::Excluded
    );
    assert_eq!(s.plant.imu.seed, 7);
    // Untouched siblings keep their defaults.
    assert_eq!(s.plant.transport_delay_s, 0.048);
    assert_eq!(s.controller.mpmca.horizon_steps, 409);
}

/// A `[plant.mount]` overlay whose x axis is `{ x }` and whose other five axes are the
/// defaults.
fn mount_axes(x: &str) -> String {
    format!(
        "[plant.mount]\naxes = [{{ {x} }}, {{ frequency_rad_s = 21.1, damping_ratio = 0.06 }}, \
         {{ frequency_rad_s = 27.0, damping_ratio = 0.1 }}, \
         {{ frequency_rad_s = 60.0, damping_ratio = 0.2 }}, \
         {{ frequency_rad_s = 60.0, damping_ratio = 0.2 }}, \
         {{ frequency_rad_s = 60.0, damping_ratio = 0.2 }}]\n"
    )
}

/// Each (overlay, key, words): loading the overlay as the user's file fails at `key`, in the
/// user's file, with a message containing the words.
fn assert_key_errors(cases: &[(&str, &str, &str)]) {
    for (text, key, what) in cases {
        let (file, path, message) = key_error(from_overlay_str(text, USER));
        assert_eq!((file.as_str(), path.as_str()), (USER, *key), "{text}");
        assert!(message.contains(what), "{text}: {message}");
    }
}

#[test]
fn a_wrong_key_or_type_in_a_typed_section_fails_at_load_naming_file_and_key() {
    let unknown_mount_key =
        mount_axes("frequency_rad_s = 24.2, damping_ratio = 0.13, stiffness = 1.0");
    let cases = [
        // Unknown keys, at every depth.
        (
            unknown_mount_key.as_str(),
            "plant.mount.axes[0].stiffness",
            "unknown field",
        ),
        (
            "[plant]\ntransport_delay = 0.05\n",
            "plant.transport_delay",
            "unknown field",
        ),
        (
            "[plant.servo]\nstifness = 1e6\n",
            "plant.servo.stifness",
            "unknown field",
        ),
        (
            "[controller.mpmca.weights]\noutputs = [1.0, 1.0, 0.5, 10.0, 10.0, 10.0]\n",
            "controller.mpmca.weights.outputs",
            "unknown field",
        ),
        // Wrong types.
        (
            "[plant]\ncycle_steps = 12.5\n",
            "plant.cycle_steps",
            "invalid type",
        ),
        (
            "[plant.imu]\nseed = \"one\"\n",
            "plant.imu.seed",
            "invalid type",
        ),
        (
            "[controller.mpmca]\nhorizon_steps = \"409\"\n",
            "controller.mpmca.horizon_steps",
            "invalid type",
        ),
        (
            "[controller.mpmca]\noscillation_model = 1\n",
            "controller.mpmca.oscillation_model",
            "",
        ),
        (
            "[controller.mpmca.limits]\nvelocity_max = [1.0, 2.0]\n",
            "controller.mpmca.limits.velocity_max",
            "",
        ),
    ];
    assert_key_errors(&cases);
}

#[test]
fn a_bad_plant_value_fails_at_load_naming_file_and_key() {
    let overdamped_mount = mount_axes("frequency_rad_s = 24.2, damping_ratio = 1.5");
    // Each of these was found only when the session built its plant before issue 20.
    let cases = [
        (
            overdamped_mount.as_str(),
            "plant.mount.axes[0].damping_ratio",
            "[0, 1)",
        ),
        (
            "[plant.servo]\nfeedforward = 2.0\n",
            "plant.servo.feedforward",
            "[0, 1]",
        ),
        (
            "[plant.safety]\nbraking_fraction = 0.0\n",
            "plant.safety.braking_fraction",
            "(0, 1]",
        ),
        // 0.0485 s is not a whole number of 1 ms physics steps.
        (
            "[plant]\ntransport_delay_s = 0.0485\n",
            "plant.transport_delay_s",
            "whole number",
        ),
        (
            "[plant.collision]\nexcluded_links = [\"cabin_axis\", \"link_9\"]\n",
            "plant.collision.excluded_links",
            "link_9",
        ),
        // 100 m is far outside the rail's range (fixtures/cms.urdf).
        (
            "[plant]\ninitial_position = [100.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]\n",
            "plant.initial_position[0]",
            "outside",
        ),
    ];
    assert_key_errors(&cases);
}

#[test]
fn the_saved_scenario_is_the_typed_spec_and_loads_back_to_it() {
    // Non-default values in every typed section, and in the plain ones.
    let mut start = models::cms::NEUTRAL_POSE;
    start[0] += 0.5;
    let s = from_overlay_str(
        &format!(
            "duration = 4.0\n[controller.mpmca]\nterminal_constraint = \"rest\"\n\
             [controller.mpmca.fallback]\nbraking_ramp = 0.05\n[controller.solver]\nkind = \"admm\"\n\
             [plant]\ntransport_delay_s = 0.036\ninitial_position = {start:?}\n\
             [plant.imu]\nseed = 11\n[clock]\nmode = \"realtime\"\n"
        ),
        USER,
    )
    .unwrap();
    assert_eq!(s.plant.initial_position, Some(start));
    let text = s.merged_toml();
    let saved: toml::Table = text.parse().unwrap();
    // Complete: every field of the typed sections is written, not only the ones set.
    let plant = saved["plant"].as_table().unwrap();
    for key in [
        "step_s",
        "cycle_steps",
        "servo",
        "mount",
        "imu",
        "safety",
        "collision",
    ] {
        assert!(plant.contains_key(key), "[plant] lacks {key}: {text}");
    }
    assert_eq!(plant["imu"]["seed"].as_integer(), Some(11));
    let mpmca = saved["controller"]["mpmca"].as_table().unwrap();
    for key in [
        "cycle_time",
        "grid",
        "weights",
        "neutral",
        "limits",
        "braking",
        "fallback",
    ] {
        assert!(
            mpmca.contains_key(key),
            "[controller.mpmca] lacks {key}: {text}"
        );
    }
    let again = from_overlay_str(&text, "scenario.toml").unwrap();
    assert_eq!(again.controller, s.controller);
    assert_eq!(again.plant, s.plant);
    assert_eq!(again.prediction, s.prediction);
    assert_eq!(again.clock, s.clock);
    assert_eq!(again.duration, 4.0);
    // And the text is a fixed point.
    assert_eq!(again.merged_toml(), text);
}

#[test]
fn the_solver_and_its_settings_come_from_controller_solver() {
    use controller::{AdmmSettings, SolverKind, SolverSettings};
    // Default: the ALM with its default settings (what every session ran before the table
    // existed, so lockstep runs are unchanged).
    assert_eq!(
        Scenario::default_embedded().controller.solver,
        SolverSettings::default()
    );
    let s = from_overlay_str("[controller.solver]\nkind = \"admm\"\nrho = 0.01\n", USER).unwrap();
    assert_eq!(s.controller.solver.kind(), SolverKind::Admm);
    assert_eq!(
        s.controller.solver,
        SolverSettings::Admm(AdmmSettings {
            rho: 0.01,
            ..AdmmSettings::default()
        })
    );
    // The saved scenario writes the table back complete and loads to the same settings.
    let saved: toml::Table = s.merged_toml().parse().unwrap();
    assert_eq!(
        saved["controller"]["solver"]["screen_margin"].as_float(),
        Some(0.2)
    );
    // An out-of-range setting fails at load, named with its path and the user's file.
    match from_overlay_str(
        "[controller.solver]\nkind = \"alm\"\npenalty_growth = 0.5\n",
        USER,
    ) {
        Err(ScenarioError::Key {
            file,
            path,
            message,
        }) => {
            assert_eq!(
                (file.as_str(), path.as_str()),
                (USER, "controller.solver.penalty_growth")
            );
            assert!(message.contains("> 1"), "{message}");
        }
        other => panic!("expected a key error, got {other:?}"),
    }
    // The old place of the choice is an unknown key of the problem description.
    assert!(from_overlay_str("[controller.mpmca]\nsolver = \"alm\"\n", USER).is_err());
}

#[test]
fn resolve_takes_names_then_files_and_lists_names_otherwise() {
    assert_eq!(
        resolve("hover-edp").unwrap().prediction.method,
        PredictionMethod::Edp
    );
    let dir = std::env::temp_dir().join(format!("cuebench-scenario-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let f = dir.join("s.toml");
    std::fs::write(&f, "[vehicle]\nseed = 9\n").unwrap();
    assert_eq!(resolve(f.to_str().unwrap()).unwrap().vehicle.seed, 9);
    std::fs::remove_dir_all(&dir).unwrap();
    match resolve("no-such-thing") {
        Err(ScenarioError::UnknownName { known, .. }) => assert!(known.contains("default")),
        other => panic!("expected UnknownName, got {other:?}"),
    }
}

fn inconsistent(result: Result<Scenario, ScenarioError>) -> (String, String, String, String) {
    match result {
        Err(ScenarioError::Inconsistent(c)) => (c.file_a, c.key_a, c.file_b, c.key_b),
        other => panic!("expected an inconsistency error, got {other:?}"),
    }
}

#[test]
fn a_second_horizon_that_disagrees_fails_at_load_naming_both_keys() {
    // Issue 20: the vehicle's prediction (`prediction.horizon_steps`) and the MPMCA's grid
    // (`controller.mpmca.horizon_steps`) are one fact; a user file that sets only one of them
    // is caught by the loader, not by a session that stops on missing commands.
    let (fa, ka, fb, kb) = inconsistent(from_overlay_str(
        "[controller.mpmca]\nhorizon_steps = 300\n",
        USER,
    ));
    assert_eq!(
        (ka.as_str(), kb.as_str()),
        ("prediction.horizon_steps", "controller.mpmca.horizon_steps")
    );
    assert_eq!((fa.as_str(), fb.as_str()), (DEFAULT_SCENARIO_FILE, USER));
    let e = from_overlay_str("[prediction]\nhorizon_steps = 300\n", USER).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("= 300") && text.contains("= 409"), "{text}");
    // Both set: accepted.
    let s = from_overlay_str(
        "[prediction]\nhorizon_steps = 300\n[controller.mpmca]\nhorizon_steps = 300\n",
        USER,
    )
    .unwrap();
    assert_eq!(s.prediction.horizon_steps, 300);
}

#[test]
fn cycle_times_that_disagree_fail_at_load_naming_both_keys() {
    let (_, ka, fb, kb) = inconsistent(from_overlay_str(
        "[controller.mpmca]\ncycle_time = 0.004\n",
        USER,
    ));
    assert_eq!(
        (ka.as_str(), kb.as_str(), fb.as_str()),
        ("prediction.dt", "controller.mpmca.cycle_time", USER)
    );
    // Prediction and controller at 4 ms, plant still at 12 cycle steps of 1 ms.
    let (fa, ka, _, kb) = inconsistent(from_overlay_str(
        "[prediction]\ndt = 0.006\n[controller.mpmca]\ncycle_time = 0.006\n",
        USER,
    ));
    assert_eq!(
        (ka.as_str(), kb.as_str()),
        (
            "plant.step_s × plant.cycle_steps",
            "controller.mpmca.cycle_time"
        )
    );
    assert_eq!(fa, DEFAULT_SCENARIO_FILE);
    // All three at 6 ms: accepted.
    from_overlay_str(
        "[prediction]\ndt = 0.006\n[controller.mpmca]\ncycle_time = 0.006\n[plant]\ncycle_steps = 6\n",
        USER,
    )
    .unwrap();
}

#[test]
fn a_bad_controller_value_fails_at_load_in_the_users_file() {
    // Before issue 20 a bad `[controller.mpmca]` value was found only when the session built
    // its controller; now the loader checks the section's ranges and names the user's file.
    let (file, path, message) = key_error(from_overlay_str(
        "[controller.mpmca.braking]\nacceleration_fraction = 2.0\n",
        USER,
    ));
    assert_eq!(
        (file.as_str(), path.as_str()),
        (USER, "controller.mpmca.braking.acceleration_fraction")
    );
    assert!(message.contains("(0, 1]"), "{message}");
}

#[test]
fn issue_21_ranges_are_checked_when_the_file_is_read() {
    // Each of these once panicked, aborted or ran for a minute before failing: duration 1e300
    // (capacity overflow in `run` and `plant`), horizon_steps 100000 (rejected after 61 s).
    let cases = [
        ("duration = 1e300\n", "duration", "(0, 86400]"),
        ("duration = 86400.5\n", "duration", "(0, 86400]"),
        ("duration = -1.0\n", "duration", "(0, 86400]"),
        (
            "[prediction]\nhorizon_steps = 100000\n",
            "prediction.horizon_steps",
            "1..=1362",
        ),
        ("[vehicle]\ndt = 1e-12\n", "vehicle.dt", "[0.0001, 1]"),
        (
            "[vehicle.sum_of_sines]\nperiod = 1e300\n",
            "vehicle.sum_of_sines.period",
            "[0, 86400]",
        ),
        (
            "[clock]\nvehicle_silence = 0.0\n",
            "clock.vehicle_silence",
            "[0.05, 60]",
        ),
        ("[clock]\nwashout = nan\n", "clock.washout", "[0, 60]"),
    ];
    for (text, key, range) in cases {
        let (file, path, msg) = key_error(from_overlay_str(text, USER));
        assert_eq!((file.as_str(), path.as_str()), (USER, key), "{text}");
        assert!(msg.contains(range), "{text}: {msg}");
    }
    // The stated defaults of the liveness keys (fixtures/scenarios/default.toml).
    let s = Scenario::default_embedded();
    assert_eq!(
        (
            s.clock.vehicle_silence,
            s.clock.vehicle_wait,
            s.clock.washout
        ),
        (0.5, 2.0, 3.0)
    );
}

#[test]
fn a_nan_in_a_list_of_the_users_file_names_the_users_file() {
    // Issue 21: reported against `fixtures/scenarios/default.toml (embedded)` before, because
    // the indexed path `remnant_rms[1]` was looked up as a key of its own.
    let (file, path, msg) = key_error(from_overlay_str(
        "[vehicle.synthetic]\nremnant_rms = [0.03, nan, 0.03, 0.03]\n",
        USER,
    ));
    assert_eq!(
        (file.as_str(), path.as_str()),
        (USER, "vehicle.synthetic.remnant_rms[1]")
    );
    assert!(msg.contains("NaN"), "{msg}");
}

#[test]
fn the_pilot_feels_no_motion_by_default_and_the_file_restates_the_models_defaults() {
    // Off in the paper's default hover (its figures and the regress goldens stay); the embedded
    // file's parameters are the ones `models::pilot` documents and cites.
    let s = Scenario::default_embedded();
    let p = &s.vehicle.synthetic;
    assert!(!p.motion_perception.enabled && !p.biodynamic_feedthrough.enabled);
    assert!(!p.feels_motion());
    assert_eq!(
        p.motion_perception.parameters,
        models::pilot::MotionPerceptionParameters::default()
    );
    assert_eq!(
        p.biodynamic_feedthrough.parameters,
        models::pilot::BiodynamicFeedthroughParameters::default()
    );
}

#[test]
fn motion_options_are_checked_and_named() {
    let bad = "[vehicle.synthetic.biodynamic_feedthrough.parameters]\nzeta = 0.0\n";
    let (file, path, msg) = key_error(from_overlay_str(bad, USER));
    assert_eq!(file, USER);
    assert_eq!(
        path,
        "vehicle.synthetic.biodynamic_feedthrough.parameters.zeta"
    );
    assert!(msg.contains("> 0"), "{msg}");
    let bad = "[vehicle.synthetic.motion_perception.parameters]\nrate_gains = [0.7, -1.0, 0.3]\n";
    let (_, path, _) = key_error(from_overlay_str(bad, USER));
    assert_eq!(
        path,
        "vehicle.synthetic.motion_perception.parameters.rate_gains[1]"
    );
    // Recorded inputs cannot react to the motion.
    let bad = "base = \"hover-recorded\"\n[vehicle.synthetic.motion_perception]\nenabled = true\n";
    let (file, path, msg) = key_error(from_overlay_str(bad, USER));
    assert_eq!(
        (file.as_str(), path.as_str()),
        (USER, "vehicle.synthetic.motion_perception.enabled")
    );
    assert!(msg.contains("synthetic"), "{msg}");
}
