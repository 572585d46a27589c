//! A plot as the tracker measures with it: where it is over ground (own ship's dead-reckoned
//! position when the beam crossed it, plus the plot's offset), the line of sight, and the
//! variances of its two independent errors — along the line of sight (range) and across it
//! (bearing). Made once per plot and scan; a plot with a value that is not a number is not
//! a measurement at all.

use super::ownship::OwnShip;
use super::plots::Plot;
use super::tracker::TrackerConfig;

/// A small floor under the across-beam variance, m²: even at close range an echo's centre is
/// known to a few metres only (the target's own width).
const ACROSS_FLOOR_M2: f64 = 25.0;

/// One plot, measured (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measured {
    /// When, seconds.
    pub time_s: f64,
    /// Position over ground, metres east and north of the dead reckoning's origin.
    pub ground: [f64; 2],
    /// Unit line of sight from own ship, east and north.
    pub u: [f64; 2],
    /// Error variances along and across the line of sight, m².
    pub along_var: f64,
    /// See `along_var`.
    pub across_var: f64,
}

/// Metres east and north of a range and true bearing.
pub fn east_north(range_m: f64, bearing_deg: f64) -> [f64; 2] {
    let (s, c) = bearing_deg.to_radians().sin_cos();
    [range_m * s, range_m * c]
}

/// The plot measured, or None when its time, range or bearing is not a finite number (or the
/// range not positive).
pub fn measure(p: &Plot, own: &OwnShip, config: &TrackerConfig) -> Option<Measured> {
    let sound = p.time_s.is_finite() && p.range_m.is_finite() && p.range_m > 0.0 && p.bearing_deg.is_finite();
    if !sound || !p.cell_m.is_finite() {
        return None;
    }
    let (own_p, _) = own.at(p.time_s);
    let offset = east_north(p.range_m, p.bearing_deg);
    let glint = config.glint_m.powi(2);
    Some(Measured {
        time_s: p.time_s,
        ground: [own_p[0] + offset[0], own_p[1] + offset[1]],
        u: east_north(1.0, p.bearing_deg),
        along_var: config.range_sigma_m.powi(2) + p.cell_m.powi(2) / 12.0 + glint,
        across_var: (p.range_m * config.bearing_sigma_deg.to_radians()).powi(2) + glint + ACROSS_FLOOR_M2,
    })
}
