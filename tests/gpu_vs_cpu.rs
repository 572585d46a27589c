//! Each GPU stage on the adapter (lavapipe in CI) against the CPU reference, and the golden
//! images (made by the CPU reference) against both.
//!
//! Tolerance: none. Angles are fixed point and interpolation is integer, and the only float
//! operations (pixel radius × scale, ±0.5, ceil) are single correctly rounded IEEE operations
//! on both sides, so the budget (±1 LSB on ≥ 99.9 % of pixels) is met by exact
//! equality, which is what is asserted.

mod common;

use common::{check_gpu_against_snapshot, check_snapshot, gpu, repo};
use radar_ppi::gpu::GpuContext;
use radar_ppi::{Interpolation, Motion, Orientation, PaletteKind, Ppi, PpiConfig, Scenario, Simulator};

/// Uneven batch sizes on purpose: batching must not change the picture.
const PUSHES: [u64; 3] = [97, 256, 13];

/// Renders `rotations` of a scenario on a fresh display, the circle closed by one more sweep,
/// pushed `pushes[0]`, `pushes[1]`, … sweeps at a time, round and round.
fn render(mut ppi: Ppi, scenario: &Scenario, rotations: u64, pushes: &[u64]) -> Ppi {
    let mut sim = Simulator::new(scenario.clone());
    let n = rotations * sim.sweeps_per_rotation() + 1;
    let mut left = n;
    let mut k = 0;
    while left > 0 {
        let take = left.min(pushes[k % pushes.len()]);
        ppi.push(&sim.take(take));
        left -= take;
        k += 1;
    }
    ppi.flush();
    ppi
}

fn scenario(name: &str) -> Scenario {
    Scenario::load(&repo(&format!("assets/scenarios/{name}.toml"))).unwrap()
}

fn config(s: &Scenario, size: u32) -> PpiConfig {
    PpiConfig::new(size, s.radar.range_m as f32, s.radar.samples)
}

/// Renders on both backends and asserts every stage's output is identical.
fn compare(ctx: &GpuContext, s: &Scenario, config: PpiConfig, rotations: u64) -> (Ppi, Ppi) {
    compare_pushed(ctx, s, config, rotations, &PUSHES)
}

fn compare_pushed(ctx: &GpuContext, s: &Scenario, config: PpiConfig, rotations: u64, pushes: &[u64]) -> (Ppi, Ppi) {
    let cpu = render(Ppi::new_cpu(config.clone()).unwrap(), s, rotations, pushes);
    let gpu = render(Ppi::new_gpu(config, ctx).unwrap(), s, rotations, pushes);
    assert_eq!(gpu.counters(), cpu.counters());
    let (dg, dc) = (gpu.despeckled().unwrap(), cpu.despeckled().unwrap());
    assert_eq!(dg.len(), dc.len());
    let bad = dg.iter().zip(&dc).filter(|(a, b)| a != b).count();
    assert_eq!(bad, 0, "despeckle: {bad} ring samples differ");
    let (rg, rc) = (gpu.raster().unwrap(), cpu.raster().unwrap());
    let bad = rg.iter().zip(&rc).filter(|(a, b)| a != b).count();
    assert_eq!(bad, 0, "scan_convert: {bad} of {} raster words differ", rc.len());
    let (ig, ic) = (gpu.image().unwrap(), cpu.image().unwrap());
    let bad = ig.pixels().zip(ic.pixels()).filter(|(a, b)| a != b).count();
    assert_eq!(bad, 0, "colorize: {bad} pixels differ");
    (cpu, gpu)
}

#[test]
fn stages_agree_north_up_linear_day() {
    let Some(ctx) = gpu() else { return };
    let s = scenario("harbour");
    let mut c = config(&s, 256);
    c.palette = PaletteKind::Day;
    compare(&ctx, &s, c, 1);
}

#[test]
fn stages_agree_head_up_hold_and_average_night() {
    let Some(ctx) = gpu() else { return };
    let s = scenario("harbour");
    for interp in [Interpolation::Hold, Interpolation::Average] {
        let mut c = config(&s, 200);
        c.orientation = Orientation::HeadUp;
        c.interpolation = interp;
        c.palette = PaletteKind::Night;
        compare(&ctx, &s, c, 1);
    }
}

#[test]
fn stages_agree_along_azimuth_despeckle_and_heading_jumps() {
    let Some(ctx) = gpu() else { return };
    let s = scenario("heading_jump");
    let mut c = config(&s, 192);
    c.despeckle.along_azimuth = true;
    c.despeckle.n1 = 2;
    c.despeckle.n2 = 3;
    c.max_gap_deg = 10.0;
    let (cpu, _) = compare(&ctx, &s, c, 2);
    assert!(cpu.counters().gaps_no_data >= 1 && cpu.counters().backward_swings >= 1, "{}", cpu.counters().summary());
}

/// A GPU group reads its sectors' sweeps through two 64 KiB windows of the despeckled ring, every
/// other slot from its first and every other from the next, 512 slots at 256 px: batches of 700
/// sweeps in a ring of 1 796 slots cut groups there (at even and odd slots) and where the ring
/// wraps. The CPU twin's groups are never cut, so a window bound a slot off shows. A group cut
/// by its windows borrows the last sectors of the one before and takes over the tiles on their
/// edge; with trails on, a pixel drawn by both would fade its trail twice.
#[test]
fn stages_agree_where_groups_are_cut_at_the_despeckled_windows() {
    let Some(ctx) = gpu() else { return };
    let s = scenario("harbour");
    for trails in [0.0, 0.8] {
        let mut c = config(&s, 256);
        c.max_batch = 1024;
        c.despeckle.along_azimuth = true;
        c.trail_persistence = trails;
        compare_pushed(&ctx, &s, c, 3, &[700]);
    }
}

/// The despeckle window and mode are the shader's pipeline constants: displays of different
/// windows on one device each get their own pipeline, and each agrees with the CPU reference
/// (one built with another display's constants would not).
#[test]
fn each_despeckle_window_gets_its_own_pipeline_and_agrees() {
    let Some(ctx) = gpu() else { return };
    let s = scenario("harbour");
    let windows = [(0, 4, false, true), (3, 0, true, true), (16, 16, false, true), (1, 1, false, false)];
    for (n1, n2, along_azimuth, enabled) in windows {
        // At one sample a ring or more, and magnified (a sample spanning several rings).
        for range in [s.radar.range_m as f32, s.radar.range_m as f32 / 4.0] {
            let mut c = config(&s, 128);
            c.display_range_m = range;
            c.despeckle.n1 = n1;
            c.despeckle.n2 = n2;
            c.despeckle.along_azimuth = along_azimuth;
            c.despeckle.enabled = enabled;
            compare(&ctx, &s, c, 1);
        }
    }
    // Despeckle five times a window (its loop over a ring's samples unrolled to 1, 2, 4 and 8,
    // and the loop); scan_convert with trails and without, colorize and motion once.
    assert_eq!(ctx.pipelines_built(), 5 * windows.len() + 4);
}

#[test]
fn stages_agree_when_the_display_range_is_shorter_and_longer_than_the_radar() {
    let Some(ctx) = gpu() else { return };
    let s = scenario("harbour");
    for range in [1200.0, 4500.0] {
        let mut c = config(&s, 160);
        c.display_range_m = range;
        compare(&ctx, &s, c, 1);
    }
}

/// The GPU's despeckle unrolls its loop over a ring's samples to 1, 2, 4 or 8 (the fewest
/// enough for the batch), or keeps the loop past 8: at scales that take each of them —
/// harbour's 1024 samples over 3000 m on 128 rings, so a display range of 375 m is one sample
/// a ring — the GPU agrees with the CPU's loop. A count too small for a scale (one sample
/// read where a ring takes three) would drop the strongest of them.
#[test]
fn despeckle_agrees_at_every_unrolled_count_and_the_loop() {
    let Some(ctx) = gpu() else { return };
    let s = scenario("harbour");
    // Samples a ring, and the count that takes them: 1 (1); 0.5, magnified (2 read: 2); 2.5
    // (3: 4); 5 (5 or 6, as f32 rounds the scale: 8); 12 (12 or 13: the loop).
    for scale in [1.0, 0.5, 2.5, 5.0, 12.0] {
        let mut c = config(&s, 256);
        c.display_range_m = scale * 375.0;
        compare(&ctx, &s, c, 1);
    }
}

#[test]
fn palette_switch_recolours_the_same_on_both() {
    let Some(ctx) = gpu() else { return };
    let s = scenario("harbour");
    let (mut cpu, mut gpu) = compare(&ctx, &s, config(&s, 128), 1);
    cpu.set_palette(PaletteKind::Night);
    gpu.set_palette(PaletteKind::Night);
    assert_eq!(gpu.image().unwrap(), cpu.image().unwrap());
    cpu.set_gain(40);
    gpu.set_gain(40);
    assert_eq!(gpu.image().unwrap(), cpu.image().unwrap(), "gain recolours the same on both");
    cpu.set_gain(0);
    gpu.set_gain(0);
    let fresh = {
        let mut c = config(&s, 128);
        c.palette = PaletteKind::Night;
        render(Ppi::new_cpu(c).unwrap(), &s, 1, &PUSHES)
    };
    assert_eq!(cpu.image().unwrap(), fresh.image().unwrap(), "recolouring equals rendering in that palette");
}

/// The golden images: CPU reference, and the GPU must produce the same bytes.
fn golden(name: &str, s: &Scenario, config: PpiConfig, rotations: u64) {
    let cpu = render(Ppi::new_cpu(config.clone()).unwrap(), s, rotations, &PUSHES);
    check_snapshot(name, &cpu.image().unwrap());
    if let Some(ctx) = gpu() {
        let gpu = render(Ppi::new_gpu(config, &ctx).unwrap(), s, rotations, &PUSHES);
        check_gpu_against_snapshot(name, &gpu.image().unwrap());
    }
}

#[test]
fn golden_north_up() {
    let s = scenario("harbour");
    let mut c = config(&s, 160);
    c.palette = PaletteKind::Day;
    golden("north_up", &s, c, 1);
}

#[test]
fn golden_head_up() {
    let s = scenario("harbour");
    let mut c = config(&s, 160);
    c.orientation = Orientation::HeadUp;
    c.palette = PaletteKind::Day;
    golden("head_up", &s, c, 1);
}

#[test]
fn golden_heading_jump() {
    let s = scenario("heading_jump");
    golden("heading_jump", &s, config(&s, 160), 1);
}

#[test]
fn golden_magnified() {
    // 128 samples over 3000 m drawn on 1200 m of 160 px: each sample spans 3.1 px, so range is
    // interpolated (bilinear in polar with the azimuth interpolation), not stepped.
    let mut s = scenario("harbour");
    s.radar.samples = 128;
    let mut c = config(&s, 320);
    c.display_range_m = 1200.0;
    c.palette = PaletteKind::Day;
    golden("magnified", &s, c, 1);
}

#[test]
fn golden_linear_vs_hold() {
    // A slow radar (150 spokes a rotation, 2.4° apart, N = 4 divisions on this raster): linear
    // shades between real sweeps, hold shows the conventional steps of seed 002's Table 1.
    let mut s = scenario("harbour");
    s.radar.prf_hz = 60.0;
    let mut images = Vec::new();
    for (name, interp) in [("linear", Interpolation::Linear), ("hold", Interpolation::Hold)] {
        let mut c = config(&s, 160);
        c.interpolation = interp;
        golden(name, &s, c.clone(), 1);
        images.push(render(Ppi::new_cpu(c).unwrap(), &s, 1, &PUSHES).image().unwrap());
    }
    let differing = images[0].pixels().zip(images[1].pixels()).filter(|(a, b)| a != b).count();
    assert!(differing > 1000, "linear and hold differ in only {differing} pixels");
}

#[test]
fn stages_agree_with_trails_on_a_moving_scene() {
    let Some(ctx) = gpu() else { return };
    let s = scenario("harbour");
    let mut c = config(&s, 192);
    c.trail_persistence = 0.8;
    c.palette = PaletteKind::Day;
    let (cpu, _) = compare(&ctx, &s, c, 3);
    let trails = cpu.raster().unwrap().iter().filter(|w| *w >> 16 != 0).count();
    assert!(trails > 20, "the harbour's moving vessels leave trails ({trails} pixels)");
}

#[test]
fn trails_switched_on_and_off_while_drawing_agree() {
    // The GPU draws with one scan_convert pipeline without trails and one with them, each
    // built for the display's interpolation and motion, and set_trails picks between them:
    // each switch must take effect from the next sweep drawn, in every motion (true trails
    // keep the ground memory with trails off too, so switching them on finds it).
    let Some(ctx) = gpu() else { return };
    let s = scenario("harbour");
    let cases = [
        (Motion::Relative, Interpolation::Linear),
        (Motion::TrueTrails, Interpolation::Linear),
        (Motion::TrueTrails, Interpolation::Hold),
        (Motion::True, Interpolation::Average),
    ];
    for (motion, interp) in cases {
        let mut config = config(&s, 160);
        config.motion = motion;
        config.interpolation = interp;
        let mut displays = [Ppi::new_cpu(config.clone()).unwrap(), Ppi::new_gpu(config, &ctx).unwrap()];
        let mut sims = [Simulator::new(s.clone()), Simulator::new(s.clone())];
        let per = sims[0].sweeps_per_rotation();
        let mut k = 0;
        for (persistence, rotations) in [(0.0, 1.0), (0.8, 2.0), (0.0, 0.3), (0.5, 0.5)] {
            for (ppi, sim) in displays.iter_mut().zip(&mut sims) {
                ppi.set_trails(persistence).unwrap();
                // Own ship moves between batches (true motion and true trails follow it).
                for step in 0..4 {
                    let m = k + step;
                    ppi.set_motion([m / 3, -m / 2], [m, -2 * m]);
                    ppi.push(&sim.take((per as f64 * rotations / 4.0) as u64));
                }
                ppi.flush();
            }
            k += 4;
            let [cpu, gpu] = &displays;
            let raster = cpu.raster().unwrap();
            let case = format!("{motion:?} {interp:?}, trails {persistence}");
            assert_eq!(gpu.raster().unwrap(), raster, "{case}: raster");
            assert_eq!(gpu.image().unwrap(), cpu.image().unwrap(), "{case}: picture");
            if persistence == 0.8 {
                let trails = raster.iter().filter(|w| *w >> 16 != 0).count();
                assert!(trails > 20, "{case}: the moving vessels leave trails once they are on ({trails} pixels)");
            }
        }
    }
}

#[test]
fn a_display_built_again_reuses_the_devices_pipelines_and_redraws_its_history() {
    let Some(ctx) = common::gpu() else { return };
    use radar_ppi::cli::{ScenarioRun, scenario_input};
    use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig};
    let scenario = Scenario::load(&common::repo("assets/scenarios/harbour.toml")).unwrap();
    let input = scenario_input(scenario, ScenarioRun { rotations: Some(1), iq: false });
    let setup = DisplaySetup::new(256, DisplayBackend::Gpu(Box::new(ctx.clone())));
    let mut engine = Engine::new(EngineConfig::default()).with_display(setup);
    for event in input {
        engine.push(event).unwrap();
    }
    engine.finish().unwrap();
    let built = ctx.pipelines_built();
    assert_eq!(built, 9, "despeckle's five, scan_convert with trails and without, colorize, motion");
    // Half the range, another size, head-up: a new display on the same pipelines, with the
    // rotation it keeps drawn again at once.
    let mut config = engine.display().unwrap().config().clone();
    config.display_range_m /= 2.0;
    config.size = 384;
    config.orientation = Orientation::HeadUp;
    engine.reconfigure_display(config.clone(), 0.0).unwrap();
    assert_eq!(ctx.pipelines_built(), built, "no shader compiled again");
    let gpu = engine.image().unwrap().unwrap();
    assert_eq!(gpu.dimensions(), (384, 384));
    let drawn = gpu.pixels().filter(|p| p.0[3] == 255).count() as f64;
    assert!(drawn > 0.7 * std::f64::consts::PI / 4.0 * 384.0 * 384.0, "{drawn} pixels redrawn");
    // The texture may be sampled through an sRGB view.
    let texture = engine.display().unwrap().texture().unwrap();
    let scope = ctx.device.push_error_scope(radar_ppi::wgpu::ErrorFilter::Validation);
    let _ = texture.create_view(&radar_ppi::wgpu::TextureViewDescriptor {
        format: Some(radar_ppi::wgpu::TextureFormat::Rgba8UnormSrgb),
        usage: Some(radar_ppi::wgpu::TextureUsages::TEXTURE_BINDING),
        ..Default::default()
    });
    assert!(pollster::block_on(scope.pop()).is_none(), "an sRGB view for sampling");
    radar_ppi::gpu::context::wait(&ctx.device).unwrap();
}

#[test]
fn recorded_into_the_callers_encoder_the_picture_is_the_same() {
    let Some(ctx) = gpu() else { return };
    let scenario = Scenario::load(&repo("assets/scenarios/harbour.toml")).unwrap();
    let mut sim = Simulator::new(scenario.clone());
    let sweeps = sim.take(sim.sweeps_per_rotation() + 1);
    let config = PpiConfig::new(256, scenario.radar.range_m as f32, scenario.radar.samples);
    let mut submitted = Ppi::new_gpu(config.clone(), &ctx).unwrap();
    submitted.push(&sweeps);
    let mut encoded = Ppi::new_gpu(config, &ctx).unwrap();
    // A caller's frames: 300 sweeps recorded into each, the caller submitting it.
    for part in sweeps.chunks(300) {
        let mut encoder = ctx.device.create_command_encoder(&Default::default());
        encoded.push_encoded(&mut encoder, part).unwrap();
        ctx.queue.submit([encoder.finish()]);
    }
    assert!(encoded.image().unwrap() == submitted.image().unwrap());
    let mut cpu = Ppi::new_cpu(PpiConfig::new(64, 1000.0, 16)).unwrap();
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    assert!(cpu.push_encoded(&mut encoder, &sweeps[..1]).is_err(), "the CPU reference has no encoder to record into");
}

/// Sweeps too long for despeckle's uniform window of the raw ring (more than 21 760 samples)
/// are read from the storage buffer: the GPU still agrees with the CPU reference, along
/// azimuth too, round the ring's end.
#[test]
fn stages_agree_for_sweeps_too_long_for_the_raw_window() {
    let Some(ctx) = gpu() else { return };
    let samples = 30_000;
    // The display's 48 rings over the first 20 m: about 12 samples a ring.
    let mut c = PpiConfig::new(96, 20.0, samples as u32);
    c.despeckle.along_azimuth = true;
    c.max_batch = 16;
    let mut seed = 0x9E37_79B9u32;
    let sweeps: Vec<radar_ppi::Sweep> = (0..60)
        .map(|i| {
            let amplitude = (0..samples)
                .map(|_| {
                    seed ^= seed << 13;
                    seed ^= seed >> 17;
                    seed ^= seed << 5;
                    // Mostly weak, a strong sample in about one of sixteen.
                    if seed.is_multiple_of(16) { 200 } else { (seed % 24) as u8 }
                })
                .collect();
            let mut s = common::flat(i as f64 * 0.01, i as f32 * 2.0, 0.0, 0, 0);
            s.amplitude = amplitude;
            s
        })
        .collect();
    let [mut cpu, mut gpu] = [Ppi::new_cpu(c.clone()).unwrap(), Ppi::new_gpu(c, &ctx).unwrap()];
    for chunk in sweeps.chunks(7) {
        cpu.push(chunk);
        gpu.push(chunk);
    }
    cpu.flush();
    gpu.flush();
    assert_eq!(gpu.despeckled().unwrap(), cpu.despeckled().unwrap(), "despeckle");
    assert_eq!(gpu.raster().unwrap(), cpu.raster().unwrap(), "scan_convert");
}
