//! The engine's tracking stage: the plot extractor over the admitted sweeps and the tracker
//! over its plots, with the Doppler processor's rows joined to the plots they measured.
//!
//! At each pass of the bow the rotation's plots wait here until the Doppler processor has
//! processed the same rotation (it waits for attitude past the rotation's end, usually a
//! few sweeps), so each plot can take the radial velocity of the row nearest it in place
//! and time; a rotation whose sweeps had no I/Q, or an engine without Doppler, goes to the
//! tracker at once. The rows of the last `RECENT_S` are kept too, for plots that come a
//! scan late (an echo across the bow waits for the next scan's sweeps). At most
//! `MAX_WAITING` rotations wait, so a Doppler processor that falls silent delays the tracks
//! by that much and no more.

use crate::doppler::processor::TargetRow;
use crate::doppler::unambiguous_velocity;
use crate::engine::doppler::DopplerStage;
use crate::sweep::Sweep;
use crate::track::plots::{Plot, PlotConfig, PlotExtractor, Radial};
use crate::track::tracker::{ScanOutcome, Tracker, TrackerConfig};
use std::collections::VecDeque;

/// How the engine tracks targets.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrackSetup {
    /// How plots are made from the video.
    pub plots: PlotConfig,
    /// How the tracker runs.
    pub tracker: TrackerConfig,
}

/// Rotations that wait for their Doppler rows at most.
const MAX_WAITING: usize = 6;
/// Seconds of Doppler rows kept for plots that come late, and most rows kept.
const RECENT_S: f64 = 10.0;
const MAX_RECENT: usize = 4096;
/// A row and a plot more than this far apart in time are not of one echo, seconds.
const SAME_ECHO_S: f64 = 1.0;

/// A rotation's plots waiting for its Doppler rows.
struct Waiting {
    plots: Vec<Plot>,
    end_s: f64,
    /// Whether any of its sweeps had I/Q (else no rows will come).
    iq: bool,
}

/// The stage (module docs).
pub struct TrackStage {
    extractor: PlotExtractor,
    tracker: Tracker,
    waiting: VecDeque<Waiting>,
    /// The rotation in progress: its last sweep's time, and whether it had I/Q.
    scan: Option<(f64, bool)>,
    /// Valid rows of the last `RECENT_S`, with the velocity at which they fold.
    recent: VecDeque<(TargetRow, f64)>,
}

impl TrackStage {
    pub(crate) fn new(setup: TrackSetup) -> Self {
        TrackStage {
            extractor: PlotExtractor::new(setup.plots),
            tracker: Tracker::new(setup.tracker),
            waiting: VecDeque::new(),
            scan: None,
            recent: VecDeque::new(),
        }
    }

    /// The tracker: tracks, reports, alarms.
    pub fn tracker(&self) -> &Tracker {
        &self.tracker
    }

    /// The tracker, to acquire, cancel, acknowledge and set zones.
    pub fn tracker_mut(&mut self) -> &mut Tracker {
        &mut self.tracker
    }

    /// The plot extractor (its settings and what it dropped).
    pub fn extractor(&self) -> &PlotExtractor {
        &self.extractor
    }

    /// An admitted sweep (its heading already filled in from the compass).
    pub(crate) fn sweep(&mut self, sweep: &Sweep, doppler: &DopplerStage) -> Vec<ScanOutcome> {
        let mut out = Vec::new();
        if let Some(plots) = self.extractor.push(sweep) {
            self.close(plots);
            out = self.release(doppler, false);
        }
        let iq = sweep.iq.is_some();
        self.scan = Some((sweep.time_s, self.scan.is_some_and(|(_, had)| had) || iq));
        out
    }

    /// The antenna passed the bow.
    pub(crate) fn end_scan(&mut self, doppler: &DopplerStage) -> Vec<ScanOutcome> {
        let plots = self.extractor.end_scan();
        self.close(plots);
        self.release(doppler, false)
    }

    fn close(&mut self, mut plots: Vec<Plot>) {
        if let Some((end_s, iq)) = self.scan.take() {
            for (row, v_max) in &self.recent {
                join(&mut plots, row, *v_max);
            }
            self.waiting.push_back(Waiting { plots, end_s, iq });
        }
    }

    /// Rows of Doppler scans just processed: joined to the plots they measured, and kept a
    /// while for plots still to come.
    pub(crate) fn rows(&mut self, rows: &[TargetRow], doppler: &DopplerStage) -> Vec<ScanOutcome> {
        let v_max = doppler.processor().map(|p| {
            let c = p.config();
            unambiguous_velocity(c.frequency_hz, 1.0 / c.prf_hz, c.pulse_pair.lag)
        });
        if let Some(v_max) = v_max {
            for row in rows.iter().filter(|r| r.valid && r.compensation.applies()) {
                for w in &mut self.waiting {
                    join(&mut w.plots, row, v_max);
                }
                if self.recent.len() >= MAX_RECENT {
                    self.recent.pop_front();
                }
                self.recent.push_back((row.clone(), v_max));
            }
            let newest = self.recent.back().map_or(f64::NEG_INFINITY, |(r, _)| r.time_s);
            while self.recent.front().is_some_and(|(r, _)| r.time_s < newest - RECENT_S) {
                self.recent.pop_front();
            }
        }
        self.release(doppler, false)
    }

    /// Hands the rotations whose rows are all in (or that will get none) to the tracker;
    /// every one when `all`.
    fn release(&mut self, doppler: &DopplerStage, all: bool) -> Vec<ScanOutcome> {
        let done = doppler.processor().and_then(|p| p.processed_until_s());
        let no_rows = doppler.unavailable().is_some();
        let mut out = Vec::new();
        while let Some(w) = self.waiting.front() {
            let ready = all
                || no_rows
                || !w.iq
                || done.is_some_and(|d| d >= w.end_s - 1e-9)
                || self.waiting.len() > MAX_WAITING;
            if !ready {
                break;
            }
            let Some(w) = self.waiting.pop_front() else { break };
            out.push(self.tracker.scan(&w.plots, w.end_s));
        }
        out
    }

    /// The end of the input: every rotation still waiting goes to the tracker (the one in
    /// progress is incomplete and is dropped, as the Doppler processor drops it).
    pub(crate) fn finish(&mut self, doppler: &DopplerStage) -> Vec<ScanOutcome> {
        self.release(doppler, true)
    }
}

/// Gives the row's velocity to the plot nearest it, if it is close enough in place and time
/// to be the same echo (the better estimate where two rows reach one plot).
fn join(plots: &mut [Plot], row: &TargetRow, v_max: f64) {
    let (s, c) = row.bearing_deg.to_radians().sin_cos();
    let at = [row.range_m * s, row.range_m * c];
    let distance = |p: &Plot| {
        let (s, c) = p.bearing_deg.to_radians().sin_cos();
        (p.range_m * s - at[0]).hypot(p.range_m * c - at[1])
    };
    let reach =
        |p: &Plot| p.range_extent_m.max(p.range_m * p.azimuth_extent_deg.to_radians()) / 2.0 + 2.0 * p.cell_m + 30.0;
    let best = plots
        .iter_mut()
        .filter(|p| (p.time_s - row.time_s).abs() <= SAME_ECHO_S && distance(p) <= reach(p))
        .min_by(|a, b| distance(a).total_cmp(&distance(b)));
    if let Some(p) = best
        && p.radial.is_none_or(|r| r.sqi < row.sqi)
    {
        p.radial = Some(Radial { v_mps: row.v_comp_mps, sqi: row.sqi, sweeps: row.sweeps, v_max_mps: v_max });
    }
}
