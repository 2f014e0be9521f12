//! A session run into a new run folder: the folder is made and the scenario that will run is
//! saved in it first; a session that fails before anything is recorded leaves no folder behind.

use std::path::Path;

use crate::foxglove::LiveTap;
use crate::run_folder::{utc_timestamp, RunFolder};
use crate::scenario::Scenario;
use crate::session::{run_session_live, Progress, SessionResult};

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

/// Runs `scenario`'s session ([`run_session_live`], `progress` and `live` handed on) for
/// `folder`; on an error the folder is removed (nothing was recorded: the recording is
/// written after the session) and the error says which session failed.
pub fn run_session_in_folder(
    scenario: &Scenario,
    folder: &RunFolder,
    progress: Option<Progress>,
    live: Option<LiveTap>,
) -> anyhow::Result<SessionResult> {
    use anyhow::Context;
    let result = run_session_live(scenario, progress, live)
        .with_context(|| format!("session `{}`", scenario.name));
    if result.is_err() {
        folder.discard();
    }
    result
}
