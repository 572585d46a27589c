//! Doppler aiding: a plot's compensated radial velocity as a measurement of the track's
//! velocity along the line of sight. A pulse-pair velocity is known only modulo 2·v_max, so
//! it is unfolded to the track's own prediction of it, and used only when that prediction is
//! sure to within a third of v_max (3σ < v_max: the wrong fold under 0.3 % likely) and the
//! unfolded value lies within 3σ of it.

use super::filter::{Kalman, radial_row};
use super::plots::Radial;

/// Residual of the antenna-motion compensation in a radial velocity, m/s (1σ).
const COMPENSATION_RESIDUAL_MPS: f64 = 0.1;

/// Uses a radial velocity (relative to own ship, whose velocity over ground is `own_v`, along
/// the unit line of sight `u`); false when it was not used (not a number, too unsure to
/// unfold, or too far from the prediction).
pub fn radial_update(filter: &mut Kalman, r: Radial, u: [f64; 2], own_v: [f64; 2]) -> bool {
    let sound = r.v_mps.is_finite() && r.sqi.is_finite() && r.v_max_mps.is_finite() && r.v_max_mps > 0.0;
    let h = radial_row(u);
    let own_along = u[0] * own_v[0] + u[1] * own_v[1];
    let predicted = filter.expect(h) - own_along;
    let spread = filter.variance(h);
    if !sound || 3.0 * spread.sqrt() > r.v_max_mps {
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
/// index ρ over M sweeps, (v_max/π)²·(1 − ρ²)/(2Mρ²), plus the compensation's residual.
pub fn radial_variance(r: Radial) -> f64 {
    let rho = r.sqi.clamp(0.05, 0.999);
    let m = r.sweeps.max(1) as f64;
    (r.v_max_mps / std::f64::consts::PI).powi(2) * (1.0 - rho * rho) / (2.0 * m * rho * rho)
        + COMPENSATION_RESIDUAL_MPS.powi(2)
}
