//! Memory is bounded by the display, not by the input: a capture ten times longer is read
//! in the same peak memory, as the commands say it (`--verbose`, from the kernel's high-water
//! mark of their own resident memory).

mod common;

use std::path::Path;
use std::process::Command;

/// The HALO capture ten times over, each copy 7 s after the one before (a little-endian
/// microsecond pcap: 24-byte header, 16-byte record headers).
fn ten_times(original: &[u8]) -> Vec<u8> {
    let mut long = original[..24].to_vec();
    for k in 0..10u32 {
        let mut at = 24;
        while at + 16 <= original.len() {
            let len = u32::from_le_bytes(original[at + 8..at + 12].try_into().unwrap()) as usize;
            let sec = u32::from_le_bytes(original[at..at + 4].try_into().unwrap()) + 7 * k;
            long.extend_from_slice(&sec.to_le_bytes());
            long.extend_from_slice(&original[at + 4..at + 16 + len]);
            at += 16 + len;
        }
    }
    long
}

/// The peak memory a command says it used (`--verbose`), MiB.
fn peak_mib(args: &[&str], input: &Path, out: &Path) -> f64 {
    let run = Command::new(env!("CARGO_BIN_EXE_radar-ppi"))
        .args(args)
        .arg("--input")
        .arg(input)
        .arg("--out")
        .arg(out)
        .arg("--verbose")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{err}");
    let mib = err.split("peak memory ").nth(1).and_then(|t| t.split(' ').next()?.parse().ok());
    mib.unwrap_or_else(|| panic!("no peak memory said: {err}"))
}

#[test]
fn a_capture_ten_times_longer_is_read_in_the_same_memory() {
    let dir = common::scratch("memory");
    let halo = common::repo("../shared/data/navico/halo_and_0183.pcap");
    assert!(halo.exists(), "the Navico capture is needed at {}", halo.display());
    let long = dir.join("long.pcap");
    std::fs::write(&long, ten_times(&std::fs::read(&halo).unwrap())).unwrap();
    for (what, args, ext) in [
        ("render", vec!["render", "--size", "512", "--backend", "cpu", "--rotations", "1000"], "png"),
        ("convert", vec!["convert"], "rppi"),
    ] {
        let short = peak_mib(&args, &halo, &dir.join(format!("short.{ext}")));
        let ten = peak_mib(&args, &long, &dir.join(format!("long.{ext}")));
        eprintln!("{what}: peak memory {short:.1} MiB for the capture, {ten:.1} MiB for ten times it");
        // The bound: ten times the input, the same peak within 10 %.
        assert!(ten <= 1.10 * short, "{what}: {short:.1} MiB vs {ten:.1} MiB");
    }
}
