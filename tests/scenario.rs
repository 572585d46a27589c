//! The scenario file: the documented keys are read, and bad files are errors that name the key
//! and the file. Also the simulator's determinism and geometry.

mod common;

use radar_ppi::{Scenario, Simulator};
use std::path::Path;

const MINIMAL: &str = "[radar]\nfrequency_hz = 9.41e9\nprf_hz = 1000.0\nrpm = 24.0\nsamples = 1024\nrange_m = 3000.0\n";

#[test]
fn every_shipped_scenario_loads() {
    for entry in std::fs::read_dir(common::repo("assets/scenarios")).unwrap() {
        let path = entry.unwrap().path();
        Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn the_issue_example_parses_with_its_meanings() {
    let text = r#"
seed = 7
[radar]
frequency_hz = 9.41e9
prf_hz = 1000.0
rpm = 24.0
samples = 1024
range_m = 3000.0
beamwidth_deg = 2.0
noise = 6.0
speckle_rate = 0.0
speckle_amplitude = 200
[ownship]
heading_deg = 0.0
speed_kn = 0.0
course_deg = 0.0
turn_rate_deg_s = 0.0
heading_steps = [ { t_s = 1.0, delta_deg = 30.0 } ]
[[target]]
range_m = 1500.0
bearing_deg = 45.0
speed_kn = 0.0
course_deg = 0.0
amplitude = 220
size_m = 20.0
"#;
    let s = Scenario::parse(text).unwrap();
    assert_eq!(s.seed, 7);
    assert_eq!(s.radar.samples, 1024);
    assert_eq!(s.ownship.heading_steps[0].delta_deg, 30.0);
    assert_eq!(s.targets[0].bearing_deg, 45.0);
    let sim = Simulator::new(s);
    assert_eq!(sim.sweeps_per_rotation(), 2500);
    assert_eq!(sim.ownship(0.99).heading_deg, 0.0);
    assert_eq!(sim.ownship(1.0).heading_deg, 30.0);
}

fn error_of(text: &str) -> String {
    let dir = common::scratch("scenario");
    let path = dir.join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let e = Scenario::load(Path::new(&path)).unwrap_err();
    assert!(e.contains("bad.toml"), "error names the file: {e}");
    e
}

#[test]
fn unknown_key_is_an_error_naming_it() {
    let e = error_of(&format!("{MINIMAL}bogus_key = 3\n"));
    assert!(e.contains("bogus_key"), "{e}");
}

#[test]
fn missing_required_key_is_an_error_naming_it() {
    let e = error_of(&MINIMAL.replace("rpm = 24.0\n", ""));
    assert!(e.contains("rpm"), "{e}");
}

#[test]
fn negative_and_nan_values_are_errors_naming_the_key() {
    let e = error_of(&MINIMAL.replace("rpm = 24.0", "rpm = -24.0"));
    assert!(e.contains("radar.rpm"), "{e}");
    let e = error_of(&MINIMAL.replace("range_m = 3000.0", "range_m = nan"));
    assert!(e.contains("radar.range_m"), "{e}");
    let e = error_of(&format!("{MINIMAL}[[target]]\nrange_m = 100.0\nbearing_deg = 10.0\nsize_m = -1.0\n"));
    assert!(e.contains("target[0].size_m"), "{e}");
    let e = error_of(&format!("{MINIMAL}[ownship]\nheading_steps = [ {{ t_s = nan, delta_deg = 1.0 }} ]\n"));
    assert!(e.contains("ownship.heading_steps[0].t_s"), "{e}");
}

#[test]
fn the_simulator_is_deterministic_and_seeded() {
    let s =
        Scenario::parse(&format!("seed = 3\n{MINIMAL}\n[[target]]\nrange_m = 1000.0\nbearing_deg = 0.0\n")).unwrap();
    let a = Simulator::new(s.clone()).take(50);
    let b = Simulator::new(s.clone()).take(50);
    assert_eq!(a, b);
    let mut other = s;
    other.seed = 4;
    assert_ne!(a, Simulator::new(other).take(50));
}

#[test]
fn iq_and_amplitude_come_from_one_scene() {
    // A receding target's I/Q phase advances by 4π·v·T/λ per sweep; its amplitude is |I/Q|.
    let s = Scenario::parse(&format!(
        "{MINIMAL}noise = 0.0\n[[target]]\nrange_m = 1000.0\nbearing_deg = 0.0\nspeed_kn = 10.0\ncourse_deg = 0.0\n"
    ))
    .unwrap();
    let sim = Simulator::new(s.clone()).with_iq(true);
    let cell = (1000.0 / (3000.0 / 1024.0)) as usize;
    let z0 = sim.sweep(0).iq.unwrap()[cell];
    let z1 = sim.sweep(1).iq.unwrap()[cell];
    let amp = sim.sweep(0).amplitude[cell];
    assert!(((z0[0].hypot(z0[1])) - amp as f32).abs() <= 0.5);
    let dphi = (z1[1] * z0[0] - z1[0] * z0[1]).atan2(z1[0] * z0[0] + z1[1] * z0[1]) as f64;
    let v = 10.0 * 1852.0 / 3600.0;
    let lambda = 299_792_458.0 / 9.41e9;
    let want = -4.0 * std::f64::consts::PI * v * 1e-3 / lambda;
    assert!((dphi - want).abs() < 1e-3, "phase step {dphi}, expected {want}");
}

/// A target that manoeuvres (`[[target.manoeuvre]]`): 10 kn north, then at 60 s 20 kn east.
/// Its position after is the two legs end to end, its velocity the new leg's, and its echo
/// is where the truth says — at the antenna's pass of its bearing, in the range cell of its
/// range (1 cell = 3000/1024 m; the target is 30 m deep).
#[test]
fn a_target_manoeuvre_changes_its_course_and_speed_at_its_time() {
    let text = format!(
        "{MINIMAL}noise = 0.0\n[ownship]\nantenna_offset_m = [0.0, 0.0, 0.0]\n\
         [[target]]\nrange_m = 1500.0\nbearing_deg = 0.0\nspeed_kn = 10.0\ncourse_deg = 0.0\nsize_m = 30.0\n\
         [[target.manoeuvre]]\nt_s = 60.0\ncourse_deg = 90.0\nspeed_kn = 20.0\n"
    );
    let sim = Simulator::new(Scenario::parse(&text).unwrap());
    let knot = 1852.0 / 3600.0;
    let p = sim.target_position(0, 90.0);
    let expected = [20.0 * knot * 30.0, 1500.0 + 10.0 * knot * 60.0];
    assert!((p[0] - expected[0]).abs() < 1e-9 && (p[1] - expected[1]).abs() < 1e-9, "{p:?} vs {expected:?}");
    let v = sim.target_velocity(0, 90.0);
    assert!((v[0] - 20.0 * knot).abs() < 1e-12 && v[1].abs() < 1e-9, "{v:?}");
    assert_eq!(sim.target_velocity(0, 59.0), [0.0, 10.0 * knot]);
    // The echo: the first sweep at 90 s or later whose antenna looks at the target's bearing.
    let truth = sim.truth(0, 90.0);
    let sweeps_per_s = 1000.0;
    let k0 = (90.0 * sweeps_per_s) as u64;
    let k = (k0..k0 + 2600).find(|&k| {
        let az = (24.0 * 6.0 * k as f64 / sweeps_per_s).rem_euclid(360.0);
        (az - truth.bearing_deg).abs() < 0.1
    });
    let sweep = sim.sweep(k.expect("the antenna passes the bearing within a rotation"));
    let peak = sweep.amplitude.iter().enumerate().max_by_key(|(_, a)| **a).map(|(n, _)| n).unwrap();
    let peak_m = peak as f64 * 3000.0 / 1024.0;
    assert!((peak_m - truth.range_m).abs() <= 15.0 + 3000.0 / 1024.0, "echo at {peak_m} m, truth {} m", truth.range_m);
    // Out of order, or before the start: refused, naming the key.
    let bad = text.replace("t_s = 60.0", "t_s = -1.0");
    assert!(error_of(&bad).contains("target[0].manoeuvre[0].t_s"), "{}", error_of(&bad));
}

/// Own ship manoeuvres (`[[ownship.manoeuvre]]`): 10 kn north, at 30 s 10 kn east. Its
/// position is the two legs end to end, its heading turns with its course (000° → 090°), its
/// velocity is the new leg's — and the target's relative velocity follows. A steady turn rate
/// as well is refused.
#[test]
fn an_ownship_manoeuvre_turns_course_heading_and_relative_motion() {
    let text = format!(
        "{MINIMAL}[ownship]\nspeed_kn = 10.0\n\
         [[ownship.manoeuvre]]\nt_s = 30.0\ncourse_deg = 90.0\nspeed_kn = 10.0\n\
         [[target]]\nrange_m = 1000.0\nbearing_deg = 90.0\n"
    );
    let sim = Simulator::new(Scenario::parse(&text).unwrap());
    let v = 10.0 * 1852.0 / 3600.0;
    let own = sim.ownship(60.0);
    assert!(
        (own.position[0] - v * 30.0).abs() < 1e-9 && (own.position[1] - v * 30.0).abs() < 1e-9,
        "{:?}",
        own.position
    );
    assert_eq!((sim.ownship(29.9).heading_deg, own.heading_deg), (0.0, 90.0));
    let vel = sim.ownship_velocity(60.0);
    assert!((vel[0] - v).abs() < 1e-12 && vel[1].abs() < 1e-9, "{vel:?}");
    // The buoy 1 km due east: before the turn own ship passes it (closing speed v·sin of the
    // small angle off the beam, under 0.3 m/s); after it, heads for it (−v·cos of the angle
    // off the bow, within 2 % of −v at 40 s).
    assert!(sim.truth(0, 10.0).v_relative_mps.abs() < 0.3, "{}", sim.truth(0, 10.0).v_relative_mps);
    assert!((sim.truth(0, 40.0).v_relative_mps + v).abs() < 0.02 * v, "{}", sim.truth(0, 40.0).v_relative_mps);
    let turning = text.replace("speed_kn = 10.0\n[[ownship", "speed_kn = 10.0\nturn_rate_deg_s = 1.0\n[[ownship");
    assert!(error_of(&turning).contains("ownship.manoeuvre"), "{}", error_of(&turning));
}

/// Sensor errors for the tracker's tests: a gyro 2° off (with 0.5° of noise) reports headings
/// about 2° off; a speed log 1 kn fast reports 1 kn more; a 4096-step encoder reports azimuths
/// on its steps; glint moves a target's echo along its course by about its σ. Without them the
/// scene is what it was (the same sweeps, bit for bit).
#[test]
fn sensor_errors_are_in_what_the_sensors_report() {
    let base = format!(
        "{MINIMAL}noise = 0.0\n[ownship]\nspeed_kn = 10.0\nheading_deg = 30.0\n\
         [[target]]\nrange_m = 1500.0\nbearing_deg = 0.0\nspeed_kn = 10.0\ncourse_deg = 90.0\nsize_m = 30.0\n"
    );
    let plain = Simulator::new(Scenario::parse(&base).unwrap());
    let with = |key: &str, table: &str| {
        let text = base.replacen(table, &format!("{table}\n{key}"), 1);
        Simulator::new(Scenario::parse(&text).unwrap())
    };
    let gyro = with("gyro_bias_deg = 2.0\ngyro_noise_deg = 0.5", "[ownship]");
    // The gyro's noise is drawn once a second: sweeps a second apart (1000 at 1 kHz).
    let mean: f64 = (0..400).map(|j| gyro.sweep(j * 1000).heading_deg.unwrap() as f64 - 30.0).sum::<f64>() / 400.0;
    // The mean of 400 draws of σ 0.5° is within 4σ/√400 = 0.1° of the bias.
    assert!((mean - 2.0).abs() < 0.1, "mean heading error {mean}");
    let log = with("log_error_kn = 1.0", "[ownship]");
    let speed =
        |sim: &Simulator| match sim.events(1, 1.0).find(|e| matches!(e, radar_ppi::event::Event::Velocity { .. })) {
            Some(radar_ppi::event::Event::Velocity { speed_mps, .. }) => speed_mps,
            _ => panic!("no velocity reading"),
        };
    assert!((speed(&log) - speed(&plain) - 1852.0 / 3600.0).abs() < 1e-9);
    let encoder = with("bearing_steps = 4096", "[radar]");
    for k in [1, 77, 1234] {
        let steps = encoder.sweep(k).azimuth_deg as f64 * 4096.0 / 360.0;
        assert!((steps - steps.round()).abs() < 1e-3, "sweep {k}: {steps} steps");
        assert!(plain.sweep(k).azimuth_deg as f64 - encoder.sweep(k).azimuth_deg as f64 <= 360.0 / 4096.0 + 1e-4);
    }
    // Glint of σ 10 m along the target's course (east, across the beam at bearing 000°):
    // the echo's bearing moves (by about atan(10/1500) = 0.38°) from scan to scan.
    let glint = with("glint_m = 10.0", "size_m = 30.0");
    assert_eq!(plain.sweep(5).amplitude, Simulator::new(Scenario::parse(&base).unwrap()).sweep(5).amplitude);
    // The beam (heading 030° + antenna) is on the target at antenna 330°: sweep ≈ 2292.
    let on_target = 2270..2315;
    assert!(on_target.clone().any(|k| plain.sweep(k).amplitude.iter().any(|&a| a > 0)), "the echo is there");
    let differs = on_target.filter(|&k| glint.sweep(k).amplitude != plain.sweep(k).amplitude).count();
    assert!(differs > 0, "glint moves the echo");
}
