//! CPU twin of shaders/tile.wgsl: a tile's pixels as its threads find them — where each is,
//! whether it is inside the range circle, its ring in integers and its angle from the tiled
//! pixel table (a shader thread reads four pixels' angles at once, `tile_angles`; here each
//! pixel reads its own) — walked row by row, so the ring is stepped rather than rooted.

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

/// The tile's pixels row by row (the shader's pixel k), each as tile.wgsl's `tile_pixel` finds
/// it, the ring stepped along each row instead of a square root a pixel (the root was a sixth
/// to a quarter of the CPU scan conversion's time). Neighbours' rings differ by at most one,
/// and the step keeps 4·ring² ≤ q < 4·(ring + 1)², which is ⌊⌊√q⌋ / 2⌋ exactly.
pub fn tile_pixels(params: &Params, table: &PixelTable, tx: u32, ty: u32, mut pixel: impl FnMut(TilePixel)) {
    let across = params.size.div_ceil(TILE_W);
    let first = ((ty * across + tx) * TILE_PIXELS) as usize;
    // The tile's angles sliced once, so that a pixel's read is checked against them rather
    // than the whole table (3 % of a CPU rotation's instructions). A tile of the table's grid
    // has them all.
    let Some(angles) = table.angles.get(first..first + TILE_PIXELS as usize) else {
        return;
    };
    for row in 0..TILE_H {
        let y = ty * TILE_H + row;
        let mut ring = 0;
        for col in 0..TILE_W {
            let x = tx * TILE_W + col;
            // q = 4r² (place.rs): inside is r < size/2 (past the raster's edge is outside too).
            let q = four_r2(params, x, y, 0, 0);
            if col == 0 {
                ring = isqrt(q) / 2;
            } else {
                ring = step_ring(ring, q);
            }
            let inside = q < params.size * params.size;
            let mut t = TilePixel { inside, x, y, angle: 0, ring: 0 };
            if inside {
                t.ring = ring;
                t.angle = angles[(row * TILE_W + col) as usize];
            }
            pixel(t);
        }
    }
}

/// ⌊√q / 2⌋ from a neighbour's, which differs from it by at most one: both tests are made and
/// added, without a branch (the two loops' branches, taken as often as not, cost a CPU
/// rotation about 6 %).
fn step_ring(ring: u32, q: u32) -> u32 {
    let up = (4 * (ring + 1) * (ring + 1) <= q) as u32;
    let down = (4 * ring * ring > q) as u32;
    ring + up - down
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::RasterGeometry;

    /// The stepped ring is the shader's ⌊⌊√q⌋ / 2⌋ at every pixel, odd and even sizes.
    #[test]
    fn stepped_rings_are_the_square_roots() {
        for size in [1, 2, 15, 16, 17, 255, 512, 1001] {
            let geometry = RasterGeometry { size, display_range_m: 1000.0 };
            let table = PixelTable::new(&geometry);
            let params = Params { size, ..bytemuck::Zeroable::zeroed() };
            let (across, down) = table.grid();
            for ty in 0..down {
                for tx in 0..across {
                    tile_pixels(&params, &table, tx, ty, |t| {
                        let want = isqrt(four_r2(&params, t.x, t.y, 0, 0)) / 2;
                        assert!(!t.inside || t.ring == want, "size {size} pixel ({}, {})", t.x, t.y);
                    });
                }
            }
        }
    }
}
