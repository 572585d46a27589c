//! The CPU reference stages against what a user of the display would check: solitary data
//! gone and targets kept, echoes on their pixels, the seed's worked example (Table 2), the 0°
//! seam, heading jumps and backward swings leaving nothing stale or unwritten, bad sweeps
//! counted and skipped.

use super::common;

use common::{flat, small_config};
use radar_ppi::cpu::despeckle::despeckle;
use radar_ppi::cpu::words::Words;
use radar_ppi::layout::{DespeckleJob, NO_SLOT, Params, RASTER_VALID};
use radar_ppi::plan::pack_samples;
use radar_ppi::raster::{RasterGeometry, deg_to_fixed, fixed_to_deg};
use radar_ppi::{Orientation, Ppi, PpiConfig, Scenario, Simulator, Sweep};

fn despeckle_one(samples: &[u8], threshold: u32, n1: u32, n2: u32) -> Vec<u32> {
    let mut config = PpiConfig::new(64, 1000.0, samples.len() as u32);
    config.despeckle.threshold = threshold as u8;
    config.despeckle.n1 = n1;
    config.despeckle.n2 = n2;
    // One ring per sample (scale 1): the output is the despeckled sweep itself, a byte a ring.
    let n = samples.len() as u32;
    let params = Params { rings: n, slot_words: n.div_ceil(4), ..radar_ppi::ppi::params(&config) };
    let out = Words::zeroed(params.slot_words as usize);
    despeckle(&params, &[DespeckleJob::new(0, NO_SLOT, NO_SLOT, 1.0, n)], &pack_samples(samples), &out);
    ring_bytes(&out).into_iter().take(samples.len()).map(u32::from).collect()
}

/// A despeckled slot's rings, a byte each, from its words.
fn ring_bytes(words: &Words) -> Vec<u8> {
    words.to_vec().into_iter().flat_map(u32::to_le_bytes).collect()
}

#[test]
fn solitary_impulse_vanishes_two_sample_target_survives() {
    let mut s = vec![5u8; 32];
    s[10] = 200; // solitary: both neighbours below 32
    s[20] = 180; // a two-sample target
    s[21] = 190;
    let out = despeckle_one(&s, 32, 1, 1);
    assert_eq!(out[10], 5, "the impulse becomes the smaller adjacent sample");
    assert_eq!((out[20], out[21]), (180, 190), "a two-sample target is not solitary");
    assert!(out.iter().enumerate().all(|(i, &v)| i == 10 || v == s[i] as u32), "nothing else changes");
}

#[test]
fn replacement_is_the_smaller_neighbour_and_the_window_is_n1_n2() {
    let mut s = vec![0u8; 32];
    s[9] = 7;
    s[10] = 250;
    s[11] = 3;
    assert_eq!(despeckle_one(&s, 32, 1, 1)[10], 3);
    // With n2 = 3 a strong sample three cells away makes it not solitary.
    s[13] = 100;
    assert_eq!(despeckle_one(&s, 32, 1, 2)[10], 3, "cell 13 is outside n2 = 2");
    assert_eq!(despeckle_one(&s, 32, 1, 3)[10], 250, "cell 13 is inside n2 = 3");
    // At or above the threshold counts as a neighbour; just below does not.
    let mut t = vec![0u8; 8];
    t[3] = 200;
    t[4] = 32;
    assert_eq!(despeckle_one(&t, 32, 1, 1)[3], 200);
    t[4] = 31;
    assert_eq!(despeckle_one(&t, 32, 1, 1)[3], 0);
}

#[test]
fn impulse_at_the_end_of_a_sweep() {
    let mut s = vec![9u8; 16];
    s[0] = 240;
    s[15] = 240;
    let out = despeckle_one(&s, 32, 1, 1);
    assert_eq!((out[0], out[15]), (0, 0), "past the end there is nothing: the smaller neighbour is 0");
}

#[test]
fn along_azimuth_keeps_a_sample_backed_by_the_next_sweep() {
    let n = 16;
    let mut config = PpiConfig::new(64, 1000.0, n as u32);
    config.despeckle.along_azimuth = true;
    // Two sweeps packed back to back, as their slots here.
    let words = (n as u32).div_ceil(4);
    let params = Params { rings: n as u32, sweep_words: words, slot_words: words, ..radar_ppi::ppi::params(&config) };
    let mut a = vec![0u8; n];
    let mut b = vec![0u8; n];
    a[5] = 200; // alone in range, but the next sweep has the same cell strong
    b[5] = 150;
    a[9] = 200; // alone in range and in azimuth
    let mut raw = pack_samples(&a);
    raw.extend(pack_samples(&b));
    let out = Words::zeroed(2 * words as usize);
    despeckle(&params, &[DespeckleJob::new(0, NO_SLOT, 1, 1.0, n as u32)], &raw, &out);
    assert_eq!(ring_bytes(&out)[5], 200);
    assert_eq!(ring_bytes(&out)[9], 0);
}

/// Value of the raster word at the pixel nearest (range, display angle), or None for no-data.
fn value_at(raster: &[u32], g: &RasterGeometry, range_m: f64, theta_deg: f64) -> Option<u32> {
    let (x, y) = g.echo_position(range_m, theta_deg);
    let w = raster[(y.floor() as u32 * g.size + x.floor() as u32) as usize];
    (w & RASTER_VALID != 0).then_some(w & 0xFF)
}

/// The distinct values of the pixels between 900 and 1000 m whose centre lies within
/// ±`tol_deg` of `theta_deg`.
fn values_near(raster: &[u32], g: &RasterGeometry, theta_deg: f64, tol_deg: f64) -> Vec<Option<u32>> {
    let mut out = Vec::new();
    for y in 0..g.size {
        for x in 0..g.size {
            let (r, theta) = g.pixel_polar(x, y);
            let d = (theta - theta_deg + 180.0).rem_euclid(360.0) - 180.0;
            if (900.0..1000.0).contains(&r) && d.abs() <= tol_deg {
                let w = raster[(y * g.size + x) as usize];
                let v = (w & RASTER_VALID != 0).then_some(w & 0xFF);
                if !out.contains(&v) {
                    out.push(v);
                }
            }
        }
    }
    out
}

/// One full rotation of flat sweeps (every `step` degrees), closing the circle.
fn rotation(t0: f64, step: f32, heading: f32, value: u8, samples: usize) -> Vec<Sweep> {
    let n = (360.0 / step).round() as usize;
    (0..=n).map(|k| flat(t0 + k as f64 * 0.001, (k as f32 * step) % 360.0, heading, samples, value)).collect()
}

/// Draws three real sweeps B = 30, C = 120, D = 60 at θn, θn + 2.9δ and θn + 4.8δ (N = 3 then
/// N = 2 divisions) with `interpolation`, and checks the value each drawn sweep shows just
/// before its azimuth, given as (multiple of δ after θn, or the real sweep C or D, value).
fn check_drawn_sweeps(interpolation: radar_ppi::Interpolation, expect: &[(&str, u32)]) {
    let g = RasterGeometry { size: 512, display_range_m: 1000.0 };
    let delta = fixed_to_deg(g.delta());
    let az = [40.0, 40.0 + 2.9 * delta, 40.0 + 4.8 * delta];
    let sweeps: Vec<Sweep> =
        [30u8, 120, 60].iter().enumerate().map(|(k, &v)| flat(k as f64 * 0.001, az[k] as f32, 0.0, 64, v)).collect();
    let mut config = small_config(512, 64);
    config.interpolation = interpolation;
    let mut ppi = Ppi::new_cpu(config).unwrap();
    ppi.push(&sweeps);
    let raster = ppi.raster().unwrap();
    for &(name, want) in expect {
        let theta = match name {
            "θn+1" => az[0] + delta,
            "θn+2" => az[0] + 2.0 * delta,
            "θn+3 (real C)" => az[1],
            "θn+4" => az[1] + delta,
            "θn+5 (real D)" => az[2],
            _ => unreachable!(),
        };
        assert_eq!(
            values_near(&raster, &g, theta - 0.1 * delta, 0.1 * delta),
            vec![Some(want)],
            "{interpolation:?}: {name} at {theta:.4}°"
        );
    }
}

#[test]
fn table_2_worked_example() {
    // Seed 002, Table 2: real sweeps B', C', D' at θn, θn+3, θn+5 with interpolated sweeps
    // B'+(C'−B')/3, B'+2(C'−B')/3 at θn+1, θn+2 and C'+(D'−C')/2 at θn+4.
    let (b, c, d) = (30, 120, 60);
    check_drawn_sweeps(
        radar_ppi::Interpolation::Linear,
        &[
            ("θn+1", b + (c - b) / 3),
            ("θn+2", b + 2 * (c - b) / 3),
            ("θn+3 (real C)", c),
            ("θn+4", c - (c - d) / 2),
            ("θn+5 (real D)", d),
        ],
    );
}

#[test]
fn hold_repeats_the_previous_sweep_table_1() {
    check_drawn_sweeps(
        radar_ppi::Interpolation::Hold,
        &[("θn+1", 30), ("θn+2", 30), ("θn+3 (real C)", 120), ("θn+4", 120), ("θn+5 (real D)", 60)],
    );
}

#[test]
fn average_takes_the_mean_between_real_sweeps() {
    check_drawn_sweeps(
        radar_ppi::Interpolation::Average,
        &[("θn+1", 75), ("θn+2", 75), ("θn+3 (real C)", 120), ("θn+4", 90), ("θn+5 (real D)", 60)],
    );
}

#[test]
fn echo_lands_on_its_pixel() {
    // A single strong cell at 600 m in every sweep within ±1° of 75°: head-up, no heading used.
    let samples = 256;
    let cell = 1000.0 / samples as f64;
    let n0 = (600.0 / cell) as usize;
    let mut sweeps = Vec::new();
    for k in 0..=3600 {
        let az = k as f32 * 0.1;
        let mut s = flat(k as f64 * 0.001, az % 360.0, 0.0, samples, 0);
        if (az - 75.0).abs() <= 1.0 {
            s.amplitude[n0] = 255;
            s.amplitude[n0 + 1] = 255;
        }
        sweeps.push(s);
    }
    let mut ppi = Ppi::new_cpu(small_config(256, samples as u32)).unwrap();
    ppi.push(&sweeps);
    let raster = ppi.raster().unwrap();
    let g = ppi.geometry();
    let (ex, ey) = g.echo_position((n0 as f64 + 1.0) * cell, 75.0);
    // Centroid of the bright pixels.
    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
    for y in 0..256u32 {
        for x in 0..256u32 {
            if raster[(y * 256 + x) as usize] & 0xFF > 128 {
                sx += x as f64 + 0.5;
                sy += y as f64 + 0.5;
                n += 1.0;
            }
        }
    }
    assert!(n > 0.0);
    let (cx, cy) = (sx / n, sy / n);
    assert!(
        (cx - ex).abs() <= 1.0 && (cy - ey).abs() <= 1.0,
        "centroid ({cx:.2}, {cy:.2}), expected ({ex:.2}, {ey:.2})"
    );
}

#[test]
fn simulated_target_lands_on_its_pixel_north_up_and_head_up() {
    let scenario = Scenario::parse(
        "seed = 3\n[radar]\nfrequency_hz = 9.41e9\nprf_hz = 1000.0\nrpm = 24.0\nsamples = 1024\nrange_m = 3000.0\n\
         [ownship]\nheading_deg = 30.0\n[[target]]\nrange_m = 1500.0\nbearing_deg = 45.0\nsize_m = 10.0\n",
    )
    .unwrap();
    for (orientation, display_deg) in [(Orientation::NorthUp, 45.0), (Orientation::HeadUp, 15.0)] {
        let mut config = PpiConfig::new(256, 3000.0, 1024);
        config.orientation = orientation;
        let mut ppi = Ppi::new_cpu(config).unwrap();
        let mut sim = Simulator::new(scenario.clone());
        let n = sim.sweeps_per_rotation() + 1;
        ppi.push(&sim.take(n));
        let raster = ppi.raster().unwrap();
        let (ex, ey) = ppi.geometry().echo_position(1500.0, display_deg);
        let (mut sx, mut sy, mut w) = (0.0, 0.0, 0.0);
        for y in 0..256u32 {
            for x in 0..256u32 {
                let v = (raster[(y * 256 + x) as usize] & 0xFF) as f64;
                if v > 60.0 {
                    sx += (x as f64 + 0.5) * v;
                    sy += (y as f64 + 0.5) * v;
                    w += v;
                }
            }
        }
        let (cx, cy) = (sx / w, sy / w);
        assert!(
            (cx - ex).hypot(cy - ey) <= 1.0,
            "{orientation}: centroid ({cx:.2}, {cy:.2}), expected ({ex:.2}, {ey:.2})"
        );
    }
}

#[test]
fn one_rotation_writes_every_pixel_inside_the_circle_and_none_outside() {
    let mut ppi = Ppi::new_cpu(small_config(200, 64)).unwrap();
    ppi.push(&rotation(0.0, 0.7, 0.0, 77, 64));
    let raster = ppi.raster().unwrap();
    let image = ppi.image().unwrap();
    let g = ppi.geometry();
    for y in 0..200 {
        for x in 0..200 {
            let (r, _) = g.pixel_polar(x, y);
            let inside = r < 1000.0 && (x as f64 + 0.5 - 100.0).hypot(y as f64 + 0.5 - 100.0) < 100.0;
            let w = raster[(y * 200 + x) as usize];
            if inside {
                assert_eq!(w, RASTER_VALID | 77, "pixel ({x}, {y}) unwritten");
                assert_eq!(image.get_pixel(x, y).0, [77, 77, 77, 255]);
            } else {
                assert_eq!(image.get_pixel(x, y).0[3], 0, "pixel ({x}, {y}) outside the circle is transparent");
            }
        }
    }
}

#[test]
fn wrap_around_359_to_1_interpolates_across_north() {
    let mut ppi = Ppi::new_cpu(small_config(512, 64)).unwrap();
    ppi.push(&[flat(0.0, 359.0, 0.0, 64, 40), flat(0.001, 1.0, 0.0, 64, 200)]);
    let raster = ppi.raster().unwrap();
    let g = ppi.geometry();
    let delta = fixed_to_deg(g.delta());
    // Seed 002: N = ⌈2°/δ⌉ divisions, drawn sweeps at β + iδ (i < N) holding 40 + 160·i/N,
    // and the real sweep at α = β + 2° holding 200. A pixel shows the nearest drawn sweep;
    // within 1 % of δ of a midpoint either neighbour is accepted.
    let n = (2.0 / delta).ceil();
    let drawn: Vec<(f64, f64)> =
        (0..n as usize).map(|i| (i as f64 * delta, 40.0 + 160.0 * i as f64 / n)).chain([(2.0, 200.0)]).collect();
    let mut seen = 0;
    for y in 0..512 {
        for x in 0..512 {
            let (r, theta) = g.pixel_polar(x, y);
            let d = (theta - 359.0).rem_euclid(360.0);
            let w = raster[(y * 512 + x) as usize];
            if r < 990.0 && d > 0.0 && d <= 2.0 {
                seen += 1;
                assert!(w & RASTER_VALID != 0, "({x}, {y}) at {theta:.3}° unwritten");
                let v = (w & 0xFF) as f64;
                let nearest = drawn.iter().map(|(a, _)| (a - d).abs()).fold(f64::INFINITY, f64::min);
                let ok =
                    drawn.iter().any(|(a, want)| (a - d).abs() <= nearest + 0.01 * delta && (v - want).abs() <= 1.0);
                assert!(ok, "({x}, {y}) at {theta:.3}°: {v}, drawn sweeps {drawn:?}");
            } else if r < 990.0 && d > 2.3 && d < 10.0 {
                assert_eq!(w & RASTER_VALID, 0, "({x}, {y}) at {theta:.3}° beyond the current sweep");
            }
        }
    }
    assert!(seen > 100, "{seen} pixels in the sector");
}

/// Pixels whose value is not `want`, as (display angle) list, ignoring those within `tol_deg`
/// of `seam_deg` (where the last old sweep and the first new one are interpolated).
fn stale_angles(ppi: &Ppi, want: u32, seam_deg: f64, tol_deg: f64) -> Vec<f64> {
    let raster = ppi.raster().unwrap();
    let g = ppi.geometry();
    let mut bad = Vec::new();
    for y in 0..g.size {
        for x in 0..g.size {
            let (r, theta) = g.pixel_polar(x, y);
            if r >= g.display_range_m as f64 * 0.999 {
                continue;
            }
            let w = raster[(y * g.size + x) as usize];
            let d = (theta - seam_deg).rem_euclid(360.0);
            if w != RASTER_VALID | want && d > tol_deg && d < 360.0 - tol_deg {
                bad.push(theta);
            }
        }
    }
    bad
}

/// Flat north-up sweeps every 0.5° of antenna azimuth, value `v`, heading from `heading(k)`.
fn north_up_stream(k0: usize, n: usize, v: u8, heading: impl Fn(usize) -> f32) -> Vec<Sweep> {
    (k0..k0 + n).map(|k| flat(k as f64 * 0.002, (k as f32 * 0.5) % 360.0, heading(k), 64, v)).collect()
}

fn north_up(size: u32) -> PpiConfig {
    let mut c = small_config(size, 64);
    c.orientation = Orientation::NorthUp;
    c
}

#[test]
fn heading_step_within_the_gap_limit_leaves_nothing_stale_after_a_rotation() {
    let mut ppi = Ppi::new_cpu(north_up(256)).unwrap();
    // 20° heading step at sweep 300: interpolated across (max gap 30°).
    let heading = |k: usize| if k >= 300 { 20.0 } else { 0.0 };
    ppi.push(&north_up_stream(0, 720, 200, heading));
    assert_eq!(ppi.counters().gaps_no_data, 0);
    // One more antenna rotation of new data: everything must be the new value.
    ppi.push(&north_up_stream(720, 721, 100, heading));
    let seam = (720.0f64 * 0.5 + 20.0).rem_euclid(360.0);
    let bad = stale_angles(&ppi, 100, seam, 0.6);
    assert!(bad.is_empty(), "{} stale pixels, e.g. at {:?}", bad.len(), &bad[..bad.len().min(5)]);
}

#[test]
fn heading_jump_wider_than_the_limit_is_no_data_never_stale() {
    let mut ppi = Ppi::new_cpu(north_up(256)).unwrap();
    let heading = |k: usize| if k >= 900 { 50.0 } else { 0.0 };
    ppi.push(&north_up_stream(0, 900, 200, heading));
    // At sweep 900 the display azimuth jumps from 89.5° to 140°: the 50° gap is no-data.
    ppi.push(&north_up_stream(900, 1, 200, heading));
    assert_eq!(ppi.counters().gaps_no_data, 1);
    let raster = ppi.raster().unwrap();
    let g = ppi.geometry();
    for theta in [95.0, 110.0, 135.0] {
        assert_eq!(value_at(&raster, &g, 500.0, theta), None, "θ = {theta} must be no-data, not last rotation's data");
    }
    assert_eq!(value_at(&raster, &g, 500.0, 80.0), Some(200));
    ppi.push(&north_up_stream(901, 720, 100, heading));
    let seam = (900.0f64 * 0.5 + 50.0).rem_euclid(360.0);
    let bad = stale_angles(&ppi, 100, seam, 0.6);
    assert!(bad.is_empty(), "{} stale or unwritten pixels after a rotation", bad.len());
}

#[test]
fn backward_heading_swing_neither_smears_nor_leaves_holes() {
    let mut ppi = Ppi::new_cpu(north_up(256)).unwrap();
    let heading = |k: usize| if k >= 500 { -25.0 } else { 0.0 };
    ppi.push(&north_up_stream(0, 500, 200, heading));
    // Sweep 500: antenna 250°, heading −25°: display 225°, back from 249.5°.
    let mut swing = north_up_stream(500, 1, 90, heading);
    ppi.push(&swing);
    assert_eq!(ppi.counters().backward_swings, 1);
    let raster = ppi.raster().unwrap();
    let g = ppi.geometry();
    // No smear: the arc swung back over keeps what was drawn there, not an interpolation.
    for theta in [230.0, 240.0, 249.0] {
        assert_eq!(value_at(&raster, &g, 500.0, theta), Some(200), "θ = {theta}");
    }
    assert_eq!(value_at(&raster, &g, 950.0, 225.0 - 0.01), Some(90));
    swing.clear();
    ppi.push(&north_up_stream(501, 720, 100, heading));
    let seam = (500.0f64 * 0.5 - 25.0).rem_euclid(360.0);
    let bad = stale_angles(&ppi, 100, seam, 0.6);
    assert!(bad.is_empty(), "{} stale or unwritten pixels after a rotation", bad.len());
}

#[test]
fn bad_sweeps_are_counted_and_skipped_and_good_ones_kept() {
    let mut ppi = Ppi::new_cpu(north_up(128)).unwrap();
    let mut sweeps = north_up_stream(0, 721, 120, |_| 0.0);
    let ring = sweeps[100].amplitude.len();
    sweeps[100].amplitude.resize(ring + 1, 0); // more samples than the ring holds
    sweeps[150].amplitude.truncate(10); // fewer: drawn at its own scale
    sweeps[200].azimuth_deg = f32::NAN;
    sweeps[300].time_s = -1.0; // time going backwards
    sweeps[400].range_m = 0.0;
    let mut no_heading = flat(0.0, 10.0, 0.0, 64, 1);
    no_heading.heading_deg = None;
    let mut fresh = Ppi::new_cpu(north_up(128)).unwrap();
    fresh.push(&[no_heading]);
    assert_eq!(fresh.counters().no_heading, 1);

    ppi.push(&sweeps);
    let c = ppi.counters();
    assert_eq!((c.wrong_samples, c.bad_values, c.time_backwards), (1, 2, 1));
    assert_eq!(c.accepted, 721 - 4);
    assert!(c.summary().contains("4 skipped"));
    // The good sweeps around them drew the whole circle.
    assert!(stale_angles(&ppi, 120, 0.0, 0.0).is_empty());
}

#[test]
fn angles_round_trip_in_fixed_point() {
    for deg in [0.0, 0.1, 90.0, 180.0, 359.99, -0.1, 720.5] {
        let back = fixed_to_deg(deg_to_fixed(deg));
        let want = deg.rem_euclid(360.0);
        assert!((back - want).abs() < 1e-6, "{deg} → {back}");
    }
}

/// A rotation of sweeps, all `background` but for a patch of `level` at 500–560 m on the
/// sweeps within 5° of `azimuth`.
fn rotation_with_patch(t0: f64, azimuth: f32, range_m: f64, level: u8) -> Vec<Sweep> {
    let mut sweeps = rotation(t0, 1.0, 0.0, 10, 100);
    for s in &mut sweeps {
        if ((s.azimuth_deg - azimuth + 540.0) % 360.0 - 180.0).abs() <= 5.0 {
            let cell = s.range_m as f64 / s.amplitude.len() as f64;
            for k in (range_m / cell) as usize..((range_m + 60.0) / cell) as usize {
                s.amplitude[k] = level;
            }
        }
    }
    sweeps
}

#[test]
fn a_moving_echo_leaves_a_fading_trail_and_a_still_one_none() {
    let mut config = small_config(200, 100);
    config.trail_persistence = 0.75;
    let mut ppi = Ppi::new_cpu(config).unwrap();
    let g = ppi.geometry();
    let word = |ppi: &Ppi, range: f64| {
        let (x, y) = g.echo_position(range, 90.0);
        ppi.raster().unwrap()[(y as u32 * g.size + x as u32) as usize]
    };
    // Rotation 1: an echo of 200 at 500 m on 90°; rotation 2: it has moved out to 700 m.
    ppi.push(&rotation_with_patch(0.0, 90.0, 500.0, 200));
    ppi.push(&rotation_with_patch(1.0, 90.0, 700.0, 200));
    let old = word(&ppi, 530.0);
    assert_eq!((old & 0xFF, old >> 16), (10, 200 * 192 / 256), "the old place keeps 3/4 of the echo as trail");
    assert_eq!(word(&ppi, 730.0) >> 16, 0, "the echo itself has no trail");
    // Rotation 3: the trail fades again; the echo that stayed put at 700 m leaves none.
    ppi.push(&rotation_with_patch(2.0, 90.0, 700.0, 200));
    assert_eq!(word(&ppi, 530.0) >> 16, (200 * 192 / 256) * 192 / 256);
    assert_eq!(word(&ppi, 730.0) >> 16, 0);
    // The trail shows in the trail colours; with trails off the old place is background.
    let (x, y) = g.echo_position(530.0, 90.0);
    let palette = radar_ppi::palette::palette(radar_ppi::PaletteKind::Gray);
    let trail = (200 * 192 / 256) * 192 / 256;
    let shown = ppi.image().unwrap().get_pixel(x as u32, y as u32).0;
    assert_eq!(shown, palette[radar_ppi::palette::TRAILS + trail].to_le_bytes());
    ppi.set_trails(0.0).unwrap();
    ppi.push(&rotation_with_patch(3.0, 90.0, 700.0, 200));
    assert_eq!(word(&ppi, 530.0), RASTER_VALID | 10);
    assert!(ppi.set_trails(1.0).is_err(), "a trail that never fades is refused");
}

#[test]
fn gain_hides_weak_echoes_and_keeps_strong_ones_without_redrawing() {
    let mut ppi = Ppi::new_cpu(small_config(128, 100)).unwrap();
    ppi.push(&rotation_with_patch(0.0, 90.0, 500.0, 200));
    let g = ppi.geometry();
    let pixel = |ppi: &Ppi, range: f64| {
        let (x, y) = g.echo_position(range, 90.0);
        ppi.image().unwrap().get_pixel(x as u32, y as u32).0
    };
    assert_eq!(pixel(&ppi, 300.0), [10, 10, 10, 255], "background noise of 10 shows at gain 0");
    ppi.set_gain(50);
    assert_eq!(pixel(&ppi, 300.0), [0, 0, 0, 255], "below the gain: the screen's background");
    assert_eq!(pixel(&ppi, 530.0), [200, 200, 200, 255], "the echo stays");
    ppi.set_gain(0);
    assert_eq!(pixel(&ppi, 300.0), [10, 10, 10, 255], "the raster kept the weak echo");
}

/// Along-azimuth despeckle finds each sweep's neighbours across the ring's end too, where the
/// GPU reads slots 0 and 1 through their copies after the ring's last slot: a strong cell
/// alone in range is kept exactly where the previous or the next sweep has it strong, on both
/// backends, sweep by sweep round a small ring (nine slots, 40 sweeps).
#[test]
fn along_azimuth_neighbours_are_found_across_the_ring_end() {
    let n = 32;
    let mut config = small_config(2 * n as u32, n as u32);
    config.despeckle.enabled = true;
    config.despeckle.along_azimuth = true;
    config.max_batch = 5;
    let cap = radar_ppi::plan::Planner::ring_capacity(&config) as usize;
    let mut displays = vec![Ppi::new_cpu(config.clone()).unwrap()];
    if let Some(ctx) = common::gpu() {
        displays.push(Ppi::new_gpu(config.clone(), &ctx).unwrap());
    }
    // Strong at cell 10 in the sweeps in slots 0 and 8 (each kept by the other, across the
    // ring's end), 3 and 4 (kept), and 6 (alone: removed).
    let strong = |i: usize| [0, 3, 4, 6, cap - 1].contains(&(i % cap));
    let sweep = |i: usize| {
        let mut s = flat(i as f64 * 0.01, i as f32 * 0.5, 0.0, n, 0);
        s.amplitude[10] = if strong(i) { 200 } else { 0 };
        s
    };
    for ppi in &mut displays {
        for j in 0..40 {
            ppi.push(&[sweep(j)]);
            // Sweep j − 1 has its successor now: it is despeckled, in its slot.
            let Some(i) = j.checked_sub(1) else { continue };
            let kept = strong(i) && ((i > 0 && strong(i - 1)) || strong(j));
            let got = ppi.despeckled().unwrap()[(i % cap) * n + 10];
            assert_eq!(got, if kept { 200 } else { 0 }, "sweep {i} in slot {} ({})", i % cap, ppi.backend_name());
        }
    }
}
