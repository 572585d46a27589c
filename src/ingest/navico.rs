//! Navico BR24/3G/4G/HALO spoke frames, as published by radar_pi and mayara: an 8-byte frame
//! header, then spokes of a 24-byte header and 512 bytes of 4-bit samples (low nibble first,
//! 1024 samples), scaled ×17 to the 0–255 amplitude scale.
//!
//! Spoke header (little-endian): 0 header length (24), 1 status, 6–7 large range, 8–9 angle
//! 0..4095 of a turn from the bow, 10–11 heading (valid when no bit outside 0x4FFF is set;
//! 0x4000 = true rather than magnetic; low 12 bits of a turn), 12–13 small range. Range of the
//! last sample: `large == 0x80 ? small / 4 : large · small / 512` metres (3G, 4G, HALO). A BR24
//! has no large range there but a fixed mark (bytes 6–7 = 0x0D 0x0E) and a 24-bit raw range
//! in bytes 12–14: `raw · 10 / √2` metres, as radar_pi and mayara read it (the 4G formula on
//! those bytes would be 0.65 % short).
//! HALO VelocityTrack marks Doppler samples with codes 0x0E (receding) and 0x0F (approaching):
//! they become the sweep's Doppler marks (and stay in the video at their level) — but only
//! from a radar known to be a HALO. To any other Navico radar levels 14 and 15 are just
//! strong echoes, so the model must be known first: the radar's 03 C4 report (129 bytes, on
//! its report group) names it in byte 2 (0 HALO, 1 4G, 8 3G, 0x0F BR24, as radar_pi and
//! mayara read it). Until a report says HALO, no marks are made.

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

/// A Navico radar model, as its 03 C4 report names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// HALO (sends VelocityTrack Doppler codes when it is on).
    Halo,
    /// Broadband 4G.
    FourG,
    /// Broadband 3G.
    ThreeG,
    /// BR24.
    Br24,
}

/// The model a datagram names, when it is a 03 C4 report.
pub fn model_report(payload: &[u8]) -> Option<Model> {
    if payload.len() != 129 || payload[..2] != [0x03, 0xC4] {
        return None;
    }
    match payload[2] {
        0x00 => Some(Model::Halo),
        0x01 => Some(Model::FourG),
        0x08 => Some(Model::ThreeG),
        0x0F => Some(Model::Br24),
        _ => None,
    }
}

/// True when a UDP payload has the shape of a spoke frame.
pub fn is_spoke_frame(payload: &[u8]) -> bool {
    payload.len() >= FRAME_HEADER + SPOKE
        && (payload.len() - FRAME_HEADER).is_multiple_of(SPOKE)
        && payload[FRAME_HEADER] as usize == SPOKE_HEADER
}

/// Bytes 6–7 of a BR24 spoke header: a constant where later models put the large range.
const BR24_MARK: [u8; 2] = [0x0D, 0x0E];

/// The range of a spoke's last sample in metres, from its header `s`; `model`: what the
/// radar's last report said it is (a BR24 is also told by its mark, for a capture without
/// reports).
fn range_m(s: &[u8], model: Option<Model>) -> f32 {
    let le = |k: usize| u16::from_le_bytes([s[k], s[k + 1]]);
    let br24 = model == Some(Model::Br24) || (model.is_none() && s[6..8] == BR24_MARK);
    if br24 {
        let raw = u32::from_le_bytes([s[12], s[13], s[14], 0]);
        return (raw as f64 * 10.0 / std::f64::consts::SQRT_2) as f32;
    }
    let (large, small) = (le(6), le(12));
    if large == 0x80 { small as f32 / 4.0 } else { large as f32 * small as f32 / 512.0 }
}

/// Decodes every spoke of a frame received at `time_s`; `model`: what the radar's last 03 C4
/// report said it is — a HALO's levels 14 and 15 are Doppler codes too, a BR24's range is its
/// own. Spokes with a bad header length are skipped and counted in the second value.
pub fn decode_frame(payload: &[u8], time_s: f64, model: Option<Model>) -> (Vec<Spoke>, u32) {
    let velocity_track = model == Some(Model::Halo);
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
        let (angle, heading) = (le(8), le(10));
        let range_m = range_m(s, model);
        let heading_ok = heading & !0x4FFF == 0;
        let mut marks = Vec::new();
        let mut amplitude = Vec::with_capacity(SAMPLES);
        for &b in &s[SPOKE_HEADER..] {
            for nibble in [b & 0x0F, b >> 4] {
                let motion = match nibble {
                    0x0E if velocity_track => Some(Motion::Receding),
                    0x0F if velocity_track => Some(Motion::Approaching),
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
                selected_range_m: None,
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
