//! Sweeps: a base scenario and axes of values expanded into one self-contained session per
//! point (`sweep plan`), each point run as its own job, atomically (`sweep run`, locally or as
//! a Slurm array task), and the complete points merged into an experiment's report
//! (`sweep merge`). The experiment commands of Experiments II and III are this path.

mod dotted_keys;
mod experiment_run;
mod experiment_sweeps;
mod local_runner;
mod point_run;
mod slurm_script;
mod sweep_merge;
mod sweep_plan;
mod sweep_spec;

pub use dotted_keys::{expand_dotted, set_dotted};
pub use experiment_run::{plan_run_merge, plan_sweep, run_experiment_sweep};
pub use experiment_sweeps::{cwa_sweep, prediction_sweep};
pub use local_runner::{
    run_all, run_all_observed, total_cycles, LocalRunObserver, LocalRunSummary,
};
pub use point_run::{read_result, run_point, PointOutcome, RESULT_FILE};
pub use slurm_script::{
    array_script, array_task_index, merge_script, parse_job_id, submit, write_scripts,
    SlurmSettings,
};
pub use sweep_merge::{check_layout, merge, MergeOutcome, MISSING_FILE};
pub use sweep_plan::{
    coords_text, point_id, point_scenarios, write_plan, Manifest, ManifestPoint, Plan,
    MANIFEST_FILE,
};
pub use sweep_spec::{
    display, Axis, AxisValue, LogSpaced, PointSpec, ReportKind, SweepSpec, MAX_POINTS,
};
