//! The engine: the one place where events become pictures and target rows.
//!
//! Events arrive one at a time from any source (`ingest::input::Input`: a capture, a
//! recording, live UDP, the simulator) — sweeps, heading, attitude, own ship's velocity, the
//! radar's settings. The engine
//!
//! 1. admits the sweeps of the one source its display draws (`sources`), counting others;
//! 2. gives a sweep without its own heading the compass's, while fresh (`heading`: true, or
//!    magnetic turned true by the variation, or said to be magnetic), and falls the display
//!    back to head-up when the heading fails;
//! 3. tracks the antenna's rotations (`rotation`: the only bow-pass detector there is);
//! 4. feeds the Doppler processor (`doppler`): sweeps with I/Q, attitude, own ship's
//!    velocity, the ends of scans;
//! 5. tracks targets (`tracking`, when set up): plots from each rotation's video, joined to
//!    the Doppler rows of the same rotation, into the tracker (`crate::track`);
//! 6. draws the sweeps in batches on its display (`display`: a `Ppi`, built when the first
//!    sweep says its sample count), keeping about a rotation to redraw after a change.
//!
//! Each `push` says what happened (`Step`): whether the sweep was drawn, the pass of the
//! bow it made, the Doppler rows of scans completed, and the tracker's reports and alarms.
//! The commands, the viewer and the replays are loops over an input that push into an
//! engine. A second display (range B beside range A) plugs in here: another consumer of the
//! admitted sweeps, fed in step 6's place.
//!
//! ```
//! use radar_ppi::cli::{ScenarioRun, scenario_input};
//! use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig};
//!
//! let toml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenarios/harbour.toml"))?;
//! let scenario = radar_ppi::Scenario::parse(&toml)?;
//! let input = scenario_input(scenario, ScenarioRun { rotations: Some(1), iq: false });
//! let mut engine = Engine::new(EngineConfig::default()).with_display(DisplaySetup::new(256, DisplayBackend::Cpu));
//! for event in input {
//!     let step = engine.push(event)?;
//!     if step.bow.is_some_and(|b| b.rotations >= 1) {
//!         break;
//!     }
//! }
//! engine.finish()?;
//! let image = engine.image()?.expect("a sweep was drawn");
//! // Own ship at the centre of the 256 px raster; every sweep of the rotation drawn.
//! assert_eq!(image.get_pixel(128, 128).0[3], 255);
//! assert_eq!(engine.display().unwrap().counters().skipped(), 0);
//! assert_eq!(engine.rotation().rotations(), 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod display;
pub mod doppler;
pub mod heading;
mod own_motion;
pub mod rotation;
pub mod sources;
pub mod tracking;

pub use display::{DisplayBackend, DisplaySetup};
pub use doppler::{DEFAULT_LEVER_ARM, DopplerSetup};
pub use heading::{HEADING_STALE_S, HeadingChange, North};
pub use rotation::{BowPass, RotationTracker};
pub use sources::{SourceChoice, Sources};
pub use tracking::{TrackSetup, TrackStage};

use crate::config::PpiConfig;
use crate::doppler::processor::TargetRow;
use crate::event::Event;
use crate::gpu::{GpuContext, GpuError};
use crate::ppi::{Ppi, PpiError};
use crate::sweep::Sweep;
use crate::track::{Alarm, TrackReport, tracker::ScanOutcome};
use display::Display;
use doppler::DopplerStage;

/// What an engine is built from.
#[derive(Clone, Debug, Default)]
pub struct EngineConfig {
    /// The source its display draws and its Doppler processor reads.
    pub source: SourceChoice,
    /// Whether, and how, the Doppler processor runs.
    pub doppler: DopplerSetup,
    /// The device the Doppler processor's pulse-pair pass runs on; the CPU when None.
    pub doppler_gpu: Option<GpuContext>,
    /// Whether, and how, targets are tracked (off when None).
    pub tracking: Option<TrackSetup>,
}

/// Why the engine could not go on.
#[derive(Debug, thiserror::Error)]
pub enum EngineError {
    /// The display could not be built or changed (a setting, or the GPU).
    #[error("display: {0}")]
    Display(#[from] PpiError),
    /// This engine was built without a display.
    #[error("this engine has no display")]
    NoDisplay,
    /// The Doppler processor failed (its GPU pass).
    #[error("doppler: {0}")]
    Doppler(String),
    /// The GPU reported an error while drawing.
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

/// What one event did.
#[derive(Clone, Debug, Default)]
pub struct Step {
    /// The event was a sweep of the chosen source (drawn, if there is a display).
    pub admitted: bool,
    /// The sweep passed the bow.
    pub bow: Option<BowPass>,
    /// Rows of Doppler scans this event completed.
    pub rows: Vec<TargetRow>,
    /// Reports of the tracker's scans this event completed (every track, each scan's end).
    pub tracks: Vec<TrackReport>,
    /// Alarms those scans raised.
    pub alarms: Vec<Alarm>,
    /// The display fell back to head-up as the heading failed, or went back as it returned.
    pub heading_change: Option<HeadingChange>,
}

impl Step {
    fn add(&mut self, outcomes: Vec<ScanOutcome>) {
        for o in outcomes {
            self.tracks.extend(o.reports);
            self.alarms.extend(o.alarms);
        }
    }
}

/// Own ship as the sensors last said.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ownship {
    /// Degrees: the compass's, or the last sweep's own; from the north `north` says.
    pub heading_deg: Option<f64>,
    /// The north the heading is from (magnetic only when no variation is known).
    pub north: Option<North>,
    /// Course over ground, degrees true.
    pub course_deg: Option<f64>,
    /// Speed over ground, m/s.
    pub speed_mps: Option<f64>,
    /// The last position fix: latitude, longitude, degrees.
    pub position_deg: Option<[f64; 2]>,
}

/// See the module docs.
pub struct Engine {
    sources: Sources,
    rotation: RotationTracker,
    ownship: Ownship,
    /// The heading readings sweeps without their own get theirs from.
    compass: heading::Compass,
    /// The last log reading: (time, speed m/s, course degrees true).
    log: Option<(f64, f64, f64)>,
    doppler: DopplerStage,
    tracking: Option<TrackStage>,
    display: Option<Display>,
    /// Sweeps before this time are not drawn (`draw_from`).
    draw_from_s: f64,
}

impl Engine {
    /// An engine without a display (add one with `with_display`).
    pub fn new(config: EngineConfig) -> Self {
        Engine {
            sources: Sources::new(config.source),
            rotation: RotationTracker::new(),
            ownship: Ownship::default(),
            compass: heading::Compass::default(),
            log: None,
            doppler: DopplerStage::new(config.doppler, config.doppler_gpu),
            tracking: config.tracking.map(TrackStage::new),
            display: None,
            draw_from_s: f64::NEG_INFINITY,
        }
    }

    /// Draws only sweeps at or after `t_s`: those before are admitted as ever (sources are
    /// lettered, rotations counted, Doppler and tracking fed) but not drawn, for a caller
    /// drawing a chosen span of a file (`render`'s complete rotations).
    pub fn draw_from(&mut self, t_s: f64) {
        self.draw_from_s = t_s;
    }

    /// The engine with a display, built as `setup` says at the first sweep drawn.
    pub fn with_display(mut self, setup: DisplaySetup) -> Self {
        self.display = Some(Display::new(setup));
        self
    }

    /// One event, in the order the input gives them.
    pub fn push(&mut self, event: Event) -> Result<Step, EngineError> {
        match event {
            Event::Sweep(sweep) => return self.sweep(sweep),
            Event::Heading { t_s, degrees } => {
                self.compass.true_heading(t_s, degrees);
                self.ownship.heading_deg = Some(degrees);
                self.ownship.north = Some(North::True);
                if let Some(t) = &mut self.tracking {
                    t.tracker_mut().own_mut().heading_deg = Some(degrees);
                }
            }
            // The tracker's own ship takes headings from the sweeps, once filled (true or not).
            Event::MagneticHeading { t_s, degrees } => self.compass.magnetic_heading(t_s, degrees),
            Event::Variation { degrees, .. } => self.compass.variation(degrees),
            Event::Attitude(a) => self.doppler.attitude(a),
            Event::Velocity { t_s, speed_mps, course_deg } => {
                self.ownship.speed_mps = Some(speed_mps);
                self.ownship.course_deg = Some(course_deg);
                self.log = Some((t_s, speed_mps, course_deg));
                self.doppler.ownship(speed_mps, course_deg);
                if let Some(d) = &mut self.display {
                    d.own_velocity(t_s, speed_mps, course_deg);
                }
                if let Some(t) = &mut self.tracking {
                    t.tracker_mut().own_mut().velocity(t_s, speed_mps, course_deg);
                }
            }
            Event::Radar(info) => self.doppler.radar(info),
            Event::Position { t_s, lat_deg, lon_deg } => {
                self.ownship.position_deg = Some([lat_deg, lon_deg]);
                if let Some(t) = &mut self.tracking
                    && lat_deg.is_finite()
                    && lon_deg.is_finite()
                {
                    t.tracker_mut().own_mut().fix = Some(crate::track::ownship::Fix { t_s, lat_deg, lon_deg });
                }
            }
        }
        Ok(Step::default())
    }

    /// `push` for a caller that keeps the event (a writer): the engine copies only what it
    /// keeps, so with neither display nor Doppler a sweep is not copied at all.
    pub fn push_ref(&mut self, event: &Event) -> Result<Step, EngineError> {
        match event {
            Event::Sweep(s)
                if self.display.is_none() && self.tracking.is_none() && self.doppler.unavailable().is_some() =>
            {
                if !self.sources.admit(s.source) {
                    return Ok(Step::default());
                }
                let mut step = Step { admitted: true, ..Default::default() };
                step.bow = self.track(s, None, &mut step)?;
                Ok(step)
            }
            other => self.push(other.clone()),
        }
    }

    fn sweep(&mut self, mut sweep: Sweep) -> Result<Step, EngineError> {
        if !self.sources.admit(sweep.source) {
            return Ok(Step::default());
        }
        let north = self.compass.fill(&mut sweep);
        let mut step = Step { admitted: true, ..Default::default() };
        if let Some(d) = &mut self.display {
            step.heading_change = d.heading(sweep.time_s, north)?;
        }
        step.bow = self.track(&sweep, north, &mut step)?;
        step.rows = self.doppler.sweep(&sweep).map_err(EngineError::Doppler)?;
        if let Some(t) = &mut self.tracking {
            let joined = t.rows(&step.rows, &self.doppler);
            step.add(joined);
            let closed = t.sweep(&sweep, &self.doppler);
            step.add(closed);
        }
        if let Some(d) = &mut self.display
            && sweep.time_s >= self.draw_from_s
        {
            sweep.iq = None;
            d.push(sweep)?;
        }
        Ok(step)
    }

    /// Own ship's heading and the rotation from an admitted sweep; at a pass of the bow the
    /// Doppler and tracking scans end and the display starts its next rotation.
    fn track(&mut self, sweep: &Sweep, north: Option<North>, step: &mut Step) -> Result<Option<BowPass>, EngineError> {
        if let Some(h) = sweep.heading_deg {
            self.ownship.heading_deg = Some(h as f64);
            self.ownship.north = Some(north.unwrap_or(North::True));
            if let Some(t) = &mut self.tracking {
                t.tracker_mut().own_mut().heading_deg = Some(h as f64);
            }
        }
        let bow = self.rotation.observe(sweep.azimuth_deg, sweep.time_s);
        if bow.is_some() {
            self.doppler.end_scan();
            if let Some(t) = &mut self.tracking {
                step.add(t.end_scan(&self.doppler));
            }
            let per_rotation = self.rotation.sweeps_per_rotation();
            if let Some(d) = &mut self.display {
                d.bow_pass(per_rotation)?;
            }
        }
        Ok(bow)
    }

    /// The end of the input: draws what waits and processes the scans still waiting for
    /// attitude; their rows, and the tracker's scans that waited for them.
    pub fn finish(&mut self) -> Result<Step, EngineError> {
        if let Some(d) = &mut self.display {
            d.flush()?;
            if let Some(p) = d.ppi_mut() {
                p.flush();
                if let Some(e) = p.take_error() {
                    return Err(e.into());
                }
            }
        }
        let mut step = Step { rows: self.doppler.finish().map_err(EngineError::Doppler)?, ..Default::default() };
        if let Some(t) = &mut self.tracking {
            let joined = t.rows(&step.rows, &self.doppler);
            step.add(joined);
            step.add(t.finish(&self.doppler));
        }
        Ok(step)
    }

    /// Draws the sweeps waiting for a full batch (before reading the picture mid-stream).
    pub fn flush_display(&mut self) -> Result<(), EngineError> {
        match &mut self.display {
            Some(d) => Ok(d.flush()?),
            None => Ok(()),
        }
    }

    /// Records the sweeps waiting for a full batch into the caller's command encoder instead
    /// of submitting them (a plotter's frame: the PPI drawn in order with its own passes); the
    /// caller submits the encoder before its next call on this engine.
    pub fn encode_display(&mut self, encoder: &mut wgpu::CommandEncoder) -> Result<(), EngineError> {
        match &mut self.display {
            Some(d) => Ok(d.encode(encoder)?),
            None => Ok(()),
        }
    }

    /// The display's picture, once a sweep has been drawn (waits for the GPU).
    pub fn image(&mut self) -> Result<Option<image::RgbaImage>, EngineError> {
        self.flush_display()?;
        match self.display() {
            Some(p) => Ok(Some(p.image()?)),
            None => Ok(None),
        }
    }

    /// The display, once its first sweep has built it.
    pub fn display(&self) -> Option<&Ppi> {
        self.display.as_ref()?.ppi()
    }

    /// The display, for changes that apply in place (palette, gain, trails).
    pub fn display_mut(&mut self) -> Option<&mut Ppi> {
        self.display.as_mut()?.ppi_mut()
    }

    /// Builds the display again with other settings (its sample count kept), turned so that
    /// true bearing `up_deg` is up in north-up (course-up; 0 otherwise), and redraws the
    /// sweeps it keeps (about the last rotation).
    pub fn reconfigure_display(&mut self, config: PpiConfig, up_deg: f64) -> Result<(), EngineError> {
        match &mut self.display {
            Some(d) => Ok(d.reconfigure(config, up_deg)?),
            None => Err(EngineError::NoDisplay),
        }
    }

    /// The range the radar is set to now (its last sound sweep's), metres: what a display
    /// states beside its own range scale.
    pub fn radar_range_m(&self) -> Option<f32> {
        self.display.as_ref()?.radar_range_m()
    }

    /// Whether the display draws head-up because north-up was asked and the heading failed.
    pub fn heading_failed(&self) -> bool {
        self.display.as_ref().is_some_and(|d| d.fallen_back())
    }

    /// The display's settings as asked for (`display().config()` is what is drawn: head-up
    /// while the heading has failed): the base for a change passed to `reconfigure_display`.
    pub fn display_settings(&self) -> Option<PpiConfig> {
        self.display.as_ref()?.asked_config()
    }

    /// Whether north-up falls back to head-up while the heading has failed (see
    /// `DisplaySetup::auto_orientation`).
    pub fn set_auto_orientation(&mut self, on: bool) -> Result<(), EngineError> {
        match &mut self.display {
            Some(d) => Ok(d.set_auto_orientation(on)?),
            None => Err(EngineError::NoDisplay),
        }
    }

    /// The sweeps carrying the radar's own Doppler marks (HALO VelocityTrack) of the last
    /// whole rotation drawn.
    pub fn radar_marks(&self) -> &[Sweep] {
        self.display.as_ref().map_or(&[], |d| d.radar_marks())
    }

    /// Measures a target where the operator points (range m, true bearing °) every scan from
    /// now on; its id, or None when the input gives no Doppler.
    pub fn add_operator_target(&mut self, range_m: f64, bearing_deg: f64) -> Option<u32> {
        self.doppler.add_operator_target(range_m, bearing_deg)
    }

    /// The rotations of the chosen source's antenna so far.
    pub fn rotation(&self) -> &RotationTracker {
        &self.rotation
    }

    /// The sources seen, and which is drawn.
    pub fn sources(&self) -> &Sources {
        &self.sources
    }

    /// Own ship as the sensors last said.
    pub fn ownship(&self) -> Ownship {
        self.ownship
    }

    /// Starts tracking targets as `setup` says from the next sweep on (the rotation in
    /// progress is its first, partial scan), own ship as the sensors last said; or stops
    /// (None). For an embedder that turns it on after the engine was built.
    pub fn set_tracking(&mut self, setup: Option<TrackSetup>) {
        self.tracking = setup.map(TrackStage::new);
        if let Some(t) = &mut self.tracking {
            let own = t.tracker_mut().own_mut();
            own.heading_deg = self.ownship.heading_deg;
            if let Some((t_s, speed_mps, course_deg)) = self.log {
                own.velocity(t_s, speed_mps, course_deg);
            }
        }
    }

    /// The tracking stage, when the engine tracks: its tracker's tracks, reports and alarms.
    pub fn tracking(&self) -> Option<&TrackStage> {
        self.tracking.as_ref()
    }

    /// The tracking stage, to acquire and cancel tracks, acknowledge alarms, set zones.
    pub fn tracking_mut(&mut self) -> Option<&mut TrackStage> {
        self.tracking.as_mut()
    }

    /// The Doppler stage: whether it runs, why not, its processor.
    pub fn doppler(&self) -> &doppler::DopplerStage {
        &self.doppler
    }

    /// One line: the sources seen (when there was more than one) and what the display did
    /// with the sweeps.
    pub fn summary(&self) -> String {
        let mut parts = Vec::new();
        let sources = self.sources.summary();
        if !sources.is_empty() {
            parts.push(sources);
        }
        if let Some(d) = &self.display {
            if d.unusable > 0 {
                parts.push(format!(
                    "{} sweeps no display could be built from (no samples, or no range) skipped",
                    d.unusable
                ));
            }
            if let Some(p) = d.ppi() {
                parts.push(p.counters().summary());
            }
        }
        parts.join("; ")
    }
}
