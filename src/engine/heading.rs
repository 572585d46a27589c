//! Own ship's heading as the display draws with it: which reading a sweep gets, what north
//! it is from, and when the heading has failed.
//!
//! A sweep carries its own heading (Navico spokes, the simulator) or gets the compass's: a
//! true heading (HDT, THS, HDG with variation), else a magnetic one (a Navico spoke flagged
//! magnetic, HDG without variation) turned true by the magnetic variation when one is known
//! (RMC), else drawn as it is and said to be magnetic — never passed off as true. A reading
//! stands for `HEADING_STALE_S`; a sweep missing its own heading within that time of the last
//! sweep that had one gets that one (a few spokes without a heading do not blank the
//! picture). Past that the heading has failed: the display falls back to head-up (see
//! `Display::heading`) and the change is reported as an alarm.

use crate::config::Orientation;
use crate::sweep::Sweep;

/// How long a heading reading stands for the sweeps after it, seconds: older, the sweep is
/// heading-less (refused in north-up, or the display falls back to head-up).
pub const HEADING_STALE_S: f64 = 5.0;

/// The north a heading is measured from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum North {
    /// True north.
    True,
    /// Magnetic north, the variation unknown: bearings drawn from it are magnetic.
    Magnetic,
}

/// The display's orientation changed because the heading failed or came back: an alarm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadingChange {
    /// Time of the sweep that saw it.
    pub t_s: f64,
    /// True when the heading was lost (or never came), false when it is back.
    pub lost: bool,
    /// The orientation drawn from now on.
    pub drawn: Orientation,
}

impl std::fmt::Display for HeadingChange {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.lost {
            write!(f, "no heading (north-up needs one at most {HEADING_STALE_S} s old): drawing head-up")
        } else {
            write!(f, "heading back: drawing {}", self.drawn)
        }
    }
}

/// The readings a heading comes from.
#[derive(Clone, Debug, Default)]
pub(crate) struct Compass {
    /// (time, degrees) of the last true heading reading.
    true_north: Option<(f64, f64)>,
    /// (time, degrees) of the last magnetic one.
    magnetic: Option<(f64, f64)>,
    /// Magnetic variation, degrees east: it changes over years, so it stands once known.
    variation_deg: Option<f64>,
    /// (time, degrees, north) of the last sweep that had a heading.
    last: Option<(f64, f32, North)>,
}

impl Compass {
    pub(crate) fn true_heading(&mut self, t_s: f64, degrees: f64) {
        self.true_north = Some((t_s, degrees));
    }

    pub(crate) fn magnetic_heading(&mut self, t_s: f64, degrees: f64) {
        self.magnetic = Some((t_s, degrees));
    }

    pub(crate) fn variation(&mut self, degrees: f64) {
        self.variation_deg = Some(degrees);
    }

    /// Gives `sweep` a heading if it has none and one is fresh; the north it is from (None
    /// when it has no heading).
    pub(crate) fn fill(&mut self, sweep: &mut Sweep) -> Option<North> {
        let t = sweep.time_s;
        let fresh = |at: f64| t >= at && t - at <= HEADING_STALE_S;
        let read = match sweep.heading_deg {
            Some(h) => Some((h, North::True)),
            None => match (self.true_north, self.magnetic) {
                (Some((at, h)), _) if fresh(at) => Some((h as f32, North::True)),
                (_, Some((at, h))) if fresh(at) => Some(self.magnetic_to_drawn(h)),
                _ => None,
            },
        };
        // A reading renews the last heading; a sweep given the last one does not.
        let (heading, north) = match read {
            Some((h, n)) => {
                self.last = Some((t, h, n));
                (h, n)
            }
            None => self.last.filter(|&(at, ..)| fresh(at)).map(|(_, h, n)| (h, n))?,
        };
        sweep.heading_deg = Some(heading);
        Some(north)
    }

    fn magnetic_to_drawn(&self, degrees: f64) -> (f32, North) {
        match self.variation_deg {
            Some(v) => ((degrees + v).rem_euclid(360.0) as f32, North::True),
            None => (degrees.rem_euclid(360.0) as f32, North::Magnetic),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sweep(t: f64, heading: Option<f32>) -> Sweep {
        Sweep {
            time_s: t,
            azimuth_deg: 0.0,
            heading_deg: heading,
            range_m: 100.0,
            selected_range_m: None,
            amplitude: vec![0; 4],
            iq: None,
            doppler: Vec::new(),
            source: Default::default(),
        }
    }

    #[test]
    fn a_magnetic_heading_is_true_only_with_the_variation() {
        let mut c = Compass::default();
        c.magnetic_heading(0.0, 100.0);
        let mut s = sweep(1.0, None);
        assert_eq!(c.fill(&mut s), Some(North::Magnetic));
        assert_eq!(s.heading_deg, Some(100.0));
        c.variation(-3.5); // 3.5° W
        let mut s = sweep(2.0, None);
        assert_eq!(c.fill(&mut s), Some(North::True));
        assert_eq!(s.heading_deg, Some(96.5));
        // A true reading wins over a magnetic one.
        c.true_heading(2.5, 90.0);
        let mut s = sweep(3.0, None);
        assert_eq!((c.fill(&mut s), s.heading_deg), (Some(North::True), Some(90.0)));
    }

    #[test]
    fn a_heading_stands_for_its_stale_time_and_no_longer() {
        let mut c = Compass::default();
        let mut s = sweep(0.0, Some(45.0));
        assert_eq!(c.fill(&mut s), Some(North::True));
        // Spokes without a heading within the stale time keep the last one.
        let mut s = sweep(HEADING_STALE_S - 0.1, None);
        assert_eq!((c.fill(&mut s), s.heading_deg), (Some(North::True), Some(45.0)));
        let mut s = sweep(2.0 * HEADING_STALE_S, None);
        assert_eq!((c.fill(&mut s), s.heading_deg), (None, None));
    }
}
