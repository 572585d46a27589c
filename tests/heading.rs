//! Heading failure as a watch officer meets it (MSC.192(79)): north-up falls back to head-up
//! with an alarm when the heading fails and returns when it is back; a magnetic heading is
//! made true with the variation, or drawn said to be magnetic, never passed off as true.

mod common;

use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig, HEADING_STALE_S, HeadingChange, North};
use radar_ppi::event::Event;
use radar_ppi::{Orientation, Sweep};

const SIZE: u32 = 128;
/// 360 sweeps a rotation, 0.01 s apart: a rotation is 3.6 s.
const STEP_S: f64 = 0.01;

/// Sweep k (antenna azimuth k°) with an echo at 500 m of 1000 m on the bow (antenna azimuth
/// 0°–3°), heading 90° when `heading`.
fn sweep(k: u64, heading: bool) -> Sweep {
    let azimuth = (k % 360) as f32;
    let mut s = common::flat(k as f64 * STEP_S, azimuth, 90.0, 256, 0);
    s.heading_deg = heading.then_some(90.0);
    if azimuth < 3.0 {
        s.amplitude[120..136].fill(255);
    }
    s
}

fn engine() -> Engine {
    let mut setup = DisplaySetup::new(SIZE, DisplayBackend::Cpu);
    setup.config.despeckle.enabled = false;
    Engine::new(EngineConfig::default()).with_display(setup)
}

/// Pushes sweeps `from..to`, the heading given while `heading(k)`; the changes reported.
fn run(e: &mut Engine, from: u64, to: u64, heading: impl Fn(u64) -> bool) -> Vec<HeadingChange> {
    (from..to).filter_map(|k| e.push(Event::Sweep(sweep(k, heading(k)))).unwrap().heading_change).collect()
}

/// Where the echo is drawn: "right" (true bearing 090°, north-up with heading 90°) or "up"
/// (on the bow, head-up), from the picture's pixels 32 px from the centre.
fn echo_at(e: &mut Engine) -> &'static str {
    let img = e.image().unwrap().unwrap();
    let c = SIZE / 2;
    let lit = |x: u32, y: u32| img.get_pixel(x, y).0[0] > 128;
    match (lit(c + 31, c), lit(c, c - 32)) {
        (true, false) => "right",
        (false, true) => "up",
        other => panic!("echo at neither or both: {other:?}"),
    }
}

#[test]
fn north_up_falls_back_to_head_up_while_the_heading_fails_and_returns_with_it() {
    let mut e = engine();
    let rot = 360;
    assert!(run(&mut e, 0, 2 * rot, |_| true).is_empty());
    assert_eq!(echo_at(&mut e), "right");
    // The compass stops at sweep 720 (t = 7.2 s): sweeps within HEADING_STALE_S keep its
    // last heading, then the display falls back, once.
    let lost = run(&mut e, 2 * rot, 5 * rot, |_| false);
    assert_eq!(lost.len(), 1, "{lost:?}");
    assert!(lost[0].lost && lost[0].drawn == Orientation::HeadUp);
    let after = lost[0].t_s - (2 * rot - 1) as f64 * STEP_S;
    assert!((HEADING_STALE_S..HEADING_STALE_S + 2.0 * STEP_S).contains(&after), "fell back {after} s after");
    assert!(e.heading_failed());
    assert_eq!(echo_at(&mut e), "up");
    assert_eq!(e.display().unwrap().counters().no_heading, 0, "no sweep was refused: none is missing");
    // The heading is back: north-up at once, the rotation kept redrawn.
    let back = run(&mut e, 5 * rot, 6 * rot + 1, |_| true);
    assert_eq!(back.len(), 1, "{back:?}");
    assert!(!back[0].lost && back[0].drawn == Orientation::NorthUp);
    assert!(back[0].to_string().contains("heading back: drawing north-up"));
    assert!(!e.heading_failed());
    assert_eq!(echo_at(&mut e), "right");
}

#[test]
fn a_stream_without_any_heading_is_drawn_head_up_from_its_first_sweep() {
    let mut e = engine();
    let changes = run(&mut e, 0, 361, |_| false);
    assert_eq!(changes.len(), 1);
    assert_eq!(changes[0].t_s, 0.0);
    assert_eq!(echo_at(&mut e), "up");
    // Fixed north-up (no fallback) refuses every sweep instead: nothing to draw.
    let mut setup = DisplaySetup::new(SIZE, DisplayBackend::Cpu);
    setup.auto_orientation = false;
    let mut fixed = Engine::new(EngineConfig::default()).with_display(setup);
    assert!(run(&mut fixed, 0, 361, |_| false).is_empty());
    fixed.flush_display().unwrap();
    let c = fixed.display().unwrap().counters();
    assert_eq!((c.accepted, c.no_heading), (0, 361));
}

#[test]
fn a_magnetic_heading_is_said_magnetic_until_the_variation_makes_it_true() {
    let mut e = engine();
    // Magnetic 100°, no variation known: drawn with it, and said to be magnetic.
    e.push(Event::MagneticHeading { t_s: 0.0, degrees: 100.0 }).unwrap();
    run(&mut e, 0, 10, |_| false);
    assert_eq!(e.ownship().north, Some(North::Magnetic));
    assert_eq!(e.ownship().heading_deg, Some(100.0));
    assert!(!e.heading_failed());
    // Variation 10° W (RMC): true heading 90°, the echo on the bow drawn at 090° true.
    e.push(Event::Variation { t_s: 0.1, degrees: -10.0 }).unwrap();
    let mut k = 10;
    while k < 2 * 360 {
        if k % 40 == 0 {
            e.push(Event::MagneticHeading { t_s: k as f64 * STEP_S, degrees: 100.0 }).unwrap();
        }
        e.push(Event::Sweep(sweep(k, false))).unwrap();
        k += 1;
    }
    assert_eq!(e.ownship().north, Some(North::True));
    assert_eq!(e.ownship().heading_deg, Some(90.0));
    assert_eq!(echo_at(&mut e), "right");
}
