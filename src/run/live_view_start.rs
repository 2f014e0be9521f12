//! The live view of a whole session (`cuebench run --live`): every topic of `recording.mcap`,
//! served to Foxglove while the session runs.

use std::net::SocketAddr;

use crate::foxglove::{session_label, LiveView, PlantMessages, Producer, RecordMessages, Topic};
use crate::scenario::Scenario;
use crate::session::SessionParts;

/// Starts the live view of `scenario` at `addr` with the controller's, the plant's, the
/// frames' and the log's topics (the same wiring as the session's recording).
pub fn start_live_view(addr: SocketAddr, scenario: &Scenario) -> anyhow::Result<LiveView> {
    let parts = SessionParts::from_scenario(scenario)?;
    let topics = Topic::of(&[
        Producer::Controller,
        Producer::Plant,
        Producer::Frames,
        Producer::Log,
    ]);
    LiveView::start(
        addr,
        &topics,
        Some(RecordMessages::new(
            parts.cms.clone(),
            parts.plant.imu.offset_h,
            parts.cycle_s(),
            session_label(scenario),
        )),
        Some(PlantMessages::new(&parts.cms, None)),
        parts.measurement_lag_cycles(),
    )
}
