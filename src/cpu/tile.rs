//! CPU twin of shaders/tile.wgsl: a thread's pixel of its tile — where it is, whether it is
//! inside the range circle, its ring in integers and its angle from the tiled pixel table.

use super::place::four_r2;
use crate::layout::{Params, TILE_H, TILE_PIXELS, TILE_W};
use crate::raster::PixelTable;

pub struct TilePixel {
    pub inside: bool,
    pub x: u32,
    pub y: u32,
    pub angle: u32,
    pub ring: u32,
}

/// ⌊√q⌋ exactly: the f32 root is within one of it.
pub fn isqrt(q: u32) -> u32 {
    let mut s = (q as f32).sqrt() as u32;
    if s * s > q {
        s -= 1;
    }
    if (s + 1) * (s + 1) <= q {
        s += 1;
    }
    s
}

pub fn tile_pixel(params: &Params, table: &PixelTable, tx: u32, ty: u32, lid: u32) -> TilePixel {
    let x = tx * TILE_W + lid % TILE_W;
    let y = ty * TILE_H + lid / TILE_W;
    // q = 4r² (place.rs): inside is r < size/2 (past the raster's edge is outside too), and the
    // ring ⌊r⌋ = ⌊⌊√q⌋ / 2⌋.
    let q = four_r2(params, x, y, 0, 0);
    let inside = q < params.size * params.size;
    let (mut angle, mut ring) = (0, 0);
    if inside {
        ring = isqrt(q) / 2;
        let across = params.size.div_ceil(TILE_W);
        angle = table.angles[((ty * across + tx) * TILE_PIXELS + lid) as usize];
    }
    TilePixel { inside, x, y, angle, ring }
}
