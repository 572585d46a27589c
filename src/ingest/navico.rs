//! Navico BR24/3G/4G/HALO spoke frames, as published by radar_pi and mayara: an 8-byte frame
//! header, then spokes of a 24-byte header and 512 bytes of 4-bit samples (low nibble first,
//! 1024 samples), scaled ×17 to the 0–255 amplitude scale.
//!
//! Spoke header (little-endian): 0 header length (24), 1 status, 6–7 large range, 8–9 angle
//! 0..4095 of a turn from the bow, 10–11 heading (valid when no bit outside 0x4FFF is set;
//! 0x4000 = true rather than magnetic; low 12 bits of a turn), 12–13 small range. Range of the
//! last sample: `large == 0x80 ? small / 4 : large · small / 512` metres.
//! HALO VelocityTrack marks Doppler samples with codes 0x0E (receding) and 0x0F (approaching):
//! they become the sweep's Doppler marks (and stay in the video at their level).

use crate::sweep::{DopplerMark, Motion, Sweep};

const FRAME_HEADER: usize = 8;
const SPOKE_HEADER: usize = 24;
const SPOKE: usize = SPOKE_HEADER + 512;
/// Samples per spoke.
pub const SAMPLES: usize = 1024;

/// A decoded spoke.
#[derive(Clone, Debug, PartialEq)]
pub struct Spoke {
    /// The spoke as a sweep.
    pub sweep: Sweep,
    /// Whether the heading field is true (not magnetic); None without a heading.
    pub heading_true: Option<bool>,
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
                source: Default::default(),
            },
            heading_true: heading_ok.then_some(heading & 0x4000 != 0),
        });
    }
    (spokes, bad)
}
