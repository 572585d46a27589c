//! The Doppler processor on simulated scenes, against the simulator's truth.

mod common;

use radar_ppi::Scenario;
use radar_ppi::doppler::processor::TargetRow;
use radar_ppi::doppler::simulate::{config_for, run};
use radar_ppi::doppler::validity::Compensation;
use radar_ppi::sim::Simulator;

fn scenario(name: &str) -> Scenario {
    Scenario::load(&common::repo(&format!("assets/scenarios/{name}.toml"))).unwrap()
}

/// Each valid row with the index of the true target it is (nearest within 60 m) and that
/// target's truth at the row's time.
fn matched(s: &Scenario, rows: &[TargetRow]) -> Vec<(TargetRow, usize, radar_ppi::sim::TargetTruth)> {
    let sim = Simulator::new(s.clone());
    rows.iter()
        .filter(|r| r.valid)
        .filter_map(|r| {
            let xy = |range: f64, b: f64| (range * b.to_radians().sin(), range * b.to_radians().cos());
            let (x, y) = xy(r.range_m, r.bearing_deg);
            (0..s.targets.len())
                .map(|i| (i, sim.truth(i, r.time_s)))
                .map(|(i, t)| {
                    let (tx, ty) = xy(t.range_m, t.bearing_deg);
                    ((x - tx).hypot(y - ty), i, t)
                })
                .filter(|(d, _, _)| *d < 60.0)
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .map(|(_, i, t)| (r.clone(), i, t))
        })
        .collect()
}

#[test]
fn compensation_removes_roll_and_pitch_and_ground_velocity_matches_truth() {
    let s = scenario("rolling");
    let rows = run(&s, 8, config_for(&s, 1, None), None).unwrap();
    let m = matched(&s, &rows);
    for (r, i, t) in &m {
        eprintln!(
            "scan {} target {i} id {}: raw {:+.3} ant {:+.3} comp {:+.3} (rel truth {:+.3}) ground {:+.3} (truth {:+.3}) {}",
            r.scan,
            r.id,
            r.v_raw_mps,
            r.v_antenna_mps,
            r.v_comp_mps,
            t.v_relative_mps,
            r.v_ground_mps,
            t.v_ground_mps,
            r.compensation.name()
        );
    }
    let applied: Vec<_> = m.iter().filter(|(r, _, _)| r.compensation == Compensation::Applied).collect();
    assert!(applied.len() >= 12, "{} compensated rows", applied.len());
    let rms = |f: &dyn Fn(&TargetRow, &radar_ppi::sim::TargetTruth) -> f64| {
        (applied.iter().map(|(r, _, t)| f(r, t).powi(2)).sum::<f64>() / applied.len() as f64).sqrt()
    };
    let raw = rms(&|r, t| r.v_raw_mps - t.v_relative_mps);
    let comp = rms(&|r, t| r.v_comp_mps - t.v_relative_mps);
    let ground = rms(&|r, t| r.v_ground_mps - t.v_ground_mps);
    eprintln!("rms error: raw {raw:.3}, compensated {comp:.3}, ground {ground:.3} m/s");
    assert!(raw > 0.4, "the roll should show in the raw velocities ({raw:.3})");
    // The estimator's own noise here (SNR 20 dB at the peak, ~15-sweep dwells) is ~0.02 m/s.
    assert!(comp < raw / 10.0 && comp < 0.06, "compensated rms {comp:.3} vs raw {raw:.3}");
    assert!(ground < 0.06, "ground rms {ground:.3}");
}

#[test]
fn gpu_rows_equal_cpu_rows() {
    let Some(ctx) = common::gpu() else { return };
    let s = scenario("rolling");
    let cpu = run(&s, 3, config_for(&s, 1, None), None).unwrap();
    let gpu = run(&s, 3, config_for(&s, 1, None), Some(&ctx)).unwrap();
    assert_eq!(cpu.len(), gpu.len());
    assert!(!cpu.is_empty());
    for (c, g) in cpu.iter().zip(&gpu) {
        assert_eq!((c.scan, c.id, c.valid, c.compensation), (g.scan, g.id, g.valid, g.compensation));
        // Only the autocorrelation sums differ, by f32 rounding (fused multiply-adds).
        assert!((c.v_raw_mps - g.v_raw_mps).abs() < 1e-4 && (c.sqi - g.sqi).abs() < 1e-4, "{c:?}\n{g:?}");
    }
}

#[test]
fn faster_attitude_gives_smaller_compensated_error() {
    // At 10 Hz, with the scenario's 0.05° sensor noise (which the band-limited interpolation
    // mostly filters out), the compensated velocities are close to the estimator's own noise.
    let mut s = scenario("rolling");
    s.ownship.attitude_rate_hz = 10.0;
    let rows = run(&s, 8, config_for(&s, 1, None), None).unwrap();
    let m = matched(&s, &rows);
    let applied: Vec<_> = m.iter().filter(|(r, _, _)| r.compensation == Compensation::Applied).collect();
    assert!(applied.len() >= 12);
    let comp = (applied.iter().map(|(r, _, t)| (r.v_comp_mps - t.v_relative_mps).powi(2)).sum::<f64>()
        / applied.len() as f64)
        .sqrt();
    eprintln!("10 Hz attitude: compensated rms {comp:.3} m/s");
    assert!(comp < 0.05, "compensated rms {comp:.3} m/s at 10 Hz");
}

#[test]
fn bad_attitude_suspends_then_cancels_compensation_visibly() {
    let mut s = scenario("rolling");
    // A sensor that stops after 4 s: stale from then on.
    let rows = radar_ppi::doppler::simulate::run_with(&s, 9, config_for(&s, 1, None), None, Some(4.0), &[]).unwrap();
    let states: Vec<(u32, Compensation)> = rows.iter().map(|r| (r.scan, r.compensation)).collect();
    let late: Vec<_> = states.iter().filter(|(scan, _)| *scan >= 6).collect();
    assert!(!late.is_empty());
    assert!(late.iter().all(|(_, c)| *c == Compensation::Cancelled), "{states:?}");
    assert!(states.iter().any(|(_, c)| *c == Compensation::Suspended), "{states:?}");
    let stale = rows.iter().find(|r| r.scan >= 6).unwrap();
    assert!(stale.reason.as_deref().unwrap_or("").contains("stale"), "{:?}", stale.reason);
    assert_eq!(stale.v_comp_mps, stale.v_raw_mps, "nothing applied while cancelled");
    // And a roll beyond the limit is refused as such.
    s.ownship.roll[0].amplitude_deg = 35.0;
    let rows = run(&s, 4, config_for(&s, 1, None), None).unwrap();
    assert!(rows.iter().filter(|r| r.scan >= 2).all(|r| r.compensation != Compensation::Applied));
    assert!(rows.iter().any(|r| r.reason.as_deref().unwrap_or("").contains("roll")), "{rows:?}");
}

#[test]
fn lever_arm_auto_calibration_finds_the_mast_height() {
    // True mast 6 m; the processor is told 3 m. After 20 scans the calibration must find the
    // height within 0.5 m, and the compensated velocities must improve with it.
    let s = scenario("rolling");
    let wrong = glam::DVec3::new(0.0, 0.0, -3.0);
    let rows = run(&s, 20, config_for(&s, 1, Some(wrong)), None).unwrap();
    let c = radar_ppi::doppler::lever_arm::calibrate(&rows, wrong, 10, &Default::default()).unwrap();
    eprintln!("{c:?}");
    assert!((c.lever_arm.z + 6.0).abs() <= 0.5, "chose {:?}", c.lever_arm);
    assert!(c.targets >= 2 && c.spread_chosen < c.spread_nominal);
    let rms = |rows: &[TargetRow]| {
        let m = matched(&s, rows);
        let e: Vec<f64> = m
            .iter()
            .filter(|(r, _, _)| r.compensation == Compensation::Applied)
            .map(|(r, _, t)| r.v_comp_mps - t.v_relative_mps)
            .collect();
        (e.iter().map(|x| x * x).sum::<f64>() / e.len() as f64).sqrt()
    };
    let fixed: Vec<TargetRow> = rows.iter().map(|r| r.with_lever_arm(c.lever_arm)).collect();
    let (before, after) = (rms(&rows), rms(&fixed));
    eprintln!("compensated rms with 3 m {before:.3}, with the calibrated arm {after:.3}");
    assert!(after < before / 3.0 && after < 0.06);
}

#[test]
fn doppler_colours_are_warm_approaching_cool_receding_and_the_render_has_a_legend() {
    use radar_ppi::overlay::velocity_colour;
    let (appr, rest, recd) = (velocity_colour(-6.0, 8.0), velocity_colour(0.0, 8.0), velocity_colour(6.0, 8.0));
    assert!(appr[0] > 200 && appr[2] < 100, "approaching is warm: {appr:?}");
    assert!(recd[2] > 200 && recd[0] < 100, "receding is cool: {recd:?}");
    assert!(rest.iter().all(|&c| c > 200), "at rest is neutral: {rest:?}");
    let dir = common::scratch("doppler");
    let out = dir.join("doppler.png");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_radar-ppi"))
        .args([
            "render",
            "--scenario",
            &common::repo("assets/scenarios/rolling.toml").to_string_lossy(),
            "--out",
            &out.to_string_lossy(),
        ])
        .args(["--size", "256", "--rotations", "3", "--doppler", "--backend", "cpu"])
        .status()
        .unwrap();
    assert!(status.success());
    let img = image::open(&out).unwrap().to_rgba8();
    // The legend bar along the bottom left: warm at its left end, cool at its right.
    let (left, right) =
        (img.get_pixel(5, 256 - 6 - 12 - 1 + 3).0, img.get_pixel(4 + 256 / 3 - 2, 256 - 6 - 12 - 1 + 3).0);
    assert!(left[0] > 200 && left[2] < 100, "legend left {left:?}");
    assert!(right[2] > 200 && right[0] < 100, "legend right {right:?}");
}

#[test]
fn operator_targets_are_measured_where_pointed() {
    // The buoy at 1200 m on the starboard beam, and a patch of empty sea; own ship hove to (a
    // pointed place does not follow a target, and under way the buoy would drift out of it).
    let mut s = scenario("rolling");
    s.ownship.speed_kn = 0.0;
    let rows = radar_ppi::doppler::simulate::run_with(
        &s,
        8,
        config_for(&s, 1, None),
        None,
        None,
        &[(1200.0, 90.0), (700.0, 200.0)],
    )
    .unwrap();
    let ids = radar_ppi::doppler::processor::OPERATOR_IDS;
    let buoy: Vec<_> = rows.iter().filter(|r| r.id == ids && r.scan >= 3).collect();
    let empty: Vec<_> = rows.iter().filter(|r| r.id == ids + 1).collect();
    assert!(buoy.len() >= 4 && empty.len() >= 6, "{} buoy rows, {} empty rows", buoy.len(), empty.len());
    for r in &buoy {
        assert!(r.valid, "{r:?}");
        assert!(r.v_ground_mps.abs() < 0.08, "buoy ground velocity {}: {r:?}", r.v_ground_mps);
    }
    assert!(empty.iter().all(|r| !r.valid && r.reason.as_deref() == Some("low SQI (no coherent signal)")), "{empty:?}");
}

#[test]
fn yaw_of_an_antenna_forward_of_the_centre_of_gravity_is_compensated() {
    // Turning at 3°/s with the antenna 8 m forward: a buoy abeam sees the antenna swing at
    // 8 m × 0.052 rad/s = 0.42 m/s towards or away from it. No roll or pitch.
    let mut s = scenario("rolling");
    s.ownship.roll.clear();
    s.ownship.pitch.clear();
    s.ownship.speed_kn = 0.0;
    s.ownship.turn_rate_deg_s = 3.0;
    s.ownship.antenna_offset_m = [8.0, 0.0, -6.0];
    s.targets.truncate(1);
    let rows = run(&s, 8, config_for(&s, 1, None), None).unwrap();
    let m: Vec<_> = matched(&s, &rows).into_iter().filter(|(r, _, _)| r.scan >= 2).collect();
    assert!(m.len() >= 4, "{} rows", m.len());
    for (r, _, t) in &m {
        assert!(r.v_antenna_mps.abs() > 0.2, "the yaw term should show: {r:?}");
        assert!((r.v_comp_mps - t.v_relative_mps).abs() < 0.05, "comp {} truth {}", r.v_comp_mps, t.v_relative_mps);
    }
}
