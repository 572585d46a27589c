//! Runs the Doppler processor on a simulated scenario: sweeps with I/Q, the inclination
//! sensor's readings as they would arrive, and own ship's log.

use super::PulsePairConfig;
use super::processor::{DopplerConfig, DopplerProcessor, TargetRow};
use super::validity::ValidityConfig;
use crate::config::DespeckleConfig;
use crate::gpu::GpuContext;
use crate::scenario::Scenario;
use crate::sim::Simulator;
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
    DopplerConfig {
        frequency_hz: scenario.radar.frequency_hz,
        prf_hz: scenario.radar.prf_hz,
        pulse_pair: PulsePairConfig { lag, ..Default::default() },
        // Well clear of receiver noise (Rayleigh of mean `noise`: 4× the mean is passed by one
        // sample in ~10⁵), and of `min_samples` such samples joined.
        threshold: (4.0 * scenario.radar.noise).clamp(8.0, 200.0) as u8,
        min_samples: 6,
        gate_m: 150.0,
        lever_arm: lever_arm.unwrap_or(DVec3::from_array(scenario.ownship.antenna_offset_m)),
        validity: ValidityConfig::default(),
        despeckle: DespeckleConfig::default(),
        beamwidth_deg: scenario.radar.beamwidth_deg,
    }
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
    let sim = Simulator::new(scenario.clone()).with_iq(true);
    let per_rotation = sim.sweeps_per_rotation();
    let total = per_rotation * scans as u64 + 1;
    let t_end = total as f64 / scenario.radar.prf_hz;
    // The inclination sensor runs on a little after the last sweep simulated, so the last
    // rotations can be interpolated like the others.
    let readings = sim.attitude_readings(attitude_until.unwrap_or(t_end + 10.0));
    let mut processor = DopplerProcessor::new(config, scenario.radar.samples as usize, per_rotation as usize + 2, ctx);
    let o = &scenario.ownship;
    processor.set_ownship(o.speed_kn * 1852.0 / 3600.0, o.course_deg);
    for &(range_m, bearing_deg) in operator_targets {
        processor.add_operator_target(range_m, bearing_deg);
    }
    let mut next_reading = 0;
    let mut rows = Vec::new();
    for k in 0..total {
        let sweep = sim.sweep(k);
        // Readings arrive as they are made; a sweep is processed with what has arrived. The
        // rotation's rows come out at its end, by when readings cover every sweep of it.
        while next_reading < readings.len() && readings[next_reading].t_s <= sweep.time_s {
            processor.push_attitude(readings[next_reading]);
            next_reading += 1;
        }
        if let Some(scan_rows) = processor.push(&sweep)? {
            rows.extend(scan_rows);
        }
    }
    for &reading in &readings[next_reading..] {
        processor.push_attitude(reading);
    }
    rows.extend(processor.finish()?);
    Ok(rows)
}
