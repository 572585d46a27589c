//! The Doppler processor over an event stream — a recording, a capture, or the simulator's
//! sweeps and sensor readings — run through the engine (`crate::engine`), which sets the
//! processor up from what the stream says about its radar and drives it.

use super::processor::TargetRow;
use crate::engine::{DopplerSetup, Engine, EngineConfig};
use crate::event::Event;
use crate::gpu::GpuContext;
use glam::DVec3;

pub use crate::engine::DEFAULT_LEVER_ARM;

/// What a replay produced.
pub struct Replay {
    /// One row per target per completed scan.
    pub rows: Vec<TargetRow>,
    /// The antenna offset compensation used.
    pub lever_arm: DVec3,
    /// Sweeps the processor refused (no I/Q, wrong sample count).
    pub refused: u64,
    /// Attitude readings refused (not finite, out of order).
    pub attitude_refused: u64,
}

/// Runs `events` through an engine's Doppler processor set up as `setup` says (on the GPU
/// when `ctx` is given); operator targets are (range m, true bearing deg). An input that
/// cannot give Doppler is an error saying why.
pub fn replay(
    events: impl IntoIterator<Item = Event>,
    setup: DopplerSetup,
    ctx: Option<&GpuContext>,
    operator_targets: &[(f64, f64)],
) -> Result<Replay, String> {
    let config = EngineConfig { doppler: setup, doppler_gpu: ctx.cloned(), ..Default::default() };
    let mut engine = Engine::new(config);
    for &(range_m, bearing_deg) in operator_targets {
        engine.add_operator_target(range_m, bearing_deg);
    }
    let mut rows = Vec::new();
    for event in events {
        rows.extend(engine.push(event).map_err(|e| e.to_string())?.rows);
    }
    rows.extend(engine.finish().map_err(|e| e.to_string())?.rows);
    let stage = engine.doppler();
    if let Some(why) = stage.unavailable() {
        return Err(why.to_string());
    }
    let attitude = stage.processor().map(|p| p.attitude());
    Ok(Replay {
        rows,
        lever_arm: stage.lever_arm(),
        refused: stage.refused(),
        attitude_refused: attitude.map_or(0, |a| a.not_finite + a.out_of_order),
    })
}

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

/// The processor over a recorded input: the radar's settings from its radar record, the
/// video threshold 4× the noise estimated from its first sweeps unless `threshold` is given,
/// the lever arm given or `DEFAULT_LEVER_ARM`.
pub fn from_input(
    input: impl IntoIterator<Item = Event>,
    lag: u32,
    lever_arm: Option<DVec3>,
    threshold: Option<u8>,
    ctx: Option<&GpuContext>,
) -> Result<Replay, String> {
    replay(input, DopplerSetup::FromInput { lag, lever_arm, threshold }, ctx, &[])
}
