//! Real Garmin, Raymarine and Furuno captures from ../shared/data (the radar-recordings
//! collection and radar_pi's examples): read as every command reads them (`Input::open`),
//! what a user would check of each — spokes a rotation, the radar's own range, an echo at its
//! range and bearing on its pixel — and a golden image of one rotation of each.

mod common;

use radar_ppi::engine::RotationTracker;
use radar_ppi::ingest::decoder::IngestStats;
use radar_ppi::ingest::event::Event;
use radar_ppi::ingest::input::Input;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::{Orientation, Ppi, PpiConfig, Sweep};

/// A capture's sweeps as every command reads them, and what was read and skipped.
fn capture(path: &str) -> (Vec<Sweep>, IngestStats) {
    let p = common::repo(&format!("../shared/data/{path}"));
    assert!(p.exists(), "the capture is needed at {}", p.display());
    let mut input = Input::open(&p, &AttitudeSigns::default()).unwrap();
    let sweeps = input.by_ref().filter_map(|e| if let Event::Sweep(s) = e { Some(s) } else { None }).collect();
    let stats = input.stats();
    eprintln!("{}", stats.summary());
    (sweeps, stats)
}

/// The engine's rotation tracker over the sweeps, and the indices of the passes of the bow.
fn rotations(sweeps: &[Sweep]) -> (RotationTracker, Vec<usize>) {
    let mut t = RotationTracker::new();
    let passes = sweeps.iter().enumerate().filter_map(|(k, s)| t.observe(s.azimuth_deg, s.time_s).map(|_| k)).collect();
    (t, passes)
}

/// Rotation `k` (between passes of the bow k and k + 1) drawn by the CPU reference at the
/// radar's own range, despeckle off so single samples stay where they are.
fn rotation(sweeps: &[Sweep], k: usize, size: u32, orientation: Orientation) -> Ppi {
    let (_, passes) = rotations(sweeps);
    assert!(passes.len() >= k + 2, "rotation {k}: {} passes of the bow", passes.len());
    let rotation = &sweeps[passes[k]..=passes[k + 1]];
    let samples = rotation.iter().map(|s| s.amplitude.len()).max().unwrap() as u32;
    let mut config = PpiConfig::new(size, rotation[0].range_m, samples);
    config.orientation = orientation;
    config.despeckle.enabled = false;
    config.palette = radar_ppi::PaletteKind::Day;
    let mut ppi = Ppi::new_cpu(config).unwrap();
    ppi.push(rotation);
    assert_eq!(ppi.counters().skipped(), 0, "{}", ppi.counters().summary());
    ppi
}

/// The median count of spokes between passes of the bow.
fn median_spokes(passes: &[usize]) -> usize {
    let mut per: Vec<usize> = passes.windows(2).map(|w| w[1] - w[0]).collect();
    per.sort();
    per[per.len() / 2]
}

/// The strongest amplitude drawn within a pixel of (range, bearing from the bow).
fn drawn_at(ppi: &Ppi, range_m: f64, bearing_deg: f64) -> u8 {
    let g = ppi.geometry();
    let raster = ppi.raster().unwrap();
    let (x, y) = g.echo_position(range_m, bearing_deg);
    let mut best = 0;
    for dy in -1..=1 {
        for dx in -1..=1 {
            let (px, py) = (x as i64 + dx, y as i64 + dy);
            if (0..g.size as i64).contains(&px) && (0..g.size as i64).contains(&py) {
                best = best.max((raster[(py * g.size as i64 + px) as usize] & 0xFF) as u8);
            }
        }
    }
    best
}

/// Garmin xHD: 1440 spokes a turn at 24 rpm, 698 samples reaching the *display* range (2093
/// m, not the selected 1852 m: 2093/698 is the radar's 3.0 m sample), and the capture's
/// strongest return — samples 169–260 saturated at 261.0°, 508–781 m — on its pixels, with
/// the no-transmit sector (170°–190°, from the radar's own report) dark.
#[test]
fn garmin_xhd_capture_turns_1440_spokes_at_its_display_range() {
    let (sweeps, stats) = capture("garmin/xhd-txon-txoff.pcap.gz");
    assert_eq!(sweeps.len(), 2227);
    assert_eq!((stats.garmin.spokes, stats.garmin.bad, stats.garmin.model), (2227, 0, Some("GMR xHD")));
    assert!(stats.summary().contains("garmin: 2227 spokes, 0 bad skipped"), "{}", stats.summary());
    assert_eq!(stats.radar().as_deref(), Some("Garmin GMR xHD"));
    assert!(sweeps.iter().all(|s| s.range_m == 2093.0 && s.amplitude.len() == 698 && s.heading_deg.is_none()));
    assert!(sweeps.iter().all(|s| s.doppler.is_empty()), "an xHD's levels 0xF0–0xFF are echoes, not Doppler");
    let (tracker, _) = rotations(&sweeps);
    assert_eq!(tracker.sweeps_per_rotation(), Some(1440));
    let rpm = tracker.rotations_per_minute().unwrap();
    assert!((23.5..24.5).contains(&rpm), "{rpm} rpm (the radar reports 24.0)");
    let ppi = rotation(&sweeps, 0, 512, Orientation::HeadUp);
    for range_m in [550.0, 650.0, 750.0] {
        assert_eq!(drawn_at(&ppi, range_m, 261.1), 255, "the saturated return at 261°, {range_m} m");
    }
    for range_m in [300.0, 900.0, 1500.0] {
        assert_eq!(drawn_at(&ppi, range_m, 180.0), 0, "the no-transmit sector at {range_m} m");
    }
}

/// Raymarine Quantum 2, moored: 250 spokes a turn at 24 rpm, every spoke's range from the
/// status report (2 NM = 3704 m, 231 samples of 103 a range: 8307 m), Doppler codes with
/// the receding ones the most (a rain cell moving away), and the coast's strongest return —
/// wire azimuth 174, sample 48, turned half a turn as both peers do: 70.6°, 1744 m — on its
/// pixel in rotation after rotation.
#[test]
fn raymarine_quantum_capture_draws_the_coast_at_its_range_from_the_status_report() {
    let (sweeps, stats) = capture("raymarine/quantum2-solent-doppler.pcap.gz");
    assert_eq!(stats.raymarine.model, Some("Quantum"));
    assert_eq!(stats.radar().as_deref(), Some("Raymarine Quantum"));
    assert_eq!(stats.raymarine.announced, Some("232.1.215.1:2574".parse().unwrap()));
    assert_eq!(stats.raymarine.bad, 0);
    assert!(stats.raymarine.unready < 250, "at most a turn before the first status: {}", stats.raymarine.unready);
    let range = 3704.0 * 231.0 / 103.0;
    assert!(sweeps.iter().all(|s| (s.range_m - range).abs() < 0.01 && s.amplitude.len() == 231));
    let (tracker, passes) = rotations(&sweeps);
    assert_eq!(tracker.sweeps_per_rotation(), Some(250));
    let rpm = tracker.rotations_per_minute().unwrap();
    assert!((23.5..24.5).contains(&rpm), "{rpm} rpm (2.500 s a turn)");
    assert!(passes.len() >= 105, "{} rotations in 277 s", passes.len());
    let marks = sweeps.iter().flat_map(|s| &s.doppler);
    let receding = marks.clone().filter(|m| m.motion == radar_ppi::sweep::Motion::Receding).count();
    let approaching = marks.count() - receding;
    assert!(receding > 4 * approaching && approaching > 0, "receding {receding}, approaching {approaching}");
    for k in [0, 50, 100] {
        let ppi = rotation(&sweeps, k, 512, Orientation::HeadUp);
        assert!(drawn_at(&ppi, 1744.0, 71.3) >= 200, "rotation {k}: the coast at 70.6°, 1744 m");
    }
}

/// Range changes followed: the NZ Quantum stepped 1/4 → 1/8 → 1/16 → 3/8 → 1/2 → 1 NM, and
/// each spoke's range follows the status report once the spokes themselves change (the
/// report runs up to a turn ahead).
#[test]
fn raymarine_quantum_range_changes_are_followed() {
    let (sweeps, stats) = capture("raymarine/quantum2-nz-to-1nm.pcap.gz");
    assert_eq!(stats.raymarine.bad, 0);
    let mut ranges: Vec<(f32, usize)> = Vec::new();
    for s in &sweeps {
        match ranges.last_mut() {
            Some((r, n)) if *r == s.range_m => *n += 1,
            _ => ranges.push((s.range_m, 1)),
        }
    }
    eprintln!("{ranges:?}");
    // The table's ranges (1.852 m a thousandth of a mile, cut to whole metres) times scan
    // length over returns per range.
    let expected = [
        463.0 * 173.0 / 115.0,
        231.0 * 86.0 / 57.0,
        116.0 * 43.0 / 29.0,
        694.0 * 130.0 / 87.0,
        926.0 * 173.0 / 115.0,
        1852.0 * 231.0 / 154.0,
    ];
    let got: Vec<f32> = ranges.iter().map(|(r, _)| *r).collect();
    assert_eq!(got.len(), expected.len(), "{got:?}");
    for (g, e) in got.iter().zip(expected) {
        assert!((g - e as f32).abs() < 0.01, "{got:?}");
    }
}

/// Raymarine RD behind an E120: 2048 spokes a turn, 512 4-bit samples (×17) reaching twice
/// the report's 1/4 NM (926 m), and a fixed return (wire azimuth 2014, samples 185–188, at
/// level 15 in every transmitting turn) on its pixel: 174.0° after the half turn, 337 m.
#[test]
fn raymarine_rd_capture_turns_2048_spokes_of_4_bit_samples() {
    let (sweeps, stats) = capture("raymarine/rd-e120-mfd.pcap.gz");
    assert_eq!((stats.raymarine.model, stats.raymarine.bad), (Some("RD (E-series MFD)"), 0));
    assert!(sweeps.iter().all(|s| s.range_m == 926.0 && s.amplitude.len() == 512));
    assert!(sweeps.iter().flat_map(|s| &s.amplitude).all(|a| a % 17 == 0), "4-bit samples ×17");
    let (tracker, _) = rotations(&sweeps);
    assert_eq!(tracker.sweeps_per_rotation(), Some(2048));
    let rpm = tracker.rotations_per_minute().unwrap();
    assert!((22.5..24.0).contains(&rpm), "{rpm} rpm (2.583 s a turn)");
    let ppi = rotation(&sweeps, 1, 512, Orientation::HeadUp);
    assert_eq!(drawn_at(&ppi, 337.0, 174.1), 255, "the fixed return at 174°, 337 m");
}

/// Furuno DRS4D-NXT at anchor: about 636 spokes a turn at 50 rpm, 884 samples reaching
/// 1/4 NM × 884/496 (825 m), each spoke carrying the true heading TimeZero sends it (the boat
/// swings 205°–223°), and the one strong target — true bearing 261°–266°, samples 80–108
/// (75–101 m) — on its pixel north-up in rotations across the swing.
#[test]
fn furuno_nxt_capture_draws_its_target_north_up_from_the_spokes_heading() {
    let (sweeps, stats) = capture("furuno/drs4d-nxt-heading.pcap.gz");
    assert_eq!((stats.furuno.model, stats.furuno.bad), (Some("DRS4D-NXT"), 0));
    assert_eq!(stats.radar().as_deref(), Some("Furuno DRS4D-NXT"));
    assert!(sweeps.iter().all(|s| s.amplitude.len() == 884));
    let heading: Vec<f32> = sweeps.iter().filter_map(|s| s.heading_deg).collect();
    assert_eq!(heading.len(), sweeps.len());
    assert!(heading.iter().all(|h| (205.0..223.0).contains(h)), "the swing at anchor");
    let (tracker, passes) = rotations(&sweeps);
    // The angle steps 12 and 14 units of 8192 in turn: count the spokes between passes.
    let median = median_spokes(&passes);
    assert!((620..650).contains(&median), "{median} spokes a rotation, median");
    let rpm = tracker.rotations_per_minute().unwrap();
    assert!((48.0..52.0).contains(&rpm), "{rpm} rpm (1.207 s a turn)");
    let quarter_mile: Vec<usize> = (0..passes.len() - 1)
        .filter(|&k| sweeps[passes[k]..passes[k + 1]].iter().all(|s| (s.range_m - 463.0 * 884.0 / 496.0).abs() < 0.01))
        .collect();
    assert!(quarter_mile.len() > 100, "{} rotations at 1/4 NM", quarter_mile.len());
    let hits = quarter_mile
        .iter()
        .step_by(10)
        .filter(|&&k| drawn_at(&rotation(&sweeps, k, 512, Orientation::NorthUp), 88.0, 263.0) >= 120)
        .count();
    let tried = quarter_mile.iter().step_by(10).count();
    // The target is above 120 in 113 of 130 rotations (87 %): 80 % of those tried.
    assert!(hits * 10 >= tried * 8, "the target in {hits} of {tried} rotations");
}

/// Furuno DRS4W over WiFi: whole frames lost (about 7 %), so turns of about 800 spokes with
/// gaps, 430 samples, no heading (head-up), and the near returns where the radar put them.
#[test]
fn furuno_drs4w_capture_keeps_its_spokes_through_the_wifi_gaps() {
    let (sweeps, stats) = capture("furuno/drs4w-wifi.pcap.gz");
    assert_eq!((stats.furuno.model, stats.furuno.bad), (Some("DRS4W"), 0));
    assert!(sweeps.iter().all(|s| s.amplitude.len() == 430 && s.heading_deg.is_none()));
    let (_, passes) = rotations(&sweeps);
    let median = median_spokes(&passes);
    assert!((760..850).contains(&median), "{median} spokes a rotation, median");
}

/// One rotation of each brand, north-up where the spokes carry a heading, drawn by the CPU
/// reference (the golden image) and by the GPU (which must match it exactly).
#[test]
fn golden_images_of_one_rotation_of_each_brand() {
    let gpu = common::gpu();
    for (name, file, k, orientation) in [
        ("garmin_xhd", "garmin/xhd-txon-txoff.pcap.gz", 0, Orientation::HeadUp),
        ("raymarine_quantum", "raymarine/quantum2-solent-doppler.pcap.gz", 10, Orientation::HeadUp),
        ("raymarine_rd", "raymarine/rd-e120-mfd.pcap.gz", 1, Orientation::HeadUp),
        ("furuno_nxt", "furuno/drs4d-nxt-heading.pcap.gz", 40, Orientation::NorthUp),
    ] {
        let (sweeps, _) = capture(file);
        let (_, passes) = rotations(&sweeps);
        let turn = &sweeps[passes[k]..=passes[k + 1]];
        let samples = turn.iter().map(|s| s.amplitude.len()).max().unwrap() as u32;
        let mut config = PpiConfig::new(192, turn[0].range_m, samples);
        config.orientation = orientation;
        config.palette = radar_ppi::PaletteKind::Day;
        let mut cpu = Ppi::new_cpu(config.clone()).unwrap();
        cpu.push(turn);
        assert_eq!(cpu.counters().skipped(), 0, "{name}: {}", cpu.counters().summary());
        common::check_snapshot(name, &cpu.image().unwrap());
        if let Some(ctx) = &gpu {
            let mut g = Ppi::new_gpu(config, ctx).unwrap();
            g.push(turn);
            common::check_gpu_against_snapshot(name, &g.image().unwrap());
        }
    }
}

/// Random bytes, and real datagrams with bytes flipped or cut, through every vendor decoder
/// on its own ports: counted or decoded, never a panic; and a damaged spoke costs itself only.
#[test]
fn damaged_vendor_datagrams_are_counted_and_never_panic() {
    use radar_ppi::ingest::capture;
    use radar_ppi::ingest::decoder::Decoder;
    use radar_ppi::sim::rng::Rng;
    use radar_ppi::sweep::SourceId;
    let mut rng = Rng::new(32);
    for file in [
        "garmin/xhd-txon-txoff.pcap.gz",
        "raymarine/quantum2-nz-to-24nm.pcap.gz",
        "raymarine/rd-e120-mfd.pcap.gz",
        "furuno/drs4w-wifi-short.pcap.gz",
    ] {
        let file_bytes = std::fs::File::open(common::repo(&format!("../shared/data/{file}"))).unwrap();
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut flate2::read::GzDecoder::new(file_bytes), &mut bytes).unwrap();
        let (datagrams, _) = capture::parse(&bytes).unwrap();
        let (mut clean, mut damaged) = (Decoder::new(Default::default()), Decoder::new(Default::default()));
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for (k, d) in datagrams.iter().enumerate() {
            let source = SourceId::at(d.destination());
            clean.datagram(d.time_s, source, &d.payload, &mut a);
            let mut p = d.payload.clone();
            match k % 50 {
                // One datagram in 50 cut short, one flipped, one replaced by noise.
                7 => p.truncate((rng.uniform() * p.len() as f64) as usize),
                23 if !p.is_empty() => {
                    let i = (rng.uniform() * p.len() as f64) as usize;
                    p[i] ^= 1 << (rng.next_u64() % 8);
                }
                41 => p = (0..p.len()).map(|_| (rng.next_u64() & 0xFF) as u8).collect(),
                _ => {}
            }
            damaged.datagram(d.time_s, source, &p, &mut b);
        }
        let sweeps = |e: &[Event]| e.iter().filter(|e| matches!(e, Event::Sweep(_))).count();
        let (good, kept) = (sweeps(&a), sweeps(&b));
        eprintln!("{file}: {good} spokes clean, {kept} damaged; {}", damaged.stats.summary());
        // Six datagrams in 100 damaged: the rest's spokes are kept (a Furuno copy run reads
        // the spoke before it, so a damaged one can cost its successor's copied samples, not
        // the spoke).
        assert!(kept as f64 >= good as f64 * 0.90, "{file}: {kept} of {good} spokes kept");
        assert!(damaged.stats.bad() > 0 && clean.stats.bad() == 0, "{file}: the damage is counted");
    }
}

/// The engine's display shows the range the operator selected on the radar, as the radar's
/// own display does — not the farther reach of its samples (13 % for a Garmin, 1.5–2.2 times
/// for a Quantum, twice for an RD) — and follows the radar's range changes (the NZ Quantum
/// ends at 1 NM).
#[test]
fn the_engine_displays_each_radars_selected_range() {
    use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig};
    for (file, selected_m) in [
        ("garmin/xhd-txon-txoff.pcap.gz", 1852.0),
        ("raymarine/quantum2-solent-doppler.pcap.gz", 3704.0),
        ("raymarine/quantum2-nz-to-1nm.pcap.gz", 1852.0),
        ("raymarine/rd-e120-mfd.pcap.gz", 463.0),
    ] {
        let mut setup = DisplaySetup::new(128, DisplayBackend::Cpu);
        setup.config.orientation = Orientation::HeadUp;
        let mut engine = Engine::new(EngineConfig::default()).with_display(setup);
        let p = common::repo(&format!("../shared/data/{file}"));
        for event in Input::open(&p, &AttitudeSigns::default()).unwrap() {
            engine.push(event).unwrap();
        }
        engine.finish().unwrap();
        let shown = engine.display_settings().unwrap().display_range_m;
        assert_eq!(shown, selected_m, "{file}");
    }
}

/// `convert` of each brand to a recording draws the same picture as the capture, pixel for
/// pixel; to CAT240 (8-bit video, the range to the microsecond of its cells) at least 99 % of
/// the same pixels at a fixed range, and back to a recording as the CAT240 draws.
#[test]
fn each_brand_converts_to_a_recording_and_to_cat240_and_back() {
    let dir = common::scratch("brands");
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_radar-ppi")).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr).into_owned();
        assert!(out.status.success(), "{args:?}: {err}");
    };
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let render = |input: &str, png: &str| {
        run(&["render", "--input", input, "--out", png, "--size", "256", "--range", "1500", "--backend", "cpu"]);
        image::open(png).unwrap().to_rgba8()
    };
    for file in ["garmin/xhd-txon-txoff", "raymarine/quantum2-solent-doppler", "furuno/drs4d-nxt-heading"] {
        let capture = common::repo(&format!("../shared/data/{file}.pcap.gz")).to_string_lossy().into_owned();
        let name = file.replace('/', "-");
        let (rppi, cat, back) =
            (path(&format!("{name}.rppi")), path(&format!("{name}-cat.pcap")), path(&format!("{name}-back.rppi")));
        run(&["convert", "--input", &capture, "--out", &rppi]);
        run(&["convert", "--input", &capture, "--out", &cat]);
        run(&["convert", "--input", &cat, "--out", &back]);
        let original = render(&capture, &path(&format!("{name}.png")));
        assert_eq!(render(&rppi, &path(&format!("{name}-rppi.png"))), original, "{file}: the recording");
        let converted = render(&cat, &path(&format!("{name}-cat.png")));
        let same = original.pixels().zip(converted.pixels()).filter(|(a, b)| a == b).count();
        assert!(same as f64 > 0.99 * (256 * 256) as f64, "{file}: {same} of {} pixels the same", 256 * 256);
        assert_eq!(render(&back, &path(&format!("{name}-back.png"))), converted, "{file}: CAT240 back to a recording");
    }
}

/// Pixels inside the display's circle whose raster word has data, and all of them.
fn with_data(ppi: &Ppi, from_deg: f64, to_deg: f64) -> (usize, usize) {
    let g = ppi.geometry();
    let raster = ppi.raster().unwrap();
    let (mut data, mut all) = (0, 0);
    for y in 0..g.size {
        for x in 0..g.size {
            let (r, theta) = g.pixel_polar(x, y);
            let inside = r < g.display_range_m as f64 * 0.98 && r > g.metres_per_px() * 2.0;
            if inside && (from_deg..to_deg).contains(&theta) {
                all += 1;
                data += (raster[(y * g.size + x) as usize] & 0x100 != 0) as usize;
            }
        }
    }
    (data, all)
}

/// The DRS4W's WiFi drops whole frames (up to three, 10.6°, in a turn): interpolation between
/// the real spokes either side fills the picture whole. A gap wider than the display's limit
/// (30°, here 40° of spokes taken out) is drawn as no data, not filled with a guess.
#[test]
fn furuno_wifi_gaps_come_out_whole_where_narrow_and_as_no_data_where_wide() {
    let (sweeps, _) = capture("furuno/drs4w-wifi.pcap.gz");
    let (_, passes) = rotations(&sweeps);
    let gap = |w: &[Sweep]| (w[1].azimuth_deg - w[0].azimuth_deg).rem_euclid(360.0);
    let k = (0..passes.len() - 1)
        .find(|&k| sweeps[passes[k]..=passes[k + 1]].windows(2).any(|w| (5.0..30.0).contains(&gap(w))))
        .expect("a turn with frames lost");
    let ppi = rotation(&sweeps, k, 256, Orientation::HeadUp);
    let (data, all) = with_data(&ppi, 0.0, 360.0);
    assert_eq!(data, all, "every pixel of a turn with WiFi gaps drawn");
    assert_eq!(ppi.counters().gaps_no_data, 0);
    // Spokes between 100° and 140° taken out: a 40° gap.
    let turn: Vec<Sweep> = sweeps[passes[k]..=passes[k + 1]]
        .iter()
        .filter(|s| !(100.0..140.0).contains(&s.azimuth_deg))
        .cloned()
        .collect();
    let samples = turn.iter().map(|s| s.amplitude.len()).max().unwrap() as u32;
    let mut config = PpiConfig::new(256, turn[0].range_m, samples);
    config.orientation = Orientation::HeadUp;
    config.despeckle.enabled = false;
    let mut wide = Ppi::new_cpu(config).unwrap();
    wide.push(&turn);
    assert_eq!(wide.counters().gaps_no_data, 1);
    assert_eq!(with_data(&wide, 102.0, 138.0).0, 0, "the wide gap is no data");
    let (outside, all) = with_data(&wide, 145.0, 360.0);
    assert_eq!(outside, all, "the rest is drawn");
}

/// A Garmin xHD in dual range sends both ranges to one group, each spoke marked A or B (byte
/// 24): they are two sources, never mixed in one picture. The capture's spokes, every other
/// one marked range B (at half the range), drawn through the engine: range A alone by
/// default, range B with `--radar GROUP:PORT/B`.
#[test]
fn a_dual_range_garmin_keeps_range_a_and_range_b_apart() {
    use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig, SourceChoice};
    use radar_ppi::ingest::capture;
    use radar_ppi::ingest::decoder::Decoder;
    use radar_ppi::sweep::SourceId;
    let file = std::fs::File::open(common::repo("../shared/data/garmin/xhd-txon-txoff.pcap.gz")).unwrap();
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut flate2::read::GzDecoder::new(file), &mut bytes).unwrap();
    let (datagrams, _) = capture::parse(&bytes).unwrap();
    let mut decoder = Decoder::new(AttitudeSigns::default());
    let mut events = Vec::new();
    let mut spoke = 0;
    for d in &datagrams {
        let mut p = d.payload.clone();
        if d.dst_port == 50102 && p.len() > 36 {
            spoke += 1;
            if spoke % 2 == 0 {
                p[24] = 1;
                p[16..20].copy_from_slice(&926u32.to_le_bytes());
            }
        }
        decoder.datagram(d.time_s, SourceId::at(d.destination()), &p, &mut events);
    }
    let group: std::net::SocketAddrV4 = "239.254.2.0:50102".parse().unwrap();
    for (choice, selected) in [(SourceChoice::Nth(0), 1852.0), (format!("{group}/B").parse().unwrap(), 926.0)] {
        let mut setup = DisplaySetup::new(128, DisplayBackend::Cpu);
        setup.config.orientation = Orientation::HeadUp;
        let config = EngineConfig { source: choice, ..EngineConfig::default() };
        let mut engine = Engine::new(config).with_display(setup);
        for e in &events {
            engine.push_ref(e).unwrap();
        }
        engine.finish().unwrap();
        let seen = engine.sources().seen();
        assert_eq!(seen.len(), 2, "{}", engine.sources().summary());
        assert_eq!((seen[0].id, seen[1].id), (SourceId::at(group), SourceId::at(group).range_b()));
        assert!(seen.iter().all(|s| s.sweeps as usize * 2 >= spoke - 1));
        assert_eq!(engine.display_settings().unwrap().display_range_m, selected, "{choice}");
    }
}
