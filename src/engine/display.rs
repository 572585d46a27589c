//! The engine's display: a `Ppi` built when the first sweep of its source says how many
//! samples a sweep holds (and, unless given, the range), fed in batches, with the last
//! rotation or so kept so that a change of settings redraws the picture at once. Sweeps of
//! other counts and ranges are each drawn at their own scale: the ring grows for a longer
//! sweep, and the display range follows the radar's at the bow unless the user fixed it.

use super::heading::{HeadingChange, North};
use super::own_motion::OwnMotion;
use crate::config::{MAX_RANGE_M, MAX_SAMPLES, Motion, Orientation, PpiConfig};
use crate::gpu::GpuContext;
use crate::gpu::GpuError;
use crate::plan::sound;
use crate::ppi::{Ppi, PpiError};
use crate::sweep::Sweep;
use std::collections::VecDeque;

/// Where a display runs.
#[derive(Clone, Debug)]
pub enum DisplayBackend {
    /// The CPU reference.
    Cpu,
    /// The GPU, on this device.
    Gpu(Box<GpuContext>),
}

/// How to build a display.
#[derive(Clone, Debug)]
pub struct DisplaySetup {
    /// Its settings; `samples` comes from the first sweep drawn (the ring grows for longer
    /// ones), and `display_range_m` too when `range_from_input` is set.
    pub config: PpiConfig,
    /// Take the display range from the radar: the first sweep's range, then the range the
    /// radar has changed to, at the next pass of the bow (off once the user sets a range).
    pub range_from_input: bool,
    /// Where it draws.
    pub backend: DisplayBackend,
    /// North-up falls back to head-up while the heading has failed (none for
    /// `HEADING_STALE_S`, or none at all), and returns when it is back, each change an alarm
    /// (`Step::heading_change`), as MSC.192(79) asks; off, north-up refuses heading-less
    /// sweeps (counted in `no_heading`).
    pub auto_orientation: bool,
}

impl DisplaySetup {
    /// A display of `size` pixels at the radar's own range, on `backend`, north-up falling
    /// back to head-up without a heading.
    pub fn new(size: u32, backend: DisplayBackend) -> Self {
        DisplaySetup { config: PpiConfig::new(size, 1.0, 1), range_from_input: true, backend, auto_orientation: true }
    }
}

/// Sweeps kept for a redraw before a rotation's length is known, and at most.
const HISTORY_DEFAULT: usize = 4096;
const HISTORY_MAX: usize = 16_384;
/// Samples the history holds at most (a rotation of very long sweeps is cut to this), and
/// the radar's Doppler marks of a rotation too.
const HISTORY_BYTES: usize = 64 << 20;
/// Sweeps in a row that must share a new range before the display follows it.
const RANGE_AGREE: u32 = 16;

pub(crate) struct Display {
    setup: DisplaySetup,
    ppi: Option<Ppi>,
    /// Sweeps waiting to be drawn in one batch.
    pending: Vec<Sweep>,
    history: VecDeque<Sweep>,
    history_len: usize,
    /// Samples in `history`.
    history_bytes: usize,
    /// Sweeps of this rotation that carry the radar's own Doppler marks, and of the last.
    marks: Vec<Sweep>,
    last_marks: Vec<Sweep>,
    /// Degrees subtracted from each heading as it is drawn: course-up turns north-up this way.
    up_deg: f64,
    /// Sweeps before the display existed that no display could be built from.
    pub(crate) unusable: u64,
    /// The radar's range now: the last sound sweep's, metres, and how many sweeps in a row
    /// have had it.
    radar_range: Option<(f32, u32)>,
    /// Samples in `marks`.
    marks_bytes: usize,
    /// The widest ring this device could not build, less one (growth stops there).
    width_ceiling: u32,
    /// The orientation asked for (the drawn one differs while `fallen_back`).
    wanted: Orientation,
    /// Drawing head-up because north-up was asked and the heading failed.
    fallen_back: bool,
    /// Own ship's movement, for true trails and true motion.
    own: OwnMotion,
}

impl Display {
    pub(crate) fn new(setup: DisplaySetup) -> Self {
        Display {
            wanted: setup.config.orientation,
            fallen_back: false,
            own: OwnMotion::default(),
            setup,
            ppi: None,
            pending: Vec::new(),
            history: VecDeque::new(),
            history_len: HISTORY_DEFAULT,
            history_bytes: 0,
            marks: Vec::new(),
            last_marks: Vec::new(),
            up_deg: 0.0,
            unusable: 0,
            radar_range: None,
            marks_bytes: 0,
            width_ceiling: MAX_SAMPLES,
        }
    }

    pub(crate) fn ppi(&self) -> Option<&Ppi> {
        self.ppi.as_ref()
    }

    pub(crate) fn ppi_mut(&mut self) -> Option<&mut Ppi> {
        self.ppi.as_mut()
    }

    /// Own ship's velocity over ground from the log (true trails and true motion).
    pub(crate) fn own_velocity(&mut self, t_s: f64, speed_mps: f64, course_deg: f64) {
        self.own.velocity(t_s, speed_mps, course_deg);
    }

    /// One sweep of the display's source (without its I/Q).
    pub(crate) fn push(&mut self, sweep: Sweep) -> Result<(), PpiError> {
        self.own.advance(sweep.time_s);
        if !self.fit(&sweep)? {
            return Ok(());
        }
        if sound(&sweep) {
            let range = display_range(&sweep);
            self.radar_range = match self.radar_range {
                Some((r, n)) if r == range => Some((r, n.saturating_add(1))),
                _ => Some((range, 1)),
            };
        }
        // At most a long rotation's worth: an antenna that never passes the bow (a sector
        // scan) does not grow the list.
        if !sweep.doppler.is_empty() && self.marks.len() < HISTORY_MAX && self.marks_bytes < HISTORY_BYTES {
            self.marks_bytes += sweep.amplitude.len() + sweep.doppler.len() * 4;
            self.marks.push(sweep.clone());
        }
        self.pending.push(sweep);
        let batch = self.ppi.as_ref().map_or(256, |p| p.config().max_batch as usize);
        if self.pending.len() >= batch {
            self.flush()?;
        }
        Ok(())
    }

    /// Builds the display at the first sweep it can be built from, and again wider when a
    /// sweep holds more samples than its ring (doubling, up to `MAX_SAMPLES`, so a stream
    /// of ever longer sweeps rebuilds it a few times at most). False when the sweep can build
    /// none (no samples, no range or an absurd one: counted as unusable).
    fn fit(&mut self, sweep: &Sweep) -> Result<bool, PpiError> {
        let n = sweep.amplitude.len() as u32;
        let Some(ppi) = &self.ppi else {
            let mut config = self.setup.config.clone();
            config.samples = n;
            if self.setup.range_from_input {
                config.display_range_m = display_range(sweep);
            }
            return match self.build(config) {
                Ok(ppi) => {
                    self.ppi = Some(ppi);
                    Ok(true)
                }
                // The sweep's fault, not the setup's (a count or range no display, or not this
                // device, can take): the next good one builds the display.
                Err(PpiError::Config(_)) if self.setup_valid() => {
                    self.unusable += 1;
                    Ok(false)
                }
                Err(PpiError::Gpu(GpuError::Limit(_))) if self.setup_builds() => {
                    self.unusable += 1;
                    Ok(false)
                }
                Err(e) => Err(e),
            };
        };
        let width = ppi.config().samples;
        // Only a sound sweep widens the ring: a damaged one is skipped by the planner anyway.
        if n > width && n <= self.width_ceiling && sound(sweep) {
            let mut config = ppi.config().clone();
            config.samples = n.max(width.saturating_mul(2)).min(self.width_ceiling);
            match self.rebuild(config.clone()) {
                Ok(()) => {}
                // Wider than this device can take: the display stays as it is, never tries
                // that width again, and the sweep is skipped as too long (by the planner).
                Err(PpiError::Gpu(GpuError::Limit(_))) => self.width_ceiling = config.samples - 1,
                Err(e) => return Err(e),
            }
        }
        Ok(true)
    }

    /// True when the setup's own settings build on this device (with one sample of a 1 m
    /// range), so a device limit met at the first sweep is the sweep's fault.
    fn setup_builds(&self) -> bool {
        let mut c = self.setup.config.clone();
        c.samples = 1;
        if self.setup.range_from_input {
            c.display_range_m = 1.0;
        }
        self.build(c).is_ok()
    }

    /// The display built again with `config`, the sweeps kept redrawn on it; its counters
    /// carry on from the old one's (the redrawn sweeps were counted once already).
    fn rebuild(&mut self, config: PpiConfig) -> Result<(), PpiError> {
        self.flush()?;
        let mut ppi = self.build(config)?;
        place_own_ship(&mut ppi, &mut self.own, self.up_deg);
        push_turned(&mut ppi, self.history.make_contiguous(), self.up_deg);
        if let Some(old) = &self.ppi {
            ppi.carry_counters(old.counters());
        }
        let error = ppi.take_error();
        self.ppi = Some(ppi);
        error.map_or(Ok(()), |e| Err(e.into()))
    }

    /// True when the setup's own settings are good (so a failed build is the sweep's fault).
    fn setup_valid(&self) -> bool {
        let mut c = self.setup.config.clone();
        c.samples = 1;
        if self.setup.range_from_input {
            c.display_range_m = 1.0;
        }
        c.validate().is_ok()
    }

    fn build(&self, config: PpiConfig) -> Result<Ppi, PpiError> {
        match &self.setup.backend {
            DisplayBackend::Cpu => Ppi::new_cpu(config),
            DisplayBackend::Gpu(ctx) => Ppi::new_gpu(config, ctx),
        }
    }

    /// Draws the sweeps waiting; an error the GPU reported doing so.
    pub(crate) fn flush(&mut self) -> Result<(), PpiError> {
        if self.ppi.as_mut().is_some_and(|p| place_own_ship(p, &mut self.own, self.up_deg))
            && let Some(config) = self.ppi.as_ref().map(|p| p.config().clone())
        {
            // True motion reset: the picture is drawn again around own ship's new place.
            self.rebuild(config)?;
        }
        let mut error = None;
        if let Some(ppi) = &mut self.ppi {
            push_turned(ppi, &self.pending, self.up_deg);
            error = ppi.take_error();
        }
        self.keep_drawn();
        error.map_or(Ok(()), |e| Err(e.into()))
    }

    /// Records the sweeps waiting into the caller's encoder (see `Ppi::push_encoded`).
    pub(crate) fn encode(&mut self, encoder: &mut wgpu::CommandEncoder) -> Result<(), PpiError> {
        if let Some(ppi) = &mut self.ppi {
            if self.up_deg == 0.0 {
                ppi.push_encoded(encoder, &self.pending)?;
            } else {
                let copies: Vec<Sweep> = self.pending.iter().map(|s| turned(s, self.up_deg)).collect();
                ppi.push_encoded(encoder, &copies)?;
            }
            if let Some(e) = ppi.take_error() {
                return Err(e.into());
            }
        }
        self.keep_drawn();
        Ok(())
    }

    /// Moves the sweeps just drawn into the history: about the last rotation.
    fn keep_drawn(&mut self) {
        self.history_bytes += self.pending.iter().map(|s| s.amplitude.len()).sum::<usize>();
        self.history.extend(self.pending.drain(..));
        while self.history.len() > self.history_len || self.history_bytes > HISTORY_BYTES {
            let Some(old) = self.history.pop_front() else { break };
            self.history_bytes -= old.amplitude.len();
        }
    }

    /// The antenna passed the bow: the rotation's marks become the last rotation's, and the
    /// display range follows the radar's when the user has not fixed one (a radar changes
    /// range mid-stream; following at the bow redraws at most once a rotation).
    pub(crate) fn bow_pass(&mut self, sweeps_per_rotation: Option<usize>) -> Result<(), PpiError> {
        self.flush()?;
        self.last_marks = std::mem::take(&mut self.marks);
        self.marks_bytes = 0;
        if let Some(n) = sweeps_per_rotation {
            self.history_len = (n + n / 8 + 2).min(HISTORY_MAX);
        }
        // A range the last RANGE_AGREE sweeps agree on: one damaged sweep does not move it.
        let radar = self.radar_range.filter(|&(_, n)| n >= RANGE_AGREE && self.setup.range_from_input);
        if let (Some((range, _)), Some(ppi)) = (radar, &self.ppi)
            && range != ppi.config().display_range_m
        {
            let config = PpiConfig { display_range_m: range, ..ppi.config().clone() };
            self.rebuild(config)?;
        }
        Ok(())
    }

    /// The sweeps with the radar's own Doppler marks of the last whole rotation (of the one
    /// in progress before the first pass of the bow).
    pub(crate) fn radar_marks(&self) -> &[Sweep] {
        if self.last_marks.is_empty() { &self.marks } else { &self.last_marks }
    }

    /// The radar's range now (the last sound sweep's), metres.
    pub(crate) fn radar_range_m(&self) -> Option<f32> {
        self.radar_range.map(|(r, _)| r)
    }

    /// Whether the display draws head-up for want of the heading north-up needs.
    pub(crate) fn fallen_back(&self) -> bool {
        self.fallen_back
    }

    /// The display's settings as asked for: its orientation the one wanted, not the head-up
    /// drawn while the heading has failed (a caller changing one setting passes this back).
    pub(crate) fn asked_config(&self) -> Option<PpiConfig> {
        self.ppi.as_ref().map(|p| PpiConfig { orientation: self.wanted, ..p.config().clone() })
    }

    /// Turns the fall-back to head-up on or off; off while fallen back, north-up is drawn
    /// again (refusing heading-less sweeps).
    pub(crate) fn set_auto_orientation(&mut self, on: bool) -> Result<(), PpiError> {
        self.setup.auto_orientation = on;
        if on || !self.fallen_back {
            return Ok(());
        }
        self.fallen_back = false;
        match self.asked_config() {
            Some(config) => self.rebuild(config),
            None => {
                self.setup.config.orientation = self.wanted;
                Ok(())
            }
        }
    }

    /// An admitted sweep's heading (its north; None without one): with `auto_orientation`,
    /// north-up falls back to head-up when it fails and returns when it is back.
    pub(crate) fn heading(&mut self, t_s: f64, north: Option<North>) -> Result<Option<HeadingChange>, PpiError> {
        let has = north.is_some();
        if !self.setup.auto_orientation || self.wanted != Orientation::NorthUp || has != self.fallen_back {
            return Ok(None);
        }
        self.fallen_back = !has;
        let drawn = if has { Orientation::NorthUp } else { Orientation::HeadUp };
        match &self.ppi {
            Some(ppi) => {
                let config = PpiConfig { orientation: drawn, ..ppi.config().clone() };
                self.rebuild(config)?;
            }
            None => self.setup.config.orientation = drawn,
        }
        Ok(Some(HeadingChange { t_s, lost: !has, drawn }))
    }

    /// Builds the display again with `config` (its sample count kept), turned by `up_deg`,
    /// and redraws what the history holds. North-up asked while the heading has failed is
    /// drawn head-up until it is back.
    pub(crate) fn reconfigure(&mut self, mut config: PpiConfig, up_deg: f64) -> Result<(), PpiError> {
        self.flush()?;
        self.up_deg = up_deg;
        self.wanted = config.orientation;
        if self.wanted != Orientation::NorthUp {
            self.fallen_back = false;
        }
        if self.fallen_back {
            config.orientation = Orientation::HeadUp;
        }
        let Some(old) = &self.ppi else {
            // Before the first sweep: a range given now stands; otherwise the first sweep's.
            self.setup.range_from_input &= config.display_range_m == self.setup.config.display_range_m;
            self.setup.config = config;
            return Ok(());
        };
        config.samples = old.config().samples;
        if config.display_range_m != old.config().display_range_m {
            // The user chose a range: it no longer follows the radar's.
            self.setup.range_from_input = false;
        }
        self.rebuild(config)
    }
}

/// Tells the display where own ship is (true trails, true motion; north-stabilised pictures
/// only: head-up draws them relative); true when true motion was reset.
fn place_own_ship(ppi: &mut Ppi, own: &mut OwnMotion, up_deg: f64) -> bool {
    let motion = ppi.config().motion;
    if motion == Motion::Relative || ppi.config().orientation != Orientation::NorthUp {
        return false;
    }
    let (offsets, reset) = own.offsets(motion, &ppi.geometry(), up_deg);
    ppi.set_motion(offsets.origin_px, offsets.ground_px);
    reset
}

/// Draws sweeps, their headings turned by `up_deg` (copies only when it is not zero).
fn push_turned(ppi: &mut Ppi, sweeps: &[Sweep], up_deg: f64) {
    if up_deg == 0.0 {
        ppi.push(sweeps);
        return;
    }
    let turned: Vec<Sweep> = sweeps.iter().map(|s| turned(s, up_deg)).collect();
    ppi.push(&turned);
}

/// A copy of the sweep with its heading turned by `up_deg`.
fn turned(s: &Sweep, up_deg: f64) -> Sweep {
    Sweep { heading_deg: s.heading_deg.map(|h| (h as f64 - up_deg).rem_euclid(360.0) as f32), ..s.clone() }
}

/// The range a display of this sweep's radar shows: the one the operator selected where the
/// radar says it (and it is plausible), else the range of the sweep's last sample.
fn display_range(sweep: &Sweep) -> f32 {
    let plausible = |r: &f32| *r > 0.0 && *r <= MAX_RANGE_M;
    sweep.selected_range_m.filter(plausible).unwrap_or(sweep.range_m)
}
