//! The standard's tracking tests as code: the four scenarios of the auto-tracking annex
//! (MSC.64(67) Annex 4, appendix 2), the sensor errors of its appendix 3, the accuracy limits
//! of MSC.192(79) 5.25.4.7; a plot-level model of those errors, so hundreds of Monte Carlo
//! runs take seconds; and the measurements `radar-ppi bench-track` reports (`bench`):
//! errors against truth scan by scan, their 95th percentiles, the time each settles inside
//! its limit, two targets passing 150 m apart (head on, and overtaking), a 60° turn, the cost
//! of 100 tracks.

use super::KNOT_MPS;
use super::plots::{Plot, Radial};
use super::report::{TrackReport, course_of, cpa};
use super::tracker::{TrackState, Tracker, TrackerConfig};
use crate::scenario::Scenario;
use crate::sim::rng::Rng;
use std::time::Instant;

/// One of the annex's scenarios.
#[derive(Clone, Copy, Debug)]
pub struct TestScenario {
    /// Own course, degrees, and speed, knots.
    pub own: (f64, f64),
    /// Target range, NM, and true bearing, degrees.
    pub target: (f64, f64),
    /// Target course and speed relative to own ship, degrees and knots.
    pub relative: (f64, f64),
}

/// The four scenarios of MSC.64(67) Annex 4, appendix 2.
pub const SCENARIOS: [TestScenario; 4] = [
    TestScenario { own: (0.0, 10.0), target: (8.0, 0.0), relative: (180.0, 20.0) },
    TestScenario { own: (0.0, 10.0), target: (1.0, 0.0), relative: (90.0, 10.0) },
    TestScenario { own: (0.0, 5.0), target: (8.0, 45.0), relative: (225.0, 20.0) },
    TestScenario { own: (0.0, 25.0), target: (8.0, 45.0), relative: (225.0, 20.0) },
];

/// The radar of the benchmark: X band, 1 kHz PRF (so radial velocities fold at 7.97 m/s),
/// 24 rpm, 1.5° beam.
pub const FREQUENCY_HZ: f64 = 9.41e9;
/// Sweeps per second.
pub const PRF_HZ: f64 = 1000.0;
/// Antenna rotations per minute.
pub const RPM: f64 = 24.0;

/// The unit vector (east, north) of a bearing.
fn unit(deg: f64) -> [f64; 2] {
    super::measurement::east_north(1.0, deg)
}

impl TestScenario {
    /// Own ship's velocity over ground, m/s east and north.
    pub fn own_velocity(&self) -> [f64; 2] {
        let u = unit(self.own.0);
        [u[0] * self.own.1 * KNOT_MPS, u[1] * self.own.1 * KNOT_MPS]
    }

    /// The target's velocity over ground.
    pub fn target_velocity(&self) -> [f64; 2] {
        let u = unit(self.relative.0);
        let o = self.own_velocity();
        [o[0] + u[0] * self.relative.1 * KNOT_MPS, o[1] + u[1] * self.relative.1 * KNOT_MPS]
    }

    /// Where the target is from own ship at time t (both start at t = 0 as the annex says).
    pub fn offset(&self, t: f64) -> [f64; 2] {
        let u = unit(self.target.1);
        let r = self.target.0 * 1852.0;
        let rel = self.relative_velocity();
        [u[0] * r + rel[0] * t, u[1] * r + rel[1] * t]
    }

    fn relative_velocity(&self) -> [f64; 2] {
        let (t, o) = (self.target_velocity(), self.own_velocity());
        [t[0] - o[0], t[1] - o[1]]
    }

    /// The scenario for the simulator: the benchmark's radar, own ship rolling 10° with the
    /// sensor errors of `PlotErrors`, the target a 60 m echo with 30 m of glint.
    pub fn scenario(&self, seed: u64) -> Scenario {
        let v = self.target_velocity();
        let log = log_error_kn(self.own.1);
        let text = format!(
            "seed = {seed}\n[radar]\nfrequency_hz = {FREQUENCY_HZ}\nprf_hz = {PRF_HZ}\nrpm = {RPM}\nsamples = 1024\n\
             range_m = 16000.0\nbeamwidth_deg = 1.5\nnoise = 6.0\nsnr_db = 20.0\nbearing_steps = 4096\n\
             [ownship]\nheading_deg = {h}\ncourse_deg = {h}\nspeed_kn = {s}\n\
             roll = [ {{ amplitude_deg = 10.0, period_s = 10.0, phase_deg = 0.0 }} ]\nattitude_rate_hz = 10.0\n\
             attitude_noise_deg = 0.05\nantenna_offset_m = [0.0, 0.0, -10.0]\ngyro_bias_deg = 0.5\n\
             gyro_noise_deg = 0.12\nlog_error_kn = {log}\nlog_noise_kn = {ln}\n\
             [[target]]\nrange_m = {r}\nbearing_deg = {b}\nspeed_kn = {ts}\ncourse_deg = {tc}\namplitude = 230\n\
             size_m = 60.0\nglint_m = 30.0\n",
            h = self.own.0,
            s = self.own.1,
            ln = 0.2 / 3.0,
            r = self.target.0 * 1852.0,
            b = self.target.1,
            ts = v[0].hypot(v[1]) / KNOT_MPS,
            tc = course_of(v),
        );
        Scenario::parse(&text).expect("the benchmark's scenario is valid")
    }
}

/// The log's calibration error: what the speed-log standard (MSC.96(72)) allows, 2 % of the
/// speed or 0.2 kn, whichever is greater (MSC.192(79) assumes the errors the Organization's
/// standards allow; the older annex's 0.5 kn alone would put scenario 1's true speed at its
/// limit whatever the tracker did).
pub fn log_error_kn(speed_kn: f64) -> f64 {
    (0.02 * speed_kn).max(0.2)
}

/// The sensor errors of the plots the plot-level runs make (MSC.64(67) Annex 4 appendix 3).
#[derive(Clone, Copy, Debug)]
pub struct PlotErrors {
    /// Range error of the pulse shape, 1σ metres (20).
    pub range_sigma_m: f64,
    /// Range quantisation, ± metres, rectangular (0.01 NM).
    pub range_quantum_m: f64,
    /// Glint along the target's length, 1σ metres (30, a 200 m ship).
    pub glint_m: f64,
    /// Beam shape, 1σ degrees (0.05); encoder 1σ (0.03).
    pub bearing_sigma_deg: f64,
    /// Backlash ± (0.05) and quantisation ± (0.1), rectangular, degrees.
    pub bearing_rect_deg: (f64, f64),
    /// Roll: its amplitude (10°) and period (10 s): the bearing error 0.22° mean with 0.22°
    /// at twice the roll frequency, peaking at relative bearings 045°, 135°, … .
    pub roll: (f64, f64),
    /// Gyro calibration error (0.5°) and 1σ noise (0.12°).
    pub gyro: (f64, f64),
    /// Log noise, 1σ knots (3σ = 0.2); its calibration error is `log_error_kn`.
    pub log_noise_kn: f64,
    /// The radial velocity's quality index and dwell (sweeps) — its spread follows.
    pub doppler: (f64, u32),
}

impl Default for PlotErrors {
    fn default() -> Self {
        PlotErrors {
            range_sigma_m: 20.0,
            range_quantum_m: 0.01 * 1852.0,
            glint_m: 30.0,
            bearing_sigma_deg: (0.05f64.powi(2) + 0.03f64.powi(2)).sqrt(),
            bearing_rect_deg: (0.05, 0.1),
            roll: (10.0, 10.0),
            gyro: (0.5, 0.12),
            log_noise_kn: 0.2 / 3.0,
            doppler: (0.95, 20),
        }
    }
}

/// The velocity at which the benchmark radar's estimates fold, m/s.
pub fn v_max() -> f64 {
    crate::doppler::unambiguous_velocity(FREQUENCY_HZ, 1.0 / PRF_HZ, 1)
}

/// The tracker's settings in the benchmark: its measurement errors those the plots have.
pub fn tracker_config(doppler: bool) -> TrackerConfig {
    TrackerConfig { doppler, auto_acquire: true, range_sigma_m: 23.0, glint_m: 30.0, ..Default::default() }
}

/// One scan's plot of the target, as the annex's sensors would give it, and the log.
struct PlotMaker {
    rng: Rng,
    errors: PlotErrors,
    roll_phase: f64,
}

impl PlotMaker {
    fn new(seed: u64, errors: PlotErrors) -> Self {
        let mut rng = Rng::new(seed);
        let roll_phase = rng.uniform() * std::f64::consts::TAU;
        PlotMaker { rng, errors, roll_phase }
    }

    fn normal(&mut self, sigma: f64) -> f64 {
        self.rng.complex_normal(sigma)[0]
    }

    fn rect(&mut self, half: f64) -> f64 {
        (self.rng.uniform() * 2.0 - 1.0) * half
    }

    /// The plot of a target at `offset` (from own ship) moving at `velocity` over ground,
    /// own ship heading `heading` at `own_v`, at time t.
    fn plot(&mut self, t: f64, offset: [f64; 2], velocity: [f64; 2], own_v: [f64; 2], heading: f64) -> Plot {
        let e = self.errors;
        let glint = self.normal(e.glint_m);
        let along = unit(course_of(velocity));
        let seen = [offset[0] + glint * along[0], offset[1] + glint * along[1]];
        let range = seen[0].hypot(seen[1]);
        let bearing = course_of(seen);
        let relative = (bearing - heading).to_radians();
        let roll_term = 0.22
            * (e.roll.0 / 10.0).powi(2)
            * (1.0 + (2.0 * std::f64::consts::TAU * t / e.roll.1 + self.roll_phase).sin());
        let bearing_error = e.gyro.0
            + self.normal(e.gyro.1)
            + self.normal(e.bearing_sigma_deg)
            + self.rect(e.bearing_rect_deg.0)
            + self.rect(e.bearing_rect_deg.1)
            - roll_term * (2.0 * relative).sin();
        let u = unit(course_of(offset));
        let true_radial = u[0] * (velocity[0] - own_v[0]) + u[1] * (velocity[1] - own_v[1]);
        let radial = Radial { v_mps: 0.0, sqi: e.doppler.0, sweeps: e.doppler.1, v_max_mps: v_max() };
        let measured = true_radial + self.normal(super::aiding::radial_variance(radial).sqrt());
        let span = 2.0 * v_max();
        Plot {
            time_s: t,
            range_m: range + self.normal(e.range_sigma_m) + self.rect(e.range_quantum_m),
            bearing_deg: (bearing + bearing_error).rem_euclid(360.0),
            range_extent_m: 60.0,
            azimuth_extent_deg: 2.0,
            peak: 200,
            samples: 40,
            cell_m: 0.0,
            radial: Some(Radial { v_mps: measured - (measured / span).round() * span, ..radial }),
        }
    }

    /// The log's reading of own ship's velocity: speed with its calibration error and noise.
    fn log(&mut self, own_v: [f64; 2]) -> (f64, f64) {
        let speed = own_v[0].hypot(own_v[1]);
        let error = log_error_kn(speed / KNOT_MPS) + self.normal(self.errors.log_noise_kn);
        ((speed + error * KNOT_MPS).max(0.0), course_of(own_v))
    }
}

/// The seconds between scans.
pub fn scan_s() -> f64 {
    60.0 / RPM
}

/// Errors of one report against the truth: relative course °, relative speed kn, CPA NM,
/// TCPA min, true course °, true speed kn (absolute values).
pub fn errors(r: &TrackReport, offset: [f64; 2], rel_v: [f64; 2], true_v: [f64; 2]) -> [f64; 6] {
    let angle = |a: f64, b: f64| ((a - b + 540.0).rem_euclid(360.0) - 180.0).abs();
    let (cpa_m, tcpa_s) = cpa(offset, rel_v);
    [
        angle(r.rel_course_deg, course_of(rel_v)),
        (r.rel_speed_mps - rel_v[0].hypot(rel_v[1])).abs() / KNOT_MPS,
        (r.cpa_m - cpa_m).abs() / 1852.0,
        (r.tcpa_s - tcpa_s).abs() / 60.0,
        angle(r.course_deg, course_of(true_v)),
        (r.speed_mps - true_v[0].hypot(true_v[1])).abs() / KNOT_MPS,
    ]
}

/// Names of the six errors, as the tables print them.
pub const ERROR_NAMES: [&str; 6] =
    ["rel course °", "rel speed kn", "CPA NM", "TCPA min", "true course °", "true speed kn"];

/// The standard's limits (MSC.192(79) 5.25.4.7.1, 95 %) for one scenario: after 1 min
/// (relative course, relative speed, CPA; the rest not asked) and after 3 min (all six).
/// Speeds: the larger of the knots and the percentage.
pub fn limits(s: &TestScenario) -> ([f64; 6], [f64; 6]) {
    let rel = s.relative.1;
    let v = s.target_velocity();
    let true_kn = v[0].hypot(v[1]) / KNOT_MPS;
    let inf = f64::INFINITY;
    (
        [11.0, (0.1 * rel).max(1.5), 1.0, inf, inf, inf],
        [3.0, (0.01 * rel).max(0.8), 0.3, 0.5, 5.0, (0.01 * true_kn).max(0.5)],
    )
}

/// The errors of each scan of one run, from acquisition; None where no track held it.
pub type RunErrors = Vec<Option<[f64; 6]>>;

/// One plot-level run of `minutes` of scenario `s`: the target's errors scan by scan.
pub fn plot_run(s: &TestScenario, doppler: bool, seed: u64, minutes: f64) -> RunErrors {
    let mut maker = PlotMaker::new(seed, PlotErrors::default());
    let mut tracker = Tracker::new(tracker_config(doppler));
    let own_v = s.own_velocity();
    let true_v = s.target_velocity();
    let rel_v = s.relative_velocity();
    let scans = (minutes * 60.0 / scan_s()).round() as usize;
    let mut out = Vec::with_capacity(scans);
    tracker.own_mut().heading_deg = Some(s.own.0);
    for k in 0..=scans {
        let t0 = k as f64 * scan_s();
        // The log once a second.
        for second in (t0.ceil() as i64)..=((t0 + scan_s()).floor() as i64 - (k < scans) as i64) {
            let (speed, course) = maker.log(own_v);
            tracker.own_mut().velocity(second as f64, speed, course);
        }
        // The beam crosses the target when the antenna points at it.
        let offset0 = s.offset(t0);
        let t = t0 + ((course_of(offset0) - s.own.0).rem_euclid(360.0) / 360.0) * scan_s();
        let plot = maker.plot(t, s.offset(t), true_v, own_v, s.own.0);
        let end = t0 + scan_s();
        let outcome = tracker.scan(&[plot], end);
        let r = outcome.reports.iter().find(|r| r.state != TrackState::Dropped);
        out.push(r.map(|r| errors(r, s.offset(end), rel_v, true_v)));
    }
    out
}

/// The `p`-th percentile (0–1) of values, NaN when there are none.
pub fn percentile(values: &mut [f64], p: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    values[((values.len() - 1) as f64 * p).round() as usize]
}

/// The 95th percentile of each error at each scan over the runs (a run without a track at
/// that scan counts as an infinite error).
pub fn p95(runs: &[RunErrors]) -> Vec<[f64; 6]> {
    let scans = runs.iter().map(Vec::len).min().unwrap_or(0);
    (0..scans)
        .map(|k| {
            std::array::from_fn(|e| {
                let mut v: Vec<f64> = runs.iter().map(|r| r[k].map_or(f64::INFINITY, |x| x[e])).collect();
                percentile(&mut v, 0.95)
            })
        })
        .collect()
}

/// The first time (seconds after acquisition) from which the curve stays inside `limit` to
/// its end; None when it never settles there.
pub fn settles(curve: &[[f64; 6]], e: usize, limit: f64) -> Option<f64> {
    let last_out = curve.iter().rposition(|c| c[e] > limit);
    match last_out {
        None => Some(0.0),
        Some(k) if k + 1 < curve.len() => Some((k + 1) as f64 * scan_s()),
        Some(_) => None,
    }
}

/// How two targets pass 150 m apart, 4 NM ahead of own ship (stopped), across the line of
/// sight — so the 1.5° beam (194 m there) cannot part them while they are within 60 m of
/// each other in range.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Passing {
    /// Head on, on reciprocal courses along the line of sight at 12 kn each: one echo for
    /// about 10 s.
    Crossing,
    /// One overtaking the other, 14 kn and 10 kn on the same course: one echo for about a
    /// minute.
    Overtaking,
}

impl Passing {
    /// Where each target starts (m east, north) and its velocity (m/s), and the seconds run.
    fn geometry(self) -> ([[f64; 2]; 2], [[f64; 2]; 2], f64) {
        let kn = KNOT_MPS;
        match self {
            Passing::Crossing => ([[-75.0, 6208.0], [75.0, 8608.0]], [[0.0, 12.0 * kn], [0.0, -12.0 * kn]], 390.0),
            Passing::Overtaking => ([[-75.0, 7108.0], [75.0, 7408.0]], [[0.0, 14.0 * kn], [0.0, 10.0 * kn]], 300.0),
        }
    }
}

/// Two targets passing close (`Passing`): one plot, between them, while the radar cannot
/// part them. Of `runs` runs: those in which either track ends nearer the other target
/// (swaps), and those in which a track was lost or dropped.
pub fn passing_swaps(runs: u32, doppler: bool, passing: Passing) -> (u32, u32) {
    let (start, vel, seconds) = passing.geometry();
    let at = |i: usize, t: f64| [start[i][0] + vel[i][0] * t, start[i][1] + vel[i][1] * t];
    let (mut swaps, mut lost) = (0, 0);
    for run in 0..runs {
        let mut maker = PlotMaker::new(0xC405 + run as u64, PlotErrors::default());
        let mut tracker = Tracker::new(tracker_config(doppler));
        tracker.own_mut().velocity(0.0, 0.0, 0.0);
        let scans = (seconds / scan_s()) as usize;
        for k in 0..scans {
            let t = k as f64 * scan_s();
            let (a, b) = (at(0, t), at(1, t));
            let beam_m = a[0].hypot(a[1]) * 1.5f64.to_radians();
            let one_echo = (a[0] - b[0]).abs() < beam_m && (a[1] - b[1]).abs() < 60.0;
            let plots = if one_echo {
                let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
                let v = [(vel[0][0] + vel[1][0]) / 2.0, (vel[0][1] + vel[1][1]) / 2.0];
                vec![maker.plot(t, mid, v, [0.0, 0.0], 0.0)]
            } else {
                vec![maker.plot(t, a, vel[0], [0.0, 0.0], 0.0), maker.plot(t, b, vel[1], [0.0, 0.0], 0.0)]
            };
            tracker.scan(&plots, t + scan_s() * 0.99);
        }
        let end = scans as f64 * scan_s();
        let followed = tracker.tracks().iter().filter(|t| t.state() == TrackState::Tracking).count();
        if followed < 2 {
            lost += 1;
            continue;
        }
        // Track 1 was acquired on target a (its plot comes first), track 2 on b.
        let swapped = [(1u32, 0usize), (2, 1)].iter().any(|&(track, target)| {
            tracker.tracks().iter().find(|t| t.id() == track).is_some_and(|t| {
                let p = t.filter().predicted(end, 0.0).position();
                let d = |i: usize| (p[0] - at(i, end)[0]).hypot(p[1] - at(i, end)[1]);
                d(target) > d(1 - target)
            })
        });
        swaps += swapped as u32;
    }
    (swaps, lost)
}

/// A 60° turn: the target of scenario 2 tracked 3 minutes, then turning 60° to starboard at
/// once; the 95th percentile over `runs` of the seconds until its true course is within 5°
/// of the new one and stays there (None: not within the minutes run).
pub fn turn_follow_s(runs: u32, doppler: bool) -> Option<f64> {
    let s = SCENARIOS[1];
    let before = s.target_velocity();
    let turned = {
        let c = course_of(before) + 60.0;
        let speed = before[0].hypot(before[1]);
        [speed * unit(c)[0], speed * unit(c)[1]]
    };
    let own_v = s.own_velocity();
    let turn_at = 180.0;
    let mut times = Vec::new();
    for run in 0..runs {
        let mut maker = PlotMaker::new(0x7E57 + run as u64, PlotErrors::default());
        let mut tracker = Tracker::new(tracker_config(doppler));
        let mut inside_since: Option<f64> = None;
        let target = |t: f64| {
            let start = s.offset(0.0);
            let (v, dt) = if t < turn_at { (before, t) } else { (turned, t - turn_at) };
            let base =
                if t < turn_at { start } else { [start[0] + before[0] * turn_at, start[1] + before[1] * turn_at] };
            [base[0] + v[0] * dt, base[1] + v[1] * dt]
        };
        for k in 0..((turn_at + 180.0) / scan_s()) as usize {
            let t = k as f64 * scan_s();
            let (speed, course) = maker.log(own_v);
            tracker.own_mut().velocity(t, speed, course);
            let own = [own_v[0] * t, own_v[1] * t];
            let p = target(t);
            let v = if t < turn_at { before } else { turned };
            let plot = maker.plot(t, [p[0] - own[0], p[1] - own[1]], v, own_v, 0.0);
            let outcome = tracker.scan(&[plot], t);
            let Some(r) = outcome.reports.first() else { continue };
            let error = ((r.course_deg - course_of(turned) + 540.0).rem_euclid(360.0) - 180.0).abs();
            if t >= turn_at {
                inside_since = if error <= 5.0 { inside_since.or(Some(t - turn_at)) } else { None };
            }
        }
        times.push(inside_since.unwrap_or(f64::INFINITY));
    }
    let p = percentile(&mut times, 0.95);
    p.is_finite().then_some(p)
}

/// The tracker's CPU time per scan with `n` targets (scattered 1–6 NM, on random courses at
/// up to 25 kn), as a share of one core at 24 rpm; measured over 100 scans after 10.
pub fn cost_share(n: usize) -> f64 {
    let mut rng = Rng::new(100);
    let targets: Vec<([f64; 2], [f64; 2])> = (0..n)
        .map(|_| {
            let (r, b) = (1852.0 * (1.0 + 5.0 * rng.uniform()), 360.0 * rng.uniform());
            let (c, v) = (360.0 * rng.uniform(), 25.0 * KNOT_MPS * rng.uniform());
            ([r * unit(b)[0], r * unit(b)[1]], [v * unit(c)[0], v * unit(c)[1]])
        })
        .collect();
    let mut maker = PlotMaker::new(7, PlotErrors::default());
    let mut config = tracker_config(true);
    config.max_tracks = n.max(100);
    let mut tracker = Tracker::new(config);
    tracker.own_mut().velocity(0.0, 0.0, 0.0);
    let mut spent = 0.0;
    for k in 0..110 {
        let t = k as f64 * scan_s();
        let plots: Vec<Plot> = targets
            .iter()
            .map(|(p, v)| maker.plot(t, [p[0] + v[0] * t, p[1] + v[1] * t], *v, [0.0, 0.0], 0.0))
            .collect();
        let started = Instant::now();
        tracker.scan(&plots, t);
        if k >= 10 {
            spent += started.elapsed().as_secs_f64();
        }
    }
    spent / 100.0 / scan_s()
}
