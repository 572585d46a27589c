//! CPU twin of shaders/scan_convert.wgsl: azimuth-interpolated scan conversion of one group,
//! each pixel painted as it is written (with its trail when trails are on).

use super::chunk::for_each_work;
use super::colorize::paint;
use crate::layout::{Chunk, Group, NO_SAMPLE, Params, RASTER_VALID, SECTOR_NO_DATA, Sector, TRAIL_SHIFT};
use crate::raster::PixelTable;
use image::RgbaImage;

const INTERP_HOLD: u32 = 1;
const INTERP_AVERAGE: u32 = 2;

#[allow(clippy::manual_div_ceil)] // written as the WGSL is
fn interpolate(params: &Params, s: &Sector, angle: u32, radius: f32, despeckled: &[u32]) -> u32 {
    // The nearest drawn sweep i: β + i·δ for i < N, or the real sweep α = β + span for i = N.
    let d = angle.wrapping_sub(s.beta);
    // δ is a power of two: i = round(d / δ) by shifts.
    let last = (s.divisions - 1) << s.shift;
    let mut i = s.divisions;
    if 2 * d < last + s.span {
        i = (d >> s.shift) + ((d >> (s.shift - 1)) & 1);
        i = i.min(s.divisions - 1);
    }
    let ring = radius as u32;
    let mut a = despeckled[(s.slot_a * params.rings + ring) as usize];
    let mut b = despeckled[(s.slot_b * params.rings + ring) as usize];
    if a == NO_SAMPLE && b == NO_SAMPLE {
        return 0;
    }
    if a == NO_SAMPLE {
        a = b;
    }
    if b == NO_SAMPLE {
        b = a;
    }
    let n = s.divisions;
    let v = match params.interp {
        INTERP_HOLD => {
            if i == n {
                a
            } else {
                b
            }
        }
        INTERP_AVERAGE => {
            if i == 0 {
                b
            } else if i == n {
                a
            } else {
                (a + b + 1) / 2
            }
        }
        _ => {
            // b + i·(a−b)/N in 16-bit fixed point, kept between a and b.
            let t = b as i32 + (((a as i32 - b as i32) * (i * s.weight) as i32 + 32768) >> 16);
            t.clamp(a.min(b) as i32, a.max(b) as i32) as u32
        }
    };
    RASTER_VALID | v
}

// Trails: where the new word is weaker than what this pixel showed a rotation ago (its level
// or its trail), it keeps that, faded by the persistence, as its trail.
fn with_trail(params: &Params, word: u32, old: u32) -> u32 {
    if params.trails == 0 || word & RASTER_VALID == 0 {
        return word;
    }
    let mut old_level = 0;
    if old & RASTER_VALID != 0 {
        old_level = old & 0xFF;
    }
    let old_trail = (old >> TRAIL_SHIFT) & 0xFF;
    let faded = (old_level.max(old_trail) * params.trails) >> 8;
    if faded > word & 0xFF {
        return word | (faded << TRAIL_SHIFT);
    }
    word
}

#[allow(clippy::too_many_arguments)] // the shader's bindings, in its order
pub fn scan_convert(
    params: &Params,
    group: &Group,
    sectors: &[Sector],
    chunks: &[Chunk],
    table: &PixelTable,
    despeckled: &[u32],
    raster: &mut [u32],
    palette: &[u32],
    image: &mut RgbaImage,
) {
    for_each_work(group, sectors, chunks, table, |s, e| {
        let x = e.pixel & 0xFFFF;
        let y = e.pixel >> 16;
        let mut word = 0;
        if s.kind != SECTOR_NO_DATA {
            word = interpolate(params, s, e.angle, e.radius, despeckled);
        }
        let at = (y * params.size + x) as usize;
        word = with_trail(params, word, raster[at]);
        raster[at] = word;
        paint(palette, image, x, y, word);
    });
}
