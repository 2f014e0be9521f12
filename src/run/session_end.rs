//! Why a session that ran to its end is still a failure of `cuebench run`: its controller
//! failed, it ended early because the vehicle went silent, or in a plant safety stop. The run
//! folder keeps everything recorded up to the end either way.

use std::path::Path;

use hil::runtime::MpmcaEnd;

use crate::session::SessionResult;

/// The error of a session of scenario `name` that did not run as asked (`None` if it did),
/// naming its run folder `folder`.
pub fn session_end_error(
    name: &str,
    result: &SessionResult,
    folder: &Path,
) -> Option<anyhow::Error> {
    // The controller's error first: the plant's stop that follows it is its consequence.
    if let Some(e) = &result.controller_error {
        return Some(anyhow::anyhow!(
            "session `{name}`: the controller failed: {e} (the record up to it is in {})",
            folder.display()
        ));
    }
    if let MpmcaEnd::VehicleDead(_) = result.mpmca_end {
        return Some(anyhow::anyhow!(
            "session `{name}` ended early: {} (run folder {})",
            result.mpmca_end,
            folder.display()
        ));
    }
    result.plant_summary.stop.as_ref().map(|stop| {
        anyhow::anyhow!(
            "session `{name}` ended in a plant safety stop ({stop}); its record is in {}",
            folder.display()
        )
    })
}
