//! Real Navico captures from ../shared/data/navico (recorded by radar_pi and mayara): what a
//! user would check of each, a golden image of one rotation, and bad input.

mod common;

use radar_ppi::engine::RotationTracker;
use radar_ppi::ingest::capture;
use radar_ppi::ingest::decoder::IngestStats;
use radar_ppi::ingest::event::Event;
use radar_ppi::ingest::input::Input;
use radar_ppi::ingest::navico::decode_frame;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::sim::rng::Rng;
use radar_ppi::sweep::Motion;
use radar_ppi::{Orientation, Ppi, PpiConfig, Sweep};
use std::path::PathBuf;

fn capture_path(name: &str) -> PathBuf {
    let p = common::repo(&format!("../shared/data/navico/{name}"));
    assert!(p.exists(), "the Navico capture is needed at {}", p.display());
    p
}

/// A capture's events as every command reads them, what was skipped, and its sweeps.
struct Capture {
    events: Vec<Event>,
    stats: IngestStats,
}

fn capture(name: &str) -> (Capture, Vec<Sweep>) {
    let mut input = Input::open(&capture_path(name), &AttitudeSigns::default()).unwrap();
    let events: Vec<Event> = input.by_ref().collect();
    let stats = input.stats();
    eprintln!("{}", stats.summary());
    let sweeps = events.iter().filter_map(|e| if let Event::Sweep(s) = e { Some(s.clone()) } else { None }).collect();
    (Capture { events, stats }, sweeps)
}

/// The sweeps with the heading the engine gives them: their own, or the last magnetic
/// reading's (the 4G's, drawn as given with no variation known).
fn with_heading(c: &Capture) -> Vec<Sweep> {
    let mut magnetic = None;
    c.events
        .iter()
        .filter_map(|e| match e {
            Event::MagneticHeading { degrees, .. } => {
                magnetic = Some(*degrees as f32);
                None
            }
            Event::Sweep(s) => Some(Sweep { heading_deg: s.heading_deg.or(magnetic), ..s.clone() }),
            _ => None,
        })
        .collect()
}

/// The engine's rotation tracker over the sweeps, and the indices of the passes of the bow.
fn rotations(sweeps: &[Sweep]) -> (RotationTracker, Vec<usize>) {
    let mut t = RotationTracker::new();
    let passes = sweeps.iter().enumerate().filter_map(|(k, s)| t.observe(s.azimuth_deg, s.time_s).map(|_| k)).collect();
    (t, passes)
}

#[test]
fn halo_capture_spokes_rotation_range_and_heading_match_its_nmea() {
    let (c, sweeps) = capture("halo_and_0183.pcap");
    let (tracker, _) = rotations(&sweeps);
    assert_eq!(tracker.sweeps_per_rotation(), Some(2048), "HALO angles step by 2 of 4096");
    // 6.4 s of capture holding 6528 spokes = 3.2 rotations: about 30 rpm.
    assert_eq!(sweeps.len(), 6528);
    let rpm = tracker.rotations_per_minute().unwrap();
    assert!((27.0..33.0).contains(&rpm), "{rpm} rpm");
    let range = sweeps[0].range_m;
    assert!(sweeps.iter().all(|s| s.range_m == range) && range > 50.0);
    // Heading from the spoke headers (true, as the HALO reports) against the capture's own
    // $..HDT sentences.
    let hdt: Vec<f64> = c
        .events
        .iter()
        .filter_map(|e| match e {
            Event::Heading { degrees, .. } => Some(*degrees),
            _ => None,
        })
        .collect();
    assert!(!hdt.is_empty(), "the capture carries HDT");
    assert_eq!(c.stats.nmea.bad_checksum + c.stats.nmea.malformed, 0);
    assert_eq!(c.stats.navico_magnetic, 0, "HALO reports true heading");
    let spoke_heading: Vec<f64> = sweeps.iter().filter_map(|s| s.heading_deg).map(f64::from).collect();
    assert_eq!(spoke_heading.len(), sweeps.len());
    let mean_spoke = spoke_heading.iter().sum::<f64>() / spoke_heading.len() as f64;
    let mean_hdt = hdt.iter().sum::<f64>() / hdt.len() as f64;
    assert!((mean_spoke - mean_hdt).abs() <= 0.1, "spokes {mean_spoke:.3}°, HDT {mean_hdt:.3}°");
}

#[test]
fn navico_4g_capture_turns_at_24_rpm_for_21_rotations() {
    let (c, sweeps) = capture("4g-heading.pcap.gz");
    let (tracker, passes) = rotations(&sweeps);
    assert_eq!(tracker.sweeps_per_rotation(), Some(2048));
    let rpm = tracker.rotations_per_minute().unwrap();
    assert!((22.0..26.0).contains(&rpm), "{rpm} rpm");
    // The 52.7 s capture at ~24 rpm holds about 21 rotations; its spokes start a few seconds in.
    let passes = passes.len();
    assert!((18..=22).contains(&passes), "{passes} passes of the bow");
    // Its spokes' heading is magnetic: it comes as magnetic compass readings, not as the
    // spokes' (true) heading, and is said so.
    assert!(sweeps.iter().all(|s| s.heading_deg.is_none()), "a magnetic heading is not passed off as true");
    let magnetic = c.events.iter().filter(|e| matches!(e, Event::MagneticHeading { .. })).count();
    assert!(magnetic as f64 >= 52.0 / 0.5 * 0.9, "{magnetic} magnetic readings in 52 s");
    assert_eq!(c.stats.navico_magnetic as usize, sweeps.len());
    assert!(c.stats.summary().contains("with a magnetic heading (made true with the variation when known)"));
}

/// Levels 14 and 15 are Doppler codes only from a HALO: the 4G capture's reports name a 4G,
/// and its strong echoes (114,346 samples at those levels) are not read as marks; the
/// VelocityTrack capture's name a HALO.
#[test]
fn doppler_marks_are_read_only_from_a_radar_that_reports_itself_a_halo() {
    use radar_ppi::ingest::navico::Model;
    let (g4, sweeps) = capture("4g-heading.pcap.gz");
    assert_eq!(g4.stats.navico_model, Some(Model::FourG));
    let strong = sweeps.iter().flat_map(|s| &s.amplitude).filter(|&&a| a >= 14 * 17).count();
    assert!(strong > 100_000, "{strong} samples at levels 14 and 15");
    assert_eq!(sweeps.iter().map(|s| s.doppler.len()).sum::<usize>(), 0);
    let (vt, _) = capture("halo-velocitytrack-away.pcap.gz");
    assert_eq!(vt.stats.navico_model, Some(Model::Halo));
}

#[test]
fn velocitytrack_capture_has_doppler_coded_samples_mostly_receding() {
    let (_, sweeps) = capture("halo-velocitytrack-away.pcap.gz");
    let marks = sweeps.iter().flat_map(|s| &s.doppler);
    let (receding, approaching) = marks.fold((0u64, 0u64), |(r, a), m| match m.motion {
        Motion::Receding => (r + 1, a),
        Motion::Approaching => (r, a + 1),
    });
    eprintln!("receding {receding}, approaching {approaching}");
    assert!(receding > 1000, "{receding} receding-coded samples");
    assert!(receding > approaching, "a capture of targets going away");
    // A marked sample is a strong echo in the video too: 14·17 or 15·17.
    let s = sweeps.iter().find(|s| !s.doppler.is_empty()).unwrap();
    let m = s.doppler[0];
    let level = s.amplitude[m.sample as usize];
    assert_eq!(level, if m.motion == Motion::Receding { 14 * 17 } else { 255 });
}

/// One rotation of a capture (from its second pass of the bow), rendered north-up on `ppi`.
fn one_rotation(sweeps: &[Sweep], mut ppi: Ppi) -> Ppi {
    let (_, passes) = rotations(sweeps);
    ppi.push(&sweeps[passes[0]..=passes[1]]);
    ppi
}

#[test]
fn golden_images_of_one_rotation_of_each_capture() {
    let gpu = common::gpu();
    for (name, file) in [
        ("navico_halo", "halo_and_0183.pcap"),
        ("navico_4g", "4g-heading.pcap.gz"),
        ("navico_velocitytrack", "halo-velocitytrack-away.pcap.gz"),
    ] {
        let (c, _) = capture(file);
        let sweeps = with_heading(&c);
        let mut config = PpiConfig::new(192, sweeps[0].range_m, 1024);
        config.orientation = Orientation::NorthUp;
        config.palette = radar_ppi::PaletteKind::Day;
        let cpu = one_rotation(&sweeps, Ppi::new_cpu(config.clone()).unwrap());
        assert_eq!(cpu.counters().skipped(), 0, "{name}: {}", cpu.counters().summary());
        common::check_snapshot(name, &cpu.image().unwrap());
        if let Some(ctx) = &gpu {
            let g = one_rotation(&sweeps, Ppi::new_gpu(config, ctx).unwrap());
            common::check_gpu_against_snapshot(name, &g.image().unwrap());
        }
    }
}

#[test]
fn truncated_captures_keep_the_good_records_and_count_the_rest() {
    let bytes = std::fs::read(capture_path("halo_and_0183.pcap")).unwrap();
    let (all, stats) = capture::parse(&bytes).unwrap();
    for cut in [25, 1000, bytes.len() / 3, bytes.len() - 7] {
        let (some, s) = capture::parse(&bytes[..cut]).unwrap();
        assert!(some.len() <= all.len());
        assert!(s.truncated <= 1 && s.records <= stats.records);
        assert_eq!(some[..], all[..some.len()], "datagrams before the cut are kept as they were");
    }
    assert!(capture::parse(b"definitely not a capture").is_err());
}

#[test]
fn random_bytes_never_panic_the_parsers() {
    // A property test: random and mutated inputs give errors or counted skips, not panics.
    let mut rng = Rng::new(5);
    let real = std::fs::read(capture_path("halo_and_0183.pcap")).unwrap();
    for k in 0..400 {
        let len = (rng.uniform() * 20000.0) as usize;
        let mut b: Vec<u8> = (0..len).map(|_| (rng.next_u64() & 0xFF) as u8).collect();
        if k % 2 == 0 && b.len() > 24 {
            b[..24].copy_from_slice(&real[..24]); // a valid header, garbage after it
        }
        let _ = capture::parse(&b);
        let _ = decode_frame(&b, 0.0, Some(radar_ppi::ingest::navico::Model::Halo));
        // A real capture with bytes flipped.
        let mut m = real[..real.len().min(200_000)].to_vec();
        for _ in 0..20 {
            let i = (rng.uniform() * m.len() as f64) as usize;
            m[i] ^= (rng.next_u64() & 0xFF) as u8;
        }
        let _ = capture::parse(&m);
    }
}

/// A BR24's range is its own: radar_pi's and mayara's `raw · 10 / √2` on the 24-bit field at
/// bytes 12–14, not the 4G's `large · small / 512` (0.65 % short). The BR24 capture's spokes
/// carry raw 12 and 18 (84.85 m and 127.28 m), and no 03 C4 report: the BR24 is told by the
/// mark its headers carry where a 4G's large range is.
#[test]
fn br24_spokes_take_the_br24_range_formula() {
    let (c, sweeps) = capture("br24_davy.pcapng.gz");
    assert_eq!(c.stats.navico_model, None);
    assert!(sweeps.len() > 3000, "{} spokes", sweeps.len());
    let expected = |raw: f64| (raw * 10.0 / 2f64.sqrt()) as f32;
    assert!(sweeps.iter().all(|s| s.range_m == expected(12.0) || s.range_m == expected(18.0)));
    assert!(sweeps.iter().any(|s| s.range_m == expected(18.0)) && sweeps.iter().any(|s| s.range_m == expected(12.0)));
}
