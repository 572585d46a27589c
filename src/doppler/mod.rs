//! Radial velocity from a dwell's autocorrelation (seed 000, equation 2), in this project's
//! sign: positive = receding.
//!
//! A scatterer at range r returns phase −4πr/λ, so a receding one (r growing by v·T each
//! sweep) turns R(Δm) = mean conj(Z\[m\])·Z\[m+Δm\] by −4π·v·T·Δm/λ. Hence
//! v = −λ/(4π·T·Δm) · arg R(Δm), λ = c/f0 — the seed's c/(4π f0 T)·(1/Δm)·arg Σ… with the
//! sign turned, since it counts approach as positive. Velocities fold at ±λ/(4·T·Δm).
//!
//! The quality index SQI = |R(Δm)|/R(0) is SNR/(SNR+1) for a tone in white noise and about
//! 1/√L for noise alone; an estimate is valid only above both the configured threshold and
//! the noise-only level that L products exceed with probability `false_alarm`.

use crate::layout::Autocorrelation;

/// Speed of light, m/s.
pub const C: f64 = 299_792_458.0;

/// Estimator settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PulsePairConfig {
    /// Δm, the lag in sweeps (1 = adjacent sweeps).
    pub lag: u32,
    /// Least SQI of a valid estimate.
    pub sqi_threshold: f64,
    /// Probability that receiver noise alone passes the SQI test.
    pub false_alarm: f64,
}

impl Default for PulsePairConfig {
    fn default() -> Self {
        PulsePairConfig { lag: 1, sqi_threshold: 0.5, false_alarm: 1e-4 }
    }
}

/// One velocity estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityEstimate {
    /// Radial velocity, m/s, positive = receding (folded into ±`v_max_mps`).
    pub v_mps: f64,
    /// The unambiguous velocity λ/(4·T·Δm).
    pub v_max_mps: f64,
    /// |R(Δm)|/R(0): near 1 for a steady echo, about 1/√L for noise alone.
    pub sqi: f64,
    /// None when valid; else why not.
    pub invalid: Option<&'static str>,
}

impl VelocityEstimate {
    /// True when the estimate passed every check.
    pub fn valid(&self) -> bool {
        self.invalid.is_none()
    }
}

/// λ/(4·T·Δm): the velocity at which estimates fold.
pub fn unambiguous_velocity(frequency_hz: f64, prt_s: f64, lag: u32) -> f64 {
    C / frequency_hz / (4.0 * prt_s * lag as f64)
}

/// The SQI a dwell of `products` lagged products needs to pass: the larger of the configured
/// threshold and √(−ln p / L), the level that noise alone (|R(Δm)|/R(0) roughly Rayleigh with
/// mean square 1/L) exceeds with probability p.
pub fn sqi_needed(config: &PulsePairConfig, products: u32) -> f64 {
    config.sqi_threshold.max((-config.false_alarm.ln() / products.max(1) as f64).sqrt())
}

/// The velocity of a dwell from its autocorrelation.
pub fn estimate(ac: &Autocorrelation, frequency_hz: f64, prt_s: f64, config: &PulsePairConfig) -> VelocityEstimate {
    let v_max = unambiguous_velocity(frequency_hz, prt_s, config.lag);
    let magnitude = (ac.r_re as f64).hypot(ac.r_im as f64);
    let sqi = if ac.r0 > 0.0 { magnitude / ac.r0 as f64 } else { 0.0 };
    let phase = (ac.r_im as f64).atan2(ac.r_re as f64);
    let v = -phase / std::f64::consts::PI * v_max;
    let invalid = if ac.products == 0 {
        Some("dwell shorter than lag + 1 sweeps")
    } else if ac.r0.is_nan() || ac.r0 <= 0.0 {
        Some("no signal")
    } else if sqi < sqi_needed(config, ac.products) {
        Some("low SQI (no coherent signal)")
    } else {
        None
    };
    VelocityEstimate { v_mps: v, v_max_mps: v_max, sqi, invalid }
}

#[cfg(feature = "sim")]
pub mod bench;
pub mod lever_arm;
pub mod output;
pub mod processor;
pub mod replay;
#[cfg(feature = "sim")]
pub mod simulate;
pub mod targets;
pub mod validity;
