//! Ship motion: attitude samples, their interpolation to sweep times, and the antenna's
//! position and velocity about the centre of gravity (seed 000, equations 3–10).
//!
//! Body axes: x forward, y starboard, z down. Roll φ positive = starboard down, pitch θ
//! positive = bow up. The antenna's offset from the centre of gravity is A (a mast of height
//! h is A = (0, 0, −h)); with roll and pitch it sits at R = Θ(θ)·Φ(φ)·A.

use glam::{DMat3, DVec3};

/// One inclination-sensor reading.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attitude {
    /// Time of the reading, seconds.
    pub t_s: f64,
    /// Roll, degrees, + starboard down.
    pub roll_deg: f64,
    /// Pitch, degrees, + bow up.
    pub pitch_deg: f64,
}

/// Why a reading was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AttitudeReject {
    /// NaN or infinite time, roll or pitch.
    NotFinite,
    /// Not later than the reading before it.
    OutOfOrder,
}

/// How readings are interpolated to sweep times.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AttitudeInterpolation {
    /// Straight lines between readings (seed 000, second embodiment). The antenna velocity it
    /// implies is constant between readings: at 2 Hz and a 5.5 s roll on a 6 m mast it is off
    /// by up to ±0.3 m/s near each reading.
    Linear,
    /// Cubic Hermite through the readings, tangents from the neighbouring readings
    /// (Catmull–Rom); linear in the first and last interval. Its velocity follows the roll
    /// better, but still ±0.15 m/s off at 2 Hz, and it differentiates the sensor's noise.
    Cubic,
    /// Band-limited: a Lanczos-windowed sinc (6 lobes) with its cutoff at 1 Hz or the
    /// readings' Nyquist frequency, whichever is lower. Ship roll and pitch (periods of 3 s
    /// and more) lie well below it, so at 2 Hz the roll rate is reconstructed to ~1 %, and
    /// at 10 Hz most of the sensor noise is filtered out. Needs readings 3/cutoff seconds
    /// either side of the time asked for (3 s at 2 Hz and faster).
    #[default]
    LowPass,
}

/// Cutoff of the band-limited interpolation, Hz.
const LOW_PASS_HZ: f64 = 1.0;
/// Lobes of the Lanczos window.
const LANCZOS_LOBES: f64 = 6.0;

fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-9 { 1.0 } else { (std::f64::consts::PI * x).sin() / (std::f64::consts::PI * x) }
}

/// Readings in time order, interpolated to any time between the first and the last (seed
/// 000, second embodiment: the sensor is slower than the sweeps and not in step).
#[derive(Clone, Debug, Default)]
pub struct AttitudeSeries {
    samples: Vec<Attitude>,
    /// How readings are interpolated to a sweep's time.
    pub interpolation: AttitudeInterpolation,
    /// Readings refused as not finite.
    pub not_finite: u64,
    /// Readings refused as out of order.
    pub out_of_order: u64,
}

impl AttitudeSeries {
    /// An empty series, interpolated linearly.
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty series, interpolated as given.
    pub fn with_interpolation(interpolation: AttitudeInterpolation) -> Self {
        AttitudeSeries { interpolation, ..Self::default() }
    }

    /// Adds a reading; a bad one is counted and refused, the series is unchanged.
    pub fn push(&mut self, a: Attitude) -> Result<(), AttitudeReject> {
        if !(a.t_s.is_finite() && a.roll_deg.is_finite() && a.pitch_deg.is_finite()) {
            self.not_finite += 1;
            return Err(AttitudeReject::NotFinite);
        }
        if self.samples.last().is_some_and(|l| a.t_s <= l.t_s) {
            self.out_of_order += 1;
            return Err(AttitudeReject::OutOfOrder);
        }
        self.samples.push(a);
        Ok(())
    }

    /// The readings accepted, in time order.
    pub fn samples(&self) -> &[Attitude] {
        &self.samples
    }

    /// Cutoff (Hz) of the band-limited interpolation: 1 Hz or the readings' Nyquist frequency.
    fn cutoff_hz(&self) -> f64 {
        let s = &self.samples;
        let n = s.len().min(16);
        if n < 2 {
            return LOW_PASS_HZ;
        }
        let spacing = (s[s.len() - 1].t_s - s[s.len() - n].t_s) / (n - 1) as f64;
        LOW_PASS_HZ.min(0.5 / spacing)
    }

    /// How far past a time readings must reach before `at` can answer for it.
    pub fn support_s(&self) -> f64 {
        match self.interpolation {
            AttitudeInterpolation::Linear => 0.0,
            AttitudeInterpolation::Cubic => self.samples.windows(2).last().map_or(0.0, |w| w[1].t_s - w[0].t_s),
            AttitudeInterpolation::LowPass => LANCZOS_LOBES / (2.0 * self.cutoff_hz()),
        }
    }

    /// The attitude at `t_s`, interpolated as `interpolation` says; None outside the readings
    /// (for the band-limited kind, None closer to either end than its support).
    pub fn at(&self, t_s: f64) -> Option<Attitude> {
        if self.interpolation == AttitudeInterpolation::LowPass {
            return self.low_pass(t_s);
        }
        let s = &self.samples;
        let k = s.partition_point(|a| a.t_s <= t_s);
        if k == 0 || (k == s.len() && s.last()?.t_s < t_s) {
            return None;
        }
        if k == s.len() {
            return s.last().copied();
        }
        let (a, b) = (s[k - 1], s[k]);
        let h = b.t_s - a.t_s;
        let f = (t_s - a.t_s) / h;
        if self.interpolation == AttitudeInterpolation::Linear || k < 2 || k + 1 >= s.len() {
            return Some(Attitude {
                t_s,
                roll_deg: a.roll_deg + f * (b.roll_deg - a.roll_deg),
                pitch_deg: a.pitch_deg + f * (b.pitch_deg - a.pitch_deg),
            });
        }
        let (p, n) = (s[k - 2], s[k + 1]);
        // Hermite basis on [a, b]; tangents (per second) from the readings either side.
        let (f2, f3) = (f * f, f * f * f);
        let (h00, h10, h01, h11) = (2.0 * f3 - 3.0 * f2 + 1.0, f3 - 2.0 * f2 + f, -2.0 * f3 + 3.0 * f2, f3 - f2);
        let cubic = |pv: f64, av: f64, bv: f64, nv: f64| {
            let ma = (bv - pv) / (b.t_s - p.t_s);
            let mb = (nv - av) / (n.t_s - a.t_s);
            h00 * av + h10 * h * ma + h01 * bv + h11 * h * mb
        };
        Some(Attitude {
            t_s,
            roll_deg: cubic(p.roll_deg, a.roll_deg, b.roll_deg, n.roll_deg),
            pitch_deg: cubic(p.pitch_deg, a.pitch_deg, b.pitch_deg, n.pitch_deg),
        })
    }
}

impl AttitudeSeries {
    fn low_pass(&self, t_s: f64) -> Option<Attitude> {
        let s = &self.samples;
        let half_period = 0.5 / self.cutoff_hz();
        let reach = LANCZOS_LOBES * half_period;
        if s.is_empty() || t_s - reach < s[0].t_s || t_s + reach > s[s.len() - 1].t_s {
            return None;
        }
        let (lo, hi) = (s.partition_point(|a| a.t_s < t_s - reach), s.partition_point(|a| a.t_s <= t_s + reach));
        let (mut w_sum, mut roll, mut pitch) = (0.0, 0.0, 0.0);
        for a in &s[lo..hi] {
            let x = (t_s - a.t_s) / half_period;
            let w = sinc(x) * sinc(x / LANCZOS_LOBES);
            w_sum += w;
            roll += w * a.roll_deg;
            pitch += w * a.pitch_deg;
        }
        (w_sum.abs() > 1e-9).then(|| Attitude { t_s, roll_deg: roll / w_sum, pitch_deg: pitch / w_sum })
    }
}

/// Φ(φ), seed equation 6: rotation about the x (forward) axis by the roll.
pub fn roll_matrix(roll_rad: f64) -> DMat3 {
    let (s, c) = roll_rad.sin_cos();
    DMat3::from_cols(DVec3::new(1.0, 0.0, 0.0), DVec3::new(0.0, c, s), DVec3::new(0.0, -s, c))
}

/// Θ(θ), seed equation 7: rotation about the y (starboard) axis by the pitch.
pub fn pitch_matrix(pitch_rad: f64) -> DMat3 {
    let (s, c) = pitch_rad.sin_cos();
    DMat3::from_cols(DVec3::new(c, 0.0, -s), DVec3::new(0.0, 1.0, 0.0), DVec3::new(s, 0.0, c))
}

/// R = Θ(θ)·Φ(φ)·A, seed equation 5.
pub fn antenna_position(attitude: &Attitude, lever_arm: DVec3) -> DVec3 {
    pitch_matrix(attitude.pitch_deg.to_radians()) * roll_matrix(attitude.roll_deg.to_radians()) * lever_arm
}

/// The antenna's velocity about the centre of gravity at `t_s`: the central difference of its
/// position over `dt_s` (the sweep spacing), from the interpolated attitude (seed equation 8,
/// at sweep rate rather than sensor rate). None where the series does not cover t ± dt/2.
pub fn antenna_velocity(series: &AttitudeSeries, lever_arm: DVec3, t_s: f64, dt_s: f64) -> Option<DVec3> {
    let a = series.at(t_s - dt_s / 2.0)?;
    let b = series.at(t_s + dt_s / 2.0)?;
    Some((antenna_position(&b, lever_arm) - antenna_position(&a, lever_arm)) / dt_s)
}

/// The component of a body-frame velocity along the antenna azimuth α (degrees from the bow,
/// clockwise): vx·cos α + vy·sin α, seed equation 10. Positive = towards the target.
pub fn along_azimuth(v: DVec3, azimuth_deg: f64) -> f64 {
    let (s, c) = azimuth_deg.to_radians().sin_cos();
    v.x * c + v.y * s
}
