//! The data both backends consume, laid out exactly as the WGSL in shaders/common.wgsl sees it.
//!
//! The planner fills these; the GPU backend uploads them byte for byte and the CPU reference
//! reads the very same values. `src/tests/shaders.rs` checks every offset and size against naga's
//! layout of the WGSL structs, so a field added on one side only fails a test.

use bytemuck::{Pod, Zeroable};

/// Sentinel ring slot: "no neighbouring sweep" for along-azimuth despeckle.
pub const NO_SLOT: u32 = u32::MAX;
/// Raster word flag: the pixel holds data (bits 0–7 are the amplitude). A word without it is no-data.
pub const RASTER_VALID: u32 = 0x100;
/// Where a raster word keeps its trail level (bits 16–23).
pub const TRAIL_SHIFT: u32 = 16;
/// Threads per workgroup in every 1-D pass (`WORKGROUP` in common.wgsl).
pub const WORKGROUP: u32 = 256;
/// `Params::motion` with true trails: the only mode that reads the ground memory.
pub const MOTION_TRUE_TRAILS: u32 = 1;

/// Words of the ground memory a display needs: a raster's worth with true trails, else one
/// (the shaders never touch it then, and a display should not carry 16 MiB it does not use).
pub fn ground_words(params: &Params) -> usize {
    if params.motion == MOTION_TRUE_TRAILS { (params.size as usize).pow(2) } else { 1 }
}

/// Consecutive slots of the despeckled ring that the GPU's two uniform windows hold, from a
/// group's first slot: a group's sectors read no others (the CPU twin, whose windows are the rest
/// of the ring, any).
pub fn window_slots(params: &Params) -> u32 {
    2 * (DESPECKLED_WINDOW_WORDS / params.slot_words)
}

/// Words of each half of the despeckled ring of a display whose planner has `ring_capacity`
/// slots: the even slots in the first half, the odd in the second (`despeckled_slot`), among
/// them the copy of slot 0 after the last (`Planner::push_job`), and a window's worth more, so
/// that a group's window from any slot stays inside its half. A sector's two sweeps are
/// consecutive slots, one even and one odd, so a pixel reads each from its own window, and
/// a group spans twice the slots one 64 KiB window holds (docs/BENCHMARKS.md).
pub(crate) fn despeckled_half_words(slot_words: u32, ring_capacity: u32) -> u32 {
    (ring_capacity + 2) / 2 * slot_words + DESPECKLED_WINDOW_WORDS
}

/// Words of the despeckled ring: its two halves, the odd slots' starting where the even
/// slots' ends (`Params::odd_slots`).
pub fn despeckled_words(params: &Params) -> usize {
    2 * params.odd_slots as usize
}

/// The word where despeckled slot `slot`'s rings begin: its place among the even or the odd
/// slots (`Params::odd_slots`). despeckle.wgsl's `despeckled_slot`.
pub(crate) fn despeckled_slot(params: &Params, slot: u32) -> u32 {
    (slot & 1) * params.odd_slots + (slot >> 1) * params.slot_words
}

/// The despeckled ring's slots `0 .. ring_capacity` from its words: `rings` bytes a slot, a
/// ring a byte (0 past the sweep's samples).
pub fn despeckled_rings(params: &Params, ring_capacity: u32, words: &[u32]) -> Vec<u8> {
    let slot = |k: u32| {
        let from = despeckled_slot(params, k) as usize;
        &words[from..from + params.slot_words as usize]
    };
    (0..ring_capacity).flat_map(|k| slot(k).iter().flat_map(|w| w.to_le_bytes()).take(params.rings as usize)).collect()
}

/// Per-pipeline constants (uniform).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct Params {
    /// Samples per sweep.
    pub samples: u32,
    /// u32 words of a raw ring slot (`raw_slot_words`: 4 samples a word, low byte first).
    pub sweep_words: u32,
    /// Raster width in pixels (the raster is square).
    pub size: u32,
    /// `Interpolation::code()`.
    pub interp: u32,
    /// `DespeckleConfig::mode()`.
    pub despeckle_mode: u32,
    pub threshold: u32,
    pub n1: u32,
    pub n2: u32,
    /// Rings of the raster (size / 2): the despeckled ring holds this many values a sweep.
    pub rings: u32,
    /// Trail persistence: the share (of 256) of a pixel's last level its trail keeps after a
    /// rotation; 0 = no trails.
    pub trails: u32,
    /// `Motion::code()`.
    pub motion: u32,
    /// True motion: where the radar's origin is drawn, in pixels from the raster's centre
    /// (x right, y down), now and before the last move.
    pub origin_x: i32,
    pub origin_y: i32,
    pub prev_origin_x: i32,
    pub prev_origin_y: i32,
    /// True trails: own ship's displacement over the ground in pixels (x east, y south), now
    /// and before the last move; the ground memory is indexed by pixel + this, wrapped.
    pub ground_x: i32,
    pub ground_y: i32,
    pub prev_ground_x: i32,
    pub prev_ground_y: i32,
    /// u32 words of a despeckled slot (`slot_words`): its rings a byte each, four to a word.
    pub slot_words: u32,
    /// The word of the despeckled ring where its odd slots begin (`despeckled_half_words`).
    pub odd_slots: u32,
}

/// One sweep to despeckle: where its rings go, and where it and its azimuth neighbours sit in
/// its dispatch's window of the raw ring.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct DespeckleJob {
    /// Its slot of the despeckled ring.
    pub slot: u32,
    /// It, the previous sweep and the next (`NO_SLOT` for none; only read in along-azimuth
    /// mode) as slots of the raw window, counted from `raw_base`.
    pub raw_slot: u32,
    pub raw_prev: u32,
    pub raw_next: u32,
    /// Ring radius (pixels) → sample index for this sweep's range.
    pub scale: f32,
    /// The sweep's own sample count: beyond it the ring holds padding, drawn as no data.
    pub samples: u32,
    /// The raw ring's slot where its dispatch's window starts (`plan::JobGroup`).
    pub raw_base: u32,
    /// A uniform array's elements are 16-byte aligned.
    pub _pad: u32,
}

impl DespeckleJob {
    /// A job for the sweep in raw slot `slot` (its despeckled slot too) and its neighbours,
    /// before the planner places it in a window (`raw_base` 0).
    pub fn new(slot: u32, prev_slot: u32, next_slot: u32, scale: f32, samples: u32) -> Self {
        DespeckleJob {
            slot,
            raw_slot: slot,
            raw_prev: prev_slot,
            raw_next: next_slot,
            scale,
            samples,
            raw_base: 0,
            _pad: 0,
        }
    }
}

/// u32 words of a raw ring slot for `samples` samples a sweep: four to a word, padded to a
/// multiple of 256 bytes so that every slot can start a uniform window.
pub fn raw_slot_words(samples: u32) -> u32 {
    samples.div_ceil(4).next_multiple_of(64)
}

/// Words of the raw ring of a display whose planner has `ring_capacity` slots: those, the
/// copies of slots 0 and 1 after them (`Planner::copy_first_slots`), and as many more as
/// keep a window starting at any slot inside the buffer.
pub fn raw_ring_words(params: &Params, ring_capacity: u32) -> usize {
    ((ring_capacity + raw_window_slots(params).unwrap_or(2)) * params.sweep_words) as usize
}

/// The raw ring as despeckle binds it: a uniform window of this many u32 words (64 KiB) from
/// its dispatch's `raw_base` (`RAW_WINDOW_VEC4S` vec4s in common.wgsl).
pub const RAW_WINDOW_WORDS: u32 = 16384;

/// Consecutive raw slots the uniform window holds, where it holds a sweep and both its
/// neighbours; `None` for sweeps too long for that (more than 21 760 samples), which
/// despeckle reads from the storage buffer instead.
pub fn raw_window_slots(params: &Params) -> Option<u32> {
    let slots = RAW_WINDOW_WORDS / params.sweep_words.max(1);
    (slots >= 3).then_some(slots)
}

/// u32 words of a despeckled slot: `rings` bytes, four to a word, low byte first, padded to a
/// multiple of 256 bytes (at least that) so that every slot can start a uniform window.
pub fn slot_words(rings: u32) -> u32 {
    rings.div_ceil(4).max(1).next_multiple_of(64)
}

/// The despeckled ring as scan_convert binds it: a uniform window of this many u32 words
/// (64 KiB) from its group's first slot (`DESPECKLED_VEC4S` vec4s in common.wgsl).
pub const DESPECKLED_WINDOW_WORDS: u32 = 16384;

/// Despeckle jobs in one despeckle dispatch: the window of the job list it binds as a uniform
/// buffer (64 KiB; `DESPECKLE_JOBS` in common.wgsl).
pub const DESPECKLE_JOBS: u32 = 2048;

/// Scan conversion's tiles: a workgroup owns a tile of `TILE_W` × `TILE_H` raster pixels
/// (a quarter as many threads, each four neighbouring pixels of a row), so neighbouring threads
/// read neighbouring table entries and write neighbouring pixels of a row (`TILE_W`, `TILE_H`
/// in common.wgsl).
pub const TILE_W: u32 = 16;
pub const TILE_H: u32 = 16;
pub const TILE_PIXELS: u32 = TILE_W * TILE_H;

/// The pixel table as scan_convert reads it: an `rgba32uint` texture, four pixels' angles a
/// texel (a thread's four, `tile_angles`), texel i of the table at column i mod this, row
/// i / this. On lavapipe a texel read costs a rotation less than a storage read of the same
/// 16 bytes (docs/BENCHMARKS.md). At the largest raster, 4096², it is 4096 rows.
pub const ANGLE_TEXELS_ACROSS: u32 = 1024;

/// Most sectors in a dispatch group, and most tiles in one scan_convert dispatch: the windows
/// of the sector and tile lists a dispatch binds as uniform buffers (48 KiB and 64 KiB, inside
/// WebGPU's 64 KiB default; `GROUP_SECTORS`, `DISPATCH_TILES` in common.wgsl).
pub const GROUP_SECTORS: u32 = 1024;
pub const DISPATCH_TILES: u32 = 4096;

/// Most bins in a group's sector lookup table: the window of the batch's tables a dispatch
/// binds as a uniform buffer (16 KiB; `LUT_BINS` in common.wgsl). A group has eight bins a
/// sector, at least `LUT_STEP` and at most this.
pub const LUT_BINS: u32 = 4096;
/// Each group's table starts at a multiple of this many words (256 bytes, as `WINDOW_STEP`).
pub const LUT_STEP: usize = 64;

/// The palette as shaders bind it: a uniform buffer of vec4s, four entries to each, the last
/// padded (`PALETTE_VEC4S` in common.wgsl).
pub const PALETTE_VEC4S: u32 = (crate::palette::PALETTE_LEN as u32).div_ceil(4);
/// A group's sectors and a dispatch's tiles start at a multiple of this many entries, so their
/// windows' byte offsets are multiples of 256, the largest uniform offset alignment WebGPU allows.
pub const WINDOW_STEP: usize = 16;

/// The pixels written from one pair of real sweeps: those whose angle lies in the arc
/// (`start`, `start` + `reach` + 1].
///
/// Drawn sweeps stand at β, β+δ, …, β+(N−1)δ and α = β + span, where β is the arc's start (the
/// planner starts every sector at its earlier real sweep b), span = reach + 1 (the arc ends at
/// α) and δ = 2^shift; a pixel takes the nearest one, i, and its data comes from the sweeps in
/// slot b (i = 0) and slot a (i = N) as the interpolation mode says. Five words read, fields
/// shared where they fit: each word a shader thread reads from the sector costs lavapipe about
/// 1 ms a 2048² rotation (docs/BENCHMARKS.md), and a pixel read twelve.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Sector {
    /// The arc's start, exclusive, fixed point (2³² = 360°): β, the display azimuth of b.
    pub start: u32,
    /// The arc's width less one unit, so a whole turn (2³²) fits.
    pub reach: u32,
    /// N, the number of divisions between the two real sweeps (N − 1 interpolated sweeps), in
    /// bits 0–14, and round(2¹⁶ / N) in bits 15–31: interpolated sweep i weighs a by
    /// i·weight / 2¹⁶ (`divisions_weight`).
    pub divisions_weight: u32,
    /// The despeckled slots of the sweeps a and b in the group's two windows (`window_pair`),
    /// slots counted from the group's first: the even one's place in the even window in bits
    /// 0–14, the odd one's in the odd window in bits 16–30; bit 15 set where a is the odd one,
    /// bit 31 where b is.
    pub slots: u32,
    /// The rings of a's (bits 0–11) and b's (bits 12–23) sweeps that their samples reach, and
    /// log2 δ in bits 24–30 (`rings_shift`): beyond its rings a sweep has no data (the other's
    /// is drawn, or none where neither reaches). No rings for a gap in the data, a sector
    /// drawn as no data. Bit 31 (`SECTOR_BORROWED`) marks a sector of the group before, which
    /// this group draws only in the tiles handed over to it (`TileWork::own_only`).
    pub rings_shift: u32,
    pub _pad0: u32,
    pub _pad1: u32,
    pub _pad2: u32,
}

/// `Sector::divisions_weight` of N divisions. N < 2¹⁴: a sector spans less than 180°
/// (`PpiConfig::max_gap_deg`), and δ is at least 2¹⁸ (a pixel of arc at 4096 px,
/// `the_packed_sector_fields_hold_their_largest_values`).
pub(crate) fn divisions_weight(divisions: u32) -> u32 {
    divisions | (((65536 + divisions / 2) / divisions) << 15)
}

/// `Sector::rings_shift` of the rings a's and b's sweeps reach (at most half a raster's side,
/// 2048 < 2¹²) and log2 δ (below 32).
pub(crate) fn rings_shift(rings_a: u32, rings_b: u32, shift: u32) -> u32 {
    rings_a | (rings_b << 12) | (shift << 24)
}

/// `Sector::slots` of sweeps a and b in slots `a` and `b` counted from the group's first slot:
/// the even window holds every other slot from that one (the same half of the ring, as
/// `despeckled_slot` places them), the odd window every other from the next. Slots are below
/// `PpiConfig::max_batch` + 6, so half of one fits 15 bits. a follows b, so one is even and
/// one odd, or they are one sweep.
pub(crate) fn window_pair(a: u32, b: u32) -> u32 {
    let even = if a & 1 == 0 { a >> 1 } else { b >> 1 };
    let odd = if a & 1 == 1 { a >> 1 } else { b >> 1 };
    even | (odd << 16) | ((a & 1) << 15) | ((b & 1) << 31)
}

/// `Sector::rings_shift`'s bit for a sector borrowed from the group before (`plan::Marks`).
pub const SECTOR_BORROWED: u32 = 1 << 31;

impl Sector {
    /// Whether fixed-point angle `a` is one of the sector's.
    pub fn holds(&self, a: u32) -> bool {
        a.wrapping_sub(self.start).wrapping_sub(1) <= self.reach
    }
}

/// One workgroup of a group: the tile at column `tile & 0xFFFF`, row `tile >> 16` of tiles
/// (padded to the 16 bytes of a uniform array's element).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct TileWork {
    pub tile: u32,
    /// 1 where the group before drew this tile too, its own sectors' pixels: here only this
    /// group's own sectors are drawn, not those it borrowed (`SECTOR_BORROWED`). 0 where this
    /// group draws every pixel of the tile that its sectors hold, a tile the group before
    /// handed over or never had.
    pub own_only: u32,
    pub _pad1: u32,
    pub _pad2: u32,
}

/// One dispatch: sectors `first_sector .. + sector_count`, none overlapping another and
/// sorted clockwise from the first, and tiles they cross, `first_tile .. + tile_count` of the
/// tile list (at most `DISPATCH_TILES`), one workgroup each. Dispatches run in order: a later
/// sweep overwrites an earlier one. A group crossing more tiles is several dispatches with
/// the same sectors.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct Group {
    pub first_sector: u32,
    pub sector_count: u32,
    pub first_tile: u32,
    pub tile_count: u32,
    /// The group's sector lookup table: `lut_bins` words of the batch's tables from
    /// `first_lut` on, bin b for the angles b·2^`lut_shift` on past the first sector's start.
    pub first_lut: u32,
    pub lut_bins: u32,
    pub lut_shift: u32,
    /// The group's windows of the despeckled ring start at this slot and the next: they
    /// hold the slots `first_slot` .. + `window_slots`, those of all its sectors.
    pub first_slot: u32,
}

/// Constants of the full-redraw baseline (benchmark only; shaders/full_redraw.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct RedrawParams {
    pub spokes: u32,
    pub samples: u32,
    pub size: u32,
    /// Pixel radius → sample index.
    pub scale: f32,
}

/// Constants of the pulse-pair pass (shaders/pulse_pair.wgsl).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct PulsePairParams {
    /// Complex samples per sweep in the I/Q ring.
    pub samples: u32,
    /// Sweeps the I/Q ring holds; sweep m of a dwell is slot (slot + m) mod this.
    pub slots: u32,
    pub dwells: u32,
    pub _pad: u32,
}

/// One target's dwell: range cell `cell` over `count` consecutive sweeps from ring slot
/// `slot` (the M sweeps that crossed it), autocorrelated at lag `lag` (Δm).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct Dwell {
    pub slot: u32,
    pub cell: u32,
    pub count: u32,
    pub lag: u32,
}

/// A dwell's autocorrelation: R(0) = mean |Z\[m\]|² over the M sweeps, and
/// R(Δm) = mean conj(Z\[m\])·Z\[m+Δm\] over the L = M − Δm products (seed 000, equation 2).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Autocorrelation {
    pub r0: f32,
    pub r_re: f32,
    pub r_im: f32,
    /// L, the products summed (0 when M < Δm + 1: no estimate).
    pub products: u32,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::PpiConfig;
    use crate::raster::RasterGeometry;

    /// The packed sector fields hold their largest values: N for a sector of 180° (wider than
    /// any `max_gap_deg` lets be interpolated) at the finest δ (the largest raster a display
    /// may have), and the rings of that raster.
    #[test]
    fn the_packed_sector_fields_hold_their_largest_values() {
        let mut config = PpiConfig::new(4096, 1000.0, 1024);
        config.max_gap_deg = 179.9;
        assert!(config.validate().is_ok());
        assert!(PpiConfig { size: 4097, ..config.clone() }.validate().is_err(), "4096 px is the largest");
        assert!(PpiConfig { max_gap_deg: 180.0, ..config.clone() }.validate().is_err(), "gaps are below 180°");
        let shift = RasterGeometry { size: config.size, display_range_m: 1000.0 }.delta_shift();
        let most = (1u32 << 31).div_ceil(1 << shift);
        for n in [1, 2, 3, most] {
            let w = divisions_weight(n);
            assert_eq!((w & 0x7FFF, w >> 15), (n, (65536 + n / 2) / n), "N = {n}");
        }
        let rings = config.size / 2;
        let r = rings_shift(rings, rings - 1, shift);
        assert_eq!((r & 0xFFF, (r >> 12) & 0xFFF, r >> 24), (rings, rings - 1, shift));
    }

    /// The raw window holds 64 slots of the bench's 1024-sample sweeps, and a sweep and both its
    /// neighbours up to 21 760 samples (slots padded to 5 440 words), not one sample more.
    #[test]
    fn the_raw_window_holds_three_sweeps_up_to_21_760_samples() {
        let slots = |samples| raw_window_slots(&Params { sweep_words: raw_slot_words(samples), ..Zeroable::zeroed() });
        assert_eq!(slots(1024), Some(64));
        assert_eq!(slots(21_760), Some(3));
        assert_eq!(slots(21_761), None);
    }
}
