//! CPU twin of shaders/scan_convert.wgsl: azimuth-interpolated scan conversion of one group,
//! each pixel painted as it is written.

use super::colorize::paint;
use super::find_sector;
use crate::layout::{Group, Params, RASTER_VALID, SECTOR_NO_DATA, Sector};
use crate::raster::PixelTable;
use image::RgbaImage;

const INTERP_HOLD: u32 = 1;
const INTERP_AVERAGE: u32 = 2;

/// Marks "beyond the sweep's last sample" (real samples are 0-255).
const NO_SAMPLE: u32 = u32::MAX;

/// The strongest despeckled sample under the pixel: its ring [radius − ½, radius + ½) px can
/// cover many sample cells at long display ranges, and a small echo must not fall between
/// pixels. NO_SAMPLE beyond the sweep's last sample.
fn peak(params: &Params, despeckled: &[u32], slot: u32, radius: f32, scale: f32) -> u32 {
    let first = ((radius - 0.5).max(0.0) * scale) as u32;
    if first >= params.samples {
        return NO_SAMPLE;
    }
    let end = (((radius + 0.5) * scale).ceil() as u32)
        .max(first + 1)
        .min(params.samples);
    let mut v = 0;
    for n in first..end {
        v = v.max(despeckled[(slot * params.samples + n) as usize]);
    }
    v
}

fn interpolate(params: &Params, s: &Sector, angle: u32, radius: f32, despeckled: &[u32]) -> u32 {
    // The nearest drawn sweep i: β + i·δ for i < N, or the real sweep α = β + span for i = N.
    let d = angle.wrapping_sub(s.beta);
    let last = (s.divisions - 1) * s.delta;
    let mut i = s.divisions;
    if 2 * d < last + s.span {
        i = d / s.delta;
        if (d - i * s.delta) * 2 >= s.delta {
            i += 1;
        }
        i = i.min(s.divisions - 1);
    }
    let mut a = peak(params, despeckled, s.slot_a, radius, s.scale_a);
    let mut b = peak(params, despeckled, s.slot_b, radius, s.scale_b);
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
        _ => (b * (n - i) + a * i + n / 2) / n,
    };
    RASTER_VALID | v
}

#[allow(clippy::too_many_arguments)] // the shader's bindings, in its order
pub fn scan_convert(
    params: &Params,
    group: &Group,
    sectors: &[Sector],
    table: &PixelTable,
    despeckled: &[u32],
    raster: &mut [u32],
    palette: &[u32],
    image: &mut RgbaImage,
) {
    for gid in 0..group.thread_count {
        let s = &sectors[find_sector(group, sectors, gid)];
        let k = (s.first + (gid - s.offset)) as usize;
        let pix = table.pixel[k];
        let x = pix & 0xFFFF;
        let y = pix >> 16;
        let mut word = 0;
        if s.kind != SECTOR_NO_DATA {
            word = interpolate(params, s, table.angle[k], table.radius[k], despeckled);
        }
        raster[(y * params.size + x) as usize] = word;
        paint(palette, image, x, y, word);
    }
}
