//! The sweep (spoke) model: one antenna azimuth, N amplitude samples and optional coherent I/Q.
//!
//! Everything upstream (simulator, and later the ingest decoders) produces `Sweep`s; everything
//! downstream (the planner and both backends) consumes them.

/// One radar sweep as it arrives from the radar.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Time of the sweep in seconds (any epoch; must not go backwards within a stream).
    pub time_s: f64,
    /// Antenna azimuth in degrees, clockwise from the bow.
    pub azimuth_deg: f32,
    /// Own-ship heading in degrees true at this sweep, when a compass is connected.
    pub heading_deg: Option<f32>,
    /// Range of the end of the last sample in metres: sample n of N covers [n·L/N, (n+1)·L/N).
    pub range_m: f32,
    /// Amplitude samples, 0–255 (4-bit radars are scaled ×17 before they get here).
    pub amplitude: Vec<u8>,
    /// Optional coherent samples (I, Q), one per amplitude sample.
    pub iq: Option<Vec<[f32; 2]>>,
    /// Samples the radar itself marked as moving (HALO VelocityTrack), in sample order; a
    /// layer of its own, drawn over the video by `overlay::draw_doppler_marks`.
    pub doppler: Vec<DopplerMark>,
}

/// Which way the radar found a sample moving.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    Approaching,
    Receding,
}

/// One sample the radar marked as moving.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DopplerMark {
    pub sample: u16,
    pub motion: Motion,
}

/// The indices of the sweeps at which the antenna passes the bow (its azimuth falls back by
/// more than half a turn from the sweep before).
pub fn bow_passes(sweeps: &[Sweep]) -> Vec<usize> {
    (1..sweeps.len()).filter(|&k| sweeps[k].azimuth_deg + 180.0 < sweeps[k - 1].azimuth_deg).collect()
}

/// Sweeps the radar sends a rotation: a turn over the commonest azimuth step between
/// consecutive sweeps (sweeps lost on the way do not change it). None for fewer than two.
pub fn sweeps_per_rotation(sweeps: &[Sweep]) -> Option<usize> {
    let mut steps: Vec<f32> = sweeps
        .windows(2)
        .map(|w| (w[1].azimuth_deg - w[0].azimuth_deg).rem_euclid(360.0))
        .filter(|&s| s > 1e-4)
        .collect();
    steps.sort_by(f32::total_cmp);
    let step = *steps.get(steps.len() / 2)?;
    Some((360.0 / step).round() as usize)
}

/// Rotations per minute, from the times of the passes of the bow; None for fewer than two.
pub fn rotations_per_minute(sweeps: &[Sweep]) -> Option<f64> {
    let times: Vec<f64> = bow_passes(sweeps).into_iter().map(|k| sweeps[k].time_s).collect();
    (times.len() >= 2).then(|| 60.0 * (times.len() - 1) as f64 / (times[times.len() - 1] - times[0]))
}
