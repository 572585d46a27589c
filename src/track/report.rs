//! What a track says to the watch officer: range and bearing from own ship, true course and
//! speed over ground, relative course and speed, and the closest point of approach (CPA)
//! and the time to it (TCPA) if both ships hold course and speed; with past positions for
//! the trails. Computed from the track's filter predicted to the end of the scan and own
//! ship's dead reckoning at that time.

use super::filter::Kalman;
use super::tracker::{Acquisition, Track, TrackState};

/// One track at one time (the row `radar-ppi track` prints).
#[derive(Clone, Debug, PartialEq)]
pub struct TrackReport {
    /// The report's time: the end of the scan, seconds.
    pub time_s: f64,
    /// The track's number.
    pub id: u32,
    /// Where it is in its life.
    pub state: TrackState,
    /// How it was acquired.
    pub acquisition: Acquisition,
    /// Range from own ship, metres.
    pub range_m: f64,
    /// True bearing from own ship, degrees.
    pub bearing_deg: f64,
    /// True course over ground, degrees.
    pub course_deg: f64,
    /// True speed over ground, m/s.
    pub speed_mps: f64,
    /// Course relative to own ship, degrees.
    pub rel_course_deg: f64,
    /// Speed relative to own ship, m/s.
    pub rel_speed_mps: f64,
    /// Closest point of approach, metres.
    pub cpa_m: f64,
    /// Time to it, seconds (negative: passed; 0 without relative motion).
    pub tcpa_s: f64,
    /// Whether a radial velocity was used this scan.
    pub doppler: bool,
    /// Whether the filter is following a manoeuvre.
    pub manoeuvring: bool,
    /// Whether its velocity is sure enough to show as a vector (and judge a CPA by).
    pub vector: bool,
    /// Where it is from own ship, metres east and north.
    pub offset_m: [f64; 2],
    /// Its velocity over ground, m/s east and north.
    pub velocity_mps: [f64; 2],
    /// Its velocity relative to own ship, m/s east and north.
    pub rel_velocity_mps: [f64; 2],
    /// Its past positions, oldest first, metres east and north of own ship now.
    pub past_m: Vec<[f64; 2]>,
    /// When it was acquired, seconds.
    pub acquired_s: f64,
}

/// CPA (metres) and TCPA (seconds) of a target at `offset` from own ship moving at `rel_v`
/// relative to it; TCPA 0 and CPA the range when they do not move relative to each other.
pub fn cpa(offset: [f64; 2], rel_v: [f64; 2]) -> (f64, f64) {
    let vv = rel_v[0] * rel_v[0] + rel_v[1] * rel_v[1];
    if vv < 1e-9 {
        return (offset[0].hypot(offset[1]), 0.0);
    }
    let tcpa = -(offset[0] * rel_v[0] + offset[1] * rel_v[1]) / vv;
    ((offset[0] + rel_v[0] * tcpa).hypot(offset[1] + rel_v[1] * tcpa), tcpa)
}

/// Degrees true of a vector east and north.
pub fn course_of(v: [f64; 2]) -> f64 {
    v[0].atan2(v[1]).to_degrees().rem_euclid(360.0)
}

pub(crate) fn report(t: &Track, k: &Kalman, time_s: f64, own_p: [f64; 2], own_v: [f64; 2]) -> TrackReport {
    let p = k.position();
    let v = k.velocity();
    let offset = [p[0] - own_p[0], p[1] - own_p[1]];
    let rel_v = [v[0] - own_v[0], v[1] - own_v[1]];
    let (cpa_m, tcpa_s) = cpa(offset, rel_v);
    TrackReport {
        time_s,
        id: t.id(),
        state: t.state(),
        acquisition: t.acquisition(),
        range_m: offset[0].hypot(offset[1]),
        bearing_deg: course_of(offset),
        course_deg: course_of(v),
        speed_mps: v[0].hypot(v[1]),
        rel_course_deg: course_of(rel_v),
        rel_speed_mps: rel_v[0].hypot(rel_v[1]),
        cpa_m,
        tcpa_s,
        doppler: t.doppler_used(),
        manoeuvring: t.manoeuvring(),
        vector: t.vector_ready(),
        offset_m: offset,
        velocity_mps: v,
        rel_velocity_mps: rel_v,
        past_m: t.past().map(|q| [q[0] - own_p[0], q[1] - own_p[1]]).collect(),
        acquired_s: t.acquired_s(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cpa_of_a_crossing_target() {
        // 1852 m north, moving west at 5 m/s while own ship stays: passes dead ahead at once.
        let (c, t) = cpa([0.0, 1852.0], [-5.0, 0.0]);
        assert!((c - 1852.0).abs() < 1e-9 && t.abs() < 1e-9);
        // 1000 m east and 1000 m north, closing straight in at 10 m/s: collision in 141 s.
        let (c, t) = cpa([1000.0, 1000.0], [-10.0 / 2f64.sqrt(), -10.0 / 2f64.sqrt()]);
        assert!(c < 1e-6 && (t - 141.421356).abs() < 1e-3, "{c} {t}");
        // Moving away: TCPA negative, CPA behind.
        assert!(cpa([0.0, 1000.0], [0.0, 5.0]).1 < 0.0);
    }
}
