//! Per-sweep geometry: sweeps of different sample counts and ranges in one stream are each
//! drawn at their own scale (a real radar changes range mid-stream), a sweep whose count or
//! range is absurd is skipped alone, and the display range follows the radar's unless fixed.

mod common;

use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig};
use radar_ppi::event::Event;
use radar_ppi::{Orientation, Sweep};

/// A sweep of `samples` over `range_m` with an echo (255) from `echo_m` to 40 m beyond it
/// (a few pixels deep at these scales, so a pixel's centre falls inside).
fn sweep(time_s: f64, azimuth_deg: f32, samples: usize, range_m: f32, echo_m: f32) -> Sweep {
    let mut s = common::flat(time_s, azimuth_deg, 0.0, samples, 0);
    s.range_m = range_m;
    for (n, v) in s.amplitude.iter_mut().enumerate() {
        let r = n as f32 * range_m / samples as f32;
        if (echo_m..echo_m + 40.0).contains(&r) {
            *v = 255;
        }
    }
    s
}

/// A rotation of 2048 sweeps: 1024 samples over 2000 m on the starboard half, 512 samples
/// over 4000 m on the port half, each with an echo at 1000 m.
fn two_geometries(rotation: u32) -> impl Iterator<Item = Sweep> {
    (0..2048u32).map(move |k| {
        let az = k as f32 * 360.0 / 2048.0;
        let t = (rotation * 2048 + k) as f64 * 0.001;
        if az < 180.0 { sweep(t, az, 1024, 2000.0, 1000.0) } else { sweep(t, az, 512, 4000.0, 1000.0) }
    })
}

fn engine(backend: DisplayBackend, range_m: Option<f32>) -> Engine {
    let mut setup = DisplaySetup::new(256, backend);
    setup.config.orientation = Orientation::HeadUp;
    setup.config.despeckle.enabled = false;
    if let Some(r) = range_m {
        setup.config.display_range_m = r;
        setup.range_from_input = false;
    }
    Engine::new(EngineConfig::default()).with_display(setup)
}

fn lit(image: &image::RgbaImage, x: u32, y: u32) -> bool {
    image.get_pixel(x, y).0[0] > 128
}

/// On a 2000 m display of 256 px an echo at 1000 m is 64 px from the centre: at bearing 90°
/// (drawn from 1024-sample sweeps) and at 270° (from 512-sample sweeps of twice the range)
/// alike — and the GPU draws the stream exactly as the CPU reference does.
#[test]
fn sweeps_of_two_sample_counts_and_ranges_are_each_drawn_at_their_own_scale() {
    let mut cpu = engine(DisplayBackend::Cpu, Some(2000.0));
    for s in two_geometries(0) {
        cpu.push(Event::Sweep(s)).unwrap();
    }
    cpu.finish().unwrap();
    let picture = cpu.image().unwrap().unwrap();
    assert_eq!(cpu.display().unwrap().counters().accepted, 2048, "{}", cpu.summary());
    // 64 px (pixel centres at 64.5 px = 1008 m) on both sides.
    assert!(lit(&picture, 128 + 64, 128) && lit(&picture, 128 - 65, 128), "echo at 1000 m on both sides");
    assert!(!lit(&picture, 128 + 70, 128) && !lit(&picture, 128 - 70, 128), "nothing beyond it");
    if let Some(ctx) = common::gpu() {
        let mut gpu = engine(DisplayBackend::Gpu(Box::new(ctx)), Some(2000.0));
        for s in two_geometries(0) {
            gpu.push(Event::Sweep(s)).unwrap();
        }
        gpu.finish().unwrap();
        assert!(gpu.image().unwrap().unwrap() == picture, "GPU differs from the CPU reference");
    }
}

/// A first sweep of one sample used to fix the ring at one sample (every later sweep skipped,
/// a blank picture); one with a range of 3·10³⁸ m fixed the scale (4 pixels drawn). Now the
/// ring grows for the longer sweeps and the absurd range is skipped alone: the picture is
/// the one the good sweeps make, and every good sweep is drawn.
#[test]
fn a_damaged_first_sweep_fixes_neither_the_sample_count_nor_the_range() {
    let good: Vec<Sweep> = two_geometries(0).filter(|s| s.amplitude.len() == 1024).collect();
    let reference = {
        let mut e = engine(DisplayBackend::Cpu, None);
        for s in &good {
            e.push(Event::Sweep(s.clone())).unwrap();
        }
        e.image().unwrap().unwrap()
    };
    let tiny = Sweep { amplitude: vec![0], ..good[0].clone() };
    let far = Sweep { range_m: 3e38, ..good[0].clone() };
    for (name, first) in [("one sample", tiny), ("range 3e38 m", far)] {
        let mut e = engine(DisplayBackend::Cpu, None);
        e.push(Event::Sweep(first)).unwrap();
        for s in &good {
            e.push(Event::Sweep(s.clone())).unwrap();
        }
        let picture = e.image().unwrap().unwrap();
        let c = e.display().unwrap().counters();
        assert!(c.accepted >= good.len() as u64, "{name}: {}", e.summary());
        assert_eq!(e.display().unwrap().config().display_range_m, 2000.0, "{name}");
        let differ = picture.pixels().zip(reference.pixels()).filter(|(a, b)| a != b).count();
        // At most the first sweep's own sector (one 360/2048° wedge) differs.
        assert!(differ * 1000 < picture.len() / 4, "{name}: {differ} pixels differ");
    }
}

/// A sweep with more samples than any display takes (65,537), or a range beyond 1,000 km,
/// is counted and skipped; the sweeps around it are drawn.
#[test]
fn an_absurd_sweep_mid_stream_is_skipped_alone() {
    let mut e = engine(DisplayBackend::Cpu, None);
    let sweeps: Vec<Sweep> = two_geometries(0).filter(|s| s.amplitude.len() == 1024).collect();
    for (k, s) in sweeps.iter().enumerate() {
        let s = match k {
            100 => Sweep { amplitude: vec![7; 65_537], ..s.clone() },
            200 => Sweep { range_m: 2.0e6, ..s.clone() },
            _ => s.clone(),
        };
        e.push(Event::Sweep(s)).unwrap();
    }
    e.finish().unwrap();
    let c = e.display().unwrap().counters();
    assert_eq!((c.wrong_samples, c.bad_values), (1, 1), "{}", e.summary());
    assert_eq!(c.accepted, sweeps.len() as u64 - 2);
    assert_eq!(e.display().unwrap().config().samples, 1024, "the ring did not grow for the absurd sweep");
}

/// The radar switches from 2000 m to 4000 m: at the next pass of the bow the display range
/// follows (the echo at 1000 m moves from 64 px to 32 px from the centre); with a range the
/// user fixed it stays.
#[test]
fn the_display_range_follows_the_radar_unless_the_user_fixed_it() {
    let rotation = |r: u32, range_m: f32| {
        (0..2048u32)
            .map(move |k| sweep((r * 2048 + k) as f64 * 0.001, k as f32 * 360.0 / 2048.0, 1024, range_m, 1000.0))
    };
    for (fixed, expected) in [(None, 4000.0), (Some(2000.0), 2000.0)] {
        let mut e = engine(DisplayBackend::Cpu, fixed);
        for s in rotation(0, 2000.0).chain(rotation(1, 4000.0)).chain(rotation(2, 4000.0).take(10)) {
            e.push(Event::Sweep(s)).unwrap();
        }
        e.finish().unwrap();
        assert_eq!(e.display().unwrap().config().display_range_m, expected, "fixed {fixed:?}");
        // The rebuilt display carries on counting: every sweep pushed, once.
        assert_eq!(e.display().unwrap().counters().received, 2 * 2048 + 10, "fixed {fixed:?}");
        let picture = e.image().unwrap().unwrap();
        let radius = (1000.0 / expected * 128.0) as u32;
        assert!(lit(&picture, 128 + radius, 128), "fixed {fixed:?}: echo at {radius} px");
    }
}
