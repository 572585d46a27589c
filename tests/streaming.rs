//! Inputs as they come: the HALO capture rewritten as pcapng, Linux cooked SLL and SLL2
//! draws exactly as the pcap does, and a dual-range capture (range A and range B on two
//! groups) draws each source apart.

mod common;

use radar_ppi::ingest::capture;
use radar_ppi::ingest::navico;
use std::path::{Path, PathBuf};
use std::process::Command;

fn halo() -> PathBuf {
    let p = common::repo("../shared/data/navico/halo_and_0183.pcap");
    assert!(p.exists(), "the Navico capture is needed at {}", p.display());
    p
}

fn radar_ppi(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_radar-ppi")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// Renders `input` on the CPU reference (256 px, extra arguments after), the picture.
fn render(dir: &Path, input: &Path, name: &str, extra: &[&str]) -> (image::RgbaImage, String) {
    let out = dir.join(name);
    let mut args = vec!["render", "--input", input.to_str().unwrap(), "--out", out.to_str().unwrap()];
    args.extend_from_slice(&["--size", "256", "--backend", "cpu"]);
    args.extend_from_slice(extra);
    let (code, err) = radar_ppi(&args);
    assert_eq!(code, 0, "{err}");
    (image::open(&out).unwrap().to_rgba8(), err)
}

/// The records of a little-endian microsecond pcap: (seconds, microseconds, frame).
fn records(pcap: &[u8]) -> Vec<(u32, u32, &[u8])> {
    assert_eq!(pcap[..4], [0xd4, 0xc3, 0xb2, 0xa1], "a little-endian microsecond pcap");
    let u32_at = |k: usize| u32::from_le_bytes(pcap[k..k + 4].try_into().unwrap());
    let mut out = Vec::new();
    let mut at = 24;
    while at + 16 <= pcap.len() {
        let len = u32_at(at + 8) as usize;
        out.push((u32_at(at), u32_at(at + 4), &pcap[at + 16..at + 16 + len]));
        at += 16 + len;
    }
    out
}

fn pcap_header(link: u32) -> Vec<u8> {
    let mut h = vec![0xd4, 0xc3, 0xb2, 0xa1, 2, 0, 4, 0];
    h.extend_from_slice(&[0; 8]);
    h.extend_from_slice(&65_535u32.to_le_bytes());
    h.extend_from_slice(&link.to_le_bytes());
    h
}

/// The capture with each Ethernet header replaced by a Linux cooked one (SLL, link type
/// 113, 16 bytes; or SLL2, 276, 20 bytes), as `tcpdump -i any` writes.
fn cooked(pcap: &[u8], v2: bool) -> Vec<u8> {
    let mut out = pcap_header(if v2 { 276 } else { 113 });
    for (sec, usec, frame) in records(pcap) {
        let (ethertype, payload) = (&frame[12..14], &frame[14..]);
        let mut head = Vec::new();
        if v2 {
            head.extend_from_slice(ethertype);
            head.extend_from_slice(&[0, 0, 0, 0, 0, 2, 0, 1, 0, 6]);
            head.extend_from_slice(&frame[6..12]);
            head.extend_from_slice(&[0, 0]);
        } else {
            head.extend_from_slice(&[0, 2, 0, 1, 0, 6]);
            head.extend_from_slice(&frame[6..12]);
            head.extend_from_slice(&[0, 0]);
            head.extend_from_slice(ethertype);
        }
        let len = (head.len() + payload.len()) as u32;
        for v in [sec, usec, len, len] {
            out.extend_from_slice(&v.to_le_bytes());
        }
        out.extend_from_slice(&head);
        out.extend_from_slice(payload);
    }
    out
}

/// The capture as pcapng, as Wireshark writes it: a section header, one Ethernet interface
/// (microsecond times), an enhanced packet block per record.
fn pcapng(pcap: &[u8]) -> Vec<u8> {
    let block = |kind: u32, body: &[u8]| {
        let pad = body.len().next_multiple_of(4) - body.len();
        let len = (12 + body.len() + pad) as u32;
        let mut b = kind.to_le_bytes().to_vec();
        b.extend_from_slice(&len.to_le_bytes());
        b.extend_from_slice(body);
        b.extend(std::iter::repeat_n(0, pad));
        b.extend_from_slice(&len.to_le_bytes());
        b
    };
    let mut shb = 0x1A2B_3C4Du32.to_le_bytes().to_vec();
    shb.extend_from_slice(&[1, 0, 0, 0]);
    shb.extend_from_slice(&(-1i64).to_le_bytes());
    let mut out = block(0x0A0D_0D0A, &shb);
    let mut idb = 1u16.to_le_bytes().to_vec();
    idb.extend_from_slice(&[0, 0]);
    idb.extend_from_slice(&65_535u32.to_le_bytes());
    out.extend(block(1, &idb));
    for (sec, usec, frame) in records(pcap) {
        let ticks = sec as u64 * 1_000_000 + usec as u64;
        let mut epb = 0u32.to_le_bytes().to_vec();
        epb.extend_from_slice(&((ticks >> 32) as u32).to_le_bytes());
        epb.extend_from_slice(&(ticks as u32).to_le_bytes());
        epb.extend_from_slice(&(frame.len() as u32).to_le_bytes());
        epb.extend_from_slice(&(frame.len() as u32).to_le_bytes());
        epb.extend_from_slice(frame);
        epb.extend(std::iter::repeat_n(0, frame.len().next_multiple_of(4) - frame.len()));
        out.extend(block(6, &epb));
    }
    out
}

#[test]
fn pcapng_and_linux_cooked_copies_draw_exactly_as_the_pcap() {
    let dir = common::scratch("streaming");
    let original = std::fs::read(halo()).unwrap();
    let (reference, _) = render(&dir, &halo(), "halo.png", &[]);
    for (name, bytes) in [
        ("halo.pcapng", pcapng(&original)),
        ("halo-sll.pcap", cooked(&original, false)),
        ("halo-sll2.pcap", cooked(&original, true)),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, &bytes).unwrap();
        let (image, err) = render(&dir, &path, &format!("{name}.png"), &[]);
        assert!(image == reference, "{name} draws otherwise: {err}");
        // What is skipped is only what these formats add (the records not UDP), not damage.
        assert!(err.contains("0 truncated, ") && err.contains(" not UDP, 0 malformed"), "{name}: {err}");
    }
}

/// The HALO capture as a dual-range radar sends it: each spoke frame to range A's group as
/// recorded, and a copy with the range doubled to range B's group right after it.
fn dual_range(dir: &Path) -> PathBuf {
    let (datagrams, _) = capture::parse(&std::fs::read(halo()).unwrap()).unwrap();
    let path = dir.join("dual.pcap");
    let mut w = radar_ppi::ingest::pcap::Writer::new(std::fs::File::create(&path).unwrap()).unwrap();
    for d in &datagrams {
        w.write(d.time_s, (d.src, d.src_port), (d.dst, d.dst_port), &d.payload).unwrap();
        if navico::is_spoke_frame(&d.payload) {
            let mut b = d.payload.clone();
            for spoke in b[8..].chunks_mut(536) {
                // Small range (bytes 12–13) doubled: the range of the last sample doubles.
                let small = u16::from_le_bytes([spoke[12], spoke[13]]) * 2;
                spoke[12..14].copy_from_slice(&small.to_le_bytes());
            }
            w.write(d.time_s + 1e-6, (d.src, d.src_port), ([236, 6, 7, 13], 6657), &b).unwrap();
        }
    }
    w.finish().unwrap();
    path
}

/// Whether the summary names `source` as the one drawn: "B 236.6.7.13:6657 (N sweeps, drawn)".
fn drawn_source(summary: &str, source: &str) -> bool {
    summary.split(source).nth(1).and_then(|rest| rest.split(')').next()).is_some_and(|s| s.ends_with("sweeps, drawn"))
}

#[test]
fn a_dual_range_capture_draws_each_range_apart() {
    let dir = common::scratch("streaming");
    let dual = dual_range(&dir);
    let (alone, _) = render(&dir, &halo(), "alone.png", &[]);
    // Range A by default: exactly the picture of the capture without range B in it.
    let (a, err) = render(&dir, &dual, "a.png", &[]);
    assert!(a == alone, "range A is drawn alone: {err}");
    assert!(drawn_source(&err, "A 236.6.9.51:7059"), "{err}");
    assert!(err.contains("B 236.6.7.13:6657"), "the other range is reported: {err}");
    // Range B, by letter or address, at its own scale: the same echoes over twice the range
    // fill the same circle; drawn on range A's scale, they come out at half the radius.
    let (b, err) = render(&dir, &dual, "b.png", &["--radar", "B"]);
    assert!(drawn_source(&err, "B 236.6.7.13:6657"), "{err}");
    assert!(b == a, "each range on its own scale");
    let (by_address, _) = render(&dir, &dual, "b2.png", &["--radar", "236.6.7.13:6657"]);
    assert!(b == by_address);
    // Its own scale is 50 930 m (the range in its spokes); on range A's 25 465 m it differs.
    let (b_own, _) = render(&dir, &dual, "b3.png", &["--radar", "B", "--range", "50930"]);
    assert!(b_own == b);
    let (b_on_a, _) = render(&dir, &dual, "b4.png", &["--radar", "B", "--range", "25465"]);
    assert!(b_on_a != a);
    // A source that is not there is said, not drawn blank.
    let (code, err) = radar_ppi(&[
        "render",
        "--input",
        dual.to_str().unwrap(),
        "--out",
        dir.join("c.png").to_str().unwrap(),
        "--radar",
        "C",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("none is source C"), "{err}");
}

#[test]
fn errors_are_typed_so_a_caller_can_tell_them_apart() {
    let dir = common::scratch("streaming");
    use radar_ppi::ingest::input::{Input, InputError};
    use radar_ppi::ingest::nmea::AttitudeSigns;
    let signs = AttitudeSigns::default();
    assert!(matches!(Input::open(Path::new("/nonexistent.pcap"), &signs), Err(InputError::Io { .. })));
    let toml = common::repo("assets/scenarios/harbour.toml");
    assert!(matches!(Input::open(&toml, &signs), Err(InputError::Unrecognised(p)) if p == toml));
    let cut = dir.join("cut.rppi");
    std::fs::write(&cut, b"RPPIREC\n\x07").unwrap();
    assert!(matches!(Input::open(&cut, &signs), Err(InputError::Header { .. })));
    let small = radar_ppi::PpiConfig::new(8, 1000.0, 64);
    assert!(matches!(radar_ppi::Ppi::new_cpu(small), Err(radar_ppi::PpiError::Config(m)) if m.contains("size")));
}
