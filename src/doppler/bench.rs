//! `radar-ppi bench-doppler`: the Doppler processor on a suite of simulated scenes, against
//! the simulator's truth.
//!
//! Per scene: the RMS error of v_ground against the true ground radial velocity without
//! compensation (v_raw + own ship's term) and with it, over the valid rows of the scans after
//! a warm-up (the validity rule needs a few rocking periods); and the estimator's theoretical
//! floor for those rows: σ_v = v_max/π · √(1/(SNR·L²) + 1/(2·SNR²·L)) with L = M − 1 and SNR
//! the scene's per-pulse SNR at the target's amplitude, weighted by the two-way beam power
//! averaged over the dwell's width. Plus the lever-arm error after auto-calibration.

use super::lever_arm::{Candidates, calibrate};
use super::processor::TargetRow;
use super::simulate::{config_for, run, run_with, scenario_lever_arm};
use super::unambiguous_velocity;
use super::validity::Compensation;
use crate::scenario::Scenario;
use crate::sim::Simulator;
use glam::DVec3;

const ROLLING: &str = include_str!("../../assets/scenarios/rolling.toml");
const ROLLING_SLOW: &str = include_str!("../../assets/scenarios/rolling_slow.toml");

/// Scans simulated per scene, and the warm-up scans left out of the errors.
const SCANS: u32 = 16;
const WARM_UP: u32 = 6;

/// One scene against its truth.
pub struct SceneResult {
    /// The scene.
    pub name: String,
    /// Valid rows compared with the truth.
    pub rows: usize,
    /// RMS error of the uncompensated velocity, m/s.
    pub rms_uncompensated: f64,
    /// RMS error of the compensated velocity, m/s.
    pub rms_compensated: f64,
    /// The estimator's theoretical RMS floor for those rows, m/s.
    pub floor: f64,
    /// Rows whose compensation was not applied (suspended, cancelled, improper).
    pub not_applied: usize,
}

/// The Doppler benchmark's figures.
pub struct Report {
    /// Each scene's figures.
    pub scenes: Vec<SceneResult>,
    /// Mast height error after auto-calibration from a 3 m nominal, 20 scans, 6 m mast.
    pub lever_arm_error_m: f64,
    /// The lever arm auto-calibration chose (body axes, metres).
    pub lever_arm_chosen: DVec3,
}

fn parse(text: &str) -> Scenario {
    Scenario::parse(text).expect("the bench scenes are valid")
}

/// The suite: name and scene.
fn scenes() -> Vec<(&'static str, Scenario)> {
    let rolling = parse(ROLLING);
    let mut calm = rolling.clone();
    calm.ownship.roll.clear();
    calm.ownship.pitch.clear();
    let mut slow = parse(ROLLING_SLOW);
    // The model's path is relative to the project root; the bench may run from anywhere.
    slow.ownship.ship_model = None;
    let mut hz1 = rolling.clone();
    hz1.ownship.attitude_rate_hz = 1.0;
    let mut hz10 = rolling.clone();
    hz10.ownship.attitude_rate_hz = 10.0;
    let mut slow_targets = rolling.clone();
    for t in &mut slow_targets.targets {
        t.speed_kn = t.speed_kn.min(2.0);
    }
    // 20 kn closing is beyond the ±7.97 m/s of 1 kHz PRF: a 2 kHz radar (±15.9 m/s).
    let mut fast_targets = rolling.clone();
    fast_targets.radar.prf_hz = 2000.0;
    for t in &mut fast_targets.targets {
        t.speed_kn = 20.0;
        t.course_deg = t.bearing_deg + 180.0;
    }
    let mut bad = rolling.clone();
    bad.ownship.attitude_delay_s = 0.0;
    vec![
        ("calm", calm),
        ("roll 10° 5.5 s, mast 6 m, 2 Hz", rolling),
        ("roll 5° 8.5 s, mast 9.8 m, 2 Hz", slow),
        ("roll 10° 5.5 s, 1 Hz attitude", hz1),
        ("roll 10° 5.5 s, 10 Hz attitude", hz10),
        ("slow targets (≤ 2 kn)", slow_targets),
        ("fast targets (20 kn closing, 2 kHz PRF)", fast_targets),
        ("bad attitude (sensor stops at 8 s)", bad),
    ]
}

/// Each valid row after the warm-up, with its true ground radial velocity (nearest target
/// within 60 m).
fn truth_pairs(s: &Scenario, rows: &[TargetRow]) -> Vec<(TargetRow, f64, f64)> {
    let sim = Simulator::new(s.clone());
    rows.iter()
        .filter(|r| r.valid && r.scan >= WARM_UP)
        .filter_map(|r| {
            let (x, y) = (r.range_m * r.bearing_deg.to_radians().sin(), r.range_m * r.bearing_deg.to_radians().cos());
            (0..s.targets.len())
                .map(|i| (i, sim.truth(i, r.time_s)))
                .map(|(i, t)| {
                    let d = (x - t.range_m * t.bearing_deg.to_radians().sin())
                        .hypot(y - t.range_m * t.bearing_deg.to_radians().cos());
                    (d, i, t)
                })
                .filter(|(d, _, _)| *d < 60.0)
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, i, t)| (r.clone(), t.v_ground_mps, s.targets[i].amplitude))
        })
        .collect()
}

/// The theoretical σ_v of a row's estimate.
fn floor(s: &Scenario, row: &TargetRow, amplitude: f64) -> f64 {
    let snr_peak = 10f64.powf(s.radar.snr_db.unwrap_or(20.0) / 10.0) * (amplitude / 255.0).powi(2);
    // The dwell spans M sweeps of azimuth; average the two-way beam power across it.
    let step = 360.0 * s.radar.rpm / 60.0 / s.radar.prf_hz;
    let m = row.sweeps.max(2) as f64;
    let bw = s.radar.beamwidth_deg;
    let power: f64 = (0..row.sweeps.max(2))
        .map(|k| (k as f64 - (m - 1.0) / 2.0) * step)
        .map(|d| (-4.0 * std::f64::consts::LN_2 * (d / bw).powi(2)).exp())
        .sum::<f64>()
        / m;
    let snr = snr_peak * power;
    let l = m - 1.0;
    let v_max = unambiguous_velocity(s.radar.frequency_hz, 1.0 / s.radar.prf_hz, 1);
    v_max / std::f64::consts::PI * (1.0 / (snr * l * l) + 1.0 / (2.0 * snr * snr * l)).sqrt()
}

fn scene(name: &str, s: &Scenario, stop_attitude_at: Option<f64>) -> Result<SceneResult, String> {
    let lever = scenario_lever_arm(s)?;
    let rows = run_with(s, SCANS, config_for(s, 1, Some(lever)), None, stop_attitude_at, &[])?;
    let pairs = truth_pairs(s, &rows);
    let n = pairs.len().max(1) as f64;
    let rms =
        |f: &dyn Fn(&TargetRow) -> f64| (pairs.iter().map(|(r, t, _)| (f(r) - t).powi(2)).sum::<f64>() / n).sqrt();
    let floor_rms = (pairs.iter().map(|(r, _, a)| floor(s, r, *a).powi(2)).sum::<f64>() / n).sqrt();
    Ok(SceneResult {
        name: name.to_string(),
        rows: pairs.len(),
        rms_uncompensated: rms(&|r| r.v_raw_mps + r.ownship_mps),
        rms_compensated: rms(&|r| r.v_ground_mps),
        floor: floor_rms,
        not_applied: pairs.iter().filter(|(r, _, _)| r.compensation != Compensation::Applied).count(),
    })
}

/// Runs the suite.
pub fn run_suite(step: &mut dyn FnMut(u64, u64)) -> Result<Report, String> {
    let mut results = Vec::new();
    let all = scenes();
    let total = all.len() as u64 + 1;
    step(0, total);
    for (name, s) in all {
        let stop = name.starts_with("bad attitude").then_some(8.0);
        results.push(scene(name, &s, stop)?);
        step(results.len() as u64, total);
    }
    let s = parse(ROLLING);
    let nominal = DVec3::new(0.0, 0.0, -3.0);
    let rows = run(&s, 20, config_for(&s, 1, Some(nominal)), None)?;
    let c = calibrate(&rows, nominal, 10, &Candidates::default()).ok_or("no steady target for the lever arm")?;
    step(total, total);
    Ok(Report {
        scenes: results,
        lever_arm_error_m: (c.lever_arm.z - s.ownship.antenna_offset_m[2]).abs(),
        lever_arm_chosen: c.lever_arm,
    })
}

impl Report {
    /// The figures as a Markdown table.
    pub fn to_table(&self) -> String {
        let mut s = format!(
            "radar-ppi bench-doppler: {SCANS} scans per scene, errors over scans {WARM_UP}+, v_ground against truth (m/s)\n\
             | scene | rows | RMS uncompensated | RMS compensated | floor | compensated / floor | uncompensated / compensated | rows not compensated |\n\
             |---|---|---|---|---|---|---|---|\n"
        );
        for r in &self.scenes {
            s += &format!(
                "| {} | {} | {:.3} | {:.3} | {:.3} | {:.2} | {:.1} | {} |\n",
                r.name,
                r.rows,
                r.rms_uncompensated,
                r.rms_compensated,
                r.floor,
                r.rms_compensated / r.floor,
                r.rms_uncompensated / r.rms_compensated,
                r.not_applied
            );
        }
        s += &format!(
            "\nlever arm after auto-calibration (20 scans, nominal 3 m, true 6 m): ({:.2}, {:.2}, {:.2}) m, height error {:.2} m\n",
            self.lever_arm_chosen.x, self.lever_arm_chosen.y, self.lever_arm_chosen.z, self.lever_arm_error_m
        );
        s
    }

    /// The figures as JSON.
    pub fn to_json(&self) -> String {
        let scenes: Vec<String> = self
            .scenes
            .iter()
            .map(|r| {
                format!(
                    "{{\"scene\":{:?},\"rows\":{},\"rms_uncompensated_mps\":{:.4},\"rms_compensated_mps\":{:.4},\"floor_mps\":{:.4},\"rows_not_compensated\":{}}}",
                    r.name, r.rows, r.rms_uncompensated, r.rms_compensated, r.floor, r.not_applied
                )
            })
            .collect();
        format!("{{\"scenes\":[{}],\"lever_arm_height_error_m\":{:.3}}}", scenes.join(","), self.lever_arm_error_m)
    }
}
