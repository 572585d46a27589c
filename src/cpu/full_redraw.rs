//! CPU twin of shaders/full_redraw.wgsl: the benchmark's full-redraw baseline.

use crate::layout::RedrawParams;
use crate::palette::NO_DATA;
use crate::raster::PixelTable;
use image::RgbaImage;

pub fn full_redraw(
    redraw: &RedrawParams,
    table: &PixelTable,
    polar: &[u32],
    palette: &[u32],
    image: &mut RgbaImage,
) {
    for k in 0..table.len() {
        let pix = table.pixel[k];
        let spoke = (table.angle[k] / redraw.spoke_width).min(redraw.spokes - 1);
        let n = (table.radius[k] * redraw.scale) as u32;
        let mut colour = palette[NO_DATA];
        if n < redraw.samples {
            colour = palette[polar[(spoke * redraw.samples + n) as usize] as usize];
        }
        image.put_pixel(pix & 0xFFFF, pix >> 16, image::Rgba(colour.to_le_bytes()));
    }
}
