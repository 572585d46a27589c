//! The data both backends consume, laid out exactly as the WGSL in shaders/common.wgsl sees it.
//!
//! The planner fills these; the GPU backend uploads them byte for byte and the CPU reference
//! reads the very same values. `src/tests/shaders.rs` checks every offset and size against naga's
//! layout of the WGSL structs, so a field added on one side only fails a test.

use bytemuck::{Pod, Zeroable};

/// Sentinel ring slot: "no neighbouring sweep" for along-azimuth despeckle.
pub const NO_SLOT: u32 = u32::MAX;
/// A despeckled ring value beyond the sweep's last sample (real values are 0–255).
pub const NO_SAMPLE: u32 = u32::MAX;
/// Raster word flag: the pixel holds data (bits 0–7 are the amplitude). A word without it is no-data.
pub const RASTER_VALID: u32 = 0x100;
/// Where a raster word keeps its trail level (bits 16–23).
pub const TRAIL_SHIFT: u32 = 16;
/// Sector kinds.
pub const SECTOR_INTERPOLATE: u32 = 0;
pub const SECTOR_NO_DATA: u32 = 1;
/// Threads per workgroup in every 1-D pass (`WORKGROUP` in common.wgsl).
pub const WORKGROUP: u32 = 256;
/// Most workgroups along x; larger passes spill into y (WebGPU's per-dimension limit).
pub const MAX_GROUPS_X: u32 = 65535;

/// Per-pipeline constants (uniform).
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct Params {
    /// Samples per sweep.
    pub samples: u32,
    /// u32 words per packed raw sweep (4 samples a word, low byte first).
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
    pub _pad1: u32,
    pub _pad2: u32,
}

/// One sweep to despeckle: where it and its azimuth neighbours sit in the ring.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct DespeckleJob {
    pub slot: u32,
    /// Previous sweep's slot, or `NO_SLOT` (only read in along-azimuth mode).
    pub prev_slot: u32,
    /// Next sweep's slot, or `NO_SLOT`.
    pub next_slot: u32,
    /// Ring radius (pixels) → sample index for this sweep's range.
    pub scale: f32,
}

/// One pixel of the angle-sorted table.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct TableEntry {
    /// Packed pixel coordinates: x | y << 16.
    pub pixel: u32,
    /// Pixel-centre angle clockwise from up, fixed point (2³² = 360°).
    pub angle: u32,
    /// Pixel-centre distance from the centre, pixels.
    pub radius: f32,
}

/// A run of the angle-sorted pixel table written from one pair of real sweeps.
///
/// Pixel k of the run is table entry `first + k`. Drawn sweeps stand at β, β+δ, …, β+(N−1)δ
/// and α = β + span; a pixel takes the nearest one, i, and its data comes from the sweeps in
/// `slot_b` (i = 0) and `slot_a` (i = N) as the interpolation mode says.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Sector {
    pub first: u32,
    pub count: u32,
    /// `SECTOR_INTERPOLATE` or `SECTOR_NO_DATA`.
    pub kind: u32,
    /// Display azimuth of the previous real sweep, fixed point (2³² = 360°).
    pub beta: u32,
    /// α − β, fixed point: the real sweep a is drawn at β + span, not at β + N·δ.
    pub span: u32,
    /// log2 of the angular step δ between drawn sweeps (fixed point).
    pub shift: u32,
    /// N: the number of divisions between the two real sweeps (N − 1 interpolated sweeps).
    pub divisions: u32,
    /// round(2¹⁶ / N): interpolated sweep i weighs a by i·weight / 2¹⁶.
    pub weight: u32,
    pub slot_a: u32,
    pub slot_b: u32,
}

/// One workgroup's share of a sector: its pixels `start .. start + WORKGROUP` (clipped to the
/// sector). A chunk list instead of a per-thread search for the sector: on lavapipe the search
/// cost a fifth of the pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct Chunk {
    pub sector: u32,
    pub start: u32,
}

/// One dispatch: chunks `first_chunk .. first_chunk + chunk_count`, one workgroup each, of
/// sectors none of which overlaps another, so their pixels can be written in any order.
/// Groups run in order: a later sweep overwrites an earlier one.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Pod, Zeroable)]
pub struct Group {
    pub first_chunk: u32,
    pub chunk_count: u32,
    pub _pad0: u32,
    pub _pad1: u32,
}

impl Group {
    /// Workgroups to dispatch for this group, as (x, y).
    pub fn workgroups(&self) -> (u32, u32) {
        workgroups_for(self.chunk_count)
    }
}

/// `n` workgroups as (x, y), spilling into y past the per-dimension limit.
pub fn workgroups_for(n: u32) -> (u32, u32) {
    if n <= MAX_GROUPS_X { (n, 1) } else { (MAX_GROUPS_X, n.div_ceil(MAX_GROUPS_X)) }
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
