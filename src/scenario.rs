//! The scenario file (TOML): radar, own ship, targets, land and sea, read strictly.
//!
//! Unknown keys, missing required keys and negative or non-finite values are errors that name
//! the file and the key. The key names are an interface: checks outside the project use them.

use serde::Deserialize;
use std::path::Path;

/// A scenario file: the radar, own ship, targets, land and sea (assets/scenarios/).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Seed of every random draw: the same file gives the same sweeps, bit for bit.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// The radar.
    pub radar: Radar,
    /// Own ship: its track and its motion.
    #[serde(default)]
    pub ownship: Ownship,
    /// The targets (`[[target]]` tables).
    #[serde(default, rename = "target")]
    pub targets: Vec<Target>,
    /// Land masses.
    #[serde(default)]
    pub land: Vec<Land>,
    /// Sea clutter.
    #[serde(default)]
    pub sea: Sea,
}

/// The radar of a scenario.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Radar {
    /// Carrier frequency f0, Hz.
    pub frequency_hz: f64,
    /// Sweeps per second.
    pub prf_hz: f64,
    /// Antenna rotations per minute.
    pub rpm: f64,
    /// Samples per sweep.
    pub samples: u32,
    /// Range of the last sample, metres.
    pub range_m: f64,
    /// Two-way −3 dB beamwidth, degrees.
    #[serde(default = "default_beamwidth")]
    pub beamwidth_deg: f64,
    /// Mean receiver-noise amplitude on the 0–255 scale.
    #[serde(default = "default_noise")]
    pub noise: f64,
    /// Probability per sample of a solitary impulse.
    #[serde(default)]
    pub speckle_rate: f64,
    /// Amplitude of a solitary impulse, 0–255.
    #[serde(default = "default_speckle_amplitude")]
    pub speckle_amplitude: f64,
    /// Per-pulse SNR of a target of amplitude 255 (others scale with amplitude²). Without it
    /// target amplitudes are used as they are against `noise`.
    #[serde(default)]
    pub snr_db: Option<f64>,
    /// The antenna's bearing encoder, steps a turn: each sweep reports its azimuth rounded
    /// down to a step (Navico: 4096). Without it the azimuth is exact.
    #[serde(default)]
    pub bearing_steps: Option<u32>,
}

/// Own ship of a scenario.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Ownship {
    /// Heading at the start, degrees true.
    #[serde(default)]
    pub heading_deg: f64,
    /// Speed over ground, knots (on `course_deg`).
    #[serde(default)]
    pub speed_kn: f64,
    /// Course over ground, degrees true.
    #[serde(default)]
    pub course_deg: f64,
    /// Steady turn, degrees per second (heading and course turn together).
    #[serde(default)]
    pub turn_rate_deg_s: f64,
    /// Sudden heading changes (the seed's foul-weather case): the compass jumps, the track does not.
    #[serde(default)]
    pub heading_steps: Vec<HeadingStep>,
    /// Changes of course and speed, in time order (`[[ownship.manoeuvre]]`): the heading turns
    /// with the course. Not with a steady `turn_rate_deg_s`.
    #[serde(default, rename = "manoeuvre")]
    pub manoeuvres: Vec<Manoeuvre>,
    /// Roll, a sum of sinusoids (positive = starboard down).
    #[serde(default)]
    pub roll: Vec<Oscillation>,
    /// Pitch, a sum of sinusoids (positive = bow up).
    #[serde(default)]
    pub pitch: Vec<Oscillation>,
    /// Inclination-sensor rate (not in step with the sweeps).
    #[serde(default = "default_attitude_rate")]
    pub attitude_rate_hz: f64,
    /// The sensor reports the attitude of this long ago.
    #[serde(default)]
    pub attitude_delay_s: f64,
    /// Standard deviation of the sensor's noise.
    #[serde(default)]
    pub attitude_noise_deg: f64,
    /// The gyro compass's constant error: every heading it reports is this much off, degrees.
    #[serde(default)]
    pub gyro_bias_deg: f64,
    /// Standard deviation of the gyro's noise on each heading it reports, degrees.
    #[serde(default)]
    pub gyro_noise_deg: f64,
    /// The speed log's constant error: every speed it reports is this much off, knots.
    #[serde(default)]
    pub log_error_kn: f64,
    /// Standard deviation of the log's noise on each speed it reports, knots.
    #[serde(default)]
    pub log_noise_kn: f64,
    /// Where own ship is at t = 0: latitude and longitude, degrees (the tracker's position
    /// fix, for `$RATLL`); unknown when absent.
    #[serde(default)]
    pub position_deg: Option<[f64; 2]>,
    /// Antenna offset from the centre of gravity, body axes (x forward, y starboard, z down).
    #[serde(default = "default_antenna_offset")]
    pub antenna_offset_m: [f64; 3],
    /// A ship model (OBJ) whose `antenna` and `cog`/`hull` objects give the lever arm the
    /// Doppler processor uses (the simulator's antenna stays at `antenna_offset_m`, the truth).
    #[serde(default)]
    pub ship_model: Option<String>,
}

impl Default for Ownship {
    fn default() -> Self {
        Ownship {
            heading_deg: 0.0,
            speed_kn: 0.0,
            course_deg: 0.0,
            turn_rate_deg_s: 0.0,
            heading_steps: Vec::new(),
            manoeuvres: Vec::new(),
            roll: Vec::new(),
            pitch: Vec::new(),
            attitude_rate_hz: default_attitude_rate(),
            attitude_delay_s: 0.0,
            attitude_noise_deg: 0.0,
            gyro_bias_deg: 0.0,
            gyro_noise_deg: 0.0,
            log_error_kn: 0.0,
            log_noise_kn: 0.0,
            position_deg: None,
            antenna_offset_m: default_antenna_offset(),
            ship_model: None,
        }
    }
}

/// One sinusoidal component of roll or pitch.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Oscillation {
    /// Amplitude, degrees.
    pub amplitude_deg: f64,
    /// Period, seconds.
    pub period_s: f64,
    /// Phase at t = 0, degrees.
    #[serde(default)]
    pub phase_deg: f64,
}

impl Oscillation {
    /// Angle (deg) and rate (deg/s) at time t of a sum of components.
    pub fn sum(components: &[Oscillation], t: f64) -> (f64, f64) {
        components.iter().fold((0.0, 0.0), |(a, r), c| {
            let w = std::f64::consts::TAU / c.period_s;
            let p = w * t + c.phase_deg.to_radians();
            (a + c.amplitude_deg * p.sin(), r + c.amplitude_deg * w * p.cos())
        })
    }
}

/// A sudden change of heading (a yaw step).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HeadingStep {
    /// When, seconds.
    pub t_s: f64,
    /// By how much, degrees (+ to starboard).
    pub delta_deg: f64,
}

/// A target's manoeuvre: from `t_s` on it steers `course_deg` at `speed_kn` (a step change,
/// the hardest case for a tracker: a real turn takes some seconds).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Manoeuvre {
    /// When, seconds.
    pub t_s: f64,
    /// The new course, degrees true.
    pub course_deg: f64,
    /// The new speed, knots.
    pub speed_kn: f64,
}

/// A point target moving on straight legs: its course and speed, then its manoeuvres.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Target {
    /// Initial range from own ship, metres.
    pub range_m: f64,
    /// Initial true bearing, degrees.
    pub bearing_deg: f64,
    /// Speed, knots.
    #[serde(default)]
    pub speed_kn: f64,
    /// Course, degrees true.
    #[serde(default)]
    pub course_deg: f64,
    /// Peak echo amplitude, 0–255.
    #[serde(default = "default_target_amplitude")]
    pub amplitude: f64,
    /// Radial extent, metres.
    #[serde(default = "default_target_size")]
    pub size_m: f64,
    /// Glint: standard deviation of the echo's centre along the target's length (its course),
    /// drawn afresh each sweep, metres.
    #[serde(default)]
    pub glint_m: f64,
    /// Changes of course and speed, in time order (`[[target.manoeuvre]]`).
    #[serde(default, rename = "manoeuvre")]
    pub manoeuvres: Vec<Manoeuvre>,
}

/// A land mass: a closed polygon in metres east and north of own ship's starting position.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Land {
    /// The polygon's corners, metres east and north.
    pub points: Vec<[f64; 2]>,
    /// Echo amplitude at the coastline, 0–255; it falls off inland.
    #[serde(default = "default_land_amplitude")]
    pub amplitude: f64,
}

/// Sea clutter: Rayleigh amplitude with `clutter` mean out to `clutter_range_m`, falling off
/// as range^−1.5 beyond.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Sea {
    /// Mean clutter amplitude near own ship, 0–255.
    #[serde(default)]
    pub clutter: f64,
    /// Range out to which the clutter keeps its mean, metres.
    #[serde(default = "default_clutter_range")]
    pub clutter_range_m: f64,
}

impl Default for Sea {
    fn default() -> Self {
        Sea { clutter: 0.0, clutter_range_m: default_clutter_range() }
    }
}

fn default_seed() -> u64 {
    1
}
fn default_beamwidth() -> f64 {
    2.0
}
fn default_noise() -> f64 {
    6.0
}
fn default_speckle_amplitude() -> f64 {
    200.0
}
fn default_target_amplitude() -> f64 {
    220.0
}
fn default_target_size() -> f64 {
    20.0
}
fn default_land_amplitude() -> f64 {
    200.0
}
fn default_clutter_range() -> f64 {
    500.0
}
fn default_attitude_rate() -> f64 {
    2.0
}
fn default_antenna_offset() -> [f64; 3] {
    [0.0, 0.0, -6.0]
}

/// Largest scenario file read, bytes: far more than any scene needs; a larger file (or an
/// endless one, `/dev/zero`) is refused before it fills memory.
pub const MAX_FILE: u64 = 1 << 20;
/// Longest error message passed on, characters (a deeply nested line would print it all).
const MAX_MESSAGE: usize = 400;

/// Limits on the radar's timing, so that a scenario cannot ask for more sweeps, readings or
/// memory than a real radar would (the key is named when one is out of range). Ship radars
/// turn at 12–60 rpm and fire at up to a few kHz; sensors report at up to a few hundred Hz.
const PRF_HZ: (f64, f64) = (1.0, 100_000.0);
const RPM: (f64, f64) = (1.0, 120.0);
const ATTITUDE_RATE_HZ: (f64, f64) = (0.01, 1000.0);
/// Most sweeps in one rotation (prf · 60 / rpm): what one scan's Doppler buffers hold.
const MAX_SWEEPS_PER_ROTATION: f64 = 1.0e6;
/// Shortest roll or pitch period, seconds (faster than any hull moves).
const MIN_PERIOD_S: f64 = 0.1;

impl Scenario {
    /// Reads and checks a scenario file (at most `MAX_FILE` bytes).
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = crate::files::read_capped(path, MAX_FILE)?;
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Parses and checks scenario text; the error names the key.
    pub fn parse(text: &str) -> Result<Self, String> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| shorten(e.to_string().trim_end()))?;
        scenario.validate()?;
        Ok(scenario)
    }

    /// Checks every value against its range (after changing one in code); the error names
    /// the key.
    pub fn validate(&self) -> Result<(), String> {
        let r = &self.radar;
        positive("radar.frequency_hz", r.frequency_hz)?;
        within("radar.prf_hz", r.prf_hz, PRF_HZ.0, PRF_HZ.1)?;
        within("radar.rpm", r.rpm, RPM.0, RPM.1)?;
        if r.prf_hz * 60.0 / r.rpm > MAX_SWEEPS_PER_ROTATION {
            return Err(format!(
                "radar.prf_hz: {} Hz at {} rpm is {:.0} sweeps a rotation; at most {MAX_SWEEPS_PER_ROTATION}",
                r.prf_hz,
                r.rpm,
                r.prf_hz * 60.0 / r.rpm
            ));
        }
        within("radar.range_m", r.range_m, f64::MIN_POSITIVE, crate::config::MAX_RANGE_M as f64)?;
        positive("radar.beamwidth_deg", r.beamwidth_deg)?;
        non_negative("radar.noise", r.noise)?;
        within("radar.speckle_rate", r.speckle_rate, 0.0, 1.0)?;
        within("radar.speckle_amplitude", r.speckle_amplitude, 0.0, 255.0)?;
        if r.samples == 0 || r.samples > 65536 {
            return Err(format!("radar.samples: must be 1..=65536, got {}", r.samples));
        }
        let o = &self.ownship;
        finite("ownship.heading_deg", o.heading_deg)?;
        non_negative("ownship.speed_kn", o.speed_kn)?;
        finite("ownship.course_deg", o.course_deg)?;
        finite("ownship.turn_rate_deg_s", o.turn_rate_deg_s)?;
        for (key, list) in [("roll", &o.roll), ("pitch", &o.pitch)] {
            for (i, c) in list.iter().enumerate() {
                within(&format!("ownship.{key}[{i}].amplitude_deg"), c.amplitude_deg, 0.0, 45.0)?;
                within(&format!("ownship.{key}[{i}].period_s"), c.period_s, MIN_PERIOD_S, 1.0e6)?;
                finite(&format!("ownship.{key}[{i}].phase_deg"), c.phase_deg)?;
            }
        }
        within("ownship.attitude_rate_hz", o.attitude_rate_hz, ATTITUDE_RATE_HZ.0, ATTITUDE_RATE_HZ.1)?;
        non_negative("ownship.attitude_delay_s", o.attitude_delay_s)?;
        non_negative("ownship.attitude_noise_deg", o.attitude_noise_deg)?;
        within("ownship.gyro_bias_deg", o.gyro_bias_deg, -180.0, 180.0)?;
        within("ownship.gyro_noise_deg", o.gyro_noise_deg, 0.0, 45.0)?;
        within("ownship.log_error_kn", o.log_error_kn, -100.0, 100.0)?;
        within("ownship.log_noise_kn", o.log_noise_kn, 0.0, 100.0)?;
        if let Some([lat, lon]) = o.position_deg {
            within("ownship.position_deg[0]", lat, -89.0, 89.0)?;
            within("ownship.position_deg[1]", lon, -180.0, 180.0)?;
        }
        for (i, v) in o.antenna_offset_m.iter().enumerate() {
            finite(&format!("ownship.antenna_offset_m[{i}]"), *v)?;
        }
        if let Some(snr) = r.snr_db {
            finite("radar.snr_db", snr)?;
        }
        if r.bearing_steps.is_some_and(|n| !(4..=1 << 20).contains(&n)) {
            return Err(format!("radar.bearing_steps: must be 4..=1048576, got {:?}", r.bearing_steps));
        }
        check_manoeuvres("ownship", &o.manoeuvres)?;
        if !o.manoeuvres.is_empty() && o.turn_rate_deg_s != 0.0 {
            return Err("ownship.manoeuvre: not together with a steady ownship.turn_rate_deg_s".into());
        }
        for (i, s) in o.heading_steps.iter().enumerate() {
            non_negative(&format!("ownship.heading_steps[{i}].t_s"), s.t_s)?;
            finite(&format!("ownship.heading_steps[{i}].delta_deg"), s.delta_deg)?;
        }
        for (i, t) in self.targets.iter().enumerate() {
            non_negative(&format!("target[{i}].range_m"), t.range_m)?;
            finite(&format!("target[{i}].bearing_deg"), t.bearing_deg)?;
            non_negative(&format!("target[{i}].speed_kn"), t.speed_kn)?;
            finite(&format!("target[{i}].course_deg"), t.course_deg)?;
            within(&format!("target[{i}].amplitude"), t.amplitude, 0.0, 255.0)?;
            positive(&format!("target[{i}].size_m"), t.size_m)?;
            within(&format!("target[{i}].glint_m"), t.glint_m, 0.0, 1000.0)?;
            check_manoeuvres(&format!("target[{i}]"), &t.manoeuvres)?;
        }
        for (i, l) in self.land.iter().enumerate() {
            if l.points.len() < 3 {
                return Err(format!("land[{i}].points: a polygon needs at least 3 points, got {}", l.points.len()));
            }
            for (j, p) in l.points.iter().enumerate() {
                finite(&format!("land[{i}].points[{j}]"), p[0])?;
                finite(&format!("land[{i}].points[{j}]"), p[1])?;
            }
            within(&format!("land[{i}].amplitude"), l.amplitude, 0.0, 255.0)?;
        }
        non_negative("sea.clutter", self.sea.clutter)?;
        positive("sea.clutter_range_m", self.sea.clutter_range_m)?;
        Ok(())
    }
}

/// A message cut to `MAX_MESSAGE` characters.
fn shorten(message: &str) -> String {
    match message.char_indices().nth(MAX_MESSAGE) {
        Some((at, _)) => format!("{} …", &message[..at]),
        None => message.to_string(),
    }
}

/// Manoeuvres in time order from 0, each course finite and speed not negative.
fn check_manoeuvres(owner: &str, manoeuvres: &[Manoeuvre]) -> Result<(), String> {
    let mut after = 0.0;
    for (j, m) in manoeuvres.iter().enumerate() {
        let key = |k: &str| format!("{owner}.manoeuvre[{j}].{k}");
        within(&key("t_s"), m.t_s, after, 1.0e7)?;
        finite(&key("course_deg"), m.course_deg)?;
        non_negative(&key("speed_kn"), m.speed_kn)?;
        after = m.t_s;
    }
    Ok(())
}

fn finite(key: &str, v: f64) -> Result<(), String> {
    if v.is_finite() { Ok(()) } else { Err(format!("{key}: must be a finite number, got {v}")) }
}
fn non_negative(key: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 { Ok(()) } else { Err(format!("{key}: must be zero or positive, got {v}")) }
}
fn positive(key: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 { Ok(()) } else { Err(format!("{key}: must be positive, got {v}")) }
}
fn within(key: &str, v: f64, lo: f64, hi: f64) -> Result<(), String> {
    if v.is_finite() && (lo..=hi).contains(&v) {
        Ok(())
    } else {
        Err(format!("{key}: must be in {lo}..={hi}, got {v}"))
    }
}
