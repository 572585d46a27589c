//! Real Navico captures from ../shared/data/navico (recorded by radar_pi and mayara): what a
//! user would check of each, a golden image of one rotation, and bad input.

mod common;

use radar_ppi::ingest::navico::{Capture, decode_frame, read_capture};
use radar_ppi::ingest::nmea::true_headings;
use radar_ppi::ingest::pcap;
use radar_ppi::sim::rng::Rng;
use radar_ppi::{Orientation, Ppi, PpiConfig};
use std::path::PathBuf;

fn capture_path(name: &str) -> PathBuf {
    let p = common::repo(&format!("../shared/data/navico/{name}"));
    assert!(p.exists(), "the Navico capture is needed at {}", p.display());
    p
}

fn capture(name: &str) -> Capture {
    read_capture(&capture_path(name)).unwrap()
}

#[test]
fn halo_capture_spokes_rotation_range_and_heading_match_its_nmea() {
    let c = capture("halo_and_0183.pcap");
    eprintln!("{}", c.summary());
    assert_eq!(c.spokes_per_rotation(), Some(2048), "HALO angles step by 2 of 4096");
    // 6.4 s of capture holding 6528 spokes = 3.2 rotations: about 30 rpm.
    let rpm = c.rpm().unwrap();
    assert!((27.0..33.0).contains(&rpm), "{rpm} rpm");
    let range = c.spokes[0].sweep.range_m;
    assert!(c.spokes.iter().all(|s| s.sweep.range_m == range) && range > 50.0);
    // Heading from the spoke headers against the capture's own $..HDT sentences.
    let (hdt, refused) = true_headings(&c.nmea);
    assert!(!hdt.is_empty(), "the capture carries HDT");
    assert_eq!(refused, 0);
    let spoke_heading: Vec<f64> = c.spokes.iter().filter_map(|s| s.sweep.heading_deg).map(f64::from).collect();
    assert_eq!(spoke_heading.len(), c.spokes.len());
    assert!(c.spokes.iter().all(|s| s.heading_true == Some(true)), "HALO reports true heading");
    let mean_spoke = spoke_heading.iter().sum::<f64>() / spoke_heading.len() as f64;
    let mean_hdt = hdt.iter().sum::<f64>() / hdt.len() as f64;
    assert!((mean_spoke - mean_hdt).abs() <= 0.1, "spokes {mean_spoke:.3}°, HDT {mean_hdt:.3}°");
}

#[test]
fn navico_4g_capture_turns_at_24_rpm_for_21_rotations() {
    let c = capture("4g-heading.pcap.gz");
    eprintln!("{}", c.summary());
    assert_eq!(c.spokes_per_rotation(), Some(2048));
    let rpm = c.rpm().unwrap();
    assert!((22.0..26.0).contains(&rpm), "{rpm} rpm");
    // The 52.7 s capture at ~24 rpm holds about 21 rotations; its spokes start a few seconds in.
    let passes = (1..c.spokes.len())
        .filter(|&k| c.spokes[k].sweep.azimuth_deg + 180.0 < c.spokes[k - 1].sweep.azimuth_deg)
        .count();
    assert!((18..=22).contains(&passes), "{passes} passes of the bow");
    assert!(c.spokes.iter().all(|s| s.sweep.heading_deg.is_some()), "the 4G capture has heading in its spokes");
}

#[test]
fn velocitytrack_capture_has_doppler_coded_samples_mostly_receding() {
    let c = capture("halo-velocitytrack-away.pcap.gz");
    let (receding, approaching) = c
        .spokes
        .iter()
        .fold((0u64, 0u64), |(r, a), s| (r + s.doppler.receding as u64, a + s.doppler.approaching as u64));
    eprintln!("{}; receding {receding}, approaching {approaching}", c.summary());
    assert!(receding > 1000, "{receding} receding-coded samples");
    assert!(receding > approaching, "a capture of targets going away");
}

/// One rotation of a capture (from its second pass of the bow), rendered north-up on `ppi`.
fn one_rotation(c: &Capture, mut ppi: Ppi) -> Ppi {
    let passes: Vec<usize> = (1..c.spokes.len())
        .filter(|&k| c.spokes[k].sweep.azimuth_deg + 180.0 < c.spokes[k - 1].sweep.azimuth_deg)
        .collect();
    let sweeps: Vec<_> = c.spokes[passes[0]..=passes[1]].iter().map(|s| s.sweep.clone()).collect();
    ppi.push(&sweeps);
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
        let c = capture(file);
        let mut config = PpiConfig::new(192, c.spokes[0].sweep.range_m, 1024);
        config.orientation = Orientation::NorthUp;
        config.palette = radar_ppi::PaletteKind::Day;
        let cpu = one_rotation(&c, Ppi::new_cpu(config.clone()).unwrap());
        assert_eq!(cpu.counters().skipped(), 0, "{name}: {}", cpu.counters().summary());
        common::check_snapshot(name, &cpu.image().unwrap());
        if let Some(ctx) = &gpu {
            let g = one_rotation(&c, Ppi::new_gpu(config, ctx).unwrap());
            common::check_gpu_against_snapshot(name, &g.image().unwrap());
        }
    }
}

#[test]
fn truncated_captures_keep_the_good_records_and_count_the_rest() {
    let bytes = std::fs::read(capture_path("halo_and_0183.pcap")).unwrap();
    let (all, stats) = pcap::parse(&bytes).unwrap();
    for cut in [25, 1000, bytes.len() / 3, bytes.len() - 7] {
        let (some, s) = pcap::parse(&bytes[..cut]).unwrap();
        assert!(some.len() <= all.len());
        assert!(s.truncated <= 1 && s.records <= stats.records);
        assert_eq!(some[..], all[..some.len()], "datagrams before the cut are kept as they were");
    }
    assert!(pcap::parse(b"definitely not a capture").is_err());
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
        let _ = pcap::parse(&b);
        let _ = decode_frame(&b, 0.0);
        // A real capture with bytes flipped.
        let mut m = real[..real.len().min(200_000)].to_vec();
        for _ in 0..20 {
            let i = (rng.uniform() * m.len() as f64) as usize;
            m[i] ^= (rng.next_u64() & 0xFF) as u8;
        }
        let _ = pcap::parse(&m);
    }
}
