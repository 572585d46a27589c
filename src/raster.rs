//! Raster geometry: where each pixel is in range and angle, and the tiled pixel table.
//!
//! Scan conversion writes, for each real sweep, the pixels whose own angle lies between the
//! previous sweep's azimuth and this one's. The raster is cut into tiles of `TILE_W` ×
//! `TILE_H` pixels, one workgroup each: the table holds every pixel's angle tile by tile (its
//! ring the shaders find in integers), and each tile's arc (the angles its pixels span), so the planner finds the tiles a
//! sector crosses through angle bins, and a workgroup tests its own pixels against the
//! sectors — neighbouring threads then read neighbouring entries and write neighbouring pixels
//! of a row. The table is built once per raster size on the CPU and shared, read-only, by both
//! backends.
//!
//! Angles are fixed point, 2³² units per turn, clockwise from up: CPU and GPU then agree on
//! every quantisation step bit for bit.

use crate::layout::{TILE_H, TILE_PIXELS, TILE_W};

/// Fixed-point units per turn.
pub(crate) const TURN: f64 = 4_294_967_296.0;

/// Degrees (any value) to fixed-point turns.
pub(crate) fn deg_to_fixed(deg: f64) -> u32 {
    let turns = (deg / 360.0).rem_euclid(1.0);
    ((turns * TURN) as u64 & 0xFFFF_FFFF) as u32
}

/// Fixed-point turns to degrees in [0, 360) (the tests read the δ grid with it).
#[cfg(test)]
pub(crate) fn fixed_to_deg(a: u32) -> f64 {
    a as f64 / TURN * 360.0
}

/// Size and scale of the raster.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RasterGeometry {
    /// Width and height, pixels.
    pub size: u32,
    /// Range on the inscribed circle, metres.
    pub display_range_m: f32,
}

impl RasterGeometry {
    /// Radius of the inscribed circle in pixels.
    pub fn radius_px(&self) -> f64 {
        self.size as f64 / 2.0
    }

    /// Metres per pixel.
    pub fn metres_per_px(&self) -> f64 {
        self.display_range_m as f64 / self.radius_px()
    }

    /// log2 of δ, the angle between drawn sweeps: the largest power of two (fixed point) not
    /// above one pixel of arc at the display edge, so the shaders quantise by a shift.
    pub fn delta_shift(&self) -> u32 {
        (TURN / (std::f64::consts::TAU * self.radius_px())).log2().floor() as u32
    }

    /// δ in fixed point: 1 << `delta_shift()`.
    pub fn delta(&self) -> u32 {
        1 << self.delta_shift()
    }

    /// Pixel (column, row) of an echo at `range_m` and display angle `theta_deg`
    /// (x = xc + r·sin θ, y = yc − r·cos θ), as continuous coordinates.
    pub fn echo_position(&self, range_m: f64, theta_deg: f64) -> (f64, f64) {
        let c = self.radius_px();
        let r = range_m / self.metres_per_px();
        let t = theta_deg.to_radians();
        (c + r * t.sin(), c - r * t.cos())
    }

    /// Range (m) and display angle (deg) of a pixel's centre.
    pub fn pixel_polar(&self, x: u32, y: u32) -> (f64, f64) {
        let c = self.radius_px();
        let dx = x as f64 + 0.5 - c;
        let dy = y as f64 + 0.5 - c;
        let r = (dx * dx + dy * dy).sqrt() * self.metres_per_px();
        let theta = dx.atan2(-dy).to_degrees().rem_euclid(360.0);
        (r, theta)
    }

    /// Scale from pixel radius to sample index for a sweep of `samples` reaching `range_m`.
    pub fn sample_scale(&self, samples: u32, range_m: f32) -> f32 {
        (self.metres_per_px() * samples as f64 / range_m as f64) as f32
    }
}

/// Angle bins for finding the tiles an arc crosses: bin b holds the angles whose top
/// `BIN_BITS` bits are b (about a third of a degree each).
const BIN_BITS: u32 = 10;
const BIN_SHIFT: u32 = 32 - BIN_BITS;

/// The closed arc [start, start + extent] (fixed point, wrapping) holding the angles of every
/// pixel of a tile that is inside the range circle.
#[derive(Clone, Copy, Debug)]
struct TileArc {
    start: u32,
    extent: u32,
}

impl TileArc {
    /// The smallest arc holding `angles` (any order, not empty): the turn less the widest gap
    /// between neighbouring angles, so a tile round the centre gets the whole turn but one gap.
    fn of(angles: &mut [u32]) -> TileArc {
        angles.sort_unstable();
        let n = angles.len();
        let (mut gap, mut after) = (0u64, 0);
        for k in 0..n {
            let next = angles[(k + 1) % n];
            let g = if k + 1 < n { (next - angles[k]) as u64 } else { (1u64 << 32) - (angles[k] - angles[0]) as u64 };
            if g > gap {
                (gap, after) = (g, (k + 1) % n);
            }
        }
        let start = angles[after];
        TileArc { start, extent: angles[(after + n - 1) % n].wrapping_sub(start) }
    }

    /// Whether the arc meets the closed arc [first, first + reach].
    fn meets(&self, first: u32, reach: u32) -> bool {
        self.start.wrapping_sub(first) <= reach || first.wrapping_sub(self.start) <= self.extent
    }
}

/// The bins a closed arc [first, first + reach] touches, clockwise.
fn bins_of(first: u32, reach: u32) -> impl Iterator<Item = u32> {
    let bins = 1u32 << BIN_BITS;
    let count = if reach >= u32::MAX - (1 << BIN_SHIFT) {
        bins
    } else {
        ((first.wrapping_add(reach) >> BIN_SHIFT).wrapping_sub(first >> BIN_SHIFT) & (bins - 1)) + 1
    };
    (0..count).map(move |k| ((first >> BIN_SHIFT) + k) & (bins - 1))
}

/// Every pixel of the raster, tile by tile, with each tile's arc and the tiles of each angle bin.
pub(crate) struct PixelTable {
    /// Each pixel's angle (clockwise from up, fixed point), `TILE_PIXELS` a tile, tiles row by
    /// row, pixels row by row within a tile; 0 for a pixel outside the range circle (or past the
    /// raster's edge, in the last row or column of tiles), which no shader reads.
    pub angles: Vec<u32>,
    /// Tiles across and down the raster.
    across: u32,
    down: u32,
    /// Each tile's arc; `None` when no pixel of it is inside the circle.
    arcs: Vec<Option<TileArc>>,
    /// Bin b's tiles are `bin_tiles[bin_start[b] .. bin_start[b + 1]]`.
    bin_start: Vec<u32>,
    bin_tiles: Vec<u32>,
}

impl PixelTable {
    pub fn new(geometry: &RasterGeometry) -> Self {
        let size = geometry.size;
        let c = geometry.radius_px();
        let (across, down) = (size.div_ceil(TILE_W), size.div_ceil(TILE_H));
        let tiles = (across * down) as usize;
        let mut table = vec![0; tiles * TILE_PIXELS as usize];
        let mut arcs = Vec::with_capacity(tiles);
        let mut angles = Vec::with_capacity(TILE_PIXELS as usize);
        for tile in 0..tiles as u32 {
            angles.clear();
            for k in 0..TILE_PIXELS {
                let (x, y) = Self::position(across, tile, k);
                let dx = x as f64 + 0.5 - c;
                let dy = y as f64 + 0.5 - c;
                let r = (dx * dx + dy * dy).sqrt();
                if x < size && y < size && r < c {
                    let angle = deg_to_fixed(dx.atan2(-dy).to_degrees());
                    table[(tile * TILE_PIXELS + k) as usize] = angle;
                    angles.push(angle);
                }
            }
            arcs.push((!angles.is_empty()).then(|| TileArc::of(&mut angles)));
        }
        let (bin_start, bin_tiles) = Self::bins(&arcs);
        PixelTable { angles: table, across, down, arcs, bin_start, bin_tiles }
    }

    /// Raster column and row of pixel `k` of `tile` (possibly past the raster's edge).
    pub fn position(across: u32, tile: u32, k: u32) -> (u32, u32) {
        ((tile % across) * TILE_W + k % TILE_W, (tile / across) * TILE_H + k / TILE_W)
    }

    /// Each bin's tiles, as compressed rows.
    fn bins(arcs: &[Option<TileArc>]) -> (Vec<u32>, Vec<u32>) {
        let mut lists = vec![Vec::new(); 1 << BIN_BITS];
        for (tile, arc) in arcs.iter().enumerate() {
            if let Some(arc) = arc {
                for b in bins_of(arc.start, arc.extent) {
                    lists[b as usize].push(tile as u32);
                }
            }
        }
        let mut start = Vec::with_capacity(lists.len() + 1);
        start.push(0);
        for list in &lists {
            start.push(start.last().copied().unwrap_or(0) + list.len() as u32);
        }
        (start, lists.concat())
    }

    /// Tiles across and down.
    pub fn grid(&self) -> (u32, u32) {
        (self.across, self.down)
    }

    /// Tiles of the raster.
    pub fn tiles(&self) -> u32 {
        self.across * self.down
    }

    /// Calls `tile(t)` for each tile t holding a pixel whose angle may lie in the closed arc
    /// [first, first + reach] (a tile whose arc spans bins may be called more than once).
    pub fn tiles_meeting(&self, first: u32, reach: u32, mut tile: impl FnMut(u32)) {
        for b in bins_of(first, reach) {
            let (lo, hi) = (self.bin_start[b as usize] as usize, self.bin_start[b as usize + 1] as usize);
            for &t in &self.bin_tiles[lo..hi] {
                if self.arcs[t as usize].is_some_and(|a| a.meets(first, reach)) {
                    tile(t);
                }
            }
        }
    }

    /// Tile t's place as a `TileWork` names it: column in the low 16 bits, row in the high.
    pub(crate) fn tile_place(&self, t: u32) -> u32 {
        (t % self.across) | ((t / self.across) << 16)
    }
}

#[cfg(test)]
mod tests {
    use crate::cpu::tile::isqrt;

    /// The shaders find a pixel's ring as ⌊⌊√q⌋ / 2⌋ with q = 4r² in integers, and whether it is
    /// inside as q < size²; the pixel table and the display before it took ⌊r⌋ of r in f32 and
    /// r < size/2 in f64. They agree on every pixel of every size up to the largest (4096), so
    /// the integer form changes no pixel.
    #[test]
    fn the_integer_ring_and_circle_are_the_float_ones() {
        for size in [16u32, 17, 255, 1000, 1001, 2048, 4095, 4096] {
            let c = size as f64 / 2.0;
            for y in 0..size {
                for x in 0..size {
                    let (dx, dy) = (x as f64 + 0.5 - c, y as f64 + 0.5 - c);
                    let r = (dx * dx + dy * dy).sqrt();
                    let (qx, qy) = (2 * x as i64 + 1 - size as i64, 2 * y as i64 + 1 - size as i64);
                    let q = (qx * qx + qy * qy) as u32;
                    assert_eq!(q < size * size, r < c, "inside, size {size} pixel ({x}, {y})");
                    if r < c {
                        assert_eq!(isqrt(q) / 2, r as f32 as u32, "ring, size {size} pixel ({x}, {y})");
                    }
                }
            }
        }
    }
}
