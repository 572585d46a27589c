//! Furuno DRS-NXT, DRS4W and the radars that share their spoke frames, from the public
//! description in mayara (facts only; our code), checked on the shared captures; fields and
//! evidence in docs/INGEST.md.
//!
//! A frame on UDP 10024 is a 16-byte header of bit fields — magic 0x02, spokes in the frame,
//! samples a spoke, the sample encoding, the range index, the scale (the samples that make
//! the selected range), range A/B — then spokes of a 4-byte header (13-bit angle from the
//! bow, 13-bit true heading, of 8192 a turn) and their coded samples, each padded to 4
//! bytes. Four encodings: raw bytes; literals and runs of the last value; literals and runs
//! copied from the previous spoke; and the two runs mixed. The previous spoke is kept per
//! source (and range), so a copy run reads the spoke before it even across frames; a spoke
//! with no predecessor copies zeros. A spoke cut short by the frame's end is padded with
//! zeros (one magnetron's frames are all 4 bytes short). The radar's model comes from its
//! 170-byte report on UDP 10010.

use super::vendor::VendorStats;
use crate::sweep::{Range, SourceId, Sweep};
use std::collections::HashMap;

/// Where the spokes are sent (multicast 239.255.0.2, or broadcast 172.31.255.255).
pub const SPOKE_PORT: u16 = 10024;
/// Where a Furuno radar announces itself and its model.
pub const REPORT_PORT: u16 = 10010;

const HEADER: usize = 16;
const MAGIC: u8 = 0x02;
const TURN: f32 = 8192.0;
const MODEL_REPORT: usize = 170;
/// Sources whose previous spoke is kept; more (a flood of forged sources) start afresh.
const MAX_SOURCES: usize = 8;

/// The selected range of each range index, in nautical miles (mayara's table; the frame
/// carries no unit, and every shared capture is in miles).
const RANGE_NM: [(u8, f32); 22] = [
    (21, 1.0 / 16.0),
    (0, 0.125),
    (1, 0.25),
    (2, 0.5),
    (3, 0.75),
    (4, 1.0),
    (5, 1.5),
    (6, 2.0),
    (7, 3.0),
    (8, 4.0),
    (9, 6.0),
    (10, 8.0),
    (11, 12.0),
    (12, 16.0),
    (13, 24.0),
    (14, 32.0),
    (19, 36.0),
    (15, 48.0),
    (20, 64.0),
    (16, 72.0),
    (17, 96.0),
    (18, 120.0),
];

/// Model names as the 10010 report spells them.
const MODELS: [&str; 8] =
    ["DRS4D-NXT", "DRS6A-NXT", "DRS12A-NXT", "DRS25A-NXT", "DRS2D-NXT", "DRS4W", "DRS4DL", "DRS6AXCLASS"];

/// What a frame's header says.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Header {
    spokes: usize,
    samples: usize,
    encoding: u8,
    /// The range of the last sample, metres.
    range_m: f32,
    /// The range selected, metres (the first `scale` samples).
    selected_m: f32,
    heading_valid: bool,
    range_b: bool,
}

/// The header's fields, None when they cannot be a frame's (no samples, no scale, a range
/// index not in the table).
fn header(p: &[u8]) -> Option<Header> {
    if p.len() < HEADER || p[0] != MAGIC {
        return None;
    }
    let samples = p[10] as usize | ((p[11] & 0x07) as usize) << 8;
    let scale = p[14] as usize | ((p[15] & 0x07) as usize) << 8;
    let index = p[12] & 0x3F;
    let nm = RANGE_NM.iter().find(|(k, _)| *k == index)?.1;
    if samples == 0 || scale == 0 {
        return None;
    }
    Some(Header {
        spokes: (p[9] >> 1) as usize,
        samples,
        encoding: (p[11] >> 3) & 0x03,
        range_m: nm * 1852.0 * samples as f32 / scale as f32,
        selected_m: nm * 1852.0,
        heading_valid: (p[15] >> 4) & 0x03 == 1,
        range_b: p[15] & 0x40 != 0,
    })
}

/// True when a datagram sent to `port` is Furuno's: anything on the spoke port (a damaged
/// frame is counted as Furuno's), a model report on the report port.
pub fn is_furuno(port: u16, payload: &[u8]) -> bool {
    port == SPOKE_PORT || (port == REPORT_PORT && payload.len() == MODEL_REPORT)
}

/// Furuno's datagrams to sweeps; the previous spoke of each source.
#[derive(Default)]
pub struct Decoder {
    /// What was read and skipped.
    pub stats: VendorStats,
    previous: HashMap<SourceId, Vec<u8>>,
}

impl Decoder {
    /// One datagram (told to be Furuno's by `is_furuno`), its sweeps into `out`.
    pub fn datagram(&mut self, time_s: f64, source: SourceId, payload: &[u8], out: &mut Vec<Sweep>) {
        if payload.len() == MODEL_REPORT && source.0.is_some_and(|a| a.port() == REPORT_PORT) {
            self.stats.reports += 1;
            let name = &payload[24..56];
            let name = &name[..name.iter().position(|&b| b == 0).unwrap_or(name.len())];
            if let Some(m) = MODELS.iter().find(|m| m.as_bytes() == name) {
                self.stats.model = Some(m);
            }
            return;
        }
        let Some(h) = header(payload) else {
            self.stats.bad += 1;
            return;
        };
        let source = if h.range_b { SourceId(source.0, Range::B) } else { source };
        if self.previous.len() >= MAX_SOURCES && !self.previous.contains_key(&source) {
            self.previous.clear();
        }
        let previous = self.previous.entry(source).or_default();
        let before = out.len();
        frame(&h, &payload[HEADER..], previous, |angle, heading, amplitude| {
            out.push(Sweep {
                time_s,
                azimuth_deg: angle as f32 * 360.0 / TURN,
                heading_deg: h.heading_valid.then(|| heading as f32 * 360.0 / TURN),
                range_m: h.range_m,
                selected_range_m: Some(h.selected_m),
                amplitude,
                iq: None,
                doppler: Vec::new(),
                source,
            })
        });
        self.stats.spokes += (out.len() - before) as u64;
    }
}

/// Every spoke of a frame's body: `emit(angle, heading, samples)` for each, `previous`
/// following along. A frame may hold fewer spokes than its header says; decoding stops where
/// too little is left for a spoke.
fn frame(h: &Header, mut body: &[u8], previous: &mut Vec<u8>, mut emit: impl FnMut(u16, u16, Vec<u8>)) {
    for k in 0..h.spokes {
        if body.len() < 5 {
            break;
        }
        let angle = u16::from_le_bytes([body[0], body[1]]) & 0x1FFF;
        let heading = u16::from_le_bytes([body[2], body[3]]) & 0x1FFF;
        previous.resize(h.samples, 0);
        let mut samples = vec![0u8; h.samples];
        // mayara: the first spoke of a frame in encoding 2 takes encoding 1's rules.
        let encoding = if h.encoding == 2 && k == 0 { 1 } else { h.encoding };
        let used = decode(encoding, &body[4..], previous, &mut samples);
        let advance = (4 + used).next_multiple_of(4).min(body.len());
        body = &body[advance..];
        previous.copy_from_slice(&samples);
        emit(angle, heading, samples);
    }
}

/// Decodes one spoke's samples from `code` into `out` (already zeroed: what the code does not
/// reach stays zero), reading copy runs from `previous`; returns the code bytes used.
fn decode(encoding: u8, code: &[u8], previous: &[u8], out: &mut [u8]) -> usize {
    if encoding == 0 {
        let n = out.len().min(code.len());
        out[..n].copy_from_slice(&code[..n]);
        return n;
    }
    // Encodings 1 and 2 count runs in the upper seven bits (0 = 128), encoding 3 in the upper
    // six (0 = 64).
    let (shift, zero_run) = if encoding == 3 { (2, 64) } else { (1, 128) };
    let (mut at, mut used, mut last) = (0, 0, 0u8);
    for &b in code {
        if at >= out.len() {
            break;
        }
        used += 1;
        let run = match (b >> shift) as usize {
            0 => zero_run,
            n => n,
        };
        let end = (at + run).min(out.len());
        match Run::of(encoding, b) {
            Run::Literal => {
                out[at] = b;
                last = b;
                at += 1;
            }
            Run::Repeat => {
                out[at..end].fill(last);
                at = end;
            }
            Run::Copy => {
                out[at..end].copy_from_slice(&previous[at..end]);
                last = out[end - 1];
                at = end;
            }
        }
    }
    used
}

/// What a code byte means.
enum Run {
    Literal,
    Repeat,
    Copy,
}

impl Run {
    fn of(encoding: u8, b: u8) -> Run {
        match (encoding, b & 0x03) {
            (1, 1 | 3) => Run::Repeat,
            (2, 1 | 3) => Run::Copy,
            (3, 0) | (1 | 2, _) => Run::Literal,
            (3, 2) => Run::Copy,
            _ => Run::Repeat,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn header_for(encoding: u8, samples: usize) -> Header {
        Header {
            spokes: 2,
            samples,
            encoding,
            range_m: 1000.0,
            selected_m: 561.0,
            heading_valid: false,
            range_b: false,
        }
    }

    /// Each of the four encodings, on a spoke and the one after it (copy runs read it).
    #[test]
    fn the_four_encodings_decode_literals_runs_and_copies() {
        let previous = [9u8, 9, 9, 9, 7, 7, 7, 7];
        let mut out = [0u8; 8];
        assert_eq!(decode(0, &[1, 2, 3, 4, 5, 6, 7, 8, 99], &previous, &mut out), 8);
        assert_eq!(out, [1, 2, 3, 4, 5, 6, 7, 8]);
        // Encoding 1: literal 4, repeat it 3 times (3 << 1 | 1), literal 6, repeat to the end.
        let mut out = [0u8; 8];
        decode(1, &[4, 0x07, 6, 0x07], &previous, &mut out);
        assert_eq!(out, [4, 4, 4, 4, 6, 6, 6, 6]);
        // Encoding 2: literal 2, copy 4 from the previous spoke at the same samples, literal
        // 4, copy the rest.
        let mut out = [0u8; 8];
        decode(2, &[2, 0x09, 4, 0x05], &previous, &mut out);
        assert_eq!(out, [2, 9, 9, 9, 7, 4, 7, 7]);
        // Encoding 3: literal 8, repeat 2 (2 << 2 | 1), copy 3 (3 << 2 | 2), repeat 2 of the
        // last copied value (7).
        let mut out = [0u8; 8];
        assert_eq!(decode(3, &[8, 0x09, 0x0E, 0x09], &previous, &mut out), 4);
        assert_eq!(out, [8, 8, 8, 9, 7, 7, 7, 7]);
        // A run of 0 is 64: it fills the spoke and stops there.
        let mut out = [0u8; 8];
        decode(3, &[12, 0x01, 40], &previous, &mut out);
        assert_eq!(out, [12; 8]);
    }

    /// Spokes padded to 4 bytes follow one another; a frame short of its last spoke's code
    /// pads that spoke with zeros, and one holding fewer spokes than it says stops there.
    #[test]
    fn a_frames_spokes_are_found_by_decoding_them_and_a_short_one_is_padded() {
        let h = Header { spokes: 3, ..header_for(3, 6) };
        // Spoke 1: angle 100, literal 16 then repeat 5 (used 2 → 8 bytes with its header).
        // Spoke 2: angle 200, copy 6 from spoke 1 (used 1 → 8 bytes). Spoke 3: cut short.
        let body = [100, 0, 0, 0, 16, 0x15, 0, 0, 200, 0, 0, 0, 0x1A, 0, 0, 0, 44, 1, 0, 0, 20];
        let mut spokes = Vec::new();
        frame(&h, &body, &mut Vec::new(), |a, _, s| spokes.push((a, s)));
        assert_eq!(spokes[0], (100, vec![16; 6]));
        assert_eq!(spokes[1], (200, vec![16; 6]));
        assert_eq!(spokes[2], (300, vec![20, 0, 0, 0, 0, 0]));
        let mut fewer = Vec::new();
        frame(&Header { spokes: 5, ..h }, &body[..16], &mut Vec::new(), |a, _, _| fewer.push(a));
        assert_eq!(fewer, [100, 200]);
    }

    #[test]
    fn the_header_gives_the_range_of_the_last_sample_from_the_index_and_scale() {
        // The DRS4D-NXT capture's: 884 samples, scale 496, index 1 (1/4 NM), encoding 3.
        let mut p = [0u8; HEADER];
        p[0] = MAGIC;
        p[9] = 6 << 1;
        p[10] = (884 & 0xFF) as u8;
        p[11] = (884 >> 8) as u8 | 3 << 3;
        p[12] = 1;
        p[14] = (496 & 0xFF) as u8;
        p[15] = (496 >> 8) as u8 | 1 << 4;
        let h = header(&p).unwrap();
        assert_eq!((h.spokes, h.samples, h.encoding, h.heading_valid, h.range_b), (6, 884, 3, true, false));
        assert!((h.range_m - 463.0 * 884.0 / 496.0).abs() < 0.01);
        p[12] = 30; // no such range
        assert!(header(&p).is_none());
    }
}
