//! Palettes: amplitude (0–255) to sRGB-encoded RGBA8, the no-data colour, and 256 trail
//! colours (a trail's level, 0–255, from the screen's background to the palette's trail hue).
//!
//! Packed low byte first (r | g<<8 | b<<16 | a<<24), the layout WGSL's `unpack4x8unorm` reads.

use crate::config::PaletteKind;

/// Entries in a palette buffer: 256 amplitude colours, no-data, 256 trail colours.
pub(crate) const PALETTE_LEN: usize = 513;
/// Index of the no-data colour.
pub(crate) const NO_DATA: usize = 256;
/// Index of the first trail colour.
pub const TRAILS: usize = 257;

pub(crate) fn pack(rgba: [u8; 4]) -> u32 {
    u32::from_le_bytes(rgba)
}

/// The palette table for `kind`, with echoes below `gain_threshold` shown as the screen's
/// background (the operator's gain: weak returns and noise drop out of sight, the raster
/// keeps them).
pub(crate) fn palette_with_gain(kind: PaletteKind, gain_threshold: u8) -> Vec<u32> {
    let mut p = palette(kind);
    let background = p[0];
    for colour in p.iter_mut().take(gain_threshold as usize) {
        *colour = background;
    }
    p
}

/// The palette table for `kind`.
pub fn palette(kind: PaletteKind) -> Vec<u32> {
    let mut p = vec![0u32; PALETTE_LEN];
    for (v, colour) in p.iter_mut().take(256).enumerate() {
        *colour = pack(match kind {
            PaletteKind::Gray => [v as u8, v as u8, v as u8, 255],
            PaletteKind::Day => ramp(v as f32 / 255.0, &DAY),
            PaletteKind::Dusk => ramp(v as f32 / 255.0, &DUSK),
            PaletteKind::Night => ramp(v as f32 / 255.0, &NIGHT),
        });
    }
    // No-data is transparent in every palette: the caller's background shows through.
    p[NO_DATA] = pack([0, 0, 0, 0]);
    // Trails in a hue of their own, never as bright as an echo: blue on the gray and day
    // screens, dim purple at night.
    let (background, hue) = match kind {
        PaletteKind::Gray => ([0, 0, 0], [70, 130, 230]),
        PaletteKind::Day => (DAY[0].1, [90, 170, 255]),
        PaletteKind::Dusk => (DUSK[0].1, [70, 110, 180]),
        PaletteKind::Night => (NIGHT[0].1, [110, 40, 110]),
    };
    for t in 0..256 {
        let f = t as f32 / 255.0;
        let mix = |k: usize| (background[k] as f32 + (hue[k] as f32 - background[k] as f32) * f).round() as u8;
        p[TRAILS + t] = pack([mix(0), mix(1), mix(2), 255]);
    }
    p
}

/// Piecewise-linear colour ramp over stops (position, rgb).
fn ramp(t: f32, stops: &[(f32, [u8; 3])]) -> [u8; 4] {
    let mut k = 0;
    while k + 2 < stops.len() && t > stops[k + 1].0 {
        k += 1;
    }
    let (t0, c0) = stops[k];
    let (t1, c1) = stops[k + 1];
    let f = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    let mix = |a: u8, b: u8| (a as f32 + (b as f32 - a as f32) * f).round() as u8;
    [mix(c0[0], c1[0]), mix(c0[1], c1[1]), mix(c0[2], c1[2]), 255]
}

// Day: a dark blue screen, echoes through green and yellow to red (what radar_pi users know).
const DAY: [(f32, [u8; 3]); 4] = [(0.0, [0, 16, 48]), (0.25, [0, 160, 64]), (0.6, [255, 220, 0]), (1.0, [255, 40, 0])];
// Dusk: a dark slate screen, echoes green to amber, dimmer than day.
const DUSK: [(f32, [u8; 3]); 4] =
    [(0.0, [12, 18, 26]), (0.3, [30, 120, 60]), (0.7, [200, 170, 40]), (1.0, [230, 90, 20])];
// Night: black to dim red and amber, nothing bright enough to spoil night vision.
const NIGHT: [(f32, [u8; 3]); 3] = [(0.0, [0, 0, 0]), (0.5, [110, 20, 0]), (1.0, [200, 110, 0])];
