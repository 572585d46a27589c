//! CPU twin of shaders/colorize.wgsl (repaint after a palette change) and of
//! shaders/paint.wgsl (a raster word through the palette into the image).

use super::find_sector;
use crate::layout::{Group, Params, RASTER_VALID, Sector};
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
    table: &PixelTable,
    raster: &[u32],
    palette: &[u32],
    image: &mut RgbaImage,
) {
    for gid in 0..group.thread_count {
        let s = &sectors[find_sector(group, sectors, gid)];
        let pix = table.pixel[(s.first + (gid - s.offset)) as usize];
        let x = pix & 0xFFFF;
        let y = pix >> 16;
        paint(palette, image, x, y, raster[(y * params.size + x) as usize]);
    }
}
