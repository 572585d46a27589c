//! The Doppler processor over an event stream — a recording, a capture, or the simulator's
//! sweeps and sensor readings — in the order the events arrive: attitude readings go to the
//! attitude series, the log sets own ship's velocity, sweeps with I/Q are processed.

use super::processor::{DopplerConfig, DopplerProcessor, TargetRow};
use crate::gpu::GpuContext;
use crate::ingest::event::{Event, RadarInfo};
use crate::ingest::input::Input;
use glam::DVec3;

/// What a replay produced.
pub struct Replay {
    pub rows: Vec<TargetRow>,
    /// The antenna offset compensation used.
    pub lever_arm: DVec3,
    /// Sweeps the processor refused (no I/Q, wrong sample count).
    pub refused: u64,
    /// Attitude readings refused (not finite, out of order).
    pub attitude_refused: u64,
}

/// Sweeps a rotation holds at most in a stream that has been read already: the processor's
/// I/Q ring is sized by it.
pub fn longest_rotation<'a>(sweeps: impl IntoIterator<Item = &'a crate::Sweep>) -> usize {
    let (mut longest, mut run, mut last) = (0, 0, None::<f32>);
    for s in sweeps {
        if last.is_some_and(|l| s.azimuth_deg < l - 180.0) {
            run = 0;
        }
        run += 1;
        longest = longest.max(run);
        last = Some(s.azimuth_deg);
    }
    longest
}

/// Runs `events` through a processor for sweeps of `samples` samples and rotations of up to
/// `max_scan` sweeps; operator targets are (range m, true bearing deg).
pub fn replay(
    events: impl IntoIterator<Item = Event>,
    config: DopplerConfig,
    samples: usize,
    max_scan: usize,
    ctx: Option<&GpuContext>,
    operator_targets: &[(f64, f64)],
) -> Result<Replay, String> {
    let processor_lever_arm = config.lever_arm;
    let mut processor = DopplerProcessor::new(config, samples, max_scan + 2, ctx);
    for &(range_m, bearing_deg) in operator_targets {
        processor.add_operator_target(range_m, bearing_deg);
    }
    let mut rows = Vec::new();
    for event in events {
        match event {
            Event::Sweep(sweep) => {
                if let Some(scan_rows) = processor.push(&sweep)? {
                    rows.extend(scan_rows);
                }
            }
            Event::Attitude(a) => processor.push_attitude(a),
            Event::Velocity { speed_mps, course_deg, .. } => processor.set_ownship(speed_mps, course_deg),
            Event::Heading { .. } | Event::Radar(_) => {}
        }
    }
    rows.extend(processor.finish()?);
    Ok(Replay {
        rows,
        lever_arm: processor_lever_arm,
        refused: processor.refused,
        attitude_refused: processor.attitude().not_finite + processor.attitude().out_of_order,
    })
}

/// A mast of 6 m: the lever arm assumed when a recording's ship is not described.
pub const DEFAULT_LEVER_ARM: DVec3 = DVec3::new(0.0, 0.0, -6.0);

/// Mean amplitude of receiver noise, estimated from a set of sweeps as the median sample
/// (targets and land are a small part of a scan) over the Rayleigh median-to-mean ratio
/// √(2 ln 2)/√(π/2) = 0.939.
pub fn noise_level<'a>(sweeps: impl IntoIterator<Item = &'a crate::Sweep>) -> f64 {
    let mut histogram = [0u64; 256];
    for s in sweeps {
        for &a in &s.amplitude {
            histogram[a as usize] += 1;
        }
    }
    let total: u64 = histogram.iter().sum();
    let mut seen = 0;
    for (level, &n) in histogram.iter().enumerate() {
        seen += n;
        if 2 * seen >= total {
            return level as f64 / 0.939;
        }
    }
    0.0
}

/// The processor's settings for a recorded input, with its sample count and longest rotation:
/// the radar's settings from its radar record, the video threshold 4× the noise estimated
/// from the data unless `threshold` is given, the lever arm given or `DEFAULT_LEVER_ARM`.
pub fn config_for_input(
    input: &Input,
    lag: u32,
    lever_arm: Option<DVec3>,
    threshold: Option<u8>,
) -> Result<(DopplerConfig, usize, usize), String> {
    let radar: RadarInfo = input
        .events
        .iter()
        .find_map(|e| match e {
            Event::Radar(r) => Some(*r),
            _ => None,
        })
        .ok_or_else(|| {
            format!("the {} does not say the radar's frequency and PRF (no radar record)", input.kind.name())
        })?;
    let with_iq: Vec<&crate::Sweep> = input.sweeps().filter(|s| s.iq.is_some()).collect();
    let first = with_iq.first().ok_or_else(|| {
        format!("the {} has no sweeps with I/Q: per-target Doppler needs coherent samples", input.kind.name())
    })?;
    let samples = first.amplitude.len();
    let threshold =
        threshold.unwrap_or(DopplerConfig::threshold_for_noise(noise_level(with_iq.iter().take(4096).copied())));
    let config = DopplerConfig::new(
        (radar.frequency_hz, radar.prf_hz, radar.beamwidth_deg),
        lag,
        threshold,
        lever_arm.unwrap_or(DEFAULT_LEVER_ARM),
    );
    Ok((config, samples, longest_rotation(input.sweeps())))
}

/// The processor over a recorded input (see `config_for_input`).
pub fn from_input(
    input: &Input,
    lag: u32,
    lever_arm: Option<DVec3>,
    threshold: Option<u8>,
    ctx: Option<&GpuContext>,
) -> Result<Replay, String> {
    let (config, samples, max_scan) = config_for_input(input, lag, lever_arm, threshold)?;
    replay(input.events.iter().cloned(), config, samples, max_scan, ctx, &[])
}
