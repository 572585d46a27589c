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

/// Highest target number a sentence carries.
pub const MAX_NUMBER: u32 = 99;

/// `$…*hh\r\n` around a sentence body.
fn sentence(body: &str) -> String {
    let sum = body.bytes().fold(0u8, |a, b| a ^ b);
    format!("${body}*{sum:02X}\r\n")
}

/// hhmmss.ss of a time in seconds (its time of day).
fn utc(time_s: f64) -> String {
    let day = time_s.rem_euclid(86_400.0);
    let (h, m) = ((day / 3600.0) as u32, ((day % 3600.0) / 60.0) as u32);
    format!("{h:02}{m:02}{:05.2}", (day % 60.0).min(59.99))
}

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
        utc(r.time_s),
        acquisition
    )))
}

/// Degrees as NMEA's d…dmm.mmmm and its hemisphere letter.
fn angle(deg: f64, digits: usize, pos: char, neg: char) -> (String, char) {
    let a = deg.abs();
    let whole = a.floor();
    let minutes = (a - whole) * 60.0;
    (format!("{:0digits$}{:07.4}", whole as u32, minutes.min(59.9999)), if deg < 0.0 { neg } else { pos })
}

/// The track's `$RATLL`, or None when own position is unknown or its number too big.
pub fn tll(r: &TrackReport, own: &OwnShip) -> Option<String> {
    if r.id > MAX_NUMBER {
        return None;
    }
    let (lat, lon) = own.lat_lon(r.time_s, r.offset_m)?;
    let (la, ns) = angle(lat, 2, 'N', 'S');
    let (lo, ew) = angle(lon, 3, 'E', 'W');
    Some(sentence(&format!(
        "RATLL,{:02},{la},{ns},{lo},{ew},T{:02},{},{},",
        r.id,
        r.id,
        utc(r.time_s),
        status(r.state)
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksums_and_angles() {
        // The classic example: $GPGLL,4916.45,N,12311.12,W,225444,A*31
        assert_eq!(sentence("GPGLL,4916.45,N,12311.12,W,225444,A"), "$GPGLL,4916.45,N,12311.12,W,225444,A*31\r\n");
        assert_eq!(angle(-123.5, 3, 'E', 'W'), ("12330.0000".to_string(), 'W'));
        assert_eq!(utc(3723.5), "010203.50");
    }
}
