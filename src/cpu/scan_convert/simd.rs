//! The CPU's pixel loop eight pixels at a time, on x86-64 CPUs with AVX2 (chosen at run time):
//! a run of a tile's pixels, in angle order, that one sector draws (`draw_tile`), for the
//! display without trails whose tile is drawn inside the raster. Each lane does for its pixel
//! what the scalar loop (`interpolate`, `paint`) does, in the same integer arithmetic with the
//! same wrapping, so the picture is the same bit for bit; `cpu::tests` draws scenes both ways.
//! The loads are gathered; the stores go a lane at a time (AVX2 has no scatter), to the same
//! shared words as the scalar loop's. Elsewhere (no AVX2, or not x86-64) the scalar loop runs.

use super::Unpacked;
use crate::cpu::colorize::Palette;
use crate::cpu::tile_order::Entry;
use crate::layout::TILE_PIXELS;
use std::sync::atomic::AtomicU32;

// A pixel's row and column in its tile are k's high and low four bits.
const _: () = assert!(crate::layout::TILE_W == 16);

/// The lanes of the loop.
pub(super) const LANES: usize = 8;

/// What a run's pixels read and write besides their sector: the tile's angles (the pixel
/// table's, by k), the despeckled ring, the palette, the raster and the picture. (Off x86-64
/// only `draw_run`'s checks read it.)
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(super) struct Run<'a> {
    pub(super) angles: &'a [u32],
    pub(super) despeckled: &'a [AtomicU32],
    pub(super) palette: &'a Palette,
    pub(super) raster: &'a [AtomicU32],
    pub(super) image: &'a [AtomicU32],
    /// The raster word of the tile's first pixel, and the raster's width.
    pub(super) tile_at: u32,
    pub(super) size: u32,
    /// One past the largest ring of the tile order's pixels (`TileOrder::rings`).
    pub(super) rings: u32,
}

/// Whether this CPU runs the loop.
pub(super) fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    return false;
}

/// Draws `entries`, at least `LANES` of them and every one in sector `s`, `LANES` at a time;
/// where their count is not a multiple of it, the last lanes overlap the ones before (those
/// pixels are drawn twice, the same). False, drawing none, where it cannot: the CPU has no AVX2
/// (`available` said so first), or a gather could read past its buffer (where the scalar loop's
/// checked reads would stop).
pub(super) fn draw_run<const INTERP: u32>(run: &Run, s: &Unpacked, entries: &[Entry]) -> bool {
    // Every ring the entries hold is below `run.rings`: its word is within this many of ring 0's.
    let last_word = (s.a_at.max(s.b_at) as usize).saturating_add(run.rings as usize / 4);
    let in_bounds = run.angles.len() >= TILE_PIXELS as usize
        && last_word < run.despeckled.len()
        && run.despeckled.len() <= i32::MAX as usize;
    if entries.len() < LANES || !in_bounds || !available() {
        return false;
    }
    #[cfg(target_arch = "x86_64")]
    // SAFETY: AVX2 is available (checked above), and every gather is within its buffer: a
    // pixel's k is below TILE_PIXELS, its ring's word within `last_word`, a palette index at
    // most NO_DATA.
    unsafe {
        avx2::draw_run::<INTERP>(run, s, entries)
    };
    cfg!(target_arch = "x86_64")
}

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::super::{INTERP_AVERAGE, INTERP_HOLD};
    use super::*;
    use crate::layout::RASTER_VALID;
    use crate::palette::NO_DATA;
    use std::arch::x86_64::*;
    use std::sync::atomic::Ordering::Relaxed;

    /// A sector's fields in every lane.
    struct Lanes {
        start: __m256i,
        halfway: __m256i,
        a_at: __m256i,
        b_at: __m256i,
        rings_a: __m256i,
        rings_b: __m256i,
        n: __m256i,
        n_less_1: __m256i,
        weight: __m256i,
        /// The shifts as the scalar `>>` takes them in a release build: modulo 32.
        shift: __m128i,
        shift_less_1: __m128i,
    }

    #[target_feature(enable = "avx2")]
    fn lanes(s: &Unpacked) -> Lanes {
        let all = |v: u32| _mm256_set1_epi32(v as i32);
        Lanes {
            start: all(s.start),
            halfway: all(s.halfway),
            a_at: all(s.a_at),
            b_at: all(s.b_at),
            rings_a: all(s.rings_a),
            rings_b: all(s.rings_b),
            n: all(s.n),
            n_less_1: all(s.n.wrapping_sub(1)),
            weight: all(s.weight),
            shift: _mm_cvtsi32_si128((s.shift & 31) as i32),
            shift_less_1: _mm_cvtsi32_si128((s.shift.wrapping_sub(1) & 31) as i32),
        }
    }

    /// `draw_run`'s loop. Safety: the caller's (`super::draw_run`).
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn draw_run<const INTERP: u32>(run: &Run, s: &Unpacked, entries: &[Entry]) {
        let sector = lanes(s);
        let mut from = 0;
        loop {
            let at = from.min(entries.len() - LANES);
            // SAFETY: `LANES` entries from `at`, a u32 each (`Entry` is transparent).
            let e = unsafe { _mm256_loadu_si256(entries[at..at + LANES].as_ptr() as *const __m256i) };
            // SAFETY: the caller's.
            unsafe { draw_eight::<INTERP>(run, &sector, e) };
            if at + LANES == entries.len() {
                return;
            }
            from += LANES;
        }
    }

    /// Unsigned a < b, lane by lane (AVX2 compares signed).
    #[target_feature(enable = "avx2")]
    fn below(a: __m256i, b: __m256i) -> __m256i {
        let sign = _mm256_set1_epi32(i32::MIN);
        _mm256_cmpgt_epi32(_mm256_xor_si256(b, sign), _mm256_xor_si256(a, sign))
    }

    /// Eight pixels (entries `e`): `interpolate` and `paint`, lane by lane. Safety: the
    /// caller's.
    #[target_feature(enable = "avx2")]
    unsafe fn draw_eight<const INTERP: u32>(run: &Run, c: &Lanes, e: __m256i) {
        let all = |v: u32| _mm256_set1_epi32(v as i32);
        let k = _mm256_and_si256(e, all(0xFF));
        let ring = _mm256_srli_epi32::<8>(e);
        // SAFETY (each gather): the caller's.
        let angle = unsafe { _mm256_i32gather_epi32::<4>(run.angles.as_ptr() as *const i32, k) };
        // Past a sweep's samples it has no data: the other's is drawn, or none.
        let has_a = _mm256_cmpgt_epi32(c.rings_a, ring);
        let has_b = _mm256_cmpgt_epi32(c.rings_b, ring);
        let word = _mm256_srli_epi32::<2>(ring);
        let byte = _mm256_slli_epi32::<3>(_mm256_and_si256(ring, all(3)));
        let despeckled = run.despeckled.as_ptr() as *const i32;
        let a_word = unsafe { _mm256_i32gather_epi32::<4>(despeckled, _mm256_add_epi32(c.a_at, word)) };
        let b_word = unsafe { _mm256_i32gather_epi32::<4>(despeckled, _mm256_add_epi32(c.b_at, word)) };
        let mut a = _mm256_and_si256(_mm256_srlv_epi32(a_word, byte), all(0xFF));
        let mut b = _mm256_and_si256(_mm256_srlv_epi32(b_word, byte), all(0xFF));
        a = _mm256_blendv_epi8(b, a, has_a);
        b = _mm256_blendv_epi8(a, b, has_b);
        // The nearest drawn sweep i, as `interpolate` rounds it.
        let d = _mm256_sub_epi32(angle, c.start);
        let nearest = _mm256_add_epi32(
            _mm256_srl_epi32(d, c.shift),
            _mm256_and_si256(_mm256_srl_epi32(d, c.shift_less_1), all(1)),
        );
        let before_half = below(_mm256_add_epi32(d, d), c.halfway);
        let i = _mm256_blendv_epi8(c.n, _mm256_min_epu32(nearest, c.n_less_1), before_half);
        let v = match INTERP {
            INTERP_HOLD => _mm256_blendv_epi8(b, a, _mm256_cmpeq_epi32(i, c.n)),
            INTERP_AVERAGE => {
                let mean = _mm256_srli_epi32::<1>(_mm256_add_epi32(_mm256_add_epi32(a, b), all(1)));
                let v = _mm256_blendv_epi8(mean, a, _mm256_cmpeq_epi32(i, c.n));
                _mm256_blendv_epi8(v, b, _mm256_cmpeq_epi32(i, _mm256_setzero_si256()))
            }
            _ => {
                let step = _mm256_mullo_epi32(_mm256_sub_epi32(a, b), _mm256_mullo_epi32(i, c.weight));
                let t = _mm256_add_epi32(b, _mm256_srai_epi32::<16>(_mm256_add_epi32(step, all(32768))));
                _mm256_min_epi32(_mm256_max_epi32(t, _mm256_min_epi32(a, b)), _mm256_max_epi32(a, b))
            }
        };
        let drawn = _mm256_or_si256(has_a, has_b);
        let word = _mm256_and_si256(drawn, _mm256_or_si256(v, all(RASTER_VALID)));
        // No trails: a drawn pixel's colour is its level's, one with no data NO_DATA's.
        let index = _mm256_blendv_epi8(all(NO_DATA as u32), v, drawn);
        let colour = unsafe { _mm256_i32gather_epi32::<4>(run.palette.as_ptr() as *const i32, index) };
        let row = _mm256_mullo_epi32(_mm256_srli_epi32::<4>(k), all(run.size));
        let at = _mm256_add_epi32(all(run.tile_at), _mm256_add_epi32(row, _mm256_and_si256(k, all(15))));
        store(run, at, word, colour);
    }

    /// The eight pixels' words into the raster and their colours into the picture, a lane at
    /// a time.
    #[target_feature(enable = "avx2")]
    fn store(run: &Run, at: __m256i, word: __m256i, colour: __m256i) {
        let lanes = |v: __m256i| {
            let mut out = [0u32; LANES];
            // SAFETY: `out` holds the eight lanes.
            unsafe { _mm256_storeu_si256(out.as_mut_ptr() as *mut __m256i, v) };
            out
        };
        let (at, word, colour) = (lanes(at), lanes(word), lanes(colour));
        for lane in 0..LANES {
            run.raster[at[lane] as usize].store(word[lane], Relaxed);
            run.image[at[lane] as usize].store(colour[lane], Relaxed);
        }
    }
}
