//! Navico BR24/3G/4G/HALO spoke frames, as published by radar_pi and mayara: an 8-byte frame
//! header, then spokes of a 24-byte header and 512 bytes of 4-bit samples (low nibble first,
//! 1024 samples), scaled ×17 to the 0–255 amplitude scale.
//!
//! Spoke header (little-endian): 0 header length (24), 1 status, 6–7 large range, 8–9 angle
//! 0..4095 of a turn from the bow, 10–11 heading (valid when no bit outside 0x4FFF is set;
//! 0x4000 = true rather than magnetic; low 12 bits of a turn), 12–13 small range. Range of the
//! last sample: `large == 0x80 ? small / 4 : large · small / 512` metres.
//! HALO VelocityTrack marks Doppler samples with codes 0x0E (receding) and 0x0F (approaching).

use crate::sweep::{DopplerMark, Motion, Sweep};

const FRAME_HEADER: usize = 8;
const SPOKE_HEADER: usize = 24;
const SPOKE: usize = SPOKE_HEADER + 512;
/// Samples per spoke.
pub const SAMPLES: usize = 1024;

/// Doppler codes seen in a spoke (HALO VelocityTrack).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DopplerCodes {
    pub receding: u32,
    pub approaching: u32,
}

/// A decoded spoke.
#[derive(Clone, Debug, PartialEq)]
pub struct Spoke {
    pub sweep: Sweep,
    /// Whether the heading field is true (not magnetic); None without a heading.
    pub heading_true: Option<bool>,
    pub doppler: DopplerCodes,
}

/// True when a UDP payload has the shape of a spoke frame.
pub fn is_spoke_frame(payload: &[u8]) -> bool {
    payload.len() >= FRAME_HEADER + SPOKE
        && (payload.len() - FRAME_HEADER).is_multiple_of(SPOKE)
        && payload[FRAME_HEADER] as usize == SPOKE_HEADER
}

/// Decodes every spoke of a frame received at `time_s`. Spokes with a bad header length are
/// skipped and counted in the second value.
pub fn decode_frame(payload: &[u8], time_s: f64) -> (Vec<Spoke>, u32) {
    let mut spokes = Vec::new();
    let mut bad = 0;
    if payload.len() < FRAME_HEADER {
        return (spokes, 1);
    }
    for s in payload[FRAME_HEADER..].chunks(SPOKE) {
        if s.len() != SPOKE || s[0] as usize != SPOKE_HEADER {
            bad += 1;
            continue;
        }
        let le = |k: usize| u16::from_le_bytes([s[k], s[k + 1]]);
        let (large, angle, heading, small) = (le(6), le(8), le(10), le(12));
        let range_m = if large == 0x80 { small as f32 / 4.0 } else { large as f32 * small as f32 / 512.0 };
        let heading_ok = heading & !0x4FFF == 0;
        let mut doppler = DopplerCodes::default();
        let mut marks = Vec::new();
        let mut amplitude = Vec::with_capacity(SAMPLES);
        for &b in &s[SPOKE_HEADER..] {
            for nibble in [b & 0x0F, b >> 4] {
                let motion = match nibble {
                    0x0E => Some(Motion::Receding),
                    0x0F => Some(Motion::Approaching),
                    _ => None,
                };
                if let Some(motion) = motion {
                    match motion {
                        Motion::Receding => doppler.receding += 1,
                        Motion::Approaching => doppler.approaching += 1,
                    }
                    marks.push(DopplerMark { sample: amplitude.len() as u16, motion });
                }
                // A coded sample is a strong echo as well: it stays in the video at its level.
                amplitude.push(nibble * 17);
            }
        }
        spokes.push(Spoke {
            sweep: Sweep {
                time_s,
                azimuth_deg: (angle % 4096) as f32 * 360.0 / 4096.0,
                heading_deg: heading_ok.then(|| (heading & 0x0FFF) as f32 * 360.0 / 4096.0),
                range_m,
                amplitude,
                iq: None,
                doppler: marks,
            },
            heading_true: heading_ok.then_some(heading & 0x4000 != 0),
            doppler,
        });
    }
    (spokes, bad)
}

/// Everything a capture holds for the display: spokes in order, NMEA text, what was skipped.
pub struct Capture {
    pub spokes: Vec<Spoke>,
    /// NMEA 0183 payloads (UDP datagrams starting with '$' or '!'), concatenated.
    pub nmea: String,
    pub pcap: super::pcap::PcapStats,
    /// Spokes with a bad header, skipped.
    pub bad_spokes: u32,
}

impl Capture {
    pub fn summary(&self) -> String {
        format!("{}; {} spokes ({} bad, skipped)", self.pcap.summary(), self.spokes.len(), self.bad_spokes)
    }

    /// Spokes per rotation the radar sends: a turn over the commonest angle step between
    /// consecutive spokes (frames lost in capture do not change it).
    pub fn spokes_per_rotation(&self) -> Option<usize> {
        let mut steps: Vec<u32> = self
            .spokes
            .windows(2)
            .map(|w| {
                ((w[1].sweep.azimuth_deg - w[0].sweep.azimuth_deg).rem_euclid(360.0) / 360.0 * 4096.0).round() as u32
            })
            .filter(|&s| s > 0)
            .collect();
        steps.sort_unstable();
        let step = *steps.get(steps.len() / 2)?;
        Some(4096 / step as usize)
    }

    /// Rotations per minute, from the times of the passes of the bow.
    pub fn rpm(&self) -> Option<f64> {
        let times: Vec<f64> = (1..self.spokes.len())
            .filter(|&k| self.spokes[k].sweep.azimuth_deg + 180.0 < self.spokes[k - 1].sweep.azimuth_deg)
            .map(|k| self.spokes[k].sweep.time_s)
            .collect();
        (times.len() >= 2).then(|| 60.0 * (times.len() - 1) as f64 / (times[times.len() - 1] - times[0]))
    }
}

/// Reads a capture (pcap, plain or gzip) for its Navico spokes and NMEA text.
pub fn read_capture(path: &std::path::Path) -> Result<Capture, String> {
    let (datagrams, pcap) = super::pcap::read(path)?;
    let mut capture = Capture { spokes: Vec::new(), nmea: String::new(), pcap, bad_spokes: 0 };
    for d in &datagrams {
        if is_spoke_frame(&d.payload) {
            let (spokes, bad) = decode_frame(&d.payload, d.time_s);
            capture.spokes.extend(spokes);
            capture.bad_spokes += bad;
        } else if matches!(d.payload.first(), Some(b'$' | b'!')) {
            capture.nmea.push_str(&String::from_utf8_lossy(&d.payload));
            capture.nmea.push('\n');
        }
    }
    Ok(capture)
}
