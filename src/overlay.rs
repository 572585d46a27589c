//! The Doppler overlays of `render --doppler`: each target of the last scan marked in the
//! colour of its compensated radial velocity — approaching warm (yellow to red), receding cool
//! (cyan to blue), full colour at the unambiguous velocity — with a legend bar and its scale;
//! or, for a radar that measures Doppler itself (HALO VelocityTrack), its marked samples in
//! the same two hues. Drawn on the CPU over the finished raster (a few targets, a sparse
//! layer; the PPI itself stays on the GPU).

use crate::config::Orientation;
use crate::doppler::processor::TargetRow;
use crate::raster::RasterGeometry;
use crate::sweep::{Motion, Sweep};
use image::{Rgba, RgbaImage};

/// The colour of a radial velocity (receding positive) on a scale of ±`v_max`: white at rest,
/// through yellow to red approaching, through cyan to blue receding.
pub fn velocity_colour(v: f64, v_max: f64) -> [u8; 3] {
    let t = (v / v_max).clamp(-1.0, 1.0);
    let mix = |a: [f64; 3], b: [f64; 3], f: f64| [0, 1, 2].map(|i| (a[i] + (b[i] - a[i]) * f).round() as u8);
    let (mid, end) =
        if t < 0.0 { ([255.0, 220.0, 40.0], [255.0, 30.0, 0.0]) } else { ([40.0, 220.0, 255.0], [30.0, 60.0, 255.0]) };
    let f = t.abs();
    if f < 0.5 { mix([235.0, 235.0, 235.0], mid, f * 2.0) } else { mix(mid, end, f * 2.0 - 1.0) }
}

/// 3×5 glyphs, one row per string of bits, for the legend's numbers and units.
fn glyph(c: char) -> Option<[u8; 5]> {
    Some(match c {
        '0' => [0b111, 0b101, 0b101, 0b101, 0b111],
        '1' => [0b010, 0b110, 0b010, 0b010, 0b111],
        '2' => [0b111, 0b001, 0b111, 0b100, 0b111],
        '3' => [0b111, 0b001, 0b111, 0b001, 0b111],
        '4' => [0b101, 0b101, 0b111, 0b001, 0b001],
        '5' => [0b111, 0b100, 0b111, 0b001, 0b111],
        '6' => [0b111, 0b100, 0b111, 0b101, 0b111],
        '7' => [0b111, 0b001, 0b010, 0b010, 0b010],
        '8' => [0b111, 0b101, 0b111, 0b101, 0b111],
        '9' => [0b111, 0b101, 0b111, 0b001, 0b111],
        '+' => [0b000, 0b010, 0b111, 0b010, 0b000],
        '-' => [0b000, 0b000, 0b111, 0b000, 0b000],
        '.' => [0b000, 0b000, 0b000, 0b000, 0b010],
        'k' => [0b100, 0b101, 0b110, 0b101, 0b101],
        'n' => [0b000, 0b110, 0b101, 0b101, 0b101],
        ' ' => [0; 5],
        _ => return None,
    })
}

/// Writes `text` with its top-left at (x, y), `scale` pixels per glyph pixel.
pub(crate) fn text(image: &mut RgbaImage, x: i64, y: i64, scale: i64, text: &str, colour: [u8; 3]) {
    for (k, c) in text.chars().enumerate() {
        let Some(rows) = glyph(c) else { continue };
        for (r, bits) in rows.iter().enumerate() {
            for col in 0..3 {
                if bits >> (2 - col) & 1 == 1 {
                    fill(image, x + (k as i64 * 4 + col) * scale, y + r as i64 * scale, scale, scale, colour);
                }
            }
        }
    }
}

pub(crate) fn fill(image: &mut RgbaImage, x: i64, y: i64, w: i64, h: i64, colour: [u8; 3]) {
    for yy in y.max(0)..(y + h).min(image.height() as i64) {
        for xx in x.max(0)..(x + w).min(image.width() as i64) {
            image.put_pixel(xx as u32, yy as u32, Rgba([colour[0], colour[1], colour[2], 255]));
        }
    }
}

/// Marks the rows' targets (valid estimates only) and draws the legend, in knots.
pub fn draw_doppler(
    image: &mut RgbaImage,
    geometry: &RasterGeometry,
    orientation: Orientation,
    rows: &[TargetRow],
    v_max: f64,
) {
    let radius = (image.width() as i64 / 128).max(3);
    for r in rows.iter().filter(|r| r.valid) {
        let theta = match orientation {
            Orientation::NorthUp => r.bearing_deg,
            Orientation::HeadUp => r.azimuth_deg,
        };
        let (x, y) = geometry.echo_position(r.range_m, theta);
        let colour = velocity_colour(r.v_comp_mps, v_max);
        for dy in -radius..=radius {
            for dx in -radius..=radius {
                let d2 = dx * dx + dy * dy;
                // A ring with a dark rim, so it reads on land and sea alike.
                if d2 <= radius * radius && d2 >= (radius - 2).max(0).pow(2) {
                    fill(image, x as i64 + dx, y as i64 + dy, 1, 1, colour);
                } else if d2 <= (radius + 1) * (radius + 1) && d2 > radius * radius {
                    fill(image, x as i64 + dx, y as i64 + dy, 1, 1, [0, 0, 0]);
                }
            }
        }
    }
    // Legend: a bar from −v_max (approaching, left) to +v_max (receding, right), in knots.
    let scale = (image.width() as i64 / 256).max(1);
    let (w, h) = (image.width() as i64 / 3, 6 * scale);
    let (x0, y0) = (4 * scale, image.height() as i64 - h - 12 * scale);
    fill(image, x0 - scale, y0 - scale, w + 2 * scale, h + 10 * scale, [0, 0, 0]);
    for i in 0..w {
        let v = (i as f64 / (w - 1).max(1) as f64 * 2.0 - 1.0) * v_max;
        fill(image, x0 + i, y0, 1, h, velocity_colour(v, v_max));
    }
    let knots = v_max * 3600.0 / 1852.0;
    let label_y = y0 + h + 2 * scale;
    text(image, x0, label_y, scale, &format!("-{knots:.0}"), [255, 255, 255]);
    text(image, x0 + w / 2 - 2 * scale, label_y, scale, "0", [255, 255, 255]);
    let label = format!("+{knots:.0} kn");
    text(image, x0 + w - 4 * scale * label.len() as i64, label_y, scale, &label, [255, 255, 255]);
}

/// Colour of a sample the radar marked approaching (warm) or receding (cool), as the
/// velocity overlay's ends.
pub fn mark_colour(motion: Motion) -> [u8; 3] {
    match motion {
        Motion::Approaching => [255, 200, 0],
        Motion::Receding => [0, 200, 255],
    }
}

/// Draws the radar's own Doppler layer (HALO VelocityTrack marks) of `sweeps` over the
/// image; returns the number of marked samples drawn.
pub fn draw_doppler_marks(
    image: &mut RgbaImage,
    geometry: &RasterGeometry,
    orientation: Orientation,
    sweeps: &[Sweep],
) -> usize {
    let mut drawn = 0;
    for s in sweeps.iter().filter(|s| !s.doppler.is_empty()) {
        let theta = match orientation {
            Orientation::NorthUp => s.azimuth_deg as f64 + s.heading_deg.unwrap_or(0.0) as f64,
            Orientation::HeadUp => s.azimuth_deg as f64,
        };
        let cell = s.range_m as f64 / s.amplitude.len().max(1) as f64;
        for m in &s.doppler {
            let (x, y) = geometry.echo_position((m.sample as f64 + 0.5) * cell, theta);
            let c = geometry.radius_px();
            if (x - c).hypot(y - c) < c {
                fill(image, x as i64, y as i64, 1, 1, mark_colour(m.motion));
                drawn += 1;
            }
        }
    }
    drawn
}
