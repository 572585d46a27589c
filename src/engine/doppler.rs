//! The engine's Doppler stage: the processor, set up from what the input says about its
//! radar. With the settings given (a scenario's radar) it starts at the first sweep with
//! I/Q. From a recording it waits for the radar's settings (its radar record) and the first
//! `CALIBRATION_SWEEPS` sweeps with I/Q, whose median level gives the receiver noise and so
//! the video threshold; what arrived meanwhile is held (bounded by that count) and then fed
//! through in order, so the rows are those of a processor that knew the settings from the
//! start.

use crate::doppler::processor::{DopplerConfig, DopplerProcessor, OPERATOR_IDS, TargetRow};
use crate::event::RadarInfo;
use crate::gpu::GpuContext;
use crate::motion::Attitude;
use crate::sweep::Sweep;
use glam::DVec3;
use std::collections::VecDeque;

/// How the engine runs the Doppler processor.
#[derive(Clone, Debug, Default)]
pub enum DopplerSetup {
    /// No Doppler processing.
    #[default]
    Off,
    /// With these settings (the simulator's radar, or an embedder's).
    Given(DopplerConfig),
    /// With the settings the input gives: its radar record, the noise of its first sweeps.
    FromInput {
        /// Δm, the pulse-pair lag in sweeps.
        lag: u32,
        /// Antenna offset; `DEFAULT_LEVER_ARM` when None.
        lever_arm: Option<DVec3>,
        /// Video threshold; four times the estimated noise when None.
        threshold: Option<u8>,
    },
}

/// A mast of 6 m: the lever arm assumed when a recording's ship is not described.
pub const DEFAULT_LEVER_ARM: DVec3 = DVec3::new(0.0, 0.0, -6.0);

/// Sweeps with I/Q whose levels set the noise estimate of a recorded input.
pub const CALIBRATION_SWEEPS: usize = 4096;

/// Items held while calibrating at most (sweeps and readings): a stream of readings between
/// few sweeps starts the processor early instead of growing without bound.
const MAX_HELD: usize = 4 * CALIBRATION_SWEEPS + 65_536;

/// Sweeps a scan may hold before it is ended anyway: an antenna that never passes the bow
/// (a sector scan, a fixed beam) is processed in pieces instead of held whole.
const MAX_SCAN: usize = 16_384;
/// Bytes a scan may hold before it is ended anyway (3× a rotation of 2048 sweeps of 1024
/// samples): very long sweeps are processed in pieces, so the processor's memory — this scan,
/// the few waiting for attitude, and the ring — stays bounded whatever the input's sweeps,
/// and the ring (a scan's I/Q, 8 of every 9 bytes) under the 128 MiB any device binds.
const MAX_SCAN_BYTES: usize = 64 << 20;

const NO_IQ: &str = "no I/Q in its sweeps: per-target Doppler needs coherent samples";

/// What reaches the processor, held while it is being set up.
enum Held {
    Sweep(Sweep),
    EndScan,
    Attitude(Attitude),
    Ownship(f64, f64),
}

enum State {
    Off,
    /// Waiting for the radar's settings and enough sweeps to calibrate.
    Calibrating {
        held: VecDeque<Held>,
        iq_sweeps: usize,
    },
    Running(Box<DopplerProcessor>),
    /// Why there is no Doppler from this input.
    Unavailable(String),
}

/// The processor and its set-up.
pub struct DopplerStage {
    setup: DopplerSetup,
    ctx: Option<GpuContext>,
    radar: Option<RadarInfo>,
    state: State,
    /// Operator targets asked for before the processor started: (range m, true bearing °).
    operator: Vec<(f64, f64)>,
    /// Sweeps without I/Q that arrived before the processor started (it refuses them too).
    refused_early: u64,
}

impl DopplerStage {
    /// A stage set up as `setup` says, its pulse-pair pass on `ctx` (the CPU when None).
    pub fn new(setup: DopplerSetup, ctx: Option<GpuContext>) -> Self {
        let state = match &setup {
            DopplerSetup::Off => State::Off,
            _ => State::Calibrating { held: VecDeque::new(), iq_sweeps: 0 },
        };
        DopplerStage { setup, ctx, radar: None, state, operator: Vec::new(), refused_early: 0 }
    }

    /// The radar's settings, as the input says them (the first are kept).
    pub fn radar(&mut self, info: RadarInfo) {
        self.radar.get_or_insert(info);
    }

    /// The end of a scan. An input whose first scan brought no sweep with I/Q gives none.
    pub fn end_scan(&mut self) {
        if let State::Calibrating { iq_sweeps: 0, .. } = self.state
            && self.refused_early > 0
        {
            self.state = State::Unavailable(NO_IQ.into());
            return;
        }
        self.feed(Held::EndScan).ok();
    }

    /// An attitude reading, for the antenna-motion compensation.
    pub fn attitude(&mut self, a: Attitude) {
        self.feed(Held::Attitude(a)).ok();
    }

    /// Own ship's speed (m/s) and course (degrees true) over ground.
    pub fn ownship(&mut self, speed_mps: f64, course_deg: f64) {
        self.feed(Held::Ownship(speed_mps, course_deg)).ok();
    }

    /// A sweep (its I/Q, if it has any, is what the processor reads); the rows of scans it
    /// completes.
    pub fn sweep(&mut self, s: &Sweep) -> Result<Vec<TargetRow>, String> {
        match &mut self.state {
            State::Running(p) => {
                if p.scan_sweeps() >= MAX_SCAN || p.scan_bytes() >= MAX_SCAN_BYTES {
                    p.end_scan();
                }
                Ok(p.push(s)?.unwrap_or_default())
            }
            State::Calibrating { .. } if s.iq.is_none() => {
                self.refused_early += 1;
                Ok(Vec::new())
            }
            State::Calibrating { .. } => self.feed(Held::Sweep(s.clone())),
            State::Off | State::Unavailable(_) => Ok(Vec::new()),
        }
    }

    fn feed(&mut self, item: Held) -> Result<Vec<TargetRow>, String> {
        match &mut self.state {
            State::Running(p) => apply(p, item),
            State::Calibrating { held, iq_sweeps } => {
                *iq_sweeps += matches!(&item, Held::Sweep(_)) as usize;
                held.push_back(item);
                // Before the first sweep with I/Q only the latest readings matter: a stream
                // of sensor readings alone is not held without bound.
                if *iq_sweeps == 0 && held.len() > CALIBRATION_SWEEPS {
                    held.pop_front();
                }
                let ready = *iq_sweeps >= CALIBRATION_SWEEPS
                    || (*iq_sweeps > 0 && (matches!(self.setup, DopplerSetup::Given(_)) || held.len() > MAX_HELD));
                if ready { self.start() } else { Ok(Vec::new()) }
            }
            State::Off | State::Unavailable(_) => Ok(Vec::new()),
        }
    }

    /// Builds the processor from what has been held and feeds it all through; the rows that
    /// gives. Without what it needs the stage becomes unavailable, with the reason.
    fn start(&mut self) -> Result<Vec<TargetRow>, String> {
        if !matches!(self.state, State::Calibrating { .. }) {
            return Ok(Vec::new());
        }
        let State::Calibrating { held, .. } = std::mem::replace(&mut self.state, State::Off) else {
            return Ok(Vec::new());
        };
        let with_iq =
            || held.iter().filter_map(|h| if let Held::Sweep(s) = h { s.iq.as_ref().map(|_| s) } else { None });
        let Some(first) = with_iq().next() else {
            self.state = State::Unavailable(NO_IQ.into());
            return Ok(Vec::new());
        };
        let samples = first.amplitude.len();
        let config = match (&self.setup, self.radar) {
            (DopplerSetup::Given(c), _) => c.clone(),
            (DopplerSetup::FromInput { lag, lever_arm, threshold }, Some(radar)) => {
                let noise = crate::doppler::replay::noise_level(with_iq().take(CALIBRATION_SWEEPS));
                DopplerConfig::new(
                    (radar.frequency_hz, radar.prf_hz, radar.beamwidth_deg),
                    *lag,
                    threshold.unwrap_or(DopplerConfig::threshold_for_noise(noise)),
                    lever_arm.unwrap_or(DEFAULT_LEVER_ARM),
                )
            }
            (DopplerSetup::FromInput { .. }, None) => {
                self.state =
                    State::Unavailable("it does not say the radar's frequency and PRF (no radar record)".into());
                return Ok(Vec::new());
            }
            (DopplerSetup::Off, _) => return Ok(Vec::new()),
        };
        let mut p = Box::new(DopplerProcessor::new(config, samples, self.ctx.as_ref()));
        for &(range_m, bearing_deg) in &self.operator {
            p.add_operator_target(range_m, bearing_deg);
        }
        let mut rows = Vec::new();
        for item in held {
            rows.extend(apply(&mut p, item)?);
        }
        self.state = State::Running(p);
        Ok(rows)
    }

    /// At the end of the input: starts the processor if it was still waiting, and flushes
    /// the scans held for attitude.
    pub fn finish(&mut self) -> Result<Vec<TargetRow>, String> {
        let mut rows = self.start()?;
        if let State::Running(p) = &mut self.state {
            rows.extend(p.finish()?);
        }
        Ok(rows)
    }

    /// Measures a target where the operator points from the next scan on; its id, or None
    /// when this input gives no Doppler.
    pub fn add_operator_target(&mut self, range_m: f64, bearing_deg: f64) -> Option<u32> {
        match &mut self.state {
            State::Running(p) => Some(p.add_operator_target(range_m, bearing_deg)),
            State::Calibrating { .. } => {
                self.operator.push((range_m, bearing_deg));
                Some(OPERATOR_IDS + self.operator.len() as u32 - 1)
            }
            State::Off | State::Unavailable(_) => None,
        }
    }

    /// Why there are no rows, when there cannot be any.
    pub fn unavailable(&self) -> Option<&str> {
        match &self.state {
            State::Unavailable(why) => Some(why),
            State::Off => Some("Doppler processing is off"),
            _ => None,
        }
    }

    /// The processor, once it has been set up.
    pub fn processor(&self) -> Option<&DopplerProcessor> {
        match &self.state {
            State::Running(p) => Some(p),
            _ => None,
        }
    }

    /// Sweeps the processor refused: no I/Q, or a sample count other than the first's.
    pub fn refused(&self) -> u64 {
        self.refused_early + self.processor().map_or(0, |p| p.refused)
    }

    /// The lever arm in use, or the one that will be.
    pub fn lever_arm(&self) -> DVec3 {
        match (&self.state, &self.setup) {
            (State::Running(p), _) => p.config().lever_arm,
            (_, DopplerSetup::Given(c)) => c.lever_arm,
            (_, DopplerSetup::FromInput { lever_arm, .. }) => lever_arm.unwrap_or(DEFAULT_LEVER_ARM),
            (_, DopplerSetup::Off) => DEFAULT_LEVER_ARM,
        }
    }
}

fn apply(p: &mut DopplerProcessor, item: Held) -> Result<Vec<TargetRow>, String> {
    match item {
        Held::Sweep(s) => Ok(p.push(&s)?.unwrap_or_default()),
        Held::EndScan => {
            p.end_scan();
            Ok(Vec::new())
        }
        Held::Attitude(a) => {
            p.push_attitude(a);
            Ok(Vec::new())
        }
        Held::Ownship(speed, course) => {
            p.set_ownship(speed, course);
            Ok(Vec::new())
        }
    }
}
