//! ASTERIX CAT240: our encoder and decoder against the byte layout of edition 1.3, against
//! each other at every resolution, against an independent decoder (Wireshark's tshark), and
//! against bad input.

mod common;

use radar_ppi::Sweep;
use radar_ppi::ingest::asterix::{
    self, CellDuration, Decoder, Message, Video, encode_summary, encode_video, sweep_from_video, video_from_sweep,
};
use radar_ppi::ingest::convert::ASTERIX_GROUP;
use radar_ppi::ingest::pcap;
use radar_ppi::sim::rng::Rng;
use std::process::Command;

fn video(bits: u8, cells: Vec<u32>, compressed: bool) -> Video {
    Video {
        sac: 1,
        sic: 2,
        index: 1,
        start_az: 1820,
        end_az: 1911,
        start_rg: 100,
        cell_duration: CellDuration::Nano(50),
        bits,
        compressed,
        cells,
        time_of_day_s: Some(45_296.5),
    }
}

fn decode(bytes: &[u8]) -> (Vec<Message>, asterix::AsterixStats) {
    let mut d = Decoder::new();
    let mut out = Vec::new();
    d.decode(bytes, &mut out);
    (out, d.stats)
}

#[test]
fn a_video_message_has_the_layout_of_edition_1_3() {
    // 8-bit cells 0,16,32,64,128,255 from 10° to 10.5°, START_RG 100, 50 ns, 12:34:56.5:
    // CAT, LEN, FSPEC (010 000 020 040 048 | 049 050 140), the items in UAP order.
    let bytes = encode_video(&video(8, vec![0, 16, 32, 64, 128, 255], false)).unwrap();
    let expected = [
        0xf0, 0x00, 0x2b, 0xeb, 0xc8, 0x01, 0x02, 0x02, 0x00, 0x00, 0x00, 0x01, 0x07, 0x1c, 0x07, 0x77, 0x00, 0x00,
        0x00, 0x64, 0x00, 0x00, 0x00, 0x32, 0x00, 0x04, 0x00, 0x06, 0x00, 0x00, 0x06, 0x02, 0x00, 0x10, 0x20, 0x40,
        0x80, 0xff, 0x00, 0x00, 0x58, 0x78, 0x40,
    ];
    assert_eq!(bytes, expected);
    let (m, stats) = decode(&bytes);
    assert_eq!(m, vec![Message::Video(video(8, vec![0, 16, 32, 64, 128, 255], false))]);
    assert_eq!((stats.video, stats.malformed), (1, 0));
}

#[test]
fn narrow_cells_pack_msb_first() {
    let v = video(1, vec![1, 0, 1, 1, 0, 0, 0, 1], false);
    let bytes = encode_video(&v).unwrap();
    // 050 REP 1, one octet 0xB1 and three of padding.
    let at = bytes.len() - 3 - 5;
    assert_eq!(&bytes[at..at + 5], &[1, 0xB1, 0, 0, 0]);
    let v2 = video(2, vec![0, 1, 2, 3], false);
    let b2 = encode_video(&v2).unwrap();
    assert_eq!(b2[b2.len() - 3 - 4], 0x1B);
}

#[test]
fn every_resolution_and_block_size_round_trips_with_and_without_zlib() {
    let mut rng = Rng::new(240);
    for bits in [1u8, 2, 4, 8, 16, 32] {
        // Lengths that need the low (4-octet), medium (64) and high (256) volume blocks.
        for n in [1usize, 7, 300, 4000, 16_000] {
            if n * bits as usize / 8 > 254 * 256 {
                continue;
            }
            let max = if bits == 32 { u32::MAX as u64 } else { (1u64 << bits) - 1 };
            let cells: Vec<u32> = (0..n).map(|_| (rng.next_u64() % (max + 1)) as u32).collect();
            for compressed in [false, true] {
                let mut v = video(bits, cells.clone(), compressed);
                v.cell_duration = CellDuration::Femto(499_654_097);
                v.index = n as u32;
                let bytes = encode_video(&v).unwrap();
                let (m, stats) = decode(&bytes);
                assert_eq!(stats.malformed, 0, "{bits} bits × {n}, zlib {compressed}");
                assert_eq!(m, vec![Message::Video(v)], "{bits} bits × {n}, zlib {compressed}");
            }
        }
    }
    let s = encode_summary(1, 2, "CAT240 test stream v1", Some(45_296.5)).unwrap();
    // 3 header, 2 FSPEC, 2 + 1 + (1 + 21) + 3 of items.
    assert_eq!(&s[..5], &[0xf0, 0x00, 33, 0xd1, 0x08]);
    let (m, _) = decode(&s);
    assert_eq!(
        m,
        vec![Message::Summary { sac: 1, sic: 2, text: "CAT240 test stream v1".into(), time_of_day_s: Some(45_296.5) }]
    );
}

#[test]
fn several_blocks_in_a_datagram_and_lost_messages_are_counted() {
    let mut datagram = Vec::new();
    for index in [1u32, 2, 5] {
        let mut v = video(8, vec![9; 10], false);
        v.index = index;
        datagram.extend(encode_video(&v).unwrap());
    }
    let (m, stats) = decode(&datagram);
    assert_eq!(m.len(), 3);
    assert_eq!(stats.lost, 2, "indices 3 and 4 never arrived");
}

#[test]
fn a_sweep_survives_the_trip_through_cat240() {
    let sweep = Sweep {
        time_s: 1_700_000_123.25,
        azimuth_deg: 123.456,
        heading_deg: Some(10.0),
        range_m: 1852.0,
        selected_range_m: None,
        amplitude: (0..1024).map(|k| (k * 7 % 256) as u8).collect(),
        iq: None,
        doppler: Vec::new(),
        source: Default::default(),
    };
    let v = video_from_sweep(&sweep, 0.18, 7, true);
    let (m, _) = decode(&encode_video(&v).unwrap());
    let Message::Video(back) = &m[0] else { panic!("a video message") };
    let s = sweep_from_video(back, sweep.time_s).unwrap();
    assert_eq!(s.amplitude, sweep.amplitude);
    assert!((s.azimuth_deg - sweep.azimuth_deg).abs() <= 360.0 / 65_536.0, "{}", s.azimuth_deg);
    assert!((s.range_m - sweep.range_m).abs() / sweep.range_m < 1e-6, "{}", s.range_m);
    assert_eq!(s.heading_deg, None, "CAT240 carries no heading");
    // A 4-bit radar's cells land on the 0–255 scale ×17.
    let four = sweep_from_video(&video(4, vec![0, 1, 15], false), 0.0).unwrap();
    assert_eq!(&four.amplitude[100..], &[0, 17, 255]);
}

#[test]
fn bad_blocks_are_counted_and_never_panic() {
    let good = encode_video(&video(8, vec![1, 2, 3, 4, 5, 6], false)).unwrap();
    // LEN beyond the datagram, LEN below the header, a record cut short, NB_CELLS beyond the data.
    let mut long = good.clone();
    long[2] += 10;
    let mut tiny = good.clone();
    tiny[1..3].copy_from_slice(&[0, 2]);
    let mut short = good[..20].to_vec();
    short[1..3].copy_from_slice(&[0, 20]);
    let mut counts = good.clone();
    counts[30] = 9; // NB_CELLS 6 → 9, more than NB_VB holds
    for (what, bytes) in [("long LEN", long), ("tiny LEN", tiny), ("short record", short), ("counts", counts)] {
        let (m, stats) = decode(&bytes);
        assert!(m.is_empty() && stats.malformed == 1, "{what}: {stats:?}");
    }
    // Good data after a block of another category is kept.
    let mut mixed = vec![48, 0, 5, 0x80, 0];
    mixed.extend(&good);
    let (m, stats) = decode(&mixed);
    assert_eq!((m.len(), stats.other_category), (1, 1));
    // A property test: random bytes and bit flips of good blocks.
    let mut rng = Rng::new(77);
    let big = encode_video(&video(4, (0..3000).map(|k| k % 16).collect(), true)).unwrap();
    for k in 0..3000 {
        let len = (rng.uniform() * 600.0) as usize;
        let mut b: Vec<u8> = (0..len).map(|_| (rng.next_u64() & 0xFF) as u8).collect();
        if k % 2 == 0 && len > 3 {
            b[0] = 240;
        }
        let _ = decode(&b);
        let mut m = if k % 3 == 0 { big.clone() } else { good.clone() };
        for _ in 0..1 + k % 4 {
            let i = (rng.uniform() * m.len() as f64) as usize;
            m[i] ^= 1 << (rng.next_u64() % 8);
        }
        let (msgs, _) = decode(&m);
        for msg in msgs {
            if let Message::Video(v) = msg {
                let _ = sweep_from_video(&v, 0.0);
            }
        }
    }
}

/// Runs tshark on a capture, `fields` per frame (one line each, `;`-separated).
fn tshark(path: &std::path::Path, fields: &[&str]) -> Option<Vec<Vec<String>>> {
    let mut cmd = Command::new("tshark");
    cmd.arg("-r").arg(path).args(["-T", "fields", "-E", "separator=;", "-E", "occurrence=a"]);
    for f in fields {
        cmd.args(["-e", f]);
    }
    let out = match cmd.output() {
        Ok(o) if o.status.success() => o,
        Ok(o) => panic!("tshark failed: {}", String::from_utf8_lossy(&o.stderr)),
        Err(e) => {
            if std::env::var("RADAR_PPI_REQUIRE_TSHARK").as_deref() == Ok("1") {
                panic!("RADAR_PPI_REQUIRE_TSHARK=1 but tshark cannot be run: {e}");
            }
            eprintln!("SKIPPED, no tshark: {e}");
            return None;
        }
    };
    Some(String::from_utf8_lossy(&out.stdout).lines().map(|l| l.split(';').map(str::to_string).collect()).collect())
}

#[test]
fn tshark_reads_our_video_as_we_do() {
    // Messages of every resolution, nano and femto headers, each block size, zlib on and off,
    // written to a capture on the ASTERIX port and dissected by Wireshark.
    let mut rng = Rng::new(8600);
    let mut videos = Vec::new();
    for (k, bits) in [1u8, 2, 4, 8, 16, 32, 8, 4].into_iter().enumerate() {
        let n = [5usize, 40, 700, 1024, 300, 20, 6000, 9][k];
        let max = if bits == 32 { u32::MAX as u64 } else { (1u64 << bits) - 1 };
        videos.push(Video {
            sac: k as u8,
            sic: 100 + k as u8,
            index: 1000 + k as u32,
            start_az: (rng.next_u64() & 0xFFFF) as u16,
            end_az: (rng.next_u64() & 0xFFFF) as u16,
            start_rg: k as u32 * 3,
            cell_duration: if k % 2 == 0 {
                CellDuration::Nano(10 + k as u32)
            } else {
                CellDuration::Femto(9_999_000 + k as u32)
            },
            bits,
            compressed: k % 3 == 1,
            cells: (0..n).map(|_| (rng.next_u64() % (max + 1)) as u32).collect(),
            time_of_day_s: Some(40_000.0 + k as f64 * 0.25),
        });
    }
    let dir = common::scratch("tshark");
    let path = dir.join("tshark.pcap");
    let mut w = pcap::Writer::new(std::fs::File::create(&path).unwrap()).unwrap();
    for (k, v) in videos.iter().enumerate() {
        w.write(k as f64, ([10, 0, 0, 1], 40_000), ASTERIX_GROUP, &encode_video(v).unwrap()).unwrap();
    }
    w.write(9.0, ([10, 0, 0, 1], 40_000), ASTERIX_GROUP, &encode_summary(3, 4, "radar-ppi", None).unwrap()).unwrap();
    w.finish().unwrap();
    let fields = [
        "asterix.240_010_SAC",
        "asterix.240_010_SIC",
        "asterix.240_000_VALUE",
        "asterix.240_020_VALUE",
        "asterix.240_040_STARTAZ",
        "asterix.240_040_ENDAZ",
        "asterix.240_040_STARTRG",
        "asterix.240_040_CELLDUR",
        "asterix.240_041_STARTAZ",
        "asterix.240_041_ENDAZ",
        "asterix.240_041_STARTRG",
        "asterix.240_041_CELLDUR",
        "asterix.240_048_C",
        "asterix.240_048_RES",
        "asterix.240_049_NBVB",
        "asterix.240_049_NBCELLS",
        "asterix.240_140_VALUE",
        "asterix.240_050_VALUE",
        "asterix.240_030_VALUE",
        "_ws.malformed",
    ];
    let Some(rows) = tshark(&path, &fields) else { return };
    assert_eq!(rows.len(), videos.len() + 1, "{rows:?}");
    let num = |s: &str| -> f64 {
        let s = s.trim();
        if let Some(h) = s.strip_prefix("0x") { u64::from_str_radix(h, 16).unwrap() as f64 } else { s.parse().unwrap() }
    };
    for (v, row) in videos.iter().zip(&rows) {
        let f = |name: &str| row[fields.iter().position(|x| *x == name).unwrap()].clone();
        let what = format!("{} bits × {}", v.bits, v.cells.len());
        assert_eq!(f("_ws.malformed"), "", "{what}: tshark found it malformed");
        assert_eq!(num(&f("asterix.240_010_SAC")), v.sac as f64, "{what}");
        assert_eq!(num(&f("asterix.240_010_SIC")), v.sic as f64, "{what}");
        assert_eq!(num(&f("asterix.240_000_VALUE")), 2.0, "{what}");
        assert_eq!(num(&f("asterix.240_020_VALUE")), v.index as f64, "{what}");
        let (head, dur) = match v.cell_duration {
            CellDuration::Nano(d) => ("040", d),
            CellDuration::Femto(d) => ("041", d),
        };
        let deg = |u: u16| u as f64 * 360.0 / 65_536.0;
        assert!((num(&f(&format!("asterix.240_{head}_STARTAZ"))) - deg(v.start_az)).abs() < 1e-6, "{what}");
        assert!((num(&f(&format!("asterix.240_{head}_ENDAZ"))) - deg(v.end_az)).abs() < 1e-6, "{what}");
        assert_eq!(num(&f(&format!("asterix.240_{head}_STARTRG"))), v.start_rg as f64, "{what}");
        assert_eq!(num(&f(&format!("asterix.240_{head}_CELLDUR"))), dur as f64, "{what}");
        assert_eq!(num(&f("asterix.240_048_C")), v.compressed as u8 as f64, "{what}");
        let res = [1u8, 2, 4, 8, 16, 32].iter().position(|&b| b == v.bits).unwrap() + 1;
        assert_eq!(num(&f("asterix.240_048_RES")), res as f64, "{what}");
        assert_eq!(num(&f("asterix.240_049_NBCELLS")), v.cells.len() as f64, "{what}");
        assert_eq!(num(&f("asterix.240_140_VALUE")), v.time_of_day_s.unwrap(), "{what}");
        // tshark counts the valid octets we sent; for an uncompressed low-volume block it also
        // shows each 4-octet block, which must be our packing of the cells.
        let nb_vb = num(&f("asterix.240_049_NBVB")) as usize;
        if !v.compressed {
            assert_eq!(nb_vb, (v.cells.len() * v.bits as usize).div_ceil(8), "{what}");
        }
        let blocks = f("asterix.240_050_VALUE");
        if !blocks.is_empty() && !v.compressed {
            let octets: Vec<u8> = blocks.split(',').flat_map(|b| (num(b) as u32).to_be_bytes()).collect();
            let mut again = video(v.bits, Vec::new(), false);
            again.cells = v.cells.clone();
            let ours = encode_video(&again).unwrap();
            let at = ours.windows(octets.len().min(ours.len())).position(|w| w == &octets[..]);
            assert!(at.is_some(), "{what}: tshark's video block octets are not ours");
        }
    }
    let summary = rows.last().unwrap();
    assert_eq!(
        summary[fields.iter().position(|x| *x == "asterix.240_030_VALUE").unwrap()].replace(',', ""),
        "radar-ppi"
    );
}
