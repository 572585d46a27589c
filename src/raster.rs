//! Raster geometry: where each pixel is in range and angle, and the angle-sorted pixel table.
//!
//! Scan conversion writes, for each real sweep, the pixels whose own angle lies between the
//! previous sweep's azimuth and this one's. Sorting every pixel inside the range circle by its
//! angle turns that wedge into one contiguous run of the table (two at the 0° seam), so a
//! sector costs exactly its area and no pixel is missed or written twice. The table is built
//! once per raster size on the CPU and shared, read-only, by both backends.
//!
//! Angles are fixed point, 2³² units per turn, clockwise from up: CPU and GPU then agree on
//! every quantisation step bit for bit.

use crate::layout::TableEntry;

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

/// Every pixel inside the range circle, sorted by angle (ties by position).
pub(crate) struct PixelTable {
    pub entries: Vec<TableEntry>,
    /// `bins[b]`: the first entry whose angle's top 16 bits are ≥ b (65 537 of them), so a
    /// lookup searches one bin of ~R/10 entries instead of the whole table.
    bins: Vec<u32>,
}

impl PixelTable {
    pub fn new(geometry: &RasterGeometry) -> Self {
        let size = geometry.size;
        let c = geometry.radius_px();
        let mut entries = Vec::with_capacity((size as usize).pow(2) * 4 / 5);
        for y in 0..size {
            for x in 0..size {
                let dx = x as f64 + 0.5 - c;
                let dy = y as f64 + 0.5 - c;
                let r = (dx * dx + dy * dy).sqrt();
                if r < c {
                    let theta = dx.atan2(-dy).to_degrees();
                    entries.push(TableEntry { pixel: x | (y << 16), angle: deg_to_fixed(theta), radius: r as f32 });
                }
            }
        }
        entries.sort_unstable_by_key(|e| (e.angle, e.pixel));
        let mut bins = Vec::with_capacity(65537);
        let mut k = 0;
        for b in 0..=65536u32 {
            while k < entries.len() && (entries[k].angle >> 16) < b {
                k += 1;
            }
            bins.push(k as u32);
        }
        PixelTable { entries, bins }
    }

    /// Index of the first entry with angle > `a`.
    fn after(&self, a: u32) -> u32 {
        let b = (a >> 16) as usize;
        let (lo, hi) = (self.bins[b] as usize, self.bins[b + 1] as usize);
        (lo + self.entries[lo..hi].partition_point(|e| e.angle <= a)) as u32
    }

    pub fn len(&self) -> usize {
        self.entries.len()
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Table index range(s) of the pixels with angle in the half-open arc (from, to],
    /// walking clockwise. Two ranges when the arc crosses 0°; none when from == to.
    pub fn arc(&self, from: u32, to: u32) -> Vec<(u32, u32)> {
        let lo = self.after(from);
        let hi = self.after(to);
        let n = self.len() as u32;
        let ranges = if from < to {
            vec![(lo, hi)]
        } else if from > to {
            vec![(lo, n), (0, hi)]
        } else {
            vec![]
        };
        ranges.into_iter().filter(|(s, e)| e > s).collect()
    }
}
