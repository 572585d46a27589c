//! Scene-to-sweeps simulator: a deterministic radar looking at a scenario.
//!
//! Sweep k is at t = k / PRF, antenna azimuth rpm·6°·t from the bow. Each range cell's
//! complex sample is the sum of every scatterer's echo e^{−j4πr/λ} (targets through the
//! beam pattern across azimuth, land, sea clutter falling off with range) plus receiver
//! noise; the amplitude sample is its magnitude. So the I/Q phase of a scatterer advances with
//! its radial velocity relative to the antenna, and amplitude and I/Q come from one scene.
//! Solitary impulses (speckle) are added last, to amplitude and I/Q alike.

pub mod rng;

use crate::event::{Event, RadarInfo};
use crate::motion::{Attitude, antenna_position};
use crate::scenario::{Manoeuvre, Oscillation, Scenario};
use crate::sweep::Sweep;
use glam::DVec3;
use rng::Rng;
use std::f64::consts::{PI, TAU};

const KNOT: f64 = 1852.0 / 3600.0;
const C: f64 = 299_792_458.0;
/// Mean of a Rayleigh amplitude per unit component standard deviation: √(π/2).
const RAYLEIGH_MEAN: f64 = 1.253_314_137_315_500_3;

/// A deterministic radar looking at a scenario (module docs).
#[derive(Clone)]
pub struct Simulator {
    scenario: Scenario,
    with_iq: bool,
    next: u64,
}

/// What a target really does at a time, seen from own ship's centre of gravity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetTruth {
    /// Range from own ship's centre of gravity, metres.
    pub range_m: f64,
    /// True bearing, degrees.
    pub bearing_deg: f64,
    /// Ground radial velocity (the target's own motion along the line of sight), receding +.
    pub v_ground_mps: f64,
    /// Radial velocity relative to own ship's centre of gravity, receding +.
    pub v_relative_mps: f64,
}

/// Own ship's state at a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OwnshipState {
    /// Metres east and north of the start.
    pub position: [f64; 2],
    /// Heading, degrees true.
    pub heading_deg: f64,
}

impl Simulator {
    /// A simulator of `scenario`, amplitude only (see `with_iq`).
    pub fn new(scenario: Scenario) -> Self {
        Simulator { scenario, with_iq: false, next: 0 }
    }

    /// Also produce coherent I/Q samples.
    pub fn with_iq(mut self, on: bool) -> Self {
        self.with_iq = on;
        self
    }

    /// The scenario it simulates.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Sweeps in one antenna rotation (rounded up).
    pub fn sweeps_per_rotation(&self) -> u64 {
        (self.scenario.radar.prf_hz * 60.0 / self.scenario.radar.rpm).ceil() as u64
    }

    /// The next `n` sweeps.
    pub fn take(&mut self, n: u64) -> Vec<Sweep> {
        let out = (self.next..self.next + n).map(|k| self.sweep(k)).collect();
        self.next += n;
        out
    }

    /// Own ship's position and heading at time t.
    pub fn ownship(&self, t: f64) -> OwnshipState {
        let o = &self.scenario.ownship;
        let v = o.speed_kn * KNOT;
        let c0 = o.course_deg.to_radians();
        let w = o.turn_rate_deg_s.to_radians();
        let position = if !o.manoeuvres.is_empty() {
            along_legs([0.0, 0.0], (o.course_deg, o.speed_kn), &o.manoeuvres, t)
        } else if w.abs() < 1e-12 {
            [v * t * c0.sin(), v * t * c0.cos()]
        } else {
            [v / w * (c0.cos() - (c0 + w * t).cos()), v / w * ((c0 + w * t).sin() - c0.sin())]
        };
        let steps: f64 = o.heading_steps.iter().filter(|s| s.t_s <= t).map(|s| s.delta_deg).sum();
        // A manoeuvre turns the heading with the course (the crab angle stays).
        let turned = leg_at(&o.manoeuvres, t).map_or(0.0, |m| m.course_deg - o.course_deg);
        let heading_deg = (o.heading_deg + o.turn_rate_deg_s * t + steps + turned).rem_euclid(360.0);
        OwnshipState { position, heading_deg }
    }

    /// Own ship's velocity over ground, m/s east and north.
    pub fn ownship_velocity(&self, t: f64) -> [f64; 2] {
        let o = &self.scenario.ownship;
        let (course_deg, speed_kn) = match leg_at(&o.manoeuvres, t) {
            Some(m) => (m.course_deg, m.speed_kn),
            None => (o.course_deg + o.turn_rate_deg_s * t, o.speed_kn),
        };
        let c = course_deg.to_radians();
        [speed_kn * KNOT * c.sin(), speed_kn * KNOT * c.cos()]
    }

    /// The true attitude at time t.
    pub fn attitude(&self, t: f64) -> Attitude {
        let o = &self.scenario.ownship;
        Attitude { t_s: t, roll_deg: Oscillation::sum(&o.roll, t).0, pitch_deg: Oscillation::sum(&o.pitch, t).0 }
    }

    /// The antenna's offset from the centre of gravity, body axes.
    pub fn lever_arm(&self) -> DVec3 {
        DVec3::from_array(self.scenario.ownship.antenna_offset_m)
    }

    /// The antenna's position at time t, metres east and north of own ship's start.
    pub fn antenna_position(&self, t: f64) -> [f64; 2] {
        let own = self.ownship(t);
        let r = antenna_position(&self.attitude(t), self.lever_arm());
        let (s, c) = own.heading_deg.to_radians().sin_cos();
        [own.position[0] + r.x * s + r.y * c, own.position[1] + r.x * c - r.y * s]
    }

    /// Own ship's log: speed and course over ground once a second up to `t_end`.
    pub fn velocity_readings(&self, t_end: f64) -> Vec<Event> {
        let mut sensors = Sensors::new(self);
        let mut out = Vec::new();
        while sensors.next_velocity_s <= t_end {
            out.push(sensors.velocity(self));
        }
        out
    }

    /// Everything the ship's sensors and the radar send for the first `sweeps` sweeps, in
    /// time order: the log and the inclination sensor run on to `sensors_until` (a reading
    /// at a sweep's time comes before the sweep, as if it had just arrived). Made as the
    /// stream is read, so a long run holds one sweep at a time.
    pub fn events(&self, sweeps: u64, sensors_until: f64) -> ScenarioEvents {
        ScenarioEvents::new(self.clone(), Some(sweeps), Some(sensors_until))
    }

    /// The inclination sensor's readings up to `t_end`: at `attitude_rate_hz`, starting a
    /// third of a period in (so not in step with the sweeps), each the attitude of
    /// `attitude_delay_s` earlier plus Gaussian noise of `attitude_noise_deg`.
    pub fn attitude_readings(&self, t_end: f64) -> Vec<Attitude> {
        let mut sensors = Sensors::new(self);
        let mut out = Vec::new();
        while sensors.next_attitude_s <= t_end {
            out.push(sensors.attitude(self));
        }
        out
    }

    /// What target `i` really does at time t.
    pub fn truth(&self, i: usize, t: f64) -> TargetTruth {
        let own = self.ownship(t);
        let p = self.target_position(i, t);
        let (dx, dy) = (p[0] - own.position[0], p[1] - own.position[1]);
        let range = dx.hypot(dy);
        let u = [dx / range, dy / range];
        let vt = self.target_velocity(i, t);
        let vo = self.ownship_velocity(t);
        TargetTruth {
            range_m: range,
            bearing_deg: dx.atan2(dy).to_degrees().rem_euclid(360.0),
            v_ground_mps: u[0] * vt[0] + u[1] * vt[1],
            v_relative_mps: u[0] * (vt[0] - vo[0]) + u[1] * (vt[1] - vo[1]),
        }
    }

    /// Position of target `i` at time t, metres east and north of own ship's start.
    pub fn target_position(&self, i: usize, t: f64) -> [f64; 2] {
        let tg = &self.scenario.targets[i];
        let b = tg.bearing_deg.to_radians();
        along_legs([tg.range_m * b.sin(), tg.range_m * b.cos()], (tg.course_deg, tg.speed_kn), &tg.manoeuvres, t)
    }

    /// Velocity of target `i` at time t over ground, m/s east and north.
    pub fn target_velocity(&self, i: usize, t: f64) -> [f64; 2] {
        let tg = &self.scenario.targets[i];
        let (course_deg, speed_kn) =
            leg_at(&tg.manoeuvres, t).map_or((tg.course_deg, tg.speed_kn), |m| (m.course_deg, m.speed_kn));
        let c = course_deg.to_radians();
        [speed_kn * KNOT * c.sin(), speed_kn * KNOT * c.cos()]
    }

    /// The heading the gyro reports at time t: the truth, its bias and its noise — a new
    /// draw each second, as a compass's readings come (from a generator of its own, so a scene
    /// without gyro noise is unchanged).
    fn gyro(&self, heading_deg: f64, t: f64) -> f64 {
        let o = &self.scenario.ownship;
        let second = t.floor() as u64;
        let noise = if o.gyro_noise_deg > 0.0 {
            Rng::new(self.scenario.seed ^ second.wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x6779)
                .complex_normal(o.gyro_noise_deg)[0]
        } else {
            0.0
        };
        (heading_deg + o.gyro_bias_deg + noise).rem_euclid(360.0)
    }

    /// The azimuth the bearing encoder reports: rounded down to its step, if it has one.
    fn encoded(&self, antenna_deg: f64) -> f64 {
        match self.scenario.radar.bearing_steps {
            Some(n) => (antenna_deg * n as f64 / 360.0).floor() * 360.0 / n as f64,
            None => antenna_deg,
        }
    }

    /// Target `i`'s echo centre at time t: its position, moved along its course by its glint.
    /// The glint is drawn anew for each pass of the beam (numbered so that the count changes
    /// half a rotation away from the target), so it holds through a dwell — the echo stays
    /// coherent — and differs from scan to scan, as the centroid of a long ship wanders.
    fn glinted(&self, i: usize, t: f64, own: &OwnshipState) -> [f64; 2] {
        let p = self.target_position(i, t);
        let glint = self.scenario.targets[i].glint_m;
        if glint <= 0.0 {
            return p;
        }
        let relative = (p[0] - own.position[0]).atan2(p[1] - own.position[1]).to_degrees() - own.heading_deg;
        let pass = (t * self.scenario.radar.rpm / 60.0 - relative.rem_euclid(360.0) / 360.0).round() as i64 as u64;
        let seed =
            self.scenario.seed ^ pass.wrapping_mul(0xA24B_AED4_963E_E407) ^ (i as u64 + 1).wrapping_mul(0x9FB2_1C65);
        let d = Rng::new(seed).complex_normal(glint)[0];
        let [e, n] = self.target_velocity(i, t);
        let speed = e.hypot(n);
        // Along its course; a target at rest along north.
        let (ue, un) = if speed > 0.0 { (e / speed, n / speed) } else { (0.0, 1.0) };
        [p[0] + d * ue, p[1] + d * un]
    }

    /// Sweep number k, computed on its own (its noise is seeded by k).
    pub fn sweep(&self, k: u64) -> Sweep {
        let s = &self.scenario;
        let r = &s.radar;
        let n = r.samples as usize;
        let t = k as f64 / r.prf_hz;
        let antenna_deg = (r.rpm * 6.0 * t).rem_euclid(360.0);
        let own = self.ownship(t);
        let beam_deg = own.heading_deg + antenna_deg;
        let cell = r.range_m / n as f64;
        let wavelength = C / r.frequency_hz;
        let mut rng = Rng::new(s.seed ^ k.wrapping_mul(0xD1B5_4A32_D192_ED03));
        let mut z = vec![[0.0f64; 2]; n];

        // Targets, through the two-way power pattern exp(−4 ln2 (Δ/bw)²): −3 dB at ±bw/2, seen
        // from the antenna, which rolls and pitches about the centre of gravity.
        let antenna = self.antenna_position(t);
        // With an SNR given, a target of amplitude 255 has that per-pulse SNR against the noise.
        let snr_scale = match r.snr_db {
            Some(db) if r.noise > 0.0 => (10f64.powf(db / 10.0) * 2.0).sqrt() * (r.noise / RAYLEIGH_MEAN) / 255.0,
            _ => 1.0,
        };
        for i in 0..s.targets.len() {
            let tg = &s.targets[i];
            let p = self.glinted(i, t, &own);
            let (dx, dy) = (p[0] - antenna[0], p[1] - antenna[1]);
            let range = (dx * dx + dy * dy).sqrt();
            let off = wrap180(dx.atan2(dy).to_degrees() - beam_deg);
            if off.abs() > 2.0 * r.beamwidth_deg {
                continue;
            }
            let gain = (-2.0 * std::f64::consts::LN_2 * (off / r.beamwidth_deg).powi(2)).exp();
            let amp = tg.amplitude * snr_scale * gain;
            let phase = -4.0 * PI * range / wavelength;
            let (lo, hi) = (range - tg.size_m / 2.0, range + tg.size_m / 2.0);
            let first = (lo / cell).floor().max(0.0) as usize;
            let last = ((hi / cell).ceil() as usize).min(n);
            for cell_z in z.iter_mut().take(last).skip(first) {
                cell_z[0] += amp * phase.cos();
                cell_z[1] += amp * phase.sin();
            }
        }

        // Land: the beam's entry into each polygon is the bright coastline; inland it dims and
        // breaks up into hills and hollows (a fixed texture of the ground, the same every scan).
        let dir = [beam_deg.to_radians().sin(), beam_deg.to_radians().cos()];
        for land in &s.land {
            for (enter, leave) in ray_polygon(own.position, dir, &land.points) {
                let first = (enter / cell).floor().max(0.0) as usize;
                let last = ((leave / cell).ceil() as usize).min(n);
                for (j, cell_z) in z.iter_mut().enumerate().take(last).skip(first) {
                    let range = (j as f64 + 0.5) * cell;
                    let depth = (range - enter).max(0.0);
                    let ground = [own.position[0] + dir[0] * range, own.position[1] + dir[1] * range];
                    let relief = 0.65 * terrain(ground, 140.0, s.seed) + 0.35 * terrain(ground, 45.0, s.seed ^ 1);
                    let amp = land.amplitude
                        * (-depth / 120.0).exp().max(0.1 + 0.7 * relief.powi(2))
                        * (0.85 + 0.3 * rng.uniform());
                    let phase = TAU * rng.uniform();
                    cell_z[0] += amp * phase.cos();
                    cell_z[1] += amp * phase.sin();
                }
            }
        }

        // Sea clutter and receiver noise: complex Gaussian, so Rayleigh in amplitude.
        let noise_sigma = r.noise / RAYLEIGH_MEAN;
        for (j, cell_z) in z.iter_mut().enumerate() {
            let range = (j as f64 + 0.5) * cell;
            let clutter = s.sea.clutter * (s.sea.clutter_range_m / range.max(s.sea.clutter_range_m)).powf(1.5);
            let sigma = ((noise_sigma * noise_sigma) + (clutter / RAYLEIGH_MEAN).powi(2)).sqrt();
            let w = rng.complex_normal(sigma);
            cell_z[0] += w[0];
            cell_z[1] += w[1];
        }

        // Solitary impulses.
        if r.speckle_rate > 0.0 {
            for cell_z in z.iter_mut() {
                if rng.uniform() < r.speckle_rate {
                    *cell_z = [r.speckle_amplitude, 0.0];
                }
            }
        }

        let amplitude = z.iter().map(|c| (c[0].hypot(c[1])).round().min(255.0) as u8).collect();
        let iq = self.with_iq.then(|| z.iter().map(|c| [c[0] as f32, c[1] as f32]).collect());
        Sweep {
            time_s: t,
            azimuth_deg: self.encoded(antenna_deg) as f32,
            heading_deg: Some(self.gyro(own.heading_deg, t) as f32),
            range_m: r.range_m as f32,
            selected_range_m: None,
            amplitude,
            iq,
            doppler: Vec::new(),
            source: Default::default(),
        }
    }
}

/// Smooth value noise in [0, 1) over the ground (cells of `scale_m`), fixed by the seed.
fn terrain(p: [f64; 2], scale_m: f64, seed: u64) -> f64 {
    let (gx, gy) = (p[0] / scale_m, p[1] / scale_m);
    let (ix, iy) = (gx.floor(), gy.floor());
    let (fx, fy) = (gx - ix, gy - iy);
    let corner = |dx: f64, dy: f64| {
        let h = ((ix + dx) as i64 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
            ^ ((iy + dy) as i64 as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
            ^ seed;
        Rng::new(h).uniform()
    };
    let (sx, sy) = (fx * fx * (3.0 - 2.0 * fx), fy * fy * (3.0 - 2.0 * fy));
    let top = corner(0.0, 0.0) + (corner(1.0, 0.0) - corner(0.0, 0.0)) * sx;
    let bottom = corner(0.0, 1.0) + (corner(1.0, 1.0) - corner(0.0, 1.0)) * sx;
    top + (bottom - top) * sy
}

/// Where something starting at `start` (metres east and north) is at time t, moving at
/// (course °, speed kn) and then as each manoeuvre says from its time on: leg by leg.
fn along_legs(start: [f64; 2], first: (f64, f64), manoeuvres: &[Manoeuvre], t: f64) -> [f64; 2] {
    let mut p = start;
    let advance = |p: &mut [f64; 2], (course_deg, speed_kn): (f64, f64), dt: f64| {
        let (c, v) = (course_deg.to_radians(), speed_kn * KNOT);
        p[0] += v * dt * c.sin();
        p[1] += v * dt * c.cos();
    };
    let (mut from, mut leg) = (0.0, first);
    for m in manoeuvres.iter().take_while(|m| m.t_s < t) {
        advance(&mut p, leg, m.t_s - from);
        (from, leg) = (m.t_s, (m.course_deg, m.speed_kn));
    }
    advance(&mut p, leg, t - from);
    p
}

/// The manoeuvre in force at time t, if one has begun.
fn leg_at(manoeuvres: &[Manoeuvre], t: f64) -> Option<&Manoeuvre> {
    manoeuvres.iter().take_while(|m| m.t_s <= t).last()
}

/// Degrees wrapped into (−180, 180].
fn wrap180(d: f64) -> f64 {
    let w = d.rem_euclid(360.0);
    if w > 180.0 { w - 360.0 } else { w }
}

/// Distances along the ray from `origin` in direction `dir` where it is inside the polygon, as
/// (enter, leave) pairs; a ray starting inside gets an interval from 0.
fn ray_polygon(origin: [f64; 2], dir: [f64; 2], points: &[[f64; 2]]) -> Vec<(f64, f64)> {
    let mut hits = Vec::new();
    for i in 0..points.len() {
        let a = points[i];
        let b = points[(i + 1) % points.len()];
        let e = [b[0] - a[0], b[1] - a[1]];
        let denom = dir[0] * e[1] - dir[1] * e[0];
        if denom.abs() < 1e-12 {
            continue;
        }
        let w = [a[0] - origin[0], a[1] - origin[1]];
        let t = (w[0] * e[1] - w[1] * e[0]) / denom;
        let u = (w[0] * dir[1] - w[1] * dir[0]) / denom;
        if t > 0.0 && (0.0..1.0).contains(&u) {
            hits.push(t);
        }
    }
    hits.sort_by(f64::total_cmp);
    if hits.len() % 2 == 1 {
        hits.insert(0, 0.0);
    }
    hits.chunks(2).map(|p| (p[0], p[1])).collect()
}

/// The ship's sensors as the simulator makes them: the log once a second from t = 0 (and,
/// when the scenario gives own ship's position, a GNSS fix with each reading), the
/// inclination sensor at `attitude_rate_hz` from a third of a period in, each reading the
/// attitude of `attitude_delay_s` earlier plus noise — one reading at a time.
#[derive(Clone)]
pub struct Sensors {
    rng: Rng,
    next_velocity_s: f64,
    next_attitude_s: f64,
    /// The fix that follows the log's last reading.
    fix: Option<Event>,
}

impl Sensors {
    /// The sensors at the start of the scenario.
    pub fn new(sim: &Simulator) -> Self {
        Sensors {
            rng: Rng::new(sim.scenario.seed ^ 0xA771_7DE5),
            next_velocity_s: 0.0,
            next_attitude_s: 1.0 / sim.scenario.ownship.attitude_rate_hz / 3.0,
            fix: None,
        }
    }

    /// Time of the next reading.
    pub fn next_time(&self) -> f64 {
        match &self.fix {
            Some(f) => f.time_s(),
            None => self.next_velocity_s.min(self.next_attitude_s),
        }
    }

    /// The next reading (the log's first at equal times, then its fix).
    pub fn next(&mut self, sim: &Simulator) -> Event {
        if let Some(fix) = self.fix.take() {
            return fix;
        }
        if self.next_velocity_s <= self.next_attitude_s {
            self.velocity(sim)
        } else {
            Event::Attitude(self.attitude(sim))
        }
    }

    fn velocity(&mut self, sim: &Simulator) -> Event {
        let t = self.next_velocity_s;
        self.next_velocity_s += 1.0;
        let [e, n] = sim.ownship_velocity(t);
        // The log's error and noise are on the speed it reports (never below zero); the noise
        // is drawn only when there is some, so a scene without it is unchanged.
        let o = &sim.scenario.ownship;
        let noise = if o.log_noise_kn > 0.0 { self.rng.complex_normal(o.log_noise_kn)[0] } else { 0.0 };
        let speed_mps = (e.hypot(n) + (o.log_error_kn + noise) * KNOT).max(0.0);
        self.fix = o.position_deg.map(|[lat, lon]| {
            // The true position, flat earth about the start (1′ of latitude is 1852 m).
            let p = sim.ownship(t).position;
            let lat_deg = lat + p[1] / 1852.0 / 60.0;
            let lon_deg = lon + p[0] / (1852.0 * 60.0 * lat.to_radians().cos().max(1e-6));
            Event::Position { t_s: t, lat_deg, lon_deg }
        });
        Event::Velocity { t_s: t, speed_mps, course_deg: e.atan2(n).to_degrees().rem_euclid(360.0) }
    }

    fn attitude(&mut self, sim: &Simulator) -> Attitude {
        let o = &sim.scenario.ownship;
        let t = self.next_attitude_s;
        self.next_attitude_s += 1.0 / o.attitude_rate_hz;
        let truth = sim.attitude(t - o.attitude_delay_s);
        let n = self.rng.complex_normal(o.attitude_noise_deg);
        Attitude { t_s: t, roll_deg: truth.roll_deg + n[0], pitch_deg: truth.pitch_deg + n[1] }
    }
}

/// A scenario as an event stream: the radar's settings, then sweeps and sensor readings in
/// time order (a reading at a sweep's time first), made as they are read. Without a sweep
/// limit it runs for ever, as a live radar would.
#[derive(Clone)]
pub struct ScenarioEvents {
    sim: Simulator,
    sensors: Sensors,
    next_sweep: u64,
    sweeps: Option<u64>,
    sensors_until: Option<f64>,
    radar_sent: bool,
}

impl ScenarioEvents {
    /// `sweeps` sweeps (unlimited when None), the sensors running to `sensors_until`.
    pub fn new(sim: Simulator, sweeps: Option<u64>, sensors_until: Option<f64>) -> Self {
        ScenarioEvents { sensors: Sensors::new(&sim), sim, next_sweep: 0, sweeps, sensors_until, radar_sent: false }
    }

    /// The simulator the events come from.
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    fn sweep_due(&self) -> Option<u64> {
        Some(self.next_sweep).filter(|&k| self.sweeps.is_none_or(|n| k < n))
    }
}

impl Iterator for ScenarioEvents {
    type Item = Event;

    fn next(&mut self) -> Option<Event> {
        if !self.radar_sent {
            self.radar_sent = true;
            let r = &self.sim.scenario.radar;
            return Some(Event::Radar(RadarInfo {
                t_s: 0.0,
                frequency_hz: r.frequency_hz,
                prf_hz: r.prf_hz,
                beamwidth_deg: r.beamwidth_deg,
            }));
        }
        let sweep_t = self.sweep_due().map(|k| k as f64 / self.sim.scenario.radar.prf_hz);
        let sensor_t = Some(self.sensors.next_time()).filter(|&t| self.sensors_until.is_none_or(|u| t <= u));
        match (sweep_t, sensor_t) {
            (_, Some(s)) if sweep_t.is_none_or(|w| s <= w) => Some(self.sensors.next(&self.sim)),
            (Some(_), _) => {
                let k = self.next_sweep;
                self.next_sweep += 1;
                Some(Event::Sweep(self.sim.sweep(k)))
            }
            (None, _) => None,
        }
    }
}
