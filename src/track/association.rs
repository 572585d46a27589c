//! Which plot each track takes in a scan. Each track is predicted to each plot's own time;
//! pairs whose Mahalanobis distance d² (position along and across the line of sight,
//! chi-square of two degrees) exceeds the gate are not candidates. Plots go to tracks
//! globally nearest first by d² + ln|S| (the likelihood: a sure track's near plot beats an
//! unsure track's), each once.
//!
//! **Against swaps**: a plot that two tracks both want while one of them has nothing else is
//! one echo of two targets passing close (the radar cannot part them). Neither takes it —
//! both coast on their velocity — until it has lasted `MAX_MERGED_SCANS`; then it is a lasting
//! merge (a convoy, one ship hiding another), and the nearer track takes the echo while the
//! other goes unseen, to be lost by the 5-of-10 rule.

use super::filter::{Kalman, position_rows};
use super::measurement::Measured;

/// Plots farther than this from a track's prediction, metres, are not gated at all.
const FAR_M: f64 = 5000.0;

/// Scans two tracks may share one echo, coasting, before the nearer takes it (100 s at 24
/// rpm: a crossing 150 m apart at 8 NM, where the beam is 390 m wide, lasts about 80 s).
pub const MAX_MERGED_SCANS: u32 = 40;

/// What a track gets this scan.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick {
    /// No plot.
    Nothing,
    /// Plot `i`, its own.
    Plot(usize),
    /// Plot `i`, one echo it shares with another track; `nearer` when it would have won it.
    Merged {
        /// The plot.
        plot: usize,
        /// This track is the nearer of the two.
        nearer: bool,
    },
}

/// d² of measurement `m` to the filter predicted to its time with process noise `q`, and
/// ln|S|; None beyond `FAR_M` or for a degenerate S.
pub fn distance(filter: &Kalman, q: f64, m: &Measured) -> Option<(f64, f64)> {
    let k = filter.predicted(m.time_s, q);
    let pos = k.position();
    if (pos[0] - m.ground[0]).hypot(pos[1] - m.ground[1]) > FAR_M {
        return None;
    }
    let (ha, hc) = position_rows(m.u);
    let dot = |h: [f64; 4]| h[0] * m.ground[0] + h[1] * m.ground[1];
    let (a, c) = (dot(ha) - k.expect(ha), dot(hc) - k.expect(hc));
    let saa = k.variance(ha) + m.along_var;
    let scc = k.variance(hc) + m.across_var;
    let sac: f64 = (0..4).map(|i| ha[i] * (0..4).map(|j| k.p[i][j] * hc[j]).sum::<f64>()).sum();
    let det = saa * scc - sac * sac;
    if det.is_nan() || det <= 0.0 {
        return None;
    }
    Some(((a * a * scc - 2.0 * a * c * sac + c * c * saa) / det, det.ln()))
}

/// A track as association sees it: its filter and process noise, and whether it may share an
/// echo (a track being followed; not one still acquiring, nor one lost).
pub struct Candidate<'a> {
    /// Its filter.
    pub filter: &'a Kalman,
    /// Its process noise.
    pub q: f64,
    /// It is followed.
    pub tracking: bool,
}

/// Each track's pick among the measured plots (None entries are not plots) (module docs).
pub fn associate(tracks: &[Candidate], plots: &[Option<Measured>], gate: f64) -> Vec<Pick> {
    let mut pairs = Vec::new();
    for (ti, t) in tracks.iter().enumerate() {
        for (pi, m) in plots.iter().enumerate() {
            let Some(m) = m else { continue };
            if let Some((d2, ln_det)) = distance(t.filter, t.q, m).filter(|(d2, _)| *d2 <= gate) {
                pairs.push((d2 + ln_det, ti, pi));
            }
        }
    }
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut track_of = vec![None; plots.len()];
    let mut picks = vec![Pick::Nothing; tracks.len()];
    for &(_, ti, pi) in &pairs {
        if picks[ti] == Pick::Nothing && track_of[pi].is_none() {
            picks[ti] = Pick::Plot(pi);
            track_of[pi] = Some(ti);
        }
    }
    // A followed track left without a plot that another followed track took: one echo of two.
    for &(_, ti, pi) in &pairs {
        if let (Pick::Nothing, Some(other)) = (picks[ti], track_of[pi])
            && tracks[ti].tracking
            && tracks[other].tracking
        {
            picks[other] = Pick::Merged { plot: pi, nearer: true };
            picks[ti] = Pick::Merged { plot: pi, nearer: false };
        }
    }
    picks
}
