//! CPU twin of shaders/colorize.wgsl (repaint after a palette change) and of
//! shaders/paint.wgsl (a raster word through the palette into the image).

use super::chunk::for_each_work;
use crate::layout::{Chunk, Group, Params, RASTER_VALID, Sector, TRAIL_SHIFT};
use crate::palette::{NO_DATA, TRAILS};
use crate::raster::PixelTable;
use image::RgbaImage;

pub fn paint(palette: &[u32], image: &mut RgbaImage, x: u32, y: u32, word: u32) {
    let mut colour = palette[NO_DATA];
    if word & RASTER_VALID != 0 {
        let trail = (word >> TRAIL_SHIFT) & 0xFF;
        if trail > word & 0xFF {
            colour = palette[TRAILS + trail as usize];
        } else {
            colour = palette[(word & 0xFF) as usize];
        }
    }
    image.put_pixel(x, y, image::Rgba(colour.to_le_bytes()));
}

#[allow(clippy::too_many_arguments)] // the shader's bindings, in its order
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
    for_each_work(group, sectors, chunks, table, |_, e| {
        let x = e.pixel & 0xFFFF;
        let y = e.pixel >> 16;
        paint(palette, image, x, y, raster[(y * params.size + x) as usize]);
    });
}
