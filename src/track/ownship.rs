//! Own ship as the tracker knows it: a dead-reckoned position over ground from the log's
//! speed and course (metres east and north of where the first reading found it), kept as
//! the legs between readings so that a plot of a scan that ended a moment ago finds where
//! own ship was when the beam crossed it; the compass's heading; and the last position fix,
//! when the input gives one, to put latitude and longitude on targets (TLL).
//!
//! Without a log own ship stays at the origin, and the tracks are of relative motion.

use std::collections::VecDeque;

/// Legs kept: at the log's usual 1 Hz, eight minutes — far more than a scan waits.
const MAX_LEGS: usize = 512;
/// A reading this many seconds behind the last is of another clock.
const CLOCK_BACK_S: f64 = 10.0;

/// One leg: from time `t_s` own ship moved from `position` at `velocity`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Leg {
    t_s: f64,
    position: [f64; 2],
    velocity: [f64; 2],
}

/// A position fix: latitude and longitude, degrees, at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fix {
    /// When, seconds.
    pub t_s: f64,
    /// Latitude, degrees north.
    pub lat_deg: f64,
    /// Longitude, degrees east.
    pub lon_deg: f64,
}

/// Own ship's motion (module docs).
#[derive(Clone, Debug, Default)]
pub struct OwnShip {
    legs: VecDeque<Leg>,
    /// Degrees true, the last reading.
    pub heading_deg: Option<f64>,
    /// The last position fix.
    pub fix: Option<Fix>,
}

impl OwnShip {
    /// The log's reading: speed (m/s) and course (degrees true) over ground from `t_s`.
    pub fn velocity(&mut self, t_s: f64, speed_mps: f64, course_deg: f64) {
        if !(t_s.is_finite() && speed_mps.is_finite() && course_deg.is_finite()) {
            return;
        }
        // A reading a moment late is dropped; one far behind is another clock: start again.
        match self.legs.back() {
            Some(last) if t_s < last.t_s - CLOCK_BACK_S => self.restart(),
            Some(last) if t_s < last.t_s => return,
            _ => {}
        }
        let (s, c) = course_deg.to_radians().sin_cos();
        let velocity = [speed_mps * s, speed_mps * c];
        let position = if self.legs.is_empty() { [0.0, 0.0] } else { self.at(t_s).0 };
        if self.legs.len() >= MAX_LEGS {
            self.legs.pop_front();
        }
        self.legs.push_back(Leg { t_s, position, velocity });
    }

    /// Forgets the dead reckoning (the clock went back: its legs are of another time).
    pub fn restart(&mut self) {
        self.legs.clear();
    }

    /// Whether a log has been read: the tracks are over ground.
    pub fn ground_stabilised(&self) -> bool {
        !self.legs.is_empty()
    }

    /// Position (metres east and north of the origin) and velocity (m/s) at `t_s`.
    pub fn at(&self, t_s: f64) -> ([f64; 2], [f64; 2]) {
        // The legs are in time order: the last one begun by `t_s` (or the first).
        let after = self.legs.partition_point(|l| l.t_s <= t_s);
        let leg = self.legs.get(after.saturating_sub(1));
        match leg {
            Some(l) => {
                let dt = t_s - l.t_s;
                ([l.position[0] + l.velocity[0] * dt, l.position[1] + l.velocity[1] * dt], l.velocity)
            }
            None => ([0.0, 0.0], [0.0, 0.0]),
        }
    }

    /// Latitude and longitude of a point `offset` metres (east, north) from own ship at
    /// `t_s`, once a fix is known (flat earth about the fix: 1′ of latitude is 1852 m).
    pub fn lat_lon(&self, t_s: f64, offset: [f64; 2]) -> Option<(f64, f64)> {
        let fix = self.fix?;
        let (own_then, _) = self.at(fix.t_s);
        let (own_now, _) = self.at(t_s);
        let east = own_now[0] - own_then[0] + offset[0];
        let north = own_now[1] - own_then[1] + offset[1];
        let lat = fix.lat_deg + north / 1852.0 / 60.0;
        let lon = fix.lon_deg + east / (1852.0 * 60.0 * fix.lat_deg.to_radians().cos().max(1e-6));
        Some((lat, (lon + 180.0).rem_euclid(360.0) - 180.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dead_reckons_leg_by_leg() {
        let mut o = OwnShip::default();
        o.velocity(0.0, 10.0, 0.0);
        o.velocity(10.0, 10.0, 90.0);
        let (p, v) = o.at(15.0);
        assert!((p[0] - 50.0).abs() < 1e-9 && (p[1] - 100.0).abs() < 1e-9, "{p:?}");
        assert!((v[0] - 10.0).abs() < 1e-9);
        // A plot from the first leg finds own ship where it was then.
        assert!((o.at(5.0).0[1] - 50.0).abs() < 1e-9);
        o.fix = Some(Fix { t_s: 0.0, lat_deg: 60.0, lon_deg: 5.0 });
        let (lat, lon) = o.lat_lon(0.0, [0.0, 1852.0]).unwrap();
        assert!((lat - (60.0 + 1.0 / 60.0)).abs() < 1e-9 && (lon - 5.0).abs() < 1e-12);
    }
}
