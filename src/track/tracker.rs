//! The tracker: plots of each rotation in, tracks out. Per scan it
//!
//! 1. measures each plot (`measurement`) and associates them with the tracks
//!    (`association`: gated, globally nearest first, a shared echo coasted through);
//! 2. updates each track with its plot's position and, where the plot carries a valid radial
//!    velocity the track's prediction can unfold, with that velocity (`aiding`);
//! 3. watches each track's normalised innovations: a sustained excess is a manoeuvre, and the
//!    track's velocity is made unsure again so that the next plots turn it;
//! 4. acquires what is left over — where the operator asked, everywhere under automatic
//!    acquisition, or inside an acquisition zone — and moves each track through acquiring →
//!    tracking (3 hits) → lost (seen in fewer than 5 of the last 10 scans, as the standard
//!    says; back to tracking at 6 of 10) → dropped (not seen in 10), raising the alarms of
//!    `alarms`.
//!
//! Tracks are ground-stabilised: positions over ground from own ship's dead reckoning
//! (`ownship`), so true course and speed come from the filter and relative ones from own
//! ship's log.

use super::aiding::radial_update;
use super::alarms::{Alarm, AlarmKind, Alarms};
use super::association::{Candidate, MAX_MERGED_SCANS, Pick, associate};
use super::filter::{Kalman, position_rows};
use super::measurement::{Measured, east_north, measure};
use super::ownship::OwnShip;
use super::plots::Plot;
use super::report::{TrackReport, report};
use super::zones::{GuardZone, MAX_ZONES, ZoneKind};
use std::collections::VecDeque;

/// How the tracker runs.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackerConfig {
    /// Tracks at once; acquisitions beyond are refused and counted.
    pub max_tracks: usize,
    /// A plot's range error (1σ), metres, before its cell's quantisation.
    pub range_sigma_m: f64,
    /// A plot's bearing error (1σ), degrees.
    pub bearing_sigma_deg: f64,
    /// How far an echo's centre wanders on the target (glint, 1σ), metres, in both axes.
    pub glint_m: f64,
    /// White acceleration of a steady target, m²/s³ per axis.
    pub process_noise: f64,
    /// That of a target found manoeuvring.
    pub manoeuvre_noise: f64,
    /// Association gate: the largest d² a plot may have to a track.
    pub gate: f64,
    /// Use the plots' radial velocities.
    pub doppler: bool,
    /// Acquire every plot no track takes (else only in acquisition zones and by hand).
    pub auto_acquire: bool,
    /// CPA alarm limit, metres.
    pub cpa_limit_m: f64,
    /// TCPA alarm limit, seconds.
    pub tcpa_limit_s: f64,
    /// Guard zones at the start, at most `MAX_ZONES` (then `Tracker::set_zone`).
    pub zones: Vec<GuardZone>,
    /// Seconds between past positions kept.
    pub history_interval_s: f64,
    /// Past positions kept per track (at most `MAX_HISTORY`).
    pub history_len: usize,
    /// Speed uncertainty of a new track (1σ per axis), m/s.
    pub initial_speed_sigma_mps: f64,
}

impl Default for TrackerConfig {
    fn default() -> Self {
        TrackerConfig {
            max_tracks: 100,
            range_sigma_m: 25.0,
            bearing_sigma_deg: 0.2,
            glint_m: 10.0,
            process_noise: 2e-4,
            manoeuvre_noise: 0.3,
            gate: 16.0,
            doppler: true,
            auto_acquire: false,
            cpa_limit_m: 0.5 * 1852.0,
            tcpa_limit_s: 12.0 * 60.0,
            zones: Vec::new(),
            history_interval_s: 30.0,
            history_len: 10,
            initial_speed_sigma_mps: 15.0,
        }
    }
}

/// A track's velocity is sure enough for a vector and a CPA alarm below this 1σ, m/s
/// (0.75 m/s ≈ 1.5 kn, the standard's one-minute relative-speed accuracy).
pub const VECTOR_SIGMA_MPS: f64 = 0.75;

/// Most tracks any tracker keeps, whatever it is configured for.
pub const TRACK_LIMIT: usize = 1000;
/// Most past positions a track keeps, whatever it is configured for.
pub const MAX_HISTORY: usize = 100;
/// A scan ending this many seconds before the last one is another clock: the tracks and own
/// ship's dead reckoning start again.
const TIME_BACK_S: f64 = 10.0;
/// A lost track is tracked again once seen in this many of the last 10 scans (one more than
/// the loss's 5, so a target seen half the time does not ring the alarm every scan).
const FOUND_AGAIN: u32 = 6;
/// The fading mean d² above which a track is taken to be manoeuvring (2 when steady); it
/// leaves the manoeuvre below 3.
const MANOEUVRE_NIS: f64 = 6.0;
/// What a detected manoeuvre adds to the velocity's variance on each axis, (m/s)²: a turn
/// of 60° at 15 kn changes the velocity by 7.7 m/s.
const MANOEUVRE_INFLATION: f64 = 16.0;
/// The fading mean's weight of the newest d²: a memory of about two scans, so a turn shows
/// within three or four.
const NIS_WEIGHT: f64 = 0.4;
/// How far from where the operator points an echo may be, metres (or 3 % of its range); and
/// how far from every track an echo must be to be acquired automatically.
const MANUAL_RADIUS_M: f64 = 200.0;

/// Where a track is in its life.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TrackState {
    /// Acquired, not yet seen 3 times.
    Acquiring,
    /// Followed.
    Tracking,
    /// Seen in fewer than 5 of the last 10 scans: predicted on.
    Lost,
    /// Gone: its last report.
    Dropped,
}

impl TrackState {
    /// The word the outputs use.
    pub fn name(self) -> &'static str {
        match self {
            TrackState::Acquiring => "acquiring",
            TrackState::Tracking => "tracking",
            TrackState::Lost => "lost",
            TrackState::Dropped => "dropped",
        }
    }
}

/// How a track was acquired.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Acquisition {
    /// By the tracker (automatic acquisition, a guard zone).
    Auto,
    /// By the operator.
    Manual,
}

/// One track.
#[derive(Clone, Debug)]
pub struct Track {
    id: u32,
    state: TrackState,
    acquisition: Acquisition,
    filter: Kalman,
    /// Bit i: seen i scans ago.
    seen: u16,
    scans: u32,
    hits: u32,
    /// Fading mean of the position innovations' d² (2 on average when steady).
    nis: f64,
    manoeuvring: bool,
    /// A radial velocity was used this scan.
    doppler: bool,
    /// Scans in a row its plot was merged with another track's.
    merged: u32,
    history: VecDeque<(f64, [f64; 2])>,
    in_zone: [bool; MAX_ZONES],
    cpa_alarm: bool,
    acquired_s: f64,
}

impl Track {
    /// Its number (1…, reused once dropped, as an ARPA's target numbers are).
    pub fn id(&self) -> u32 {
        self.id
    }
    /// Where it is in its life.
    pub fn state(&self) -> TrackState {
        self.state
    }
    /// How it was acquired.
    pub fn acquisition(&self) -> Acquisition {
        self.acquisition
    }
    /// Its filter.
    pub fn filter(&self) -> &Kalman {
        &self.filter
    }
    /// Whether it is being followed through a manoeuvre.
    pub fn manoeuvring(&self) -> bool {
        self.manoeuvring
    }
    /// When it was acquired, seconds.
    pub fn acquired_s(&self) -> f64 {
        self.acquired_s
    }
    /// Whether a radial velocity was used this scan.
    pub fn doppler_used(&self) -> bool {
        self.doppler
    }
    /// Its past positions over ground, oldest first.
    pub fn past(&self) -> impl Iterator<Item = [f64; 2]> + '_ {
        self.history.iter().map(|(_, p)| *p)
    }
    /// Whether it is followed and its velocity sure enough to show a vector and judge a CPA
    /// by: 1σ under `VECTOR_SIGMA_MPS` on each axis.
    pub fn vector_ready(&self) -> bool {
        self.state == TrackState::Tracking
            && self.filter.p[2][2].max(self.filter.p[3][3]) < VECTOR_SIGMA_MPS * VECTOR_SIGMA_MPS
    }
    /// Scans in the last 10 it was seen in.
    pub fn seen_of_10(&self) -> u32 {
        (self.seen & 0x3FF).count_ones()
    }
}

/// What the tracker did with the plots it was given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TrackerCounters {
    /// Scans processed.
    pub scans: u64,
    /// Plots given.
    pub plots: u64,
    /// Plots refused: a time, range or bearing that is not a number.
    pub bad_plots: u64,
    /// Radial velocities used.
    pub radial_used: u64,
    /// Radial velocities not used: the track's prediction too unsure to unfold them, or
    /// too far from it.
    pub radial_refused: u64,
    /// Acquisitions refused because `max_tracks` were held.
    pub refused_full: u64,
    /// Operator acquisitions that found no echo within three scans.
    pub manual_failed: u64,
    /// Times the clock went back and the tracks started again.
    pub restarts: u64,
}

/// An operator's request to acquire what is at a place.
#[derive(Clone, Copy, Debug)]
struct Request {
    range_m: f64,
    bearing_deg: f64,
    scans_left: u32,
}

/// What one scan produced.
#[derive(Clone, Debug, Default)]
pub struct ScanOutcome {
    /// Every track's report at the scan's end.
    pub reports: Vec<TrackReport>,
    /// Alarms raised.
    pub alarms: Vec<Alarm>,
}

/// The tracker (module docs).
#[derive(Clone, Debug)]
pub struct Tracker {
    config: TrackerConfig,
    zones: [Option<GuardZone>; MAX_ZONES],
    tracks: Vec<Track>,
    own: OwnShip,
    alarms: Alarms,
    requests: Vec<Request>,
    reports: Vec<TrackReport>,
    counters: TrackerCounters,
    last_end_s: Option<f64>,
}

impl Tracker {
    /// A tracker with these settings (`max_tracks` at most `TRACK_LIMIT`, `history_len` at
    /// most `MAX_HISTORY`, the first `MAX_ZONES` zones).
    pub fn new(mut config: TrackerConfig) -> Self {
        config.max_tracks = config.max_tracks.min(TRACK_LIMIT);
        config.history_len = config.history_len.clamp(1, MAX_HISTORY);
        config.zones.truncate(MAX_ZONES);
        let zones = std::array::from_fn(|i| config.zones.get(i).copied());
        Tracker {
            config,
            zones,
            tracks: Vec::new(),
            own: OwnShip::default(),
            alarms: Alarms::default(),
            requests: Vec::new(),
            reports: Vec::new(),
            counters: TrackerCounters::default(),
            last_end_s: None,
        }
    }

    /// Its settings (the zones as they were at the start: `zones` for now).
    pub fn config(&self) -> &TrackerConfig {
        &self.config
    }

    /// Own ship as it knows it.
    pub fn own(&self) -> &OwnShip {
        &self.own
    }

    /// Own ship, to give it the log, the compass and position fixes.
    pub fn own_mut(&mut self) -> &mut OwnShip {
        &mut self.own
    }

    /// The tracks held.
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }

    /// The reports of the last scan.
    pub fn reports(&self) -> &[TrackReport] {
        &self.reports
    }

    /// The alarm list.
    pub fn alarms(&self) -> &Alarms {
        &self.alarms
    }

    /// The alarm list, to acknowledge.
    pub fn alarms_mut(&mut self) -> &mut Alarms {
        &mut self.alarms
    }

    /// What it counted.
    pub fn counters(&self) -> TrackerCounters {
        self.counters
    }

    /// Acquire every echo no track holds, or only by hand and in acquisition zones.
    pub fn set_auto_acquire(&mut self, on: bool) {
        self.config.auto_acquire = on;
    }

    /// The CPA alarm's limits: CPA in metres, TCPA in seconds (negative values taken as 0).
    pub fn set_cpa_limits(&mut self, cpa_m: f64, tcpa_s: f64) {
        self.config.cpa_limit_m = cpa_m.max(0.0);
        self.config.tcpa_limit_s = tcpa_s.max(0.0);
    }

    /// The guard zones, zone 1 first.
    pub fn zones(&self) -> &[Option<GuardZone>; MAX_ZONES] {
        &self.zones
    }

    /// Sets guard zone `index` (0 for zone 1, 1 for zone 2), or clears it; false for another
    /// index. Its alarms end, and targets inside a new zone raise them anew.
    pub fn set_zone(&mut self, index: usize, zone: Option<GuardZone>) -> bool {
        if index >= MAX_ZONES {
            return false;
        }
        if self.zones[index] != zone {
            self.zones[index] = zone;
            for t in &mut self.tracks {
                t.in_zone[index] = false;
                self.alarms.end(AlarmKind::Guard(index as u8 + 1), t.id);
            }
        }
        true
    }

    /// Acquire the echo nearest to this place (range m, true bearing °) in the next
    /// scans; false when `max_tracks` are held.
    pub fn acquire(&mut self, range_m: f64, bearing_deg: f64) -> bool {
        if self.tracks.len() + self.requests.len() >= self.config.max_tracks
            || !range_m.is_finite()
            || !bearing_deg.is_finite()
        {
            return false;
        }
        self.requests.push(Request { range_m, bearing_deg, scans_left: 3 });
        true
    }

    /// Stops tracking `id` (its alarms end); false when there is no such track.
    pub fn cancel(&mut self, id: u32) -> bool {
        let before = self.tracks.len();
        self.tracks.retain(|t| t.id != id);
        self.reports.retain(|r| r.id != id);
        self.alarms.end_track(id);
        before != self.tracks.len()
    }

    /// Stops tracking everything (every track's alarms end).
    pub fn cancel_all(&mut self) {
        for t in &self.tracks {
            self.alarms.end_track(t.id);
        }
        self.tracks.clear();
        self.reports.clear();
        self.requests.clear();
    }

    /// One scan's plots, the scan ending at `t_end_s`: what it produced (module docs).
    pub fn scan(&mut self, plots: &[Plot], t_end_s: f64) -> ScanOutcome {
        self.restart_if_time_went_back(t_end_s);
        self.counters.scans += 1;
        self.counters.plots += plots.len() as u64;
        let measured: Vec<Option<Measured>> = plots.iter().map(|p| measure(p, &self.own, &self.config)).collect();
        self.counters.bad_plots += measured.iter().filter(|m| m.is_none()).count() as u64;
        for t in &mut self.tracks {
            t.seen <<= 1;
            t.scans += 1;
            t.doppler = false;
        }
        let mut taken: Vec<bool> = measured.iter().map(Option::is_none).collect();
        let picks = self.picks(&measured);
        for (ti, pick) in picks.into_iter().enumerate() {
            self.take(ti, pick, plots, &measured, &mut taken);
        }
        let mut outcome = ScanOutcome::default();
        self.acquire_leftovers(plots, &measured, &mut taken);
        self.advance_states(t_end_s, &mut outcome.alarms);
        self.keep_history(t_end_s);
        self.report(t_end_s, &mut outcome);
        self.tracks.retain(|t| t.state != TrackState::Dropped);
        outcome
    }

    /// A scan ending well before the last one is another clock (a replay restarted, a clock
    /// stepped back): nothing tracked before means anything on it.
    fn restart_if_time_went_back(&mut self, t_end_s: f64) {
        if self.last_end_s.is_some_and(|last| t_end_s < last - TIME_BACK_S) {
            self.cancel_all();
            self.own.restart();
            self.counters.restarts += 1;
        }
        self.last_end_s = Some(t_end_s);
    }

    /// What association gives each track.
    fn picks(&self, measured: &[Option<Measured>]) -> Vec<Pick> {
        let candidates: Vec<Candidate> = self
            .tracks
            .iter()
            .map(|t| Candidate { filter: &t.filter, q: self.q(t), tracking: t.state == TrackState::Tracking })
            .collect();
        associate(&candidates, measured, self.config.gate)
    }

    /// Track `ti` takes its pick: its own plot; a shared echo coasted through (seen, not
    /// updated) until the merge lasts, then taken by the nearer track only.
    fn take(&mut self, ti: usize, pick: Pick, plots: &[Plot], measured: &[Option<Measured>], taken: &mut [bool]) {
        let merged = self.tracks[ti].merged;
        self.tracks[ti].merged = if matches!(pick, Pick::Merged { .. }) { merged + 1 } else { 0 };
        let plot = match pick {
            Pick::Nothing => return,
            Pick::Plot(i) => i,
            Pick::Merged { plot, nearer } => {
                taken[plot] = true;
                if merged < MAX_MERGED_SCANS {
                    self.tracks[ti].seen |= 1;
                    return;
                }
                if !nearer {
                    return;
                }
                plot
            }
        };
        taken[plot] = true;
        if let Some(m) = &measured[plot] {
            self.update(ti, &plots[plot], m);
        }
    }

    /// The process noise a track is predicted with.
    fn q(&self, t: &Track) -> f64 {
        if t.manoeuvring { self.config.manoeuvre_noise } else { self.config.process_noise }
    }

    /// Track `ti` takes plot `p` (measured `m`): position, manoeuvre watch, radial velocity.
    fn update(&mut self, ti: usize, p: &Plot, m: &Measured) {
        let (_, own_v) = self.own.at(m.time_s);
        let q = self.q(&self.tracks[ti]);
        let t = &mut self.tracks[ti];
        t.filter.predict(m.time_s, q);
        let (ha, hc) = position_rows(m.u);
        let dot = |h: [f64; 4]| h[0] * m.ground[0] + h[1] * m.ground[1];
        let nis = t.filter.update(ha, dot(ha), m.along_var) + t.filter.update(hc, dot(hc), m.across_var);
        t.watch_manoeuvre(nis);
        t.seen |= 1;
        t.hits += 1;
        if let Some(r) = p.radial.filter(|_| self.config.doppler) {
            if radial_update(&mut t.filter, r, m.u, own_v) {
                t.doppler = true;
                self.counters.radial_used += 1;
            } else {
                self.counters.radial_refused += 1;
            }
        }
    }

    /// New tracks from the plots no track took: where the operator asked, and (unless in an
    /// exclusion zone, or near a track) everywhere under automatic acquisition or in an
    /// acquisition zone.
    fn acquire_leftovers(&mut self, plots: &[Plot], measured: &[Option<Measured>], taken: &mut [bool]) {
        self.serve_requests(plots, measured, taken);
        let heading = self.own.heading_deg.unwrap_or(0.0);
        for (i, p) in plots.iter().enumerate() {
            let Some(m) = measured[i].filter(|_| !taken[i]) else { continue };
            let zones = &self.zones;
            let inside =
                |kind| zones.iter().flatten().any(|z| z.kind == kind && z.contains(p.range_m, p.bearing_deg, heading));
            // Near a track (a second piece of one echo, a merged pair): no new one.
            let clear = MANUAL_RADIUS_M.max(0.03 * p.range_m);
            let near_track = self.tracks.iter().any(|t| {
                let at = t.filter.predicted(m.time_s, 0.0).position();
                (at[0] - m.ground[0]).hypot(at[1] - m.ground[1]) <= clear
            });
            if (self.config.auto_acquire || inside(ZoneKind::Acquisition))
                && !inside(ZoneKind::Exclusion)
                && !near_track
            {
                self.start(&m, Acquisition::Auto);
            }
        }
    }

    /// The operator's requests: each takes the nearest free echo within reach of where it
    /// points (even beside a track: the operator may want both), or waits up to three scans.
    fn serve_requests(&mut self, plots: &[Plot], measured: &[Option<Measured>], taken: &mut [bool]) {
        for mut r in std::mem::take(&mut self.requests) {
            let at = east_north(r.range_m, r.bearing_deg);
            let near = |p: &Plot| {
                let q = east_north(p.range_m, p.bearing_deg);
                (q[0] - at[0]).hypot(q[1] - at[1])
            };
            let radius = MANUAL_RADIUS_M.max(0.03 * r.range_m);
            let best = (0..plots.len())
                .filter(|&i| !taken[i] && near(&plots[i]) <= radius)
                .min_by(|&a, &b| near(&plots[a]).total_cmp(&near(&plots[b])));
            match best.and_then(|i| measured[i].map(|m| (i, m))) {
                Some((i, m)) => {
                    taken[i] = true;
                    self.start(&m, Acquisition::Manual);
                }
                None if r.scans_left > 1 => {
                    r.scans_left -= 1;
                    self.requests.push(r);
                }
                None => self.counters.manual_failed += 1,
            }
        }
    }

    /// A new track at a measured plot, with the lowest free number. A new target is taken
    /// as at rest over ground, unsure by `initial_speed_sigma_mps`.
    fn start(&mut self, m: &Measured, acquisition: Acquisition) {
        if self.tracks.len() >= self.config.max_tracks {
            self.counters.refused_full += 1;
            return;
        }
        let mut ids: Vec<u32> = self.tracks.iter().map(|t| t.id).collect();
        ids.sort_unstable();
        let id = ids.iter().zip(1..).find(|(a, b)| **a != *b).map_or(ids.len() as u32 + 1, |(_, free)| free);
        let sigma = self.config.initial_speed_sigma_mps;
        let filter = Kalman::new(m.time_s, m.ground, [0.0, 0.0], m.along_var.max(m.across_var), sigma * sigma);
        self.tracks.push(Track {
            id,
            state: TrackState::Acquiring,
            acquisition,
            filter,
            seen: 1,
            scans: 0,
            hits: 1,
            nis: 2.0,
            manoeuvring: false,
            doppler: false,
            merged: 0,
            history: VecDeque::new(),
            in_zone: [false; MAX_ZONES],
            cpa_alarm: false,
            acquired_s: m.time_s,
        });
    }

    /// States from the scans seen; the alarms of lost targets.
    fn advance_states(&mut self, t_end_s: f64, alarms: &mut Vec<Alarm>) {
        for t in &mut self.tracks {
            let seen = t.seen_of_10();
            let missed_in_row = t.seen.trailing_zeros().min(16);
            t.state = match t.state {
                TrackState::Acquiring if t.hits >= 3 => TrackState::Tracking,
                TrackState::Acquiring if missed_in_row >= 3 => TrackState::Dropped,
                TrackState::Tracking if t.scans >= 5 && 10u32.min(t.scans + 1) - seen > 5 => {
                    let detail = format!("seen in {seen} of the last 10 scans");
                    alarms.push(self.alarms.raise(t_end_s, AlarmKind::Lost, t.id, detail));
                    TrackState::Lost
                }
                TrackState::Lost if seen >= FOUND_AGAIN => {
                    self.alarms.end(AlarmKind::Lost, t.id);
                    TrackState::Tracking
                }
                TrackState::Lost if missed_in_row >= 10 => {
                    self.alarms.end_track(t.id);
                    TrackState::Dropped
                }
                s => s,
            };
        }
    }

    /// Each track's past position, every `history_interval_s`.
    fn keep_history(&mut self, t_end_s: f64) {
        for t in &mut self.tracks {
            if t.history.back().is_none_or(|(ht, _)| t_end_s - ht >= self.config.history_interval_s) {
                if t.history.len() >= self.config.history_len {
                    t.history.pop_front();
                }
                t.history.push_back((t_end_s, t.filter.predicted(t_end_s, 0.0).position()));
            }
        }
    }

    /// Every track's report at `t_end_s`, and the CPA and guard-zone alarms they raise.
    fn report(&mut self, t_end_s: f64, outcome: &mut ScanOutcome) {
        let (own_p, own_v) = self.own.at(t_end_s);
        let heading = self.own.heading_deg.unwrap_or(0.0);
        let mut reports = Vec::with_capacity(self.tracks.len());
        for t in &mut self.tracks {
            let r = report(t, &t.filter.predicted(t_end_s, 0.0), t_end_s, own_p, own_v);
            if let Some(a) = t.judge_cpa(&r, &self.config, &mut self.alarms) {
                outcome.alarms.push(a);
            }
            outcome.alarms.extend(t.judge_zones(&r, &self.zones, heading, &mut self.alarms));
            reports.push(r);
        }
        outcome.reports = reports.clone();
        self.reports = reports.into_iter().filter(|r| r.state != TrackState::Dropped).collect();
    }
}

impl Track {
    /// Takes in a scan's position d²: a sustained excess is a manoeuvre — the velocity is
    /// made unsure again (its variance raised by `MANOEUVRE_INFLATION`), so the next plots
    /// turn it, and the process noise stays raised until the innovations settle.
    fn watch_manoeuvre(&mut self, nis: f64) {
        self.nis = (1.0 - NIS_WEIGHT) * self.nis + NIS_WEIGHT * nis;
        if self.scans > 4 && !self.manoeuvring && self.nis > MANOEUVRE_NIS {
            self.manoeuvring = true;
            self.filter.p[2][2] += MANOEUVRE_INFLATION;
            self.filter.p[3][3] += MANOEUVRE_INFLATION;
            self.nis = 2.0;
        } else if self.manoeuvring && self.nis < 3.0 {
            self.manoeuvring = false;
        }
    }

    /// The CPA alarm: raised when a followed track with a sure vector will pass inside the
    /// limits; ended only when it is judged again 10 % outside them (a track lost, or unsure
    /// after a manoeuvre, keeps an alarm it has: a turn towards own ship must not end it).
    fn judge_cpa(&mut self, r: &TrackReport, config: &TrackerConfig, alarms: &mut Alarms) -> Option<Alarm> {
        if self.state == TrackState::Dropped {
            return None;
        }
        if !self.vector_ready() {
            return None;
        }
        let margin = if self.cpa_alarm { 1.1 } else { 1.0 };
        let danger =
            r.tcpa_s >= 0.0 && r.tcpa_s <= margin * config.tcpa_limit_s && r.cpa_m <= margin * config.cpa_limit_m;
        let was = std::mem::replace(&mut self.cpa_alarm, danger);
        match (was, danger) {
            (false, true) => {
                let detail = format!("CPA {:.2} NM in {:.1} min", r.cpa_m / 1852.0, r.tcpa_s / 60.0);
                Some(alarms.raise(r.time_s, AlarmKind::Cpa, self.id, detail))
            }
            (true, false) => {
                alarms.end(AlarmKind::Cpa, self.id);
                None
            }
            _ => None,
        }
    }

    /// The guard-zone alarms: a followed track entering an acquisition zone raises one; one
    /// leaving it ends it (a lost track keeps its zones as they were).
    fn judge_zones(
        &mut self,
        r: &TrackReport,
        zones: &[Option<GuardZone>; MAX_ZONES],
        heading_deg: f64,
        alarms: &mut Alarms,
    ) -> Vec<Alarm> {
        let mut raised = Vec::new();
        if self.state != TrackState::Tracking {
            return raised;
        }
        for (z, zone) in zones.iter().enumerate() {
            let inside = zone.is_some_and(|zone| {
                zone.kind == ZoneKind::Acquisition && zone.contains(r.range_m, r.bearing_deg, heading_deg)
            });
            let kind = AlarmKind::Guard(z as u8 + 1);
            match (std::mem::replace(&mut self.in_zone[z], inside), inside) {
                (false, true) => {
                    let detail = format!("entered guard zone {} at {:.2} NM", z + 1, r.range_m / 1852.0);
                    raised.push(alarms.raise(r.time_s, kind, self.id, detail));
                }
                (true, false) => alarms.end(kind, self.id),
                _ => {}
            }
        }
        raised
    }
}
