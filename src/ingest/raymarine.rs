//! Raymarine radars, from the public descriptions in radar_pi and mayara (facts only; our
//! code), checked on the shared captures; fields and evidence in docs/INGEST.md.
//!
//! - **Quantum / Quantum 2** (spokes and reports on the group its beacon names, port 2574):
//!   one spoke a datagram (type 0x00280003), run-length coded (0x5C, count, value), 250 a
//!   turn, 8-bit samples with 0xFF approaching and 0xFE receding Doppler codes. The spoke
//!   carries no range: the status report (0x00280002) has a range table in 1/1000 NM and the
//!   index in use, and the last sample lies at `R · scan length / returns per range`. A new
//!   range takes effect when the spokes' own lengths change, or a turn after the report — the
//!   status runs up to a turn ahead of the spokes it describes.
//! - **RD / E-series** (an analogue scanner digitised by the MFD, port 2566): frames
//!   (0x00010003) of spokes, 2048 a turn, the same run-length code on bytes of two 4-bit
//!   samples (low nibble first, ×17), or 8-bit samples from an HD scanner; range from the
//!   0x00010001 report's table and index, the last sample at twice the table's range
//!   (radar_pi's factor; mayara's four times puts every echo outside the range in use).
//! - Both peers turn the azimuth half a turn: the spoke's zero is astern.
//! - Beacons on 224.0.0.1:5800 name the radar's data group and port; the summary says it.

use super::vendor::{VendorStats, doppler_marks, le16, le32};
use crate::sweep::{Motion, SourceId, Sweep};
use std::collections::HashMap;
use std::net::SocketAddrV4;

/// Where Quantum radars send spokes and reports (to the group their beacon names).
pub const QUANTUM_PORT: u16 = 2574;
/// Where an E-series MFD sends its RD scanner's spokes and reports.
pub const RD_PORT: u16 = 2566;
/// Where every Raymarine device sends its beacons (224.0.0.1).
pub const BEACON_PORT: u16 = 5800;

const QUANTUM_SPOKE: u32 = 0x0028_0003;
const QUANTUM_STATUS: u32 = 0x0028_0002;
const QUANTUM_HEADER: usize = 20;
const QUANTUM_STATUS_LEN: usize = 260;
const RD_FRAME: u32 = 0x0001_0003;
const RD_STATUS: u32 = 0x0001_0001;
const RD_STATUS_LEN: usize = 245;
const RD_SPOKES: f32 = 2048.0;
/// The run-length code's escape: `0x5C count value` is `count` samples of `value`.
const RUN: u8 = 0x5C;
/// Samples a spoke may decode to at most (a Quantum's are ≤ 252, an RD HD's 1024).
const MAX_SAMPLES: usize = 4096;
/// Sources whose range state is kept; more (a flood of forged ones) start afresh.
const MAX_SOURCES: usize = 8;
/// The address beacon that names a radar's data group: 36 bytes, type 0, service 0x28
/// (Quantum) or 0x01 (RD).
const BEACON_LEN: usize = 36;

/// True when a datagram sent to `port` is Raymarine's: a Raymarine port, and a beacon of
/// the address beacon's length or a message of a known type.
pub fn is_raymarine(port: u16, payload: &[u8]) -> bool {
    let kind = payload.get(..4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    match port {
        BEACON_PORT => payload.len() == BEACON_LEN && kind == Some(0),
        QUANTUM_PORT | RD_PORT => kind.is_some_and(|k| k >> 16 == 0x0028 || k >> 16 == 0x0001),
        _ => false,
    }
}

/// The range state of one source.
#[derive(Clone, Copy, Debug, Default)]
struct RangeState {
    /// The range in use, metres (the table's, before the spoke's own scale).
    range_m: Option<f32>,
    /// A range a report gave that the spokes have not yet taken up, and the spokes since.
    pending: Option<(f32, u32)>,
    /// The last spoke's (scan length, returns per range).
    lengths: (u16, u16),
}

impl RangeState {
    /// A report's range: taken at once when none is known, else when the spokes change.
    fn report(&mut self, range_m: f32) {
        match self.range_m {
            None => self.range_m = Some(range_m),
            Some(r) if r == range_m => self.pending = None,
            Some(_) => self.pending = Some((range_m, 0)),
        }
    }

    /// The range now, a pending one taken up at once.
    fn take_up(&mut self) -> Option<f32> {
        if let Some((range_m, _)) = self.pending.take() {
            self.range_m = Some(range_m);
        }
        self.range_m
    }

    /// The range for a spoke of these lengths, from a radar of `spokes` a turn.
    fn for_spoke(&mut self, lengths: (u16, u16), spokes: u32) -> Option<f32> {
        if let Some((range_m, seen)) = self.pending {
            if lengths != self.lengths || seen >= spokes {
                self.range_m = Some(range_m);
                self.pending = None;
            } else {
                self.pending = Some((range_m, seen + 1));
            }
        }
        self.lengths = lengths;
        self.range_m
    }
}

/// Raymarine's datagrams to sweeps; each source's range.
#[derive(Default)]
pub struct Decoder {
    /// What was read and skipped.
    pub stats: VendorStats,
    ranges: HashMap<SourceId, RangeState>,
}

impl Decoder {
    /// One datagram (told to be Raymarine's by `is_raymarine`), its sweeps into `out`.
    pub fn datagram(&mut self, time_s: f64, source: SourceId, payload: &[u8], out: &mut Vec<Sweep>) {
        if self.ranges.len() >= MAX_SOURCES && !self.ranges.contains_key(&source) {
            self.ranges.clear();
        }
        if payload.len() < 4 {
            self.stats.bad += 1;
            return;
        }
        let kind = le32(payload, 0);
        if source.0.is_some_and(|a| a.port() == BEACON_PORT) {
            self.beacon(payload);
            return;
        }
        let ok = match (kind, payload.len()) {
            (QUANTUM_SPOKE, _) => self.quantum_spoke(time_s, source, payload, out),
            (QUANTUM_STATUS, QUANTUM_STATUS_LEN) => self.status(source, &payload[148..228], payload[20], "Quantum"),
            (RD_FRAME, _) => self.rd_frame(time_s, source, payload, out),
            (RD_STATUS, RD_STATUS_LEN) => self.status(source, &payload[4..48], payload[193], "RD (E-series MFD)"),
            _ => {
                self.stats.reports += 1;
                true
            }
        };
        if !ok {
            self.stats.bad += 1;
        }
    }

    /// An address beacon: a Quantum's or an RD's names its data group (the other services'
    /// beacons are other devices').
    fn beacon(&mut self, p: &[u8]) {
        self.stats.reports += 1;
        if p.len() == BEACON_LEN && matches!(le32(p, 8), 0x28 | 0x01) {
            let group = SocketAddrV4::new(le32(p, 20).into(), le16(p, 24));
            self.stats.announced = Some(group);
        }
    }

    /// A status report: `table` of u32 ranges in 1/1000 NM and the index in use.
    fn status(&mut self, source: SourceId, table: &[u8], index: u8, model: &'static str) -> bool {
        self.stats.reports += 1;
        self.stats.model = Some(model);
        let Some(entry) = table.get(index as usize * 4..index as usize * 4 + 4) else { return false };
        let thousandths = le32(entry, 0);
        if thousandths == 0 || thousandths > 1_000_000 {
            return false;
        }
        let range_m = (1.852 * thousandths as f64).floor() as f32;
        self.ranges.entry(source).or_default().report(range_m);
        true
    }

    /// A Quantum spoke; false when its fields disagree with its length.
    fn quantum_spoke(&mut self, time_s: f64, source: SourceId, p: &[u8], out: &mut Vec<Sweep>) -> bool {
        if p.len() < QUANTUM_HEADER {
            return false;
        }
        let (scan, spokes, per_range, azimuth, data) = (le16(p, 8), le16(p, 10), le16(p, 14), le16(p, 16), le16(p, 18));
        let fits = data as usize == p.len() - QUANTUM_HEADER && (scan as usize) <= MAX_SAMPLES;
        if !fits || spokes == 0 || azimuth >= spokes || per_range == 0 || scan == 0 {
            return false;
        }
        let state = self.ranges.entry(source).or_default();
        let Some(range_m) = state.for_spoke((scan, per_range), spokes as u32) else {
            self.stats.unready += 1;
            return true;
        };
        let amplitude = unrun(&p[QUANTUM_HEADER..], scan as usize);
        let turned = (azimuth as u32 + spokes as u32 / 2) % spokes as u32;
        out.push(Sweep {
            time_s,
            azimuth_deg: turned as f32 * 360.0 / spokes as f32,
            heading_deg: None,
            range_m: range_m * scan as f32 / per_range as f32,
            selected_range_m: Some(range_m),
            doppler: doppler_marks(&amplitude, quantum_doppler),
            amplitude,
            iq: None,
            source,
        });
        self.stats.spokes += 1;
        self.stats.model.get_or_insert("Quantum");
        true
    }

    /// An RD frame's spokes; false when a spoke's blocks do not fit the frame (the spokes
    /// before it are kept).
    fn rd_frame(&mut self, time_s: f64, source: SourceId, p: &[u8], out: &mut Vec<Sweep>) -> bool {
        if p.len() < 32 {
            return false;
        }
        let count = le32(p, 12);
        // An RD's spokes carry no lengths that change with the range: a new range holds from
        // the report on.
        let range_m = self.ranges.get_mut(&source).and_then(RangeState::take_up);
        let mut at = 32;
        for _ in 0..count {
            let Some((spoke, next)) = rd_spoke(p, at) else { return false };
            at = next;
            let Some(range_m) = range_m else {
                self.stats.unready += 1;
                continue;
            };
            let turned = (spoke.azimuth + 1024) % 2048;
            out.push(Sweep {
                time_s,
                azimuth_deg: turned as f32 * 360.0 / RD_SPOKES,
                heading_deg: None,
                range_m: 2.0 * range_m,
                selected_range_m: Some(range_m),
                amplitude: spoke.amplitude,
                iq: None,
                doppler: Vec::new(),
                source,
            });
            self.stats.spokes += 1;
        }
        self.stats.model.get_or_insert("RD (E-series MFD)");
        true
    }
}

/// One RD spoke as decoded.
struct RdSpoke {
    azimuth: u32,
    amplitude: Vec<u8>,
}

/// The RD spoke whose blocks start at `at`, and where the next starts; None when its blocks
/// are not where they must be or run past the frame.
fn rd_spoke(p: &[u8], mut at: usize) -> Option<(RdSpoke, usize)> {
    let word = |k: usize| p.get(k..)?.get(..4).map(|b| le32(b, 0));
    if word(at)? != 1 || word(at + 4)? != 40 {
        return None;
    }
    let azimuth = word(at + 8)?;
    let hd = word(at + 12)? == 3;
    at += 40;
    if word(at)? == 2 {
        at = at.checked_add(word(at + 4)? as usize)?;
    }
    if word(at)? & 0x7FFF_FFFF != 3 {
        return None;
    }
    let (block, data) = (word(at + 4)? as usize, word(at + 8)? as usize);
    let start = at.checked_add(12)?;
    let code = p.get(start..start.checked_add(data)?)?;
    if azimuth >= RD_SPOKES as u32 || block < 12 + data {
        return None;
    }
    let amplitude = if hd {
        unrun(code, 1024)
    } else {
        unrun(code, 256).iter().flat_map(|&b| [(b & 0x0F) * 17, (b >> 4) * 17]).collect()
    };
    Some((RdSpoke { azimuth, amplitude }, at.checked_add(block)?))
}

/// Undoes the run-length code into exactly `n` values: a run past `n` is cut, a code that
/// ends short leaves zeros (no echo), and an escape cut off by the end is dropped.
fn unrun(code: &[u8], n: usize) -> Vec<u8> {
    let mut out = Vec::with_capacity(n);
    let mut k = 0;
    while k < code.len() && out.len() < n {
        if code[k] == RUN {
            let (Some(&count), Some(&value)) = (code.get(k + 1), code.get(k + 2)) else { break };
            let count = (count as usize).min(n - out.len());
            out.extend(std::iter::repeat_n(value, count));
            k += 3;
        } else {
            out.push(code[k]);
            k += 1;
        }
    }
    out.resize(n, 0);
    out
}

/// A Quantum's Doppler codes: 0xFF approaching, 0xFE receding (mayara's reading; the shared
/// capture's rain cell moving away is 98 % 0xFE).
fn quantum_doppler(level: u8) -> Option<Motion> {
    match level {
        0xFF => Some(Motion::Approaching),
        0xFE => Some(Motion::Receding),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_expand_to_the_spokes_length_and_no_further() {
        assert_eq!(unrun(&[1, RUN, 3, 7, 2], 6), [1, 7, 7, 7, 2, 0]);
        assert_eq!(unrun(&[RUN, 200, 9], 4), [9; 4]);
        assert_eq!(unrun(&[5, RUN, 3], 3), [5, 0, 0], "an escape cut off by the end");
    }

    /// The status runs ahead of the spokes: a new range waits for the spokes' lengths to
    /// change, or a turn.
    #[test]
    fn a_reported_range_is_taken_up_when_the_spokes_change() {
        let mut s = RangeState::default();
        assert_eq!(s.for_spoke((173, 115), 250), None, "no range before a report");
        s.report(463.0);
        assert_eq!(s.for_spoke((173, 115), 250), Some(463.0));
        s.report(231.0);
        assert_eq!(s.for_spoke((173, 115), 250), Some(463.0), "old spokes keep the old range");
        assert_eq!(s.for_spoke((86, 57), 250), Some(231.0), "new lengths: the new range");
        s.report(926.0);
        let ranges: Vec<_> = (0..252).map(|_| s.for_spoke((86, 57), 250).unwrap()).collect();
        assert_eq!((ranges[249], ranges[250]), (231.0, 926.0), "same lengths: a turn later");
        // An RD's spokes have no lengths to show it: a new range holds from the report on.
        s.report(463.0);
        assert_eq!(s.take_up(), Some(463.0));
    }

    #[test]
    fn rd_spokes_unpack_two_samples_a_byte_low_nibble_first() {
        let mut p = RD_FRAME.to_le_bytes().to_vec();
        p.extend_from_slice(&[0; 8]);
        p.extend_from_slice(&1u32.to_le_bytes());
        p.extend_from_slice(&[0; 16]);
        for w in [1u32, 40, 100, 1, 2, 1, 1, 500, 0, 1, 0x8000_0003, 12 + 4, 4] {
            p.extend_from_slice(&w.to_le_bytes());
        }
        p.extend_from_slice(&[0x21, RUN, 2, 0xF0]);
        let (spoke, next) = rd_spoke(&p, 32).unwrap();
        assert_eq!((spoke.azimuth, spoke.amplitude.len(), next), (100, 512, p.len()));
        assert_eq!(spoke.amplitude[..6], [17, 34, 0, 255, 0, 255]);
        assert!(rd_spoke(&p[..p.len() - 3], 32).is_none(), "data past the frame");
    }
}
