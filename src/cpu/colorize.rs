//! CPU twin of shaders/colorize.wgsl (repaint after a palette change) and of
//! shaders/paint.wgsl (a raster word through the palette into the image).

use super::place::place;
use super::tile::tile_pixels;
use super::words::Words;
use super::words::dispatch;
use crate::layout::{Params, RASTER_VALID, TRAIL_SHIFT};
use crate::palette::{NO_DATA, TRAILS};
use crate::raster::PixelTable;

/// `image` holds a pixel a word (RGBA8, low byte first, as the palette), `size` to a row.
/// The colour's index chosen first, the palette read once (as the shader does).
pub fn paint(palette: &[u32], image: &Words, size: u32, x: u32, y: u32, word: u32) {
    let mut i = NO_DATA;
    if word & RASTER_VALID != 0 {
        let level = (word & 0xFF) as usize;
        let trail = ((word >> TRAIL_SHIFT) & 0xFF) as usize;
        i = if trail > level { TRAILS + trail } else { level };
    }
    image.set((y * size + x) as usize, palette[i]);
}

/// Repaints every pixel the table draws, a tile at a time (the shader's grid of workgroups, on
/// all cores).
pub fn colorize(params: &Params, table: &PixelTable, raster: &Words, palette: &[u32], image: &Words) {
    let (across, down) = table.grid();
    dispatch(down, 2, |ty| {
        for tx in 0..across {
            tile_pixels(params, table, tx, ty, |t| {
                if !t.inside {
                    return;
                }
                let p = place(params, t.x, t.y);
                if p.inside {
                    paint(palette, image, params.size, p.x, p.y, raster.get((p.y * params.size + p.x) as usize));
                }
            });
        }
    });
}
