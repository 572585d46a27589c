//! NMEA 0183 sentences of the tracks, as chart plotters and OpenCPN read them: `$RATTM`
//! (tracked target message: range, bearing, true course and speed, CPA, TCPA, status) for
//! each track, and `$RATLL` (its latitude and longitude) when own ship's position is known.
//! Distances in nautical miles, speeds in knots, bearings and courses true. The target
//! number has two digits: tracks numbered above 99 are not sent (counted by the caller).
//! We write these few sentences ourselves: the `nmea` crate parses but does not write them.

use super::KNOT_MPS;
use super::ownship::OwnShip;
use super::report::TrackReport;
use super::tracker::{Acquisition, TrackState};
use crate::nmea_text::{degrees_minutes, sentence, time_of_day};

/// Highest target number a sentence carries.
pub const MAX_NUMBER: u32 = 99;

fn status(state: TrackState) -> char {
    match state {
        TrackState::Acquiring => 'Q',
        TrackState::Tracking => 'T',
        TrackState::Lost | TrackState::Dropped => 'L',
    }
}

/// The track's `$RATTM`, or None when its number has more than two digits.
pub fn ttm(r: &TrackReport) -> Option<String> {
    if r.id > MAX_NUMBER {
        return None;
    }
    let acquisition = match r.acquisition {
        Acquisition::Auto => 'A',
        Acquisition::Manual => 'M',
    };
    Some(sentence(&format!(
        "RATTM,{:02},{:.3},{:.1},T,{:.1},{:.1},T,{:.3},{:.2},N,T{:02},{},,{},{}",
        r.id,
        r.range_m / 1852.0,
        r.bearing_deg,
        r.speed_mps / KNOT_MPS,
        r.course_deg,
        r.cpa_m / 1852.0,
        r.tcpa_s / 60.0,
        r.id,
        status(r.state),
        time_of_day(r.time_s),
        acquisition
    )))
}

/// The track's `$RATLL`, or None when own position is unknown or its number too big.
pub fn tll(r: &TrackReport, own: &OwnShip) -> Option<String> {
    if r.id > MAX_NUMBER {
        return None;
    }
    let (lat, lon) = own.lat_lon(r.time_s, r.offset_m)?;
    let (la, ns) = degrees_minutes(lat, 2, 'N', 'S');
    let (lo, ew) = degrees_minutes(lon, 3, 'E', 'W');
    Some(sentence(&format!(
        "RATLL,{:02},{la},{ns},{lo},{ew},T{:02},{},{},",
        r.id,
        r.id,
        time_of_day(r.time_s),
        status(r.state)
    )))
}
