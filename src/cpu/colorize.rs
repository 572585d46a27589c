//! CPU twin of shaders/colorize.wgsl (repaint after a palette change) and of
//! shaders/paint.wgsl (a raster word through the palette into the image).

use super::pitch::row_pitch;
use super::place::place;
use super::tile::tile_pixels;
use super::words::Words;
use super::words::dispatch;
use crate::layout::{Params, RASTER_VALID, TRAIL_SHIFT};
use crate::palette::{NO_DATA, PALETTE_LEN, TRAILS};
use crate::raster::PixelTable;

/// The palette as the CPU stages read it: of its fixed length, so that an index that cannot
/// pass its end is not tested at every pixel.
pub(crate) type Palette = [u32; PALETTE_LEN];

/// The palette's colours (`palette::palette`'s table, always `PALETTE_LEN` long) as a `Palette`.
pub(crate) fn palette_table(colours: &[u32]) -> Box<Palette> {
    let mut table = Box::new([0; PALETTE_LEN]);
    for (slot, &colour) in table.iter_mut().zip(colours) {
        *slot = colour;
    }
    table
}

/// `image` holds a pixel a word (RGBA8, low byte first, as the palette); `at` is the pixel's.
/// The colour's index chosen first, the palette read once (as the shader does).
pub(crate) fn paint(palette: &Palette, image: &Words, at: usize, word: u32) {
    let mut i = NO_DATA;
    if word & RASTER_VALID != 0 {
        let level = (word & 0xFF) as usize;
        let trail = ((word >> TRAIL_SHIFT) & 0xFF) as usize;
        i = if trail > level { TRAILS + trail } else { level };
    }
    image.set(at, palette[i]);
}

/// Repaints every pixel the table draws, a tile at a time (the shader's grid of workgroups, on
/// all cores).
pub(crate) fn colorize(params: &Params, table: &PixelTable, raster: &Words, palette: &Palette, image: &Words) {
    let (across, down) = table.grid();
    let pitch = row_pitch(params.size);
    dispatch(down, 2, |ty| {
        for tx in 0..across {
            tile_pixels(params, table, tx, ty, |t| {
                if !t.inside {
                    return;
                }
                let p = place(params, t.x, t.y);
                if p.inside {
                    let at = (p.y * pitch + p.x) as usize;
                    paint(palette, image, at, raster.get(at));
                }
            });
        }
    });
}
