//! CPU twin of shaders/colorize.wgsl (repaint after a palette change) and of
//! shaders/paint.wgsl (a raster word through the palette into the image).

use crate::layout::{Chunk, Group, Params, RASTER_VALID, Sector, WORKGROUP};
use crate::palette::NO_DATA;
use crate::raster::PixelTable;
use image::RgbaImage;

pub fn paint(palette: &[u32], image: &mut RgbaImage, x: u32, y: u32, word: u32) {
    let mut colour = palette[NO_DATA];
    if word & RASTER_VALID != 0 {
        colour = palette[(word & 0xFF) as usize];
    }
    image.put_pixel(x, y, image::Rgba(colour.to_le_bytes()));
}

pub fn colorize(
    params: &Params,
    group: &Group,
    sectors: &[Sector],
    chunks: &[Chunk],
    table: &PixelTable,
    raster: &[u32],
    palette: &[u32],
    image: &mut RgbaImage,
) {
    for workgroup in 0..group.chunk_count {
        let c = chunks[(group.first_chunk + workgroup) as usize];
        let s = &sectors[c.sector as usize];
        for lid in 0..WORKGROUP {
            let local = c.start + lid;
            if local >= s.count {
                break;
            }
            let pixel = table.entries[(s.first + local) as usize].pixel;
            let x = pixel & 0xFFFF;
            let y = pixel >> 16;
            paint(palette, image, x, y, raster[(y * params.size + x) as usize]);
        }
    }
}
