//! The tracker: plots of each rotation in, tracks out. Per scan it
//!
//! 1. predicts each track to each plot's own time and gates the pairs by their Mahalanobis
//!    distance (position along and across the line of sight, chi-square of 2 degrees);
//! 2. assigns plots to tracks globally nearest first (cost d² + ln|S|), each once; a plot
//!    that two established tracks both want while one of them has nothing else is *merged*
//!    (two targets passing close, one echo): neither takes it, both coast on their
//!    velocity, both count as seen — so a crossing does not swap or drag the tracks;
//! 3. updates each assigned track with the plot's position and, where the plot carries a
//!    valid radial velocity and the track's own prediction is sure enough to unfold it, with
//!    that velocity (Doppler aiding);
//! 4. watches each track's normalised innovations: when they stay high the target is
//!    manoeuvring and the filter's process noise is raised until they settle;
//! 5. acquires what is left over — where the operator asked, everywhere under automatic
//!    acquisition, or inside an acquisition zone — and moves each track through acquiring →
//!    tracking (3 hits) → lost (seen in fewer than 5 of the last 10 scans, as the standard
//!    says) → dropped (not seen in 10), raising the alarms of `alarms`.
//!
//! Tracks are ground-stabilised: positions over ground from own ship's dead reckoning
//! (`ownship`), so true course and speed come from the filter and relative ones from own
//! ship's log.

use super::alarms::{Alarm, AlarmKind, Alarms};
use super::filter::{Kalman, position_rows, radial_row};
use super::ownship::OwnShip;
use super::plots::{Plot, Radial};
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
    /// Guard zones, at most `MAX_ZONES`.
    pub zones: Vec<GuardZone>,
    /// Seconds between past positions kept.
    pub history_interval_s: f64,
    /// Past positions kept per track.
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
    /// Whether its velocity is sure enough to show a vector and judge a CPA by: 1σ under
    /// `VECTOR_SIGMA_MPS` on each axis.
    pub fn vector_ready(&self) -> bool {
        self.filter.p[2][2].max(self.filter.p[3][3]) < VECTOR_SIGMA_MPS * VECTOR_SIGMA_MPS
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
    /// Radial velocities used.
    pub radial_used: u64,
    /// Radial velocities not used: the track's prediction too unsure to unfold them, or
    /// too far from it.
    pub radial_refused: u64,
    /// Acquisitions refused because `max_tracks` were held.
    pub refused_full: u64,
    /// Operator acquisitions that found no echo within three scans.
    pub manual_failed: u64,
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
    tracks: Vec<Track>,
    own: OwnShip,
    alarms: Alarms,
    requests: Vec<Request>,
    reports: Vec<TrackReport>,
    counters: TrackerCounters,
}

/// The fading mean d² above which a track is taken to be manoeuvring (2 when steady); it
/// leaves the manoeuvre below 3.
const MANOEUVRE_NIS: f64 = 6.0;
/// What a detected manoeuvre adds to the velocity's variance on each axis, (m/s)²: a turn
/// of 60° at 15 kn changes the velocity by 7.7 m/s.
const MANOEUVRE_INFLATION: f64 = 16.0;
/// Plots farther than this from a track's prediction, metres, are not gated at all.
const FAR_M: f64 = 5000.0;
/// How far from where the operator points an echo may be, metres (or 3 % of its range); and
/// how far from every track an echo must be to be acquired automatically.
const MANUAL_RADIUS_M: f64 = 200.0;

impl Tracker {
    /// A tracker with these settings (`max_tracks` at most `TRACK_LIMIT`, two zones kept).
    pub fn new(mut config: TrackerConfig) -> Self {
        config.max_tracks = config.max_tracks.min(TRACK_LIMIT);
        config.zones.truncate(MAX_ZONES);
        Tracker {
            config,
            tracks: Vec::new(),
            own: OwnShip::default(),
            alarms: Alarms::default(),
            requests: Vec::new(),
            reports: Vec::new(),
            counters: TrackerCounters::default(),
        }
    }

    /// Its settings.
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

    /// Sets guard zone `index` (0 or 1), or clears it; false for another index.
    pub fn set_zone(&mut self, index: usize, zone: Option<GuardZone>) -> bool {
        if index >= MAX_ZONES {
            return false;
        }
        match zone {
            Some(z) if index < self.config.zones.len() => self.config.zones[index] = z,
            Some(z) => self.config.zones.push(z),
            None if index < self.config.zones.len() => {
                self.config.zones.remove(index);
            }
            None => {}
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

    /// Stops tracking `id`; false when there is no such track.
    pub fn cancel(&mut self, id: u32) -> bool {
        let before = self.tracks.len();
        self.tracks.retain(|t| t.id != id);
        self.reports.retain(|r| r.id != id);
        before != self.tracks.len()
    }

    /// Stops tracking everything.
    pub fn cancel_all(&mut self) {
        self.tracks.clear();
        self.reports.clear();
        self.requests.clear();
    }

    /// One scan's plots, the scan ending at `t_end_s`: what it produced (module docs).
    pub fn scan(&mut self, plots: &[Plot], t_end_s: f64) -> ScanOutcome {
        self.counters.scans += 1;
        self.counters.plots += plots.len() as u64;
        for t in &mut self.tracks {
            t.seen <<= 1;
            t.scans += 1;
            t.doppler = false;
        }
        let (assigned, merged) = self.associate(plots);
        let mut taken = vec![false; plots.len()];
        for (ti, pick) in assigned.iter().enumerate() {
            match pick {
                Some(pi) if !merged[ti] => {
                    taken[*pi] = true;
                    self.update(ti, &plots[*pi]);
                }
                Some(pi) => {
                    taken[*pi] = true;
                    self.tracks[ti].seen |= 1;
                    self.tracks[ti].merged += 1;
                }
                None => {}
            }
            if pick.is_none() || !merged[ti] {
                self.tracks[ti].merged = 0;
            }
        }
        let mut outcome = ScanOutcome::default();
        self.acquire_leftovers(plots, &mut taken);
        self.advance_states(t_end_s, &mut outcome.alarms);
        for t in &mut self.tracks {
            if t.history.back().is_none_or(|(ht, _)| t_end_s - ht >= self.config.history_interval_s) {
                if t.history.len() >= self.config.history_len.max(1) {
                    t.history.pop_front();
                }
                t.history.push_back((t_end_s, t.filter.predicted(t_end_s, 0.0).position()));
            }
        }
        self.report(t_end_s, &mut outcome);
        self.tracks.retain(|t| t.state != TrackState::Dropped);
        outcome
    }

    /// The process noise a track is predicted with.
    fn q(&self, t: &Track) -> f64 {
        if t.manoeuvring { self.config.manoeuvre_noise } else { self.config.process_noise }
    }

    /// A plot's position over ground and its two measurement variances (along, across).
    fn measure(&self, p: &Plot) -> ([f64; 2], [f64; 2], (f64, f64)) {
        let (s, c) = p.bearing_deg.to_radians().sin_cos();
        let (own, _) = self.own.at(p.time_s);
        let ground = [own[0] + p.range_m * s, own[1] + p.range_m * c];
        let glint = self.config.glint_m.powi(2);
        let along = self.config.range_sigma_m.powi(2) + p.cell_m.powi(2) / 12.0 + glint;
        let across = (p.range_m * self.config.bearing_sigma_deg.to_radians()).powi(2) + glint + 25.0;
        (ground, [s, c], (along, across))
    }

    /// d² of plot `p` to track `t` (predicted to the plot's time), and ln|S|.
    fn distance(&self, t: &Track, p: &Plot) -> Option<(f64, f64)> {
        let (g, u, (ra, rc)) = self.measure(p);
        let k = t.filter.predicted(p.time_s, self.q(t));
        let pos = k.position();
        if (pos[0] - g[0]).hypot(pos[1] - g[1]) > FAR_M {
            return None;
        }
        let (ha, hc) = position_rows(u);
        let (a, c) = (ha[0] * g[0] + ha[1] * g[1] - k.expect(ha), hc[0] * g[0] + hc[1] * g[1] - k.expect(hc));
        let saa = k.variance(ha) + ra;
        let scc = k.variance(hc) + rc;
        let sac: f64 = (0..4).map(|i| ha[i] * (0..4).map(|j| k.p[i][j] * hc[j]).sum::<f64>()).sum();
        let det = saa * scc - sac * sac;
        if det <= 0.0 {
            return None;
        }
        Some(((a * a * scc - 2.0 * a * c * sac + c * c * saa) / det, det.ln()))
    }

    /// Each track's plot (index), and whether that plot is merged with another track's.
    fn associate(&self, plots: &[Plot]) -> (Vec<Option<usize>>, Vec<bool>) {
        let mut pairs = Vec::new();
        for (ti, t) in self.tracks.iter().enumerate() {
            for (pi, p) in plots.iter().enumerate() {
                if let Some((d2, ln_det)) = self.distance(t, p).filter(|(d2, _)| *d2 <= self.config.gate) {
                    pairs.push((d2 + ln_det, ti, pi));
                }
            }
        }
        pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut track_of = vec![None; plots.len()];
        let mut plot_of = vec![None; self.tracks.len()];
        for &(_, ti, pi) in &pairs {
            if plot_of[ti].is_none() && track_of[pi].is_none() {
                plot_of[ti] = Some(pi);
                track_of[pi] = Some(ti);
            }
        }
        // An established track left without a plot that another track took: one echo of two.
        let established = |t: &Track| t.state != TrackState::Acquiring;
        let mut merged = vec![false; self.tracks.len()];
        for &(_, ti, pi) in &pairs {
            if let (None, Some(other)) = (plot_of[ti], track_of[pi])
                && established(&self.tracks[ti])
                && established(&self.tracks[other])
            {
                merged[other] = true;
                merged[ti] = true;
                plot_of[ti] = Some(pi);
            }
        }
        (plot_of, merged)
    }

    /// Track `ti` takes plot `p`: position, then radial velocity; manoeuvre watch.
    fn update(&mut self, ti: usize, p: &Plot) {
        let (g, u, (ra, rc)) = self.measure(p);
        let (_, own_v) = self.own.at(p.time_s);
        let q = self.q(&self.tracks[ti]);
        let use_doppler = self.config.doppler;
        let t = &mut self.tracks[ti];
        t.filter.predict(p.time_s, q);
        let (ha, hc) = position_rows(u);
        let nis =
            t.filter.update(ha, ha[0] * g[0] + ha[1] * g[1], ra) + t.filter.update(hc, hc[0] * g[0] + hc[1] * g[1], rc);
        t.nis = 0.6 * t.nis + 0.4 * nis;
        // A sustained excess of the innovations is a manoeuvre: the velocity is made unsure
        // again (its variance raised by MANOEUVRE_INFLATION), so the next plots turn it, and
        // the process noise stays raised until the innovations settle.
        if t.scans > 4 && !t.manoeuvring && t.nis > MANOEUVRE_NIS {
            t.manoeuvring = true;
            t.filter.p[2][2] += MANOEUVRE_INFLATION;
            t.filter.p[3][3] += MANOEUVRE_INFLATION;
            t.nis = 2.0;
        } else if t.manoeuvring && t.nis < 3.0 {
            t.manoeuvring = false;
        }
        t.seen |= 1;
        t.hits += 1;
        if let Some(r) = p.radial.filter(|_| use_doppler) {
            if radial_update(&mut t.filter, r, u, own_v) {
                t.doppler = true;
                self.counters.radial_used += 1;
            } else {
                self.counters.radial_refused += 1;
            }
        }
    }

    /// New tracks from the plots no track took: where the operator asked, and (unless in an
    /// exclusion zone) everywhere under automatic acquisition or in an acquisition zone.
    fn acquire_leftovers(&mut self, plots: &[Plot], taken: &mut [bool]) {
        let heading = self.own.heading_deg.unwrap_or(0.0);
        let requests = std::mem::take(&mut self.requests);
        for mut r in requests {
            let near = |p: &Plot| polar_distance(p.range_m, p.bearing_deg, r.range_m, r.bearing_deg);
            let radius = MANUAL_RADIUS_M.max(0.03 * r.range_m);
            let best = (0..plots.len())
                .filter(|&i| !taken[i] && near(&plots[i]) <= radius)
                .min_by(|&a, &b| near(&plots[a]).total_cmp(&near(&plots[b])));
            match best {
                Some(i) => {
                    taken[i] = true;
                    self.start(&plots[i], Acquisition::Manual);
                }
                None if r.scans_left > 1 => {
                    r.scans_left -= 1;
                    self.requests.push(r);
                }
                None => self.counters.manual_failed += 1,
            }
        }
        for (i, p) in plots.iter().enumerate() {
            if taken[i] {
                continue;
            }
            let zones = &self.config.zones;
            let inside = |kind| zones.iter().any(|z| z.kind == kind && z.contains(p.range_m, p.bearing_deg, heading));
            // Near an existing track (a second piece of one echo, a merged pair): no new one.
            let clear = MANUAL_RADIUS_M.max(0.03 * p.range_m);
            let (g, _, _) = self.measure(p);
            let near_track = self.tracks.iter().any(|t| {
                let at = t.filter.predicted(p.time_s, 0.0).position();
                (at[0] - g[0]).hypot(at[1] - g[1]) <= clear
            });
            if (self.config.auto_acquire || inside(ZoneKind::Acquisition))
                && !inside(ZoneKind::Exclusion)
                && !near_track
            {
                self.start(p, Acquisition::Auto);
            }
        }
    }

    /// A new track at plot `p`, with the lowest free number.
    fn start(&mut self, p: &Plot, acquisition: Acquisition) {
        if self.tracks.len() >= self.config.max_tracks {
            self.counters.refused_full += 1;
            return;
        }
        let id = (1..).find(|id| self.tracks.iter().all(|t| t.id != *id)).unwrap_or(0);
        let (g, _, (ra, rc)) = self.measure(p);
        let (_, own_v) = self.own.at(p.time_s);
        // A new target is taken as at rest over ground (own ship's velocity relative), unsure.
        let sigma = self.config.initial_speed_sigma_mps;
        let mut filter = Kalman::new(p.time_s, g, [0.0, 0.0], ra.max(rc), sigma * sigma);
        if !self.own.ground_stabilised() {
            filter.x[2] = own_v[0];
            filter.x[3] = own_v[1];
        }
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
            acquired_s: p.time_s,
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
                    alarms.push(self.alarms.raise(
                        t_end_s,
                        AlarmKind::Lost,
                        t.id,
                        format!("seen in {seen} of the last 10 scans"),
                    ));
                    TrackState::Lost
                }
                TrackState::Lost if seen >= 5 => {
                    self.alarms.end(AlarmKind::Lost, t.id);
                    TrackState::Tracking
                }
                TrackState::Lost if missed_in_row >= 10 => {
                    self.alarms.end(AlarmKind::Lost, t.id);
                    TrackState::Dropped
                }
                s => s,
            };
        }
    }

    /// Every track's report at `t_end_s`, and the CPA and guard-zone alarms they raise.
    fn report(&mut self, t_end_s: f64, outcome: &mut ScanOutcome) {
        let (own_p, own_v) = self.own.at(t_end_s);
        let heading = self.own.heading_deg.unwrap_or(0.0);
        let mut reports = Vec::with_capacity(self.tracks.len());
        for t in &mut self.tracks {
            let k = t.filter.predicted(t_end_s, 0.0);
            let r = report(t, &k, t_end_s, own_p, own_v);
            let live = matches!(t.state, TrackState::Tracking);
            // Raised inside the limits; ended only 10 % outside them, so an estimate hovering
            // at a limit does not raise it again and again.
            let margin = if t.cpa_alarm { 1.1 } else { 1.0 };
            let danger = live
                && t.vector_ready()
                && r.tcpa_s >= 0.0
                && r.tcpa_s <= margin * self.config.tcpa_limit_s
                && r.cpa_m <= margin * self.config.cpa_limit_m;
            if danger && !t.cpa_alarm {
                let detail = format!("CPA {:.2} NM in {:.1} min", r.cpa_m / 1852.0, r.tcpa_s / 60.0);
                outcome.alarms.push(self.alarms.raise(t_end_s, AlarmKind::Cpa, t.id, detail));
            } else if !danger && t.cpa_alarm {
                self.alarms.end(AlarmKind::Cpa, t.id);
            }
            t.cpa_alarm = danger;
            for (z, zone) in self.config.zones.iter().enumerate() {
                let inside =
                    live && zone.kind == ZoneKind::Acquisition && zone.contains(r.range_m, r.bearing_deg, heading);
                if inside && !t.in_zone[z] {
                    let detail = format!("entered guard zone {} at {:.2} NM", z + 1, r.range_m / 1852.0);
                    outcome.alarms.push(self.alarms.raise(t_end_s, AlarmKind::Guard(z as u8 + 1), t.id, detail));
                } else if !inside && t.in_zone[z] {
                    self.alarms.end(AlarmKind::Guard(z as u8 + 1), t.id);
                }
                t.in_zone[z] = inside;
            }
            if t.state == TrackState::Dropped {
                self.alarms.end(AlarmKind::Cpa, t.id);
            }
            reports.push(r);
        }
        outcome.reports = reports.clone();
        self.reports = reports.into_iter().filter(|r| r.state != TrackState::Dropped).collect();
    }
}

/// Uses a radial velocity: unfolded to the track's prediction of it (relative to own ship,
/// whose velocity over ground is `own_v`), when that prediction is sure to well within the
/// fold; false when it was not used (too unsure, or too far from the prediction).
fn radial_update(filter: &mut Kalman, r: Radial, u: [f64; 2], own_v: [f64; 2]) -> bool {
    let h = radial_row(u);
    let own_along = u[0] * own_v[0] + u[1] * own_v[1];
    let predicted = filter.expect(h) - own_along;
    let spread = filter.variance(h);
    if r.v_max_mps <= 0.0 || 3.0 * spread.sqrt() > r.v_max_mps {
        return false;
    }
    let span = 2.0 * r.v_max_mps;
    let v = r.v_mps + ((predicted - r.v_mps) / span).round() * span;
    let var = radial_variance(r);
    if (v - predicted).powi(2) > 9.0 * (spread + var) {
        return false;
    }
    filter.update(h, v + own_along, var);
    true
}

/// The variance of a pulse-pair velocity, (m/s)²: the estimator's spread at its quality
/// index ρ over M sweeps, (v_max/π)²·(1 − ρ²)/(2Mρ²), plus (0.1 m/s)² left by the antenna
/// motion compensation.
pub fn radial_variance(r: Radial) -> f64 {
    let rho = r.sqi.clamp(0.05, 0.999);
    let m = r.sweeps.max(1) as f64;
    (r.v_max_mps / std::f64::consts::PI).powi(2) * (1.0 - rho * rho) / (2.0 * m * rho * rho) + 0.01
}

/// Metres between two places given by range and bearing from one point.
fn polar_distance(r1: f64, b1: f64, r2: f64, b2: f64) -> f64 {
    let (s1, c1) = b1.to_radians().sin_cos();
    let (s2, c2) = b2.to_radians().sin_cos();
    (r1 * s1 - r2 * s2).hypot(r1 * c1 - r2 * c2)
}
