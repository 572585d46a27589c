//! Is the attitude fit to compensate with (seed 000, third embodiment, claims 1 and 7)?
//!
//! Per scan the attitude is judged on the readings of the last `window_s`: stale (no reading
//! for `stale_s`) or NaN (refused readings leave the series stale) is invalid; |roll| or
//! |pitch| beyond its limit is invalid; a rocking period (from the roll's zero crossings)
//! outside the band is invalid, unless the ship is not rocking at all.
//!
//! The rule that turns validity into what the output says:
//! * `applied` — valid, and compensation makes targets steadier (below);
//! * `suspended` — invalid this scan: this scan is not compensated, the next valid one is;
//! * `cancelled` — invalid for `cancel_after` scans running: not compensated until the
//!   attitude has been valid for `resume_after` scans running;
//! * `improper` — valid, but over the targets followed from the last scan, compensation made
//!   Σ|Vr(k) − Vr(k−1)| larger than without it: not applied while that holds.

use crate::motion::AttitudeSeries;

/// The thresholds of the attitude validity judgement (seed 000).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ValidityConfig {
    /// Rocking periods accepted, seconds.
    pub period_min_s: f64,
    /// Longest rocking period accepted, seconds.
    pub period_max_s: f64,
    /// Largest roll accepted, degrees.
    pub roll_limit_deg: f64,
    /// Largest pitch accepted, degrees.
    pub pitch_limit_deg: f64,
    /// Longest gap since the last reading.
    pub stale_s: f64,
    /// Readings judged.
    pub window_s: f64,
    /// Below this roll amplitude the ship is not rocking and no period is needed.
    pub still_deg: f64,
    /// Scans in a row of invalid attitude before compensation is cancelled.
    pub cancel_after: u32,
    /// Scans in a row of good attitude before a cancelled compensation resumes.
    pub resume_after: u32,
    /// Targets seen in two scans needed before the many-target check can call compensation
    /// improper.
    pub min_pairs: usize,
}

impl Default for ValidityConfig {
    fn default() -> Self {
        ValidityConfig {
            period_min_s: 2.0,
            period_max_s: 30.0,
            roll_limit_deg: 30.0,
            pitch_limit_deg: 15.0,
            stale_s: 2.0,
            window_s: 60.0,
            still_deg: 0.5,
            cancel_after: 3,
            resume_after: 2,
            min_pairs: 3,
        }
    }
}

/// What the output says about compensation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compensation {
    /// Attitude valid and compensation steadies the targets: applied.
    Applied,
    /// Attitude invalid this scan (stale, beyond a limit, a period out of the band): not applied.
    Suspended,
    /// Attitude invalid for `cancel_after` scans in a row: off until valid for `resume_after`.
    Cancelled,
    /// It increased the targets' scan-to-scan change this scan.
    Improper,
}

impl Compensation {
    /// The word the output uses.
    pub fn name(self) -> &'static str {
        match self {
            Compensation::Applied => "applied",
            Compensation::Suspended => "suspended",
            Compensation::Cancelled => "cancelled",
            Compensation::Improper => "improper",
        }
    }

    /// True when the compensated velocity includes the antenna's motion.
    pub fn applies(self) -> bool {
        self == Compensation::Applied
    }
}

/// The rocking period (s) from the zero crossings of roll about its mean, or None with fewer
/// than three crossings.
pub fn rocking_period(times: &[f64], roll: &[f64]) -> Option<f64> {
    let mean = roll.iter().sum::<f64>() / roll.len().max(1) as f64;
    let mut crossings = Vec::new();
    for k in 1..roll.len() {
        let (a, b) = (roll[k - 1] - mean, roll[k] - mean);
        if a == 0.0 || a.signum() != b.signum() {
            // Linear interpolation of the crossing time between the two readings.
            let f = if a == b { 0.0 } else { a / (a - b) };
            crossings.push(times[k - 1] + f * (times[k] - times[k - 1]));
        }
    }
    (crossings.len() >= 3).then(|| 2.0 * (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64)
}

/// Judges the attitude at time `t_s`: Ok, or why not.
pub fn assess(series: &AttitudeSeries, t_s: f64, config: &ValidityConfig) -> Result<(), String> {
    let s = series.samples();
    let end = s.partition_point(|a| a.t_s <= t_s);
    let Some(last) = end.checked_sub(1).map(|k| s[k]) else {
        return Err("no attitude yet".into());
    };
    if t_s - last.t_s > config.stale_s {
        return Err(format!("attitude stale ({:.1} s old)", t_s - last.t_s));
    }
    let start = s.partition_point(|a| a.t_s < t_s - config.window_s);
    let window = &s[start..end];
    let max_roll = window.iter().map(|a| a.roll_deg.abs()).fold(0.0, f64::max);
    let max_pitch = window.iter().map(|a| a.pitch_deg.abs()).fold(0.0, f64::max);
    if max_roll > config.roll_limit_deg {
        return Err(format!("roll {max_roll:.1}° beyond {:.0}°", config.roll_limit_deg));
    }
    if max_pitch > config.pitch_limit_deg {
        return Err(format!("pitch {max_pitch:.1}° beyond {:.0}°", config.pitch_limit_deg));
    }
    let roll: Vec<f64> = window.iter().map(|a| a.roll_deg).collect();
    let spread =
        roll.iter().copied().fold(f64::NEG_INFINITY, f64::max) - roll.iter().copied().fold(f64::INFINITY, f64::min);
    if spread / 2.0 < config.still_deg {
        return Ok(());
    }
    let times: Vec<f64> = window.iter().map(|a| a.t_s).collect();
    match rocking_period(&times, &roll) {
        Some(p) if (config.period_min_s..=config.period_max_s).contains(&p) => Ok(()),
        Some(p) => {
            Err(format!("rocking period {p:.1} s outside {:.0}–{:.0} s", config.period_min_s, config.period_max_s))
        }
        None => Err("rocking period not yet known".into()),
    }
}

/// The scan-to-scan state of compensation (see the module docs for the rule).
#[derive(Clone, Debug, Default)]
pub struct CompensationState {
    invalid_run: u32,
    valid_run: u32,
    cancelled: bool,
    improper: bool,
}

impl CompensationState {
    /// Feeds one scan's attitude verdict and the many-target comparison (Σ|ΔVr| without and
    /// with compensation over `pairs` targets seen in both scans); returns this scan's state.
    pub fn update(
        &mut self,
        valid: bool,
        spread_raw: f64,
        spread_comp: f64,
        pairs: usize,
        config: &ValidityConfig,
    ) -> Compensation {
        if valid {
            self.valid_run += 1;
            self.invalid_run = 0;
            if self.cancelled && self.valid_run >= config.resume_after {
                self.cancelled = false;
            }
        } else {
            self.invalid_run += 1;
            self.valid_run = 0;
            if self.invalid_run >= config.cancel_after {
                self.cancelled = true;
            }
        }
        if pairs >= config.min_pairs {
            self.improper = spread_comp > spread_raw;
        }
        if self.cancelled {
            Compensation::Cancelled
        } else if !valid {
            Compensation::Suspended
        } else if self.improper {
            Compensation::Improper
        } else {
            Compensation::Applied
        }
    }
}
