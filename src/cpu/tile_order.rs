//! The CPU's order for drawing a tile: its pixels inside the range circle sorted by angle,
//! found once a display from `tile_pixels` (so each pixel is where, and on the ring, the
//! shader's thread finds it). A shader thread looks its pixel's sector up in the group's table;
//! walked in angle order, the CPU steps from one sector to the next instead, and stops where
//! the group's sectors end, so a tile on a group's edge walks only its pixels in the group
//! (`scan_convert::draw_tile`; docs/BENCHMARKS.md has the figures). The picture is the same: a
//! pixel's word depends on its position, ring, angle and sector, not on the order of drawing.

use super::tile::tile_pixels;
use crate::layout::{Params, TILE_H, TILE_PIXELS, TILE_W};
use crate::raster::PixelTable;
use rayon::prelude::*;

// An entry keeps the pixel's index in its tile in its low byte.
const _: () = assert!(TILE_PIXELS <= 256);

/// Each tile's inside pixels by angle (`TileOrder::tile`): eight bytes a raster pixel.
pub(crate) struct TileOrder {
    /// `TILE_PIXELS` entries a tile (in the table's order of tiles), the first `counts[tile]` of
    /// them used: `ring << 8 | k` for pixel k of the tile (row by row), by the pixel's angle.
    entries: Vec<Entry>,
    /// The entries' angles (the pixel table's), beside them: read in order, where the table's
    /// by k would be gathered.
    angles: Vec<u32>,
    counts: Vec<u16>,
    /// Each tile's lowest ring's word (ring / 4).
    first_words: Vec<u16>,
    blocks_hold_rings: bool,
    across: u32,
}

/// A tile's pixels inside the circle by angle (`TileOrder::tile`).
pub(crate) struct Tile<'a> {
    pub(crate) entries: &'a [Entry],
    /// Each entry's angle.
    pub(crate) angles: &'a [u32],
    /// The entries and angles and `READ_PAST` slots after them, which may be read (as the SIMD
    /// loop's lanes past a run's last pixel are) but hold none of the tile's pixels.
    pub(crate) readable: (&'a [Entry], &'a [u32]),
    /// The word of a sweep's samples holding the tile's lowest ring: every ring of the tile
    /// lies in the `BLOCK_WORDS` from it (`TileOrder::blocks_hold_rings`).
    pub(crate) first_word: u32,
}

/// Slots past any tile's last pixel that can be read: the SIMD loop loads eight lanes from
/// any of a tile's pixels (`scan_convert::simd`). The last tile's are the order's own.
pub(crate) const READ_PAST: usize = 8;

/// Words of a sweep's samples that hold every ring of a tile: a 16×16 tile's rings differ by
/// at most 22 (its diagonal, 15·√2, and one for taking ⌊r⌋), so they lie in at most seven.
pub(crate) const BLOCK_WORDS: u32 = 8;

/// A pixel of a tile in its order (`TileOrder::tile`). A word, so that the SIMD pixel loop
/// (`scan_convert::simd`) loads eight at once.
#[derive(Clone, Copy)]
#[repr(transparent)]
pub(crate) struct Entry(u32);

impl Entry {
    /// The pixel's index in its tile, row by row (the shader's pixel k).
    pub(crate) fn k(self) -> usize {
        (self.0 & 0xFF) as usize
    }

    /// The pixel's ring, ⌊r⌋ (the shader's `TilePixel::ring`).
    pub(crate) fn ring(self) -> u32 {
        self.0 >> 8
    }

    /// The pixel's word in a raster whose rows are `pitch` words apart, from its tile's first
    /// pixel's.
    pub(crate) fn offset(self, pitch: u32) -> u32 {
        let k = self.k() as u32;
        (k / TILE_W) * pitch + k % TILE_W
    }

    /// The pixel's column and row of the raster, in tile (tx, ty).
    pub(crate) fn position(self, tx: u32, ty: u32) -> (u32, u32) {
        let k = self.k() as u32;
        (tx * TILE_W + k % TILE_W, ty * TILE_H + k / TILE_W)
    }
}

impl TileOrder {
    /// Every tile's order, the tiles on all cores (a 2048² display's take about a third of
    /// the time the pixel table's angles do).
    pub(crate) fn new(params: &Params, table: &PixelTable) -> Self {
        let (across, down) = table.grid();
        let tiles = (across * down) as usize;
        let (whole, per_tile) = (tiles * TILE_PIXELS as usize, TILE_PIXELS as usize);
        let mut entries = vec![Entry(0); whole + READ_PAST];
        let mut angles = vec![0; whole + READ_PAST];
        let mut counts = vec![0; tiles];
        let slots = entries[..whole].par_chunks_mut(per_tile).zip(angles[..whole].par_chunks_mut(per_tile));
        slots.zip(counts.par_iter_mut()).enumerate().for_each(|(tile, ((slots, angles), count))| {
            *count = sorted(params, table, tile as u32 % across, tile as u32 / across, slots, angles);
        });
        let used = |tile: usize| &entries[tile * TILE_PIXELS as usize..][..counts[tile] as usize];
        let first_words = (0..tiles).map(|tile| used(tile).iter().map(|e| e.ring() / 4).min().unwrap_or(0) as u16);
        let first_words: Vec<u16> = first_words.collect();
        let held =
            (0..tiles).all(|tile| used(tile).iter().all(|e| e.ring() / 4 - u32::from(first_words[tile]) < BLOCK_WORDS));
        TileOrder { entries, angles, counts, first_words, blocks_hold_rings: held, across }
    }

    /// Whether every tile's rings lie in the `BLOCK_WORDS` from its first word (`Tile`), as
    /// they do in any 16×16 tile; the SIMD loop, which reads a sweep's words as that block,
    /// runs only where they do.
    pub(crate) fn blocks_hold_rings(&self) -> bool {
        self.blocks_hold_rings
    }

    /// Tile (tx, ty)'s pixels inside the circle by angle. None past the table's grid.
    pub(crate) fn tile(&self, tx: u32, ty: u32) -> Option<Tile<'_>> {
        let tile = (ty * self.across + tx) as usize;
        let first = tile * TILE_PIXELS as usize;
        let count = *self.counts.get(tile)? as usize;
        Some(Tile {
            entries: self.entries.get(first..first + count)?,
            angles: self.angles.get(first..first + count)?,
            readable: (
                self.entries.get(first..first + count + READ_PAST)?,
                self.angles.get(first..first + count + READ_PAST)?,
            ),
            first_word: self.first_words[tile].into(),
        })
    }
}

/// Tile (tx, ty)'s pixels inside the circle into `slots` by angle, their angles into
/// `angles`; how many there are.
fn sorted(params: &Params, table: &PixelTable, tx: u32, ty: u32, slots: &mut [Entry], angles: &mut [u32]) -> u16 {
    let mut inside = Vec::with_capacity(TILE_PIXELS as usize);
    tile_pixels(params, table, tx, ty, |t| {
        if t.inside {
            let k = (t.y - ty * TILE_H) * TILE_W + t.x - tx * TILE_W;
            inside.push(u64::from(t.angle) << 32 | u64::from(t.ring << 8 | k));
        }
    });
    // By angle: an entry below its angle, so that the sort compares single words.
    inside.sort_unstable();
    for ((slot, angle), &key) in slots.iter_mut().zip(angles.iter_mut()).zip(&inside) {
        *slot = Entry(key as u32);
        *angle = (key >> 32) as u32;
    }
    inside.len() as u16
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cpu::place::four_r2;
    use crate::cpu::tile::isqrt;
    use crate::raster::RasterGeometry;

    /// Every tile's order holds each of its pixels inside the circle once, where it is, on its
    /// ring, by angle, with its angle, and its rings in the block from its first word: odd and
    /// even sizes, and tiles cut by the raster's edge.
    #[test]
    fn each_tile_holds_its_inside_pixels_once_by_angle() {
        for size in [1, 15, 16, 17, 255, 512] {
            let geometry = RasterGeometry { size, display_range_m: 1000.0 };
            let table = PixelTable::new(&geometry);
            let params = Params { size, ..bytemuck::Zeroable::zeroed() };
            let order = TileOrder::new(&params, &table);
            let (across, down) = table.grid();
            let mut seen = vec![0u32; (size * size) as usize];
            for ty in 0..down {
                for tx in 0..across {
                    let tile = order.tile(tx, ty).expect("a tile of the grid");
                    assert!(tile.angles.is_sorted(), "size {size}");
                    let first = (ty * across + tx) as usize * TILE_PIXELS as usize;
                    let words = tile.entries.iter().map(|e| e.ring() / 4);
                    assert!(tile.entries.is_empty() || words.clone().min() == Some(tile.first_word));
                    assert!(words.clone().all(|w| w - tile.first_word < BLOCK_WORDS), "size {size}");
                    for (e, &angle) in tile.entries.iter().zip(tile.angles) {
                        assert_eq!(angle, table.angles[first + e.k()], "size {size}");
                        let (x, y) = e.position(tx, ty);
                        let q = four_r2(&params, x, y, 0, 0);
                        assert!(x < size && y < size && q < size * size, "size {size} pixel ({x}, {y})");
                        assert_eq!(e.ring(), isqrt(q) / 2, "size {size} pixel ({x}, {y})");
                        assert_eq!(e.offset(size), (y - ty * TILE_H) * size + x - tx * TILE_W);
                        seen[(y * size + x) as usize] += 1;
                    }
                }
            }
            for (i, &n) in seen.iter().enumerate() {
                let (x, y) = (i as u32 % size, i as u32 / size);
                let inside = four_r2(&params, x, y, 0, 0) < size * size;
                assert_eq!(n, inside as u32, "size {size} pixel ({x}, {y})");
            }
            assert!(order.blocks_hold_rings(), "size {size}");
        }
    }
}
