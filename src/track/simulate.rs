//! Runs the tracker on a simulated scenario through the whole engine: the simulator's video
//! (with I/Q when Doppler aiding is on), its log, compass and inclination sensor, plots from
//! the video, Doppler rows from the I/Q.

use super::alarms::Alarm;
use super::report::TrackReport;
use crate::doppler::processor::DopplerConfig;
use crate::doppler::simulate::config_for;
use crate::engine::{DopplerSetup, Engine, EngineConfig, TrackSetup};
use crate::scenario::Scenario;
use crate::sim::{ScenarioEvents, Simulator};

/// The engine settings that track a scenario: plots at the Doppler processor's video
/// threshold for the scenario's noise (so the rows and the plots are of the same echoes) and
/// its beamwidth; the Doppler processor when `doppler`.
pub fn engine_config(scenario: &Scenario, doppler: bool) -> EngineConfig {
    let r = &scenario.radar;
    let mut setup = TrackSetup::default();
    setup.plots.threshold = DopplerConfig::threshold_for_noise(r.noise);
    setup.plots.beamwidth_deg = r.beamwidth_deg;
    setup.tracker.doppler = doppler;
    EngineConfig {
        doppler: if doppler { DopplerSetup::Given(config_for(scenario, 1, None)) } else { DopplerSetup::Off },
        tracking: Some(setup),
        ..Default::default()
    }
}

/// The scenario's events for `minutes` of radar time (whole rotations), the sensors running
/// on 10 s past the last sweep.
pub fn events(scenario: &Scenario, minutes: f64, iq: bool) -> ScenarioEvents {
    let sim = Simulator::new(scenario.clone()).with_iq(iq);
    let rotations = (minutes * scenario.radar.rpm).ceil().max(1.0) as u64;
    let sweeps = sim.sweeps_per_rotation() * rotations + 1;
    let t_end = sweeps as f64 / scenario.radar.prf_hz;
    ScenarioEvents::new(sim, Some(sweeps), Some(t_end + 10.0))
}

/// Every report and alarm of `minutes` of the scenario tracked as `config` says (its
/// tracking set), with the operator acquiring `acquire` (range m, true bearing °) at the
/// start.
pub fn run(
    scenario: &Scenario,
    minutes: f64,
    config: EngineConfig,
    acquire: &[(f64, f64)],
) -> Result<(Vec<TrackReport>, Vec<Alarm>), String> {
    let iq = !matches!(config.doppler, DopplerSetup::Off);
    let mut engine = Engine::new(config);
    if let Some(t) = engine.tracking_mut() {
        for &(r, b) in acquire {
            t.tracker_mut().acquire(r, b);
        }
    }
    let (mut reports, mut alarms) = (Vec::new(), Vec::new());
    for event in events(scenario, minutes, iq) {
        let step = engine.push(event).map_err(|e| e.to_string())?;
        reports.extend(step.tracks);
        alarms.extend(step.alarms);
    }
    let step = engine.finish().map_err(|e| e.to_string())?;
    reports.extend(step.tracks);
    alarms.extend(step.alarms);
    Ok((reports, alarms))
}
