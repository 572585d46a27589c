//! Garmin radars, from the public descriptions in radar_pi and mayara (facts only; our code):
//! the GMR xHD and Fantom ("enhanced" protocol, type 0x09xx) and the older GMR HD (0x02xx).
//! Every message is a little-endian u32 type and a u32 length of what follows; docs/INGEST.md
//! has the fields and the evidence for each choice.
//!
//! - xHD / Fantom spokes (type 0x0998, UDP 50102): one spoke a datagram, a 36-byte header and
//!   one byte a sample; angle in 1/32° (1440 spokes a turn, from the bow: no heading); the
//!   range of the last sample is the header's *display* range (offset 20), not its selected
//!   range (offset 16), which the display shows — the samples reach about 13 % past it;
//!   byte 24 says range A or B.
//! - Reports (UDP 50100): a Fantom is told by its capability report 0x09B1; its MotionScope
//!   mode (0x0960 range A, 0x0961 range B) says whether levels 0xF0–0xF7 (approaching) and
//!   0xF8–0xFF (receding) are Doppler codes. An xHD's strong echoes reach those levels too
//!   (13.5 % of the shared capture's samples), so no marks are made until a mode says so.
//! - HD spokes (type 0x02A3, UDP 50100): four spokes a datagram, 720 a turn, one bit a sample
//!   (least significant first), an echo drawn at 255.

use super::vendor::{VendorStats, doppler_marks, le16, le32};
use crate::sweep::{Motion, Range, SourceId, Sweep};

/// Where an xHD sends its spokes; its reports (and an HD's spokes) go to `REPORT_PORT`.
pub const SPOKE_PORT: u16 = 50102;
/// Where a Garmin radar sends its reports.
pub const REPORT_PORT: u16 = 50100;

const XHD_SPOKE: u32 = 0x0998;
const XHD_HEADER: usize = 36;
const HD_SPOKE: u32 = 0x02A3;
const HD_HEADER: usize = 52;
const CAPABILITIES: u32 = 0x09B1;
const MOTIONSCOPE_A: u32 = 0x0960;
const MOTIONSCOPE_B: u32 = 0x0961;
/// Capability bits that only a Fantom sets: MotionScope (0xA3, 0xA4) and Doppler
/// sensitivity (0xC3, 0xC4), as mayara reads the 0x09B1 report.
const FANTOM_BITS: [usize; 4] = [0xA3, 0xA4, 0xC3, 0xC4];

/// Garmin's datagrams to events; the MotionScope state its reports set.
#[derive(Default)]
pub struct Decoder {
    /// What was read and skipped.
    pub stats: VendorStats,
    /// Range A's and range B's MotionScope mode: 0 off, 1 approaching only, 2 both.
    motionscope: [u8; 2],
}

/// A Garmin message's type, when `payload` is framed as one (its length field agrees).
fn message_type(payload: &[u8]) -> Option<u32> {
    (payload.len() >= 8 && le32(payload, 4) as usize == payload.len() - 8).then(|| le32(payload, 0))
}

/// True when a datagram sent to `port` is Garmin's: anything on the spoke port (a damaged
/// spoke is counted as Garmin's), a framed message on the report port.
pub fn is_garmin(port: u16, payload: &[u8]) -> bool {
    port == SPOKE_PORT || (port == REPORT_PORT && message_type(payload).is_some())
}

impl Decoder {
    /// One datagram (already told to be Garmin's by `is_garmin`), its sweeps into `out`.
    pub fn datagram(&mut self, time_s: f64, source: SourceId, payload: &[u8], out: &mut Vec<Sweep>) {
        match message_type(payload) {
            Some(XHD_SPOKE) => match self.xhd_spoke(time_s, source, payload) {
                Some(s) => {
                    self.stats.spokes += 1;
                    self.stats.model.get_or_insert("GMR xHD");
                    out.push(s);
                }
                None => self.stats.bad += 1,
            },
            Some(HD_SPOKE) => match hd_spokes(time_s, source, payload) {
                Some(spokes) => {
                    self.stats.spokes += spokes.len() as u64;
                    self.stats.model.get_or_insert("GMR HD");
                    out.extend(spokes);
                }
                None => self.stats.bad += 1,
            },
            Some(kind) => self.report(kind, payload),
            None => self.stats.bad += 1,
        }
    }

    /// A report: the model from the capabilities, the MotionScope mode of each range.
    fn report(&mut self, kind: u32, payload: &[u8]) {
        self.stats.reports += 1;
        let value = &payload[8..];
        match kind {
            CAPABILITIES => {
                let fantom = FANTOM_BITS.iter().any(|&bit| {
                    let byte = 8 + bit / 8;
                    value.get(byte).is_some_and(|b| b & (1 << (bit % 8)) != 0)
                });
                self.stats.model = Some(if fantom { "Fantom" } else { "GMR xHD" });
            }
            MOTIONSCOPE_A | MOTIONSCOPE_B => {
                if let Some(&mode) = value.first() {
                    self.motionscope[(kind - MOTIONSCOPE_A) as usize] = if mode <= 2 { mode } else { 0 };
                }
            }
            _ => {}
        }
    }

    /// An xHD or Fantom spoke; None when its lengths or fields disagree.
    fn xhd_spoke(&self, time_s: f64, source: SourceId, p: &[u8]) -> Option<Sweep> {
        if p.len() < XHD_HEADER {
            return None;
        }
        let (angle, selected_m, display_m) = (le16(p, 12), le32(p, 16), le32(p, 20));
        let (range_b, n) = (p[24], le16(p, 26) as usize);
        if p.len() != XHD_HEADER + n || le32(p, 30) as usize != n || angle >= 11_520 || range_b > 1 || display_m == 0 {
            return None;
        }
        let amplitude = p[XHD_HEADER..].to_vec();
        let mode = self.motionscope[range_b as usize];
        let doppler = doppler_marks(&amplitude, |level| motionscope(level, mode));
        Some(Sweep {
            time_s,
            azimuth_deg: angle as f32 / 32.0,
            heading_deg: None,
            range_m: display_m as f32,
            selected_range_m: (selected_m > 0).then_some(selected_m as f32),
            amplitude,
            iq: None,
            doppler,
            source: if range_b == 1 { SourceId(source.0, Range::B) } else { source },
        })
    }
}

/// A Fantom's Doppler codes in MotionScope `mode`: 0xF0–0xF7 approaching (modes 1 and 2),
/// 0xF8–0xFF receding (mode 2); none in mode 0.
fn motionscope(level: u8, mode: u8) -> Option<Motion> {
    match (level, mode) {
        (0xF0..=0xF7, 1 | 2) => Some(Motion::Approaching),
        (0xF8..=0xFF, 2) => Some(Motion::Receding),
        _ => None,
    }
}

/// An HD datagram's four spokes; None when its lengths or fields disagree. Each spoke is a
/// quarter of the sample bytes, eight samples a byte; the first spoke is number `2 · angle`
/// of 720 (0.5° each).
fn hd_spokes(time_s: f64, source: SourceId, p: &[u8]) -> Option<Vec<Sweep>> {
    if p.len() < HD_HEADER {
        return None;
    }
    let (angle, bytes, display_m) = (le16(p, 8) as usize, le16(p, 10) as usize, le32(p, 12));
    // The selected range less one metre, as both peers read it.
    let selected_m = le32(p, 16);
    if bytes == 0 || !bytes.is_multiple_of(4) || p.len() != HD_HEADER + bytes || angle >= 360 || display_m == 0 {
        return None;
    }
    let per_spoke = bytes / 4;
    let spokes = p[HD_HEADER..].chunks(per_spoke).enumerate().map(|(j, packed)| {
        let amplitude =
            packed.iter().flat_map(|&b| (0..8).map(move |bit| if b >> bit & 1 == 1 { 255 } else { 0 })).collect();
        Sweep {
            time_s,
            azimuth_deg: ((2 * angle + j) % 720) as f32 * 0.5,
            heading_deg: None,
            range_m: display_m as f32,
            selected_range_m: (selected_m > 0).then_some(selected_m as f32 + 1.0),
            amplitude,
            iq: None,
            doppler: Vec::new(),
            source,
        }
    });
    Some(spokes.collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::DopplerMark;

    fn framed(kind: u32, body: &[u8]) -> Vec<u8> {
        let mut p = kind.to_le_bytes().to_vec();
        p.extend_from_slice(&(body.len() as u32).to_le_bytes());
        p.extend_from_slice(body);
        p
    }

    fn xhd(angle: u16, range_b: u8, samples: &[u8]) -> Vec<u8> {
        let mut h = vec![0u8; XHD_HEADER - 8];
        h[4..6].copy_from_slice(&angle.to_le_bytes());
        h[12..16].copy_from_slice(&2093u32.to_le_bytes());
        h[16] = range_b;
        h[18..20].copy_from_slice(&(samples.len() as u16).to_le_bytes());
        h[22..26].copy_from_slice(&(samples.len() as u32).to_le_bytes());
        h.extend_from_slice(samples);
        framed(XHD_SPOKE, &h)
    }

    #[test]
    fn fantom_codes_are_marks_only_once_motionscope_is_on_for_that_range() {
        let mut d = Decoder::default();
        let mut out = Vec::new();
        let port = std::net::SocketAddrV4::new([239, 254, 2, 0].into(), SPOKE_PORT);
        d.datagram(0.0, SourceId::at(port), &xhd(0, 0, &[0, 0xF3, 0xFC, 0x80]), &mut out);
        assert!(out[0].doppler.is_empty(), "an xHD's strong echoes are not Doppler");
        d.datagram(0.1, SourceId::at(port), &framed(MOTIONSCOPE_A, &[2]), &mut out);
        d.datagram(0.2, SourceId::at(port), &xhd(8, 0, &[0, 0xF3, 0xFC, 0x80]), &mut out);
        d.datagram(0.3, SourceId::at(port), &xhd(16, 1, &[0, 0xF3, 0xFC, 0x80]), &mut out);
        let expected = [
            DopplerMark { sample: 1, motion: Motion::Approaching },
            DopplerMark { sample: 2, motion: Motion::Receding },
        ];
        assert_eq!(out[1].doppler, expected);
        assert_eq!((out[1].azimuth_deg, out[1].range_m, out[1].amplitude[1]), (0.25, 2093.0, 0xF3));
        assert!(out[2].doppler.is_empty(), "range B's MotionScope is off");
        assert_eq!(out[2].source, SourceId::at(port).range_b());
        // Mode 1: approaching only.
        d.datagram(0.4, SourceId::at(port), &framed(MOTIONSCOPE_B, &[1]), &mut out);
        d.datagram(0.5, SourceId::at(port), &xhd(24, 1, &[0, 0xF3, 0xFC, 0x80]), &mut out);
        assert_eq!(out[3].doppler, expected[..1]);
    }

    #[test]
    fn hd_packets_hold_four_one_bit_spokes() {
        let mut body = vec![0u8; HD_HEADER - 8];
        body[0..2].copy_from_slice(&10u16.to_le_bytes()); // angle 10 → spokes 20..23
        body[2..4].copy_from_slice(&8u16.to_le_bytes()); // 8 bytes: 2 a spoke, 16 samples
        body[4..8].copy_from_slice(&1000u32.to_le_bytes());
        body.extend_from_slice(&[0b0000_0001, 0x80, 0, 0, 0xFF, 0, 0, 0b10]);
        let spokes = hd_spokes(1.0, SourceId::default(), &framed(HD_SPOKE, &body)).unwrap();
        assert_eq!(spokes.iter().map(|s| s.azimuth_deg).collect::<Vec<_>>(), [10.0, 10.5, 11.0, 11.5]);
        assert_eq!(spokes[0].amplitude.len(), 16);
        let lit =
            |s: &Sweep| s.amplitude.iter().enumerate().filter(|(_, a)| **a == 255).map(|(k, _)| k).collect::<Vec<_>>();
        assert_eq!(lit(&spokes[0]), [0, 15]);
        assert_eq!(lit(&spokes[2]), (0..8).collect::<Vec<_>>());
        assert_eq!(lit(&spokes[3]), [9]);
        assert!(hd_spokes(1.0, SourceId::default(), &framed(HD_SPOKE, &body[..body.len() - 1])).is_none());
    }
}
