//! The viewer's state and its frame: the engine's PPI (drawn by the compute pipeline into a
//! texture on eframe's own wgpu device, shown by egui without a CPU copy), the operator's
//! settings applied to it, the targets, the ship's motion, and the status figures.

use crate::feed::{Batch, Feed, LiveFeed, SharedEngine, Speed, lock};
use crate::heading::HeadingState;
use crate::scales::{self, Units};
use eframe::egui;
use eframe::egui_wgpu::RenderState;
use radar_ppi::doppler::processor::{OPERATOR_IDS, TargetRow};
use radar_ppi::doppler::validity::Compensation;
use radar_ppi::engine::{Engine, Ownship};
use radar_ppi::motion::{Attitude, AttitudeSeries};
use radar_ppi::ship::ShipModel;
use radar_ppi::track::{Alarm, GuardZone, TrackReport, ZoneKind, ZoneReference};
use radar_ppi::{Interpolation, Motion, Orientation, PaletteKind, PpiConfig, Sweep};
use std::collections::{BTreeMap, VecDeque};
use std::sync::MutexGuard;
use std::time::Instant;

/// Which way is up on the screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    NorthUp,
    HeadUp,
    /// Up is the course over ground when it was chosen (re-chosen when the course has turned
    /// more than `COURSE_UP_RESET_DEG` from it), so the picture does not swing with yaw.
    CourseUp,
}

impl View {
    pub fn name(self) -> &'static str {
        match self {
            View::NorthUp => "north-up",
            View::HeadUp => "head-up",
            View::CourseUp => "course-up",
        }
    }

    pub fn next(self) -> View {
        match self {
            View::NorthUp => View::HeadUp,
            View::HeadUp => View::CourseUp,
            View::CourseUp => View::NorthUp,
        }
    }
}

/// How far the course may turn from course-up's reference before the reference is reset.
pub const COURSE_UP_RESET_DEG: f64 = 10.0;

/// An electronic bearing line (bearing, degrees) or variable range marker (metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Marker {
    pub on: bool,
    pub value: f64,
    /// EBL: the bearing is relative to the bow (°R), not true.
    pub relative: bool,
    /// EBL: a floating origin, metres east and north of own ship (None: from own ship).
    pub origin: Option<[f64; 2]>,
}

impl Marker {
    pub fn new(value: f64) -> Self {
        Marker { on: false, value, relative: false, origin: None }
    }

    /// An EBL's true bearing with own ship's heading (a relative one needs it; without one
    /// the picture is head-up and relative is what is drawn).
    pub fn true_bearing(&self, heading_deg: Option<f64>) -> f64 {
        match (self.relative, heading_deg) {
            (true, Some(h)) => scales::wrap360(self.value + h),
            _ => self.value,
        }
    }
}

/// A marker being dragged on the picture.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Drag {
    Ebl(usize),
    Vrm(usize),
}

/// The settings a PPI is built from: units, scale, view, despeckle on, its level, n1, n2,
/// interpolation, motion.
type PipelineKey = (Units, usize, View, bool, u8, u32, u32, Interpolation, Motion);

/// What the operator has set.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub units: Units,
    pub scale: usize,
    pub view: View,
    pub palette: PaletteKind,
    /// Echoes below this level are not shown.
    pub gain: u8,
    pub despeckle: bool,
    pub despeckle_threshold: u8,
    pub n1: u32,
    pub n2: u32,
    pub interpolation: Interpolation,
    /// Trail time constant, seconds (0 = no trails).
    pub trails_s: f32,
    /// Relative or true motion and trails (true ones in north-up and course-up only).
    pub motion: Motion,
    pub doppler_overlay: bool,
    pub ebl: [Marker; 2],
    pub vrm: [Marker; 2],
    pub help: bool,
    /// The side panels shown (each collapses to give the PPI the room).
    pub show_controls: bool,
    pub show_info: bool,
    pub tracking: TrackingSettings,
}

/// The operator's tracking settings: vectors, trails, acquisition, alarm limits, zones.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackingSettings {
    /// Vector length, minutes.
    pub vector_min: f32,
    /// True vectors (over ground), else relative to own ship.
    pub true_vectors: bool,
    pub past_positions: bool,
    pub auto_acquire: bool,
    pub cpa_limit_nm: f64,
    pub tcpa_limit_min: f64,
    /// The two guard zones, each on or off.
    pub zones: [(bool, GuardZone); 2],
}

impl Default for TrackingSettings {
    fn default() -> Self {
        let zone = |inner_nm: f64, outer_nm: f64, from_deg, to_deg| GuardZone {
            inner_m: inner_nm * 1852.0,
            outer_m: outer_nm * 1852.0,
            from_deg,
            to_deg,
            reference: ZoneReference::Bow,
            kind: ZoneKind::Acquisition,
        };
        TrackingSettings {
            vector_min: 6.0,
            true_vectors: true,
            past_positions: true,
            auto_acquire: false,
            cpa_limit_nm: 0.5,
            tcpa_limit_min: 12.0,
            zones: [(false, zone(0.5, 1.0, 315.0, 45.0)), (false, zone(0.25, 0.5, 0.0, 0.0))],
        }
    }
}

impl Settings {
    pub fn new(radar_range_m: f64) -> Self {
        let units = Units::Nautical;
        let scale = scales::initial_index(units, radar_range_m);
        let range = scales::scale(units, scale).range_m;
        Settings {
            units,
            scale,
            view: View::NorthUp,
            palette: PaletteKind::Day,
            gain: 0,
            despeckle: true,
            despeckle_threshold: 32,
            n1: 1,
            n2: 1,
            interpolation: Interpolation::Linear,
            trails_s: 0.0,
            motion: Motion::Relative,
            doppler_overlay: true,
            ebl: [Marker::new(45.0), Marker::new(315.0)],
            vrm: [Marker::new(range / 2.0), Marker::new(range / 4.0)],
            help: false,
            show_controls: true,
            show_info: true,
            tracking: TrackingSettings::default(),
        }
    }

    pub fn range_m(&self) -> f64 {
        scales::scale(self.units, self.scale).range_m
    }

    /// What forces the PPI to be built again (the rest is applied to the running one).
    fn pipeline_key(&self) -> PipelineKey {
        (
            self.units,
            self.scale,
            self.view,
            self.despeckle,
            self.despeckle_threshold,
            self.n1,
            self.n2,
            self.interpolation,
            self.motion,
        )
    }
}

/// The source, and how it is clocked.
pub enum Clock {
    /// On its own thread, paced by the wall clock.
    Live(LiveFeed),
    /// Advanced by `dt_s` of source time every frame (tests, screenshots): deterministic.
    Frames { feed: Box<Feed>, dt_s: f64, paused: bool },
}

/// The figures of the status bar.
#[derive(Clone, Debug, Default)]
pub struct Stats {
    /// Sweeps drawn per second, over the last 2 s.
    pub spokes_per_s: f64,
    /// Frame time, ms, smoothed.
    pub frame_ms: f64,
    /// How far behind the wall clock's schedule the display is, seconds.
    pub lag_s: f64,
    pub sweeps: u64,
    recent: VecDeque<(f64, usize)>,
    last_frame: Option<Instant>,
}

/// The engine's PPI texture as egui sees it.
struct Display {
    /// The engine's texture it shows (a new one after each rebuild).
    texture: wgpu::Texture,
    /// Kept alive for egui's bind group.
    _view: wgpu::TextureView,
    id: egui::TextureId,
    size: u32,
}

pub struct ViewerApp {
    render_state: RenderState,
    /// The engine: source, rotation tracker, Doppler processor and the PPI, shared with the
    /// feed that pushes into it.
    engine: SharedEngine,
    display: Option<Display>,
    built_with: Option<(PipelineKey, u32, Option<u64>)>,
    pub settings: Settings,
    pub clock: Clock,
    pub radar_range_m: f64,
    /// The course-up reference, degrees true.
    pub course_ref_deg: Option<f64>,
    /// Latest row of each target.
    pub targets: BTreeMap<u32, TargetRow>,
    pub selected: Option<u32>,
    /// The tracker's reports of its last scan, and its alarm list.
    pub tracks: Vec<TrackReport>,
    pub alarms: Vec<Alarm>,
    /// Whether north-up fell back for want of heading, its north, and the alarms it raised.
    pub heading: HeadingState,
    /// The EBL or VRM the pointer is dragging.
    pub dragging: Option<Drag>,
    /// What the operator should know about their last acquisition (a click on empty water).
    pub notice: Option<String>,
    /// The tracker's failed manual acquisitions seen so far.
    manual_failed: u64,
    pub selected_track: Option<u32>,
    /// The tracking settings last given to the tracker.
    applied_tracking: Option<TrackingSettings>,
    /// Also list estimates judged invalid.
    pub show_invalid: bool,
    pub doppler_note: Option<String>,
    pub lever_arm: glam::DVec3,
    pub ingest_summary: String,
    pub ingest_bad: u64,
    /// The radar the input named (brand and model), for the status bar.
    pub radar: Option<String>,
    pub attitude: VecDeque<Attitude>,
    pub series: AttitudeSeries,
    pub ownship: Ownship,
    pub ship: Option<ShipModel>,
    pub stats: Stats,
    pub adapter: String,
    /// Source time of the last sweep drawn.
    pub shown_s: f64,
    /// Range (m) and true bearing (°) under the pointer.
    pub cursor: Option<(f64, f64)>,
    /// The radar's own Doppler marks of the last rotation, as an overlay texture.
    pub marks: Option<egui::TextureHandle>,
    pub finished: bool,
    pub error: Option<String>,
    /// egui's context, from the first frame on (for managed textures).
    pub ctx: Option<egui::Context>,
    started: Instant,
    /// Where the PPI was drawn last frame.
    pub last_scope: Option<crate::scope::Scope>,
    /// Seconds a rotation takes, between the last two passes of the bow (2.5 until known).
    pub rotation_s: f64,
    /// The palette egui's theme was last set for.
    pub(crate) themed: Option<PaletteKind>,
}

/// Seconds of attitude kept for the motion panel.
pub const MOTION_WINDOW_S: f64 = 30.0;

impl ViewerApp {
    /// A viewer on eframe's (or the test harness's) wgpu device, reading `clock`'s source.
    pub fn new(
        render_state: &RenderState,
        clock: Clock,
        info: FeedInfo,
        ship: Option<ShipModel>,
    ) -> Result<Self, String> {
        Ok(ViewerApp {
            render_state: render_state.clone(),
            engine: info.engine,
            display: None,
            built_with: None,
            settings: Settings::new(info.radar_range_m),
            clock,
            radar_range_m: info.radar_range_m,
            course_ref_deg: None,
            targets: BTreeMap::new(),
            selected: None,
            tracks: Vec::new(),
            alarms: Vec::new(),
            heading: HeadingState::default(),
            notice: None,
            manual_failed: 0,
            dragging: None,
            selected_track: None,
            applied_tracking: None,
            show_invalid: false,
            doppler_note: info.doppler_note,
            lever_arm: info.lever_arm,
            ingest_summary: info.ingest_summary,
            ingest_bad: info.ingest_bad,
            radar: info.radar,
            attitude: VecDeque::new(),
            series: AttitudeSeries::new(),
            ownship: Ownship::default(),
            ship,
            stats: Stats::default(),
            adapter: info.adapter,
            shown_s: 0.0,
            cursor: None,
            marks: None,
            finished: false,
            error: None,
            ctx: None,
            started: Instant::now(),
            last_scope: None,
            rotation_s: 2.5,
            themed: None,
        })
    }

    /// The egui texture of the PPI, and the raster size it has.
    pub fn ppi_texture(&self) -> Option<(egui::TextureId, u32)> {
        self.display.as_ref().map(|d| (d.id, d.size))
    }

    /// The engine (its display: `engine().display()`), locked.
    pub fn engine(&self) -> MutexGuard<'_, Engine> {
        lock(&self.engine)
    }

    /// Sweeps refused by the display (wrong sample count, bad values, no heading, time back),
    /// and those of other sources.
    pub fn dropped_sweeps(&self) -> u64 {
        let engine = self.engine();
        engine.display().map_or(0, |p| p.counters().skipped()) + engine.sources().not_drawn()
    }

    /// True bearing of the screen's up (the bow's, 0, relative, while the heading has failed).
    pub fn up_deg(&self) -> f64 {
        if self.heading.failed {
            return 0.0;
        }
        match self.settings.view {
            View::NorthUp => 0.0,
            View::HeadUp => self.ownship.heading_deg.unwrap_or(0.0),
            View::CourseUp => self.course_ref_deg.unwrap_or(0.0),
        }
    }

    /// True when paced by the wall clock (not by frames).
    pub fn live(&self) -> bool {
        matches!(self.clock, Clock::Live(_))
    }

    pub fn paused(&self) -> bool {
        match &self.clock {
            Clock::Live(l) => l.control.lock().map(|c| c.paused).unwrap_or(false),
            Clock::Frames { paused, .. } => *paused,
        }
    }

    pub fn speed(&self) -> Option<Speed> {
        match &self.clock {
            Clock::Live(l) => l.control.lock().ok().map(|c| c.speed),
            Clock::Frames { .. } => None,
        }
    }

    pub fn set_paused(&mut self, paused: bool) {
        match &mut self.clock {
            Clock::Live(l) => l.with_control(|c| c.paused = paused),
            Clock::Frames { paused: p, .. } => *p = paused,
        }
    }

    pub fn set_speed(&mut self, speed: Speed) {
        if let Clock::Live(l) = &self.clock {
            l.with_control(|c| c.speed = speed);
        }
    }

    /// One more rotation, then paused.
    pub fn step(&mut self) {
        match &mut self.clock {
            Clock::Live(l) => l.with_control(|c| {
                c.paused = true;
                c.steps += 1;
            }),
            Clock::Frames { feed, paused, .. } => {
                *paused = true;
                let mut batch = Batch::default();
                let advanced = feed.advance_rotation(&mut batch);
                self.take(batch);
                if let Err(e) = advanced {
                    self.error = Some(e);
                }
            }
        }
    }

    /// Starts measuring a target at (range m, true bearing °); it appears in the table and
    /// is selected from the next scan on.
    pub fn acquire(&mut self, range_m: f64, bearing_deg: f64) {
        self.notice = None;
        if let Some(note) = &self.doppler_note {
            // Nothing can measure it: the mark is kept with its position only.
            let id = OPERATOR_IDS + self.targets.keys().filter(|&&k| k >= OPERATOR_IDS).count() as u32;
            self.targets.insert(id, position_only(id, range_m, bearing_deg, note));
            self.selected = Some(id);
            return;
        }
        let mut engine = self.engine();
        let id = engine.add_operator_target(range_m, bearing_deg);
        if let Some(t) = engine.tracking_mut() {
            t.tracker_mut().acquire(range_m, bearing_deg);
        }
        drop(engine);
        if id.is_some() {
            self.selected = id;
        }
    }

    /// The operator's tracking settings to the tracker (when changed), and its reports and
    /// alarms to the screen.
    fn sync_tracking(&mut self) {
        let settings = self.settings.tracking.clone();
        let engine = self.engine.clone();
        let mut engine = lock(&engine);
        let Some(stage) = engine.tracking_mut() else { return };
        let tracker = stage.tracker_mut();
        if self.applied_tracking.as_ref() != Some(&settings) {
            tracker.set_auto_acquire(settings.auto_acquire);
            tracker.set_cpa_limits(settings.cpa_limit_nm * 1852.0, settings.tcpa_limit_min * 60.0);
            for (i, (on, z)) in settings.zones.iter().enumerate() {
                tracker.set_zone(i, (*on && z.validate().is_ok()).then_some(*z));
            }
            self.applied_tracking = Some(settings);
        }
        self.tracks = tracker.reports().to_vec();
        self.alarms = tracker.alarms().list().to_vec();
        // A click the tracker found no echo at within its three scans: say so, rather than
        // leave a mark that looks tracked.
        let failed = tracker.counters().manual_failed;
        if failed > self.manual_failed {
            self.notice =
                Some("no echo where you clicked: nothing is tracked there (the mark only measures Doppler)".into());
        }
        self.manual_failed = failed;
        if self.selected_track.is_some_and(|id| self.tracks.iter().all(|t| t.id != id)) {
            self.selected_track = None;
        }
    }

    /// Acknowledges one alarm, or all when None.
    pub fn acknowledge(&mut self, serial: Option<u64>) {
        if let Some(t) = self.engine().tracking_mut() {
            let alarms = t.tracker_mut().alarms_mut();
            match serial {
                Some(s) => {
                    alarms.acknowledge(s);
                }
                None => alarms.acknowledge_all(),
            }
        }
        self.sync_tracking();
    }

    /// Cancels the selected track, or every track when `all`.
    pub fn cancel_tracks(&mut self, all: bool) {
        let selected = self.selected_track;
        if let Some(t) = self.engine().tracking_mut() {
            match (all, selected) {
                (true, _) => t.tracker_mut().cancel_all(),
                (false, Some(id)) => {
                    t.tracker_mut().cancel(id);
                }
                (false, None) => {}
            }
        }
        self.selected_track = None;
        self.sync_tracking();
    }

    /// Range scale one longer (+1) or shorter (−1).
    pub fn change_range(&mut self, step: i32) {
        let k = self.settings.scale as i32 + step;
        self.settings.scale = k.clamp(0, scales::SCALES as i32 - 1) as usize;
    }

    /// Everything that arrived since the last frame, drawn.
    pub fn update_data(&mut self) {
        let batch = match &mut self.clock {
            Clock::Live(l) => {
                let b = l.drain();
                if let Ok(p) = l.progress.lock() {
                    self.finished = p.finished;
                    if !p.ingest.0.is_empty() {
                        (self.ingest_summary, self.ingest_bad, self.radar) = p.ingest.clone();
                    }
                    if let Some(e) = &p.error {
                        self.error = Some(e.clone());
                    }
                    self.stats.lag_s = (p.scheduled_s - self.shown_s).max(0.0);
                }
                b
            }
            Clock::Frames { feed, dt_s, paused } => {
                let mut b = Batch::default();
                if !*paused {
                    let t = feed.time_s + *dt_s;
                    if let Err(e) = feed.advance_to(t, &mut b) {
                        self.error = Some(e);
                    }
                }
                self.finished = feed.finished();
                let stats = feed.input().stats();
                (self.ingest_summary, self.ingest_bad, self.radar) = (stats.summary(), stats.bad(), stats.radar());
                b
            }
        };
        let note = self.engine().doppler().unavailable().map(str::to_string);
        self.doppler_note = note;
        self.take(batch);
        self.sync_tracking();
    }

    /// Data read before the first frame (the first rotation), drawn when the PPI is built.
    pub fn preload(&mut self, batch: Batch) {
        self.take(batch);
    }

    fn take(&mut self, batch: Batch) {
        if let Some(o) = batch.ownship {
            self.ownship = o;
        }
        let (failed, radar_range) = {
            let engine = self.engine();
            (engine.heading_failed(), engine.radar_range_m())
        };
        self.heading.update(batch.heading_changes, failed, self.ownship.north);
        if let Some(r) = radar_range {
            self.radar_range_m = r as f64;
        }
        if let Some(t) = batch.shown_s {
            self.shown_s = t;
        }
        for a in batch.attitude {
            if self.series.push(a).is_ok() {
                self.attitude.push_back(a);
                while self.attitude.front().is_some_and(|f| a.t_s - f.t_s > MOTION_WINDOW_S) {
                    self.attitude.pop_front();
                }
            }
        }
        let latest = batch.rows.iter().map(|r| r.scan).max();
        for r in batch.rows {
            // A scan whose estimate of a target failed does not hide the last good one (it
            // still ages out with the target).
            let keep_old = !r.valid && self.targets.get(&r.id).is_some_and(|old| old.valid && old.scan + 2 >= r.scan);
            if !keep_old {
                self.targets.insert(r.id, r);
            }
        }
        if let Some(scan) = latest {
            // Targets not seen for two scans are gone (the selected one is kept).
            let selected = self.selected;
            self.targets.retain(|id, r| r.scan.saturating_add(2) >= scan || Some(*id) == selected);
        }
        if let Some(period) = batch.bows.iter().rev().find_map(|b| b.period_s) {
            self.rotation_s = period;
        }
        if let Some(marks) = batch.marks {
            self.rotation_complete(&marks);
        }
        self.update_course_ref();
        self.count(batch.sweeps);
    }

    fn update_course_ref(&mut self) {
        let course = self.ownship.course_deg.filter(|_| self.ownship.speed_mps.unwrap_or(0.0) > 0.5);
        let current = course.or(self.ownship.heading_deg);
        match (self.settings.view, self.course_ref_deg, current) {
            (View::CourseUp, None, Some(c)) => self.course_ref_deg = Some(c),
            (View::CourseUp, Some(r), Some(c)) if ((c - r + 540.0) % 360.0 - 180.0).abs() > COURSE_UP_RESET_DEG => {
                // The picture turns: the engine draws it again from what it keeps.
                self.course_ref_deg = Some(c);
            }
            (View::NorthUp | View::HeadUp, Some(_), _) => self.course_ref_deg = None,
            _ => {}
        }
    }

    /// Seconds on the clock the display runs by: the wall clock when live, source time when
    /// clocked by frames (so what a test sees does not depend on the machine's speed).
    fn clock_s(&self) -> f64 {
        match &self.clock {
            Clock::Live(_) => self.started.elapsed().as_secs_f64(),
            Clock::Frames { feed, .. } => feed.time_s,
        }
    }

    /// Sweeps drawn this frame, for the rate in the status bar.
    fn count(&mut self, sweeps: usize) {
        let now = self.clock_s();
        self.stats.sweeps += sweeps as u64;
        self.stats.recent.push_back((now, sweeps));
        while self.stats.recent.front().is_some_and(|(t, _)| now - *t > 2.0) {
            self.stats.recent.pop_front();
        }
        let n: usize = self.stats.recent.iter().map(|(_, n)| n).sum();
        let span = self.stats.recent.front().map_or(0.0, |(t, _)| now - *t);
        self.stats.spokes_per_s = if span > 0.2 { n as f64 / span } else { 0.0 };
    }

    /// True bearing at the top of a north-up picture: the course reference in course-up.
    fn picture_up_deg(&self) -> f64 {
        self.course_ref_deg.filter(|_| self.settings.view == View::CourseUp).unwrap_or(0.0)
    }

    /// At each pass of the bow: the radar's own Doppler marks of the rotation become the
    /// overlay texture.
    fn rotation_complete(&mut self, rotation: &[Sweep]) {
        let Some(size) = self.display.as_ref().map(|d| d.size) else { return };
        if rotation.iter().all(|s| s.doppler.is_empty()) {
            self.marks = None;
            return;
        }
        let Some((geometry, orientation)) = self.engine().display().map(|p| (p.geometry(), p.config().orientation))
        else {
            return;
        };
        let up = self.picture_up_deg();
        let shown: Vec<Sweep> = rotation
            .iter()
            .map(|s| Sweep { heading_deg: s.heading_deg.map(|h| scales::wrap360(h as f64 - up) as f32), ..s.clone() })
            .collect();
        let mut image = image::RgbaImage::new(size, size);
        radar_ppi::overlay::draw_doppler_marks(&mut image, &geometry, orientation, &shown);
        let colour = egui::ColorImage::from_rgba_unmultiplied([size as usize, size as usize], image.as_raw());
        self.marks = self.render_ctx_texture(colour);
    }

    fn render_ctx_texture(&self, image: egui::ColorImage) -> Option<egui::TextureHandle> {
        match &self.marks {
            Some(h) => {
                let mut h = h.clone();
                h.set(image, egui::TextureOptions::NEAREST);
                Some(h)
            }
            None => Some(self.ctx.as_ref()?.load_texture("doppler marks", image, egui::TextureOptions::NEAREST)),
        }
    }

    /// Rebuilds the engine's PPI when what it is built from changed (size, and the course-up
    /// reference, included; the engine redraws the last rotation it keeps), applies the live
    /// settings to it, and shows its texture.
    pub fn ensure_display(&mut self, size: u32) -> Result<(), String> {
        let size = size.clamp(128, 2048) / 32 * 32;
        let up = self.picture_up_deg();
        let key = (self.settings.pipeline_key(), size, (up != 0.0).then_some(up.to_bits()));
        let trails = self.trail_persistence();
        let engine = self.engine.clone();
        let mut engine = lock(&engine);
        if self.built_with.as_ref() != Some(&key) {
            let Some(samples) = engine.display().map(|p| p.config().samples) else { return Ok(()) };
            let mut config = PpiConfig::new(size, self.settings.range_m() as f32, samples);
            config.orientation = match self.settings.view {
                View::HeadUp => Orientation::HeadUp,
                View::NorthUp | View::CourseUp => Orientation::NorthUp,
            };
            config.palette = self.settings.palette;
            config.gain_threshold = self.settings.gain;
            config.interpolation = self.settings.interpolation;
            config.despeckle.enabled = self.settings.despeckle;
            config.despeckle.threshold = self.settings.despeckle_threshold;
            config.despeckle.n1 = self.settings.n1;
            config.despeckle.n2 = self.settings.n2;
            config.trail_persistence = trails;
            config.motion = self.settings.motion;
            engine.reconfigure_display(config, up).map_err(|e| e.to_string())?;
            self.built_with = Some(key);
        }
        let (palette, gain) = (self.settings.palette, self.settings.gain);
        let Some(ppi) = engine.display_mut() else { return Ok(()) };
        let c = ppi.config().clone();
        if c.palette != palette {
            ppi.set_palette(palette);
        }
        if c.gain_threshold != gain {
            ppi.set_gain(gain);
        }
        if (c.trail_persistence - trails).abs() > 1e-6 {
            ppi.set_trails(trails).map_err(|e| e.to_string())?;
        }
        let texture = ppi.texture().ok_or("the PPI has no texture")?.clone();
        drop(engine);
        self.show(texture, size);
        Ok(())
    }

    /// Registers the engine's texture with egui (in place of the last one) when it is new.
    fn show(&mut self, texture: wgpu::Texture, size: u32) {
        if self.display.as_ref().is_some_and(|d| d.texture == texture) {
            return;
        }
        let view = texture.create_view(&wgpu::TextureViewDescriptor::default());
        let rs = &self.render_state;
        let id = match &self.display {
            Some(old) => {
                rs.renderer.write().update_egui_texture_from_wgpu_texture(
                    &rs.device,
                    &view,
                    wgpu::FilterMode::Linear,
                    old.id,
                );
                old.id
            }
            None => rs.renderer.write().register_native_texture(&rs.device, &view, wgpu::FilterMode::Linear),
        };
        self.display = Some(Display { texture, _view: view, id, size });
    }

    /// The share of its level a trail keeps each rotation for the trail time constant set.
    fn trail_persistence(&self) -> f32 {
        if self.settings.trails_s <= 0.0 {
            return 0.0;
        }
        ((-self.rotation_s / self.settings.trails_s as f64).exp() as f32).min(0.99)
    }

    /// Frame bookkeeping for the status bar (wall-clock frame time when live only).
    pub fn frame_tick(&mut self) {
        if !matches!(self.clock, Clock::Live(_)) {
            return;
        }
        let now = Instant::now();
        if let Some(last) = self.stats.last_frame {
            let ms = now.duration_since(last).as_secs_f64() * 1000.0;
            self.stats.frame_ms = if self.stats.frame_ms == 0.0 { ms } else { 0.9 * self.stats.frame_ms + 0.1 * ms };
        }
        self.stats.last_frame = Some(now);
    }
}

/// A target row for a place marked where there is no Doppler: range and bearing, no velocity.
fn position_only(id: u32, range_m: f64, bearing_deg: f64, why: &str) -> TargetRow {
    TargetRow {
        scan: u32::MAX,
        id,
        time_s: 0.0,
        range_m,
        bearing_deg,
        azimuth_deg: f64::NAN,
        v_raw_mps: f64::NAN,
        v_antenna_mps: f64::NAN,
        v_comp_mps: f64::NAN,
        v_ground_mps: f64::NAN,
        antenna_gradient: [0.0; 3],
        ownship_mps: f64::NAN,
        sqi: f64::NAN,
        sweeps: 0,
        valid: false,
        compensation: Compensation::Suspended,
        reason: Some(why.to_string()),
    }
}

/// What the app needs to know about its feed before the first frame.
pub struct FeedInfo {
    pub engine: SharedEngine,
    pub radar_range_m: f64,
    pub doppler_note: Option<String>,
    pub lever_arm: glam::DVec3,
    pub ingest_summary: String,
    pub ingest_bad: u64,
    pub radar: Option<String>,
    /// The adapter the engine draws on.
    pub adapter: String,
}

impl FeedInfo {
    /// From a feed whose first rotation has been pushed.
    pub fn of(feed: &Feed, adapter: String) -> Result<Self, String> {
        let engine = feed.engine();
        let stats = feed.input().stats();
        let (radar_range_m, doppler_note, lever_arm) = {
            let e = lock(&engine);
            let range = e.display().map(|p| p.config().display_range_m as f64).ok_or("no sweeps to draw")?;
            (range, e.doppler().unavailable().map(str::to_string), e.doppler().lever_arm())
        };
        Ok(FeedInfo {
            engine,
            radar_range_m,
            doppler_note,
            lever_arm,
            ingest_summary: stats.summary(),
            ingest_bad: stats.bad(),
            radar: stats.radar(),
            adapter,
        })
    }
}
