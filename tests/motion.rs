//! True and relative trails, true and relative motion (MSC.192(79)), with own ship steaming
//! north: an echo fixed to the ground and one keeping station on own ship. Relative trails
//! show the fixed echo's apparent movement; true trails only the echo that moves over the
//! ground; true motion keeps the ground still and moves own ship. Both backends, exactly.

mod common;

use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig};
use radar_ppi::event::Event;
use radar_ppi::{Motion, Ppi, PpiConfig, Scenario, Simulator, Sweep};

/// Raster words (`Ppi::raster`): bit 8 = data, bits 0–7 the level, bits 16–23 the trail.
const RASTER_VALID: u32 = 0x100;
const TRAIL_SHIFT: u32 = 16;
const SIZE: u32 = 256;
const RANGE_M: f32 = 1000.0;
const SAMPLES: usize = 512;
/// 360 sweeps a rotation, 0.01 s apart: 3.6 s a rotation.
const STEP_S: f64 = 0.01;
/// Own ship: 5 m/s due north.
const SPEED: f64 = 5.0;
const ROTATIONS: u64 = 16;

/// Sweep k: the fixed echo starts 300 m east of own ship; the station-keeper is 300 m west,
/// moving with own ship. North-up, heading 000°.
fn sweep(k: u64) -> Sweep {
    let t = k as f64 * STEP_S;
    let azimuth = (k % 360) as f64;
    let mut s = common::flat(t, azimuth as f32, 0.0, SAMPLES, 0);
    s.range_m = RANGE_M;
    for (east, north) in [(300.0, -SPEED * t), (-300.0, 0.0)] {
        let range = f64::hypot(east, north);
        let bearing = f64::atan2(east, north).to_degrees().rem_euclid(360.0);
        let off = ((azimuth - bearing + 540.0) % 360.0 - 180.0).abs();
        if off <= 1.5 {
            let n = (range / RANGE_M as f64 * SAMPLES as f64) as usize;
            s.amplitude[n - 4..n + 4].fill(255);
        }
    }
    s
}

fn engine(motion: Motion, backend: DisplayBackend) -> Engine {
    let mut setup = DisplaySetup::new(SIZE, backend);
    setup.config.despeckle.enabled = false;
    setup.config.trail_persistence = 0.9;
    setup.config.motion = motion;
    setup.config.display_range_m = RANGE_M;
    setup.range_from_input = false;
    let mut e = Engine::new(EngineConfig::default()).with_display(setup);
    e.push(Event::Velocity { t_s: 0.0, speed_mps: SPEED, course_deg: 0.0 }).unwrap();
    for k in 0..=ROTATIONS * 360 {
        e.push(Event::Sweep(sweep(k))).unwrap();
    }
    e.finish().unwrap();
    e
}

/// Pixels within `half` px of (x, y) whose trail shows (stronger than their echo).
fn trail_pixels(raster: &[u32], x: i32, y: i32, half: i32) -> usize {
    let mut n = 0;
    for yy in y - half..=y + half {
        for xx in x - half..=x + half {
            let w = raster[(yy * SIZE as i32 + xx) as usize];
            let (level, trail) = (w & 0xFF, (w >> TRAIL_SHIFT) & 0xFF);
            n += (w & RASTER_VALID != 0 && trail > level && trail > 16) as usize;
        }
    }
    n
}

const MPP: f64 = RANGE_M as f64 / (SIZE as f64 / 2.0);

/// Own ship moved 5 m/s × 57.6 s = 288 m north (37 px): the fixed echo's apparent path runs
/// 37 px down the picture from 300 m east of the centre.
fn travel_px() -> i32 {
    (SPEED * ROTATIONS as f64 * 360.0 * STEP_S / MPP).round() as i32
}

#[test]
fn relative_trails_follow_the_fixed_echo_and_true_trails_only_the_moving_one() {
    let c = SIZE as i32 / 2;
    let east = (300.0 / MPP).round() as i32;
    let half_way = travel_px() / 2;
    // Where each echo's trail would lie: the fixed echo's path (relative), and for the
    // station-keeper, north of it by its own recent travel over the ground… which a
    // north-up relative picture does not show: it stays put there.
    let relative = engine(Motion::Relative, DisplayBackend::Cpu).display().unwrap().raster().unwrap();
    let fixed_rel = trail_pixels(&relative, c + east, c + half_way, 6);
    let keeper_rel = trail_pixels(&relative, c - east, c, 6);
    assert!(fixed_rel > 15, "relative trails: the fixed echo's apparent path shows ({fixed_rel} px)");
    assert!(keeper_rel < 5, "relative trails: the station-keeper leaves none ({keeper_rel} px)");

    let true_trails = engine(Motion::TrueTrails, DisplayBackend::Cpu).display().unwrap().raster().unwrap();
    let fixed_true = trail_pixels(&true_trails, c + east, c + half_way, 6);
    // Over the ground the station-keeper moved north with own ship: on the picture its true
    // trail lies south of it (where the ground it passed now is).
    let keeper_true = trail_pixels(&true_trails, c - east, c + 12, 6);
    assert!(fixed_true < 5, "true trails: a fixed echo leaves none ({fixed_true} px)");
    assert!(keeper_true > 15, "true trails: the station-keeper's track over the ground shows ({keeper_true} px)");
}

#[test]
fn true_motion_keeps_the_ground_still_and_moves_own_ship() {
    let e = engine(Motion::True, DisplayBackend::Cpu);
    let ppi = e.display().unwrap();
    // 288 m north at 7.8 m a pixel: own ship drawn 37 px above the centre.
    let [ox, oy] = ppi.origin_px();
    assert_eq!(ox, 0);
    assert!((oy + travel_px()).abs() <= 1, "origin {oy} px, travel {} px", travel_px());
    // The fixed echo stays where it began: 300 m east of the centre.
    let raster = ppi.raster().unwrap();
    let c = SIZE as i32 / 2;
    let east = (300.0 / MPP).round() as i32;
    let lit = |x: i32, y: i32| raster[(y * SIZE as i32 + x) as usize] & 0xFF > 128;
    // Within 2 px (the echo is 3° and 8 samples wide, its centre rounded to pixels).
    let near = |x: i32, y: i32| (-2..=2).any(|dy| (-2..=2).any(|dx| lit(x + dx, y + dy)));
    assert!(near(c + east, c), "the fixed echo at its ground position");
    assert!(!near(c + east, c + travel_px()), "nor where relative motion would have drawn it");
    // The station-keeper moved with own ship: drawn beside own ship, its trail behind it.
    assert!(near(c - east, c + oy));
    assert!(trail_pixels(&raster, c - east, c + oy + 12, 6) > 15);
    // Pixels the radar no longer covers (south edge, behind own ship) are no-data.
    assert_eq!(raster[((SIZE - 2) * SIZE + SIZE / 2) as usize] & RASTER_VALID, 0);
}

#[test]
fn true_trails_and_true_motion_are_drawn_the_same_on_the_gpu() {
    let Some(ctx) = common::gpu() else { return };
    for motion in [Motion::TrueTrails, Motion::True] {
        let cpu = engine(motion, DisplayBackend::Cpu);
        let gpu = engine(motion, DisplayBackend::Gpu(Box::new(ctx.clone())));
        let (c, g) = (cpu.display().unwrap(), gpu.display().unwrap());
        assert_eq!(g.raster().unwrap(), c.raster().unwrap(), "{motion:?}: raster");
        assert_eq!(g.image().unwrap(), c.image().unwrap(), "{motion:?}: picture");
    }
    // And a scenario pushed straight into a display, own ship moved between batches.
    let s = Scenario::load(&common::repo("assets/scenarios/harbour.toml")).unwrap();
    for motion in [Motion::TrueTrails, Motion::True] {
        let mut config = PpiConfig::new(160, s.radar.range_m as f32, s.radar.samples);
        config.trail_persistence = 0.8;
        config.motion = motion;
        let mut displays = [Ppi::new_cpu(config.clone()).unwrap(), Ppi::new_gpu(config, &ctx).unwrap()];
        for ppi in &mut displays {
            let mut sim = Simulator::new(s.clone());
            for k in 0..40i32 {
                ppi.set_motion([k / 3, -k / 2], [k, -2 * k]);
                ppi.push(&sim.take(97));
            }
            ppi.flush();
        }
        let [c, g] = &displays;
        assert_eq!(g.raster().unwrap(), c.raster().unwrap(), "{motion:?}: raster");
        assert_eq!(g.image().unwrap(), c.image().unwrap(), "{motion:?}: picture");
    }
}
