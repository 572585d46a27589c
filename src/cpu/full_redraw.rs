//! CPU twin of shaders/full_redraw.wgsl: the benchmark's full-redraw baseline.

use crate::layout::RedrawParams;
use crate::palette::NO_DATA;
use image::RgbaImage;
use std::f32::consts::TAU;

pub fn full_redraw(redraw: &RedrawParams, polar: &[u32], palette: &[u32], image: &mut RgbaImage) {
    let c = redraw.size as f32 * 0.5;
    for y in 0..redraw.size {
        for x in 0..redraw.size {
            let dx = x as f32 + 0.5 - c;
            let dy = y as f32 + 0.5 - c;
            let r = (dx * dx + dy * dy).sqrt();
            let mut colour = palette[NO_DATA];
            if r < c {
                let mut turns = dx.atan2(-dy) / TAU;
                if turns < 0.0 {
                    turns += 1.0;
                }
                let spoke = ((turns * redraw.spokes as f32) as u32).min(redraw.spokes - 1);
                let n = (r * redraw.scale) as u32;
                if n < redraw.samples {
                    colour = palette[polar[(spoke * redraw.samples + n) as usize] as usize];
                }
            }
            image.put_pixel(x, y, image::Rgba(colour.to_le_bytes()));
        }
    }
}
