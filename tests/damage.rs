//! The attack suite: damaged inputs made here from the shared captures (a flipped bit in a
//! record's length, a timestamp jump, a cut gzip stream, a bad recording record …), each read
//! as a user would. For each: no panic, the exit status the README documents, and the good
//! data around the damage kept — the bound is stated beside each test.

mod common;

use common::damaged::{converted, halo_bytes, shared, sweeps, temp};

use radar_ppi::ingest::input::Input;
use radar_ppi::ingest::nmea::AttitudeSigns;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

fn gunzip(path: &str) -> Vec<u8> {
    let mut out = Vec::new();
    let file = std::fs::File::open(shared(path)).unwrap();
    std::io::Read::read_to_end(&mut flate2::read::GzDecoder::new(file), &mut out).unwrap();
    out
}

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    gz.write_all(bytes).unwrap();
    gz.finish().unwrap()
}

fn radar_ppi(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_radar-ppi")).args(args).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!err.contains("panicked"), "{err}");
    (out.status.code().unwrap_or(-1), err)
}

/// Byte offsets of the records of a little-endian pcap (after its 24-byte header).
fn pcap_records(pcap: &[u8]) -> Vec<usize> {
    let mut at = 24;
    let mut out = Vec::new();
    while at + 16 <= pcap.len() {
        out.push(at);
        at += 16 + u32::from_le_bytes(pcap[at + 8..at + 12].try_into().unwrap()) as usize;
    }
    out
}

/// Byte offsets of the blocks of a little-endian pcapng.
fn pcapng_blocks(ng: &[u8]) -> Vec<usize> {
    let mut at = 0;
    let mut out = Vec::new();
    while at + 12 <= ng.len() {
        out.push(at);
        at += u32::from_le_bytes(ng[at + 4..at + 8].try_into().unwrap()) as usize;
    }
    out
}

/// One flipped bit in a record's length loses that record's frame (32 spokes of a HALO) and
/// no more: at least 95 % of the capture's spokes are still read, and the damage is counted.
#[test]
fn a_flipped_bit_in_one_pcap_record_length_loses_only_that_record() {
    let dir = common::scratch("damage");
    let good = halo_bytes();
    let (all, _) = sweeps(&temp(&dir, "halo.pcap", &good));
    let records = pcap_records(&good);
    for (bit, name) in [(16, "longer.pcap"), (3, "shorter.pcap"), (31, "huge.pcap")] {
        let mut bad = good.clone();
        let at = records[records.len() / 3] + 8;
        let len = u32::from_le_bytes(bad[at..at + 4].try_into().unwrap()) ^ (1 << bit);
        bad[at..at + 4].copy_from_slice(&len.to_le_bytes());
        let (kept, summary) = sweeps(&temp(&dir, name, &bad));
        assert!(kept * 100 >= all * 95, "bit {bit}: {kept} of {all} spokes kept; {summary}");
        assert!(summary.contains("(1 resynchronisations)"), "bit {bit}: {summary}");
    }
}

/// The same in a pcapng (the BR24 capture, as Wireshark writes it): one block's length
/// damaged, at least 95 % of its spokes kept.
#[test]
fn a_flipped_bit_in_one_pcapng_block_length_loses_only_that_block() {
    let dir = common::scratch("damage");
    let good = gunzip("../shared/data/navico/br24_davy.pcapng.gz");
    let (all, _) = sweeps(&temp(&dir, "br24.pcapng", &good));
    let blocks = pcapng_blocks(&good);
    let mut bad = good.clone();
    let at = blocks[blocks.len() / 2] + 4;
    bad[at + 1] ^= 0x40;
    let (kept, summary) = sweeps(&temp(&dir, "br24-bad.pcapng", &bad));
    assert!(all > 3000, "{all}");
    assert!(kept * 100 >= all * 95, "{kept} of {all} spokes kept; {summary}");
    assert!(summary.contains("(1 resynchronisations)"), "{summary}");
}

/// A stretch of garbage in the middle of a capture (a damaged disk block): the records after
/// it are found again; what was before and after is kept.
#[test]
fn garbage_inside_a_capture_is_skipped_and_the_records_after_it_found() {
    let dir = common::scratch("damage");
    let good = halo_bytes();
    let (all, _) = sweeps(&temp(&dir, "halo2.pcap", &good));
    let mut bad = good.clone();
    let from = bad.len() / 2;
    for (k, b) in bad[from..from + 20_000].iter_mut().enumerate() {
        *b = (k * 7919 % 251) as u8;
    }
    let (kept, summary) = sweeps(&temp(&dir, "garbage.pcap", &bad));
    // 20 kB of damage is at most two spoke frames of 17 kB each (64 spokes) lost — and one
    // more on either side when the damage cuts into a record header (96 in all).
    assert!(kept + 96 >= all, "{kept} of {all}; {summary}");
    // Zeros (a block the disk lost) look like empty records at time 0: they are not records,
    // and do not become the time the records after them are judged by.
    let mut zeroed = good.clone();
    zeroed[from + 3..from + 20_003].fill(0);
    let (kept, summary) = sweeps(&temp(&dir, "zeroed.pcap", &zeroed));
    assert!(kept + 96 >= all, "zeroed: {kept} of {all}; {summary}");
}

/// A gzip capture (or recording) cut in the middle keeps everything decoded before the cut:
/// at least the spokes of its first 45 % (the cut is at half its compressed length).
#[test]
fn a_cut_gzip_capture_keeps_what_came_before_the_cut() {
    let dir = common::scratch("damage");
    let good = halo_bytes();
    let (all, _) = sweeps(&temp(&dir, "halo3.pcap", &good));
    let gz = gzip(&good);
    let path = temp(&dir, "cut.pcap.gz", &gz[..gz.len() / 2]);
    let (kept, summary) = sweeps(&path);
    assert!(kept * 100 >= all * 45 && kept < all, "{kept} of {all}; {summary}");
    assert!(summary.contains("1 truncated"), "{summary}");
    let out = temp(&dir, "cut.png", b"");
    let (code, err) = radar_ppi(&[
        "render",
        "--input",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--size",
        "128",
        "--backend",
        "cpu",
    ]);
    assert_eq!(code, 0, "{err}");
    // The same for a gzipped recording of it.
    let rppi = path.with_file_name("halo3.rppi");
    converted(&path.with_file_name("halo3.pcap"), &rppi);
    let gz = gzip(&std::fs::read(&rppi).unwrap());
    let (kept, summary) = sweeps(&temp(&dir, "cut.rppi.gz", &gz[..gz.len() / 2]));
    assert!(kept * 100 >= all * 45 && kept < all, "recording: {kept} of {all}; {summary}");
    assert!(summary.contains("1 truncated"), "recording: {summary}");
}

/// What the engine's display did with every sweep of an input (CPU reference, head-up so
/// that a missing heading does not count).
fn drawn(path: &Path) -> radar_ppi::ppi::SweepCounters {
    use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig};
    let mut setup = DisplaySetup::new(128, DisplayBackend::Cpu);
    setup.config.orientation = radar_ppi::config::Orientation::HeadUp;
    let mut engine = Engine::new(EngineConfig::default()).with_display(setup);
    for event in Input::open(path, &AttitudeSigns::default()).unwrap() {
        engine.push(event).unwrap();
    }
    engine.finish().unwrap();
    engine.display().expect("a sweep was drawn").counters()
}

/// One record's timestamp an hour ahead (a flipped bit in its seconds) — in the capture, and
/// in the recording and the CAT240 file converted from it: its spokes are drawn, not taken
/// as the new clock, so no later spoke is "time backwards". Every spoke is drawn.
#[test]
fn one_timestamp_jumping_forward_does_not_make_later_sweeps_backwards() {
    let dir = common::scratch("damage");
    let mut bad = halo_bytes();
    // The last fragment of the 20th spoke frame (its time is the datagram's): Ethernet, then
    // IPv4 flags with "more fragments" clear at a non-zero offset.
    let last_fragments: Vec<usize> = pcap_records(&bad)
        .into_iter()
        .filter(|&r| bad[r + 16 + 20] & 0x20 == 0 && (bad[r + 16 + 20] & 0x1F, bad[r + 16 + 21]) != (0, 0))
        .collect();
    let at = last_fragments[20];
    let seconds = u32::from_le_bytes(bad[at..at + 4].try_into().unwrap()) ^ (1 << 12);
    bad[at..at + 4].copy_from_slice(&seconds.to_le_bytes());
    let pcap = temp(&dir, "jump.pcap", &bad);
    for name in ["jump.pcap", "jump.rppi", "jump.ast"] {
        let path = pcap.with_file_name(name);
        if name != "jump.pcap" {
            converted(&pcap, &path);
        }
        let c = drawn(&path);
        assert!(c.received > 6000, "{name}: {}", c.summary());
        assert_eq!(c.time_backwards, 0, "{name}: {}", c.summary());
        assert_eq!(c.accepted, c.received, "{name}: {}", c.summary());
        assert!(c.time_outliers > 0, "{name}: {}", c.summary());
    }
}

/// A scenario: the harbour scene with `edit` applied to its text.
fn scenario(dir: &Path, name: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(common::repo("assets/scenarios/harbour.toml")).unwrap();
    temp(dir, name, edit(text).as_bytes())
}

/// Absurd scenario timing used to wrap an integer (an empty picture, exit 0) or precompute
/// gigabytes of sensor readings; an endless file filled memory. Each is now refused at once
/// as bad input (exit 1), the key or the file named, on one short line.
#[test]
fn absurd_scenarios_are_refused_naming_the_key() {
    let dir = common::scratch("damage");
    let cases = [
        ("prf_hz = 1000.0", "prf_hz = 1e300", "radar.prf_hz"),
        ("prf_hz = 1000.0", "prf_hz = 1e-9", "radar.prf_hz"),
        ("rpm = 24.0", "rpm = 1e-300", "radar.rpm"),
        ("rpm = 24.0", "rpm = 1e-6", "radar.rpm"),
        ("prf_hz = 1000.0\nrpm = 24.0", "prf_hz = 100000.0\nrpm = 2.0", "sweeps a rotation"),
        ("[ownship]", "[ownship]\nattitude_rate_hz = 1e9", "ownship.attitude_rate_hz"),
        ("[ownship]", "[ownship]\nship_model = \"/dev/zero\"", "/dev/zero"),
    ];
    let out = temp(&dir, "absurd.png", b"");
    for (k, (from, to, named)) in cases.iter().enumerate() {
        let path = scenario(&dir, &format!("absurd{k}.toml"), |t| {
            assert!(t.contains(from), "{from}");
            t.replacen(from, to, 1)
        });
        let start = std::time::Instant::now();
        let (code, err) =
            radar_ppi(&["render", "--scenario", path.to_str().unwrap(), "--out", out.to_str().unwrap(), "--doppler"]);
        assert_eq!(code, 1, "{to}: {err}");
        assert!(err.contains(named), "{to}: {err}");
        assert!(err.lines().count() <= 2 && start.elapsed().as_secs() < 20, "{to}: {err}");
    }
    // An endless file, and a TOML nested 50,000 deep (100 KB of stderr before).
    let nested = temp(&dir, "nested.toml", format!("a = {}{}", "[".repeat(50_000), "]".repeat(50_000)).as_bytes());
    for path in [Path::new("/dev/zero"), &nested] {
        let (code, err) = radar_ppi(&["render", "--scenario", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(code, 1, "{err}");
        assert!(err.len() < 1000, "{} bytes of stderr", err.len());
    }
}

/// Counts no run could use are bad arguments (exit 2) before any work: `record --rotations 0`
/// (which used to write a recording and exit 0) and `doppler --scans 4000000000` (whose rows
/// would outgrow memory; at most 10,000).
#[test]
fn counts_no_run_can_use_are_bad_arguments() {
    let dir = common::scratch("damage");
    let harbour = common::repo("assets/scenarios/harbour.toml");
    let harbour = harbour.to_str().unwrap();
    let out = temp(&dir, "zero.rppi", b"an existing file");
    let out = out.to_str().unwrap();
    for args in [
        vec!["record", "--scenario", harbour, "--out", out, "--rotations", "0"],
        vec!["render", "--scenario", harbour, "--out", "/tmp/x.png", "--rotations", "0"],
        vec!["doppler", "--scenario", harbour, "--scans", "4000000000"],
        vec!["doppler", "--scenario", harbour, "--scans", "10001"],
    ] {
        let (code, err) = radar_ppi(&args);
        assert_eq!(code, 2, "{args:?}: {err}");
    }
    assert_eq!(std::fs::read(out).unwrap(), b"an existing file", "the old output is intact");
}

/// The capture's first spoke with a range of 0 used to stop `render` as bad *arguments*
/// (exit 2, with the usage). It is bad input, and one spoke of it: the rotations are found
/// past it and the picture drawn (exit 0). (`render` now draws the last complete rotation,
/// so the display never meets that spoke; the display built from the next good sweep when
/// its first is damaged is tests/geometry.rs's `a_damaged_first_sweep_…`.)
#[test]
fn a_first_spoke_of_range_zero_is_skipped_not_reported_as_bad_arguments() {
    let dir = common::scratch("damage");
    let mut bad = halo_bytes();
    let first_spoke_frame = pcap_records(&bad)
        .into_iter()
        .find(|&r| bad[r + 16 + 20..r + 16 + 22] == [0x20, 0] && bad[r + 16 + 42 + 8] == 24)
        .expect("a spoke frame's first fragment");
    // Ethernet 14 + IPv4 20 + UDP 8, the frame's 8-byte header; large range at 6, small at 12.
    let spoke = first_spoke_frame + 16 + 42 + 8;
    bad[spoke + 6..spoke + 8].fill(0);
    bad[spoke + 12..spoke + 14].fill(0);
    let path = temp(&dir, "range0.pcap", &bad);
    let out = temp(&dir, "range0.png", b"");
    let (code, err) = radar_ppi(&[
        "render",
        "--input",
        path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--size",
        "128",
        "--backend",
        "cpu",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("rotations: drew rotation"), "{err}");
    assert!(image::open(&out).unwrap().to_rgba8().pixels().filter(|p| p.0[0] > 0).count() > 1000, "a picture");
}

/// Outputs are never destroyed: `--out` is checked before any work (its extension, its
/// folder, that it is not the input), and written to a temporary file renamed on success.
/// `record` used to truncate its `--out` before finding that the scenario did not exist
/// (12 bytes left of 23 MB), and to destroy its own input.
#[test]
fn a_failed_run_leaves_the_old_output_intact() {
    let dir = common::scratch("damage");
    let old = b"RPPIREC\n an old recording the user wants to keep".to_vec();
    let out = temp(&dir, "keep.rppi", &old);
    let out_s = out.to_str().unwrap();
    let cases: [(&[&str], i32); 4] = [
        (&["record", "--scenario", "/nonexistent.toml", "--out", out_s], 1),
        (&["record", "--input", out_s, "--out", out_s], 2),
        (&["render", "--scenario", "/nonexistent.toml", "--out", "/nonexistent-dir/x.png"], 1),
        (&["render", "--input", out_s, "--out", "x.jpeg"], 2),
    ];
    for (args, expected) in cases {
        let started = std::time::Instant::now();
        let (code, err) = radar_ppi(args);
        assert_eq!(code, expected, "{args:?}: {err}");
        assert!(started.elapsed().as_secs() < 5, "{args:?}: refused before any work");
        assert_eq!(std::fs::read(&out).unwrap(), old, "{args:?}: the old output is intact");
    }
}

/// Endless or enormous inputs: `/dev/zero` as the input or the NMEA log (the viewer reached
/// 24 GB on it), and a gzip bomb — a capture header and 256 MiB of zeros, 250 kB compressed
/// — are read as streams: refused or read through in bounded memory (under 100 MiB, from
/// `--verbose`), as bad input (exit 1) that says what it read.
#[test]
fn endless_and_enormous_inputs_are_read_in_bounded_memory() {
    let dir = common::scratch("damage");
    let harbour = common::repo("assets/scenarios/harbour.toml");
    let out = temp(&dir, "endless.rppi", b"");
    let out = out.to_str().unwrap();
    let (code, err) = radar_ppi(&["convert", "--input", "/dev/zero", "--out", out]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("not a recognised input"), "{err}");
    let halo = shared("../shared/data/navico/halo_and_0183.pcap");
    let (code, err) = radar_ppi(&["convert", "--input", halo.to_str().unwrap(), "--nmea", "/dev/zero", "--out", out]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("/dev/zero: not a recognised input"), "{err}");
    // A scenario has its own sensors: a log merged into one (silently ignored before) is a
    // bad argument.
    let (code, err) =
        radar_ppi(&["record", "--scenario", harbour.to_str().unwrap(), "--nmea", "/dev/zero", "--out", out]);
    assert_eq!(code, 2, "{err}");
    let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::best());
    gz.write_all(&halo_bytes()[..24]).unwrap();
    let zeros = vec![0u8; 1 << 20];
    for _ in 0..256 {
        gz.write_all(&zeros).unwrap();
    }
    let bomb = temp(&dir, "bomb.pcap.gz", &gz.finish().unwrap());
    let (code, err) = radar_ppi(&["convert", "--input", bomb.to_str().unwrap(), "--out", out, "--verbose"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("268435456 bytes of damage"), "the zeros counted: {err}");
    let peak: f64 = err.split("peak memory ").nth(1).and_then(|t| t.split(' ').next()?.parse().ok()).expect(&err);
    assert!(peak < 100.0, "{peak} MiB");
    let png = temp(&dir, "bomb.png", b"");
    let (code, err) = radar_ppi(&["render", "--input", bomb.to_str().unwrap(), "--out", png.to_str().unwrap()]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("holds no sweeps") && err.contains("input: pcap:"), "says what it read: {err}");
}
