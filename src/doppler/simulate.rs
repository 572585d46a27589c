//! Runs the Doppler processor on a simulated scenario: sweeps with I/Q, the inclination
//! sensor's readings as they would arrive, and own ship's log.

use super::processor::{DopplerConfig, TargetRow};
use super::replay::replay;
use crate::engine::DopplerSetup;
use crate::event::Event;
use crate::gpu::GpuContext;
use crate::scenario::Scenario;
use crate::sim::{ScenarioEvents, Simulator};
use glam::DVec3;

/// The lever arm the processor should use for a scenario: from its ship model if it names
/// one (a relative path is taken from the current directory), else its antenna offset.
pub fn scenario_lever_arm(scenario: &Scenario) -> Result<DVec3, String> {
    match &scenario.ownship.ship_model {
        Some(path) => crate::ship::lever_arm(std::path::Path::new(path)),
        None => Ok(DVec3::from_array(scenario.ownship.antenna_offset_m)),
    }
}

/// The processor settings for a scenario: its radar, its antenna offset unless `lever_arm`
/// is given, lag Δm.
pub fn config_for(scenario: &Scenario, lag: u32, lever_arm: Option<DVec3>) -> DopplerConfig {
    let r = &scenario.radar;
    DopplerConfig::new(
        (r.frequency_hz, r.prf_hz, r.beamwidth_deg),
        lag,
        DopplerConfig::threshold_for_noise(r.noise),
        lever_arm.unwrap_or(DVec3::from_array(scenario.ownship.antenna_offset_m)),
    )
}

/// `scans` full rotations of the scenario through a processor (on the GPU when `ctx` is
/// given); the rows of every completed scan.
pub fn run(
    scenario: &Scenario,
    scans: u32,
    config: DopplerConfig,
    ctx: Option<&GpuContext>,
) -> Result<Vec<TargetRow>, String> {
    run_with(scenario, scans, config, ctx, None, &[])
}

/// `run`, with the inclination sensor falling silent at `attitude_until` seconds if given,
/// and targets the operator points at, (range m, true bearing deg).
pub fn run_with(
    scenario: &Scenario,
    scans: u32,
    config: DopplerConfig,
    ctx: Option<&GpuContext>,
    attitude_until: Option<f64>,
    operator_targets: &[(f64, f64)],
) -> Result<Vec<TargetRow>, String> {
    let silent_from = attitude_until.unwrap_or(f64::INFINITY);
    let events = events(scenario, scans).filter(|e| !matches!(e, Event::Attitude(a) if a.t_s > silent_from));
    Ok(replay(events, DopplerSetup::Given(config), ctx, operator_targets)?.rows)
}

/// `scans` full rotations of the scenario with I/Q, and the sensors' readings. The sensors
/// run on a little after the last sweep, so the last rotations can be interpolated like
/// the others: readings arrive as they are made, and a rotation's rows come out once
/// readings cover every sweep of it.
pub fn events(scenario: &Scenario, scans: u32) -> ScenarioEvents {
    let sim = Simulator::new(scenario.clone()).with_iq(true);
    let total = sim.sweeps_per_rotation() * scans as u64 + 1;
    let t_end = total as f64 / scenario.radar.prf_hz;
    ScenarioEvents::new(sim, Some(total), Some(t_end + 10.0))
}
