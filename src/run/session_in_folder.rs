//! A session run into a new run folder: the folder is made and the scenario that will run is
//! saved in it first; a session that fails before anything is recorded leaves no folder behind.

use std::path::Path;

use crate::foxglove::LiveTap;
use crate::run_folder::{utc_timestamp, RunFolder};
use crate::scenario::Scenario;
use crate::session::{run_session_with_fault, Progress, SessionResult};

/// A new run folder `<out>/<scenario name>-<UTC now>` holding `scenario.toml` (the merged
/// scenario, complete).
pub fn new_run_folder(out: &Path, scenario: &Scenario) -> anyhow::Result<RunFolder> {
    let folder = RunFolder::create(
        out,
        &scenario.name,
        &utc_timestamp(std::time::SystemTime::now()),
    )?;
    folder.write_scenario(&scenario.merged_toml())?;
    Ok(folder)
}

/// Runs `scenario`'s session ([`run_session_with_fault`], `progress`, `live` and the test
/// hook `controller_fault_from` handed on) for `folder`; on an error the folder is removed
/// (nothing was recorded: the recording is written after the session) and the error says
/// which session failed. A controller error is not such an error: it comes back in
/// [`SessionResult::controller_error`] with the record up to it ([`super::session_end_error`]).
pub fn run_session_in_folder(
    scenario: &Scenario,
    folder: &RunFolder,
    progress: Option<Progress>,
    live: Option<LiveTap>,
    controller_fault_from: Option<u64>,
) -> anyhow::Result<SessionResult> {
    use anyhow::Context;
    let result = run_session_with_fault(scenario, progress, live, controller_fault_from)
        .with_context(|| format!("session `{}`", scenario.name));
    if result.is_err() {
        folder.discard();
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::from_overlay_str;

    #[test]
    fn a_session_that_cannot_start_leaves_no_folder() {
        // Recorded inputs that do not exist: the scenario loads, the vehicle cannot be built.
        let s = from_overlay_str(
            "duration = 0.1\n[vehicle]\nsource = \"recorded\"\n\
             [vehicle.recorded]\nfile = \"/nonexistent/cuebench/inputs.csv\"\n",
            "missing-inputs.toml",
        )
        .unwrap();
        let parent =
            std::env::temp_dir().join(format!("cuebench-run-missing-{}", std::process::id()));
        let folder = new_run_folder(&parent, &s).unwrap();
        assert!(folder.file(crate::run_folder::SCENARIO_FILE).is_file());
        let Err(e) = run_session_in_folder(&s, &folder, None, None, None) else {
            panic!("a session without its recorded inputs ran");
        };
        let text = format!("{e:#}");
        assert!(text.starts_with(&format!("session `{}`", s.name)), "{text}");
        assert!(text.contains("inputs.csv"), "{text}");
        assert!(!folder.path().exists(), "{}", folder.path().display());
        let _ = std::fs::remove_dir_all(parent);
    }
}
