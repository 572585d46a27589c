//! The CPU's pixel loop eight pixels at a time, on x86-64 CPUs with AVX2 (chosen at run time):
//! a run of a tile's pixels, in angle order, that one sector draws (`draw_tile`), for the
//! display without trails whose tile is drawn inside the raster. Each lane does for its pixel
//! what the scalar loop (`interpolate`, `paint`) does, in the same integer arithmetic with the
//! same wrapping, so the picture is the same bit for bit; `cpu::tests` draws scenes both ways.
//! The entries and their angles are loaded eight at once, in order (`TileOrder` keeps the
//! angles beside the entries); each sweep's words for the tile's rings are loaded once a run,
//! as one block (`Tile::first_word`), and a lane's word is permuted out of it. The stores go a
//! lane at a time (AVX2 has no scatter), each colour read from the palette as it is stored, to
//! the same shared words as the scalar loop's. The tile's walk is compiled for AVX2 with the
//! loop inlined into it (`compiled_for_simd`). Elsewhere (no AVX2, or not x86-64) the scalar
//! loop runs.

use super::Unpacked;
use crate::cpu::colorize::Palette;
use crate::cpu::tile_order::BLOCK_WORDS;
use crate::cpu::tile_order::Entry;
use crate::layout::{TILE_H, TILE_W};
use std::sync::atomic::AtomicU32;

// A pixel's row and column in its tile are k's high and low four bits.
const _: () = assert!(crate::layout::TILE_W == 16);

/// The lanes of the loop.
pub(super) const LANES: usize = 8;

/// What a run's pixels read and write besides their sector and their angles: the despeckled
/// ring, the palette, the raster and the picture. (Off x86-64 only `draw_span`'s checks read
/// it.)
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(super) struct Run<'a> {
    pub(super) despeckled: &'a [AtomicU32],
    pub(super) palette: &'a Palette,
    pub(super) raster: &'a [AtomicU32],
    pub(super) image: &'a [AtomicU32],
    /// The raster word of the tile's first pixel, and the words from a row to the next
    /// (`pitch::row_pitch`).
    pub(super) tile_at: u32,
    pub(super) pitch: u32,
    /// The sweeps' word holding the tile's lowest ring (`Tile::first_word`): a sweep's words
    /// from it, `BLOCK_WORDS` of them, hold all the tile's rings.
    pub(super) first_word: u32,
}

/// Whether this CPU runs the loop.
pub(super) fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    return std::arch::is_x86_feature_detected!("avx2");
    #[cfg(not(target_arch = "x86_64"))]
    return false;
}

/// The pixels of a tile's walk one sector may draw from pixel `from` on: those before `end`
/// (the end of the part of the walk it is in, whose keys rise) whose key, the angle less
/// `key_of`, is at most `last_key` (`Cursor::last_key`). (Off x86-64 only `draw_span`'s checks
/// read it.)
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(super) struct Span {
    pub(super) from: usize,
    pub(super) end: usize,
    pub(super) key_of: u32,
    pub(super) last_key: u32,
}

/// Draws the pixels of `span`, every one in sector `s`, `LANES` at a time from a tile's
/// `readable` entries and angles (`Tile::readable`): each eight's keys say which of its lanes
/// are the sector's, and the first that is not ends the span. How many it drew: none where
/// it cannot (the CPU has no AVX2, which `available` said first, or a read or write could
/// fall outside its buffer, where the scalar loop's checked ones would stop) or where the
/// first pixel's key is past `last_key`. Inlined, with the loop, into the walk
/// (`compiled_for_simd`).
#[inline(always)]
pub(super) fn draw_span<const INTERP: u32>(run: &Run, s: &Unpacked, readable: (&[Entry], &[u32]), span: Span) -> usize {
    // The two sweeps' blocks of the tile's rings, and the tile's last pixel (k = 255).
    let block_end = (s.a_at.max(s.b_at) as usize).saturating_add((run.first_word + BLOCK_WORDS) as usize);
    let last_pixel = run.tile_at as usize + (TILE_H as usize - 1) * run.pitch as usize + TILE_W as usize - 1;
    // Eight lanes from any pixel before the end.
    let lanes_end = span.end + LANES - 1;
    let in_bounds = block_end <= run.despeckled.len()
        && last_pixel < run.raster.len().min(run.image.len())
        && lanes_end <= readable.0.len().min(readable.1.len());
    if span.from >= span.end || !in_bounds || !available() {
        return 0;
    }
    #[cfg(target_arch = "x86_64")]
    // SAFETY: AVX2 is available (checked above), and every read and write is within its
    // buffer: the lanes within `lanes_end`, the blocks end at `block_end`, a palette index is
    // at most NO_DATA, and a pixel's k is below TILE_PIXELS, so its word is at most
    // `last_pixel`.
    return unsafe { avx2::draw_span::<INTERP>(run, s, readable, span) };
    #[cfg(not(target_arch = "x86_64"))]
    return 0;
}

/// Runs `walk`, a tile's walk whose runs go to `draw_span`, compiled for AVX2 where the CPU
/// has it: the walk and the eight-pixel loop are then one function, whose constants stay in
/// registers from run to run where each call set them up again (docs/BENCHMARKS.md).
#[inline(always)]
pub(super) fn compiled_for_simd(walk: impl FnOnce()) {
    #[cfg(target_arch = "x86_64")]
    if available() {
        // SAFETY: AVX2 is available.
        unsafe { avx2::walk(walk) };
        return;
    }
    walk()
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
        /// Sweep a's and sweep b's words from the tile's first (`Run::first_word`), and that
        /// word in every lane.
        a_block: __m256i,
        b_block: __m256i,
        first_word: __m256i,
        rings_a: __m256i,
        rings_b: __m256i,
        n: __m256i,
        n_less_1: __m256i,
        weight: __m256i,
        /// The shifts as the scalar `>>` takes them in a release build: modulo 32.
        shift: __m128i,
        shift_less_1: __m128i,
    }

    /// Safety: the caller's (`super::draw_span`).
    #[target_feature(enable = "avx2")]
    unsafe fn lanes(run: &Run, s: &Unpacked) -> Lanes {
        let all = |v: u32| _mm256_set1_epi32(v as i32);
        // SAFETY: `BLOCK_WORDS` (eight) words from each, within the ring (the caller's check).
        let block = |at: u32| unsafe {
            _mm256_loadu_si256(run.despeckled.as_ptr().add((at + run.first_word) as usize) as *const __m256i)
        };
        Lanes {
            start: all(s.start),
            halfway: all(s.halfway),
            a_block: block(s.a_at),
            b_block: block(s.b_at),
            first_word: all(run.first_word),
            rings_a: all(s.rings_a),
            rings_b: all(s.rings_b),
            n: all(s.n),
            n_less_1: all(s.n.wrapping_sub(1)),
            weight: all(s.weight),
            shift: _mm_cvtsi32_si128((s.shift & 31) as i32),
            shift_less_1: _mm_cvtsi32_si128((s.shift.wrapping_sub(1) & 31) as i32),
        }
    }

    /// `compiled_for_simd`'s body. Safety: the CPU has AVX2.
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn walk(walk: impl FnOnce()) {
        walk()
    }

    /// `draw_span`'s loop. Safety: the caller's (`super::draw_span`).
    #[target_feature(enable = "avx2")]
    #[inline]
    pub(super) unsafe fn draw_span<const INTERP: u32>(
        run: &Run,
        s: &Unpacked,
        readable: (&[Entry], &[u32]),
        span: Span,
    ) -> usize {
        // SAFETY: the caller's.
        let sector = unsafe { lanes(run, s) };
        let (key_of, last_key) = (_mm256_set1_epi32(span.key_of as i32), _mm256_set1_epi32(span.last_key as i32));
        let mut at = span.from;
        loop {
            // SAFETY: `LANES` entries and angles from `at`, a u32 each (`Entry` is transparent),
            // within `readable` (the caller's).
            let (e, angle) = unsafe {
                let load = |p: *const u32| _mm256_loadu_si256(p as *const __m256i);
                (load(readable.0.as_ptr().add(at) as *const u32), load(readable.1.as_ptr().add(at)))
            };
            // The lanes whose key is at most the last: a first few, as the keys rise.
            let key = _mm256_sub_epi32(angle, key_of);
            let drawn = _mm256_cmpeq_epi32(_mm256_min_epu32(key, last_key), key);
            let mask = _mm256_movemask_ps(_mm256_castsi256_ps(drawn)) as u32;
            let count = ((!mask).trailing_zeros() as usize).min(span.end - at);
            // SAFETY: the caller's.
            unsafe { draw_eight::<INTERP>(run, &sector, e, angle, count) };
            at += count;
            if count < LANES || at == span.end {
                return at - span.from;
            }
        }
    }

    /// Unsigned a < b, lane by lane (AVX2 compares signed).
    #[target_feature(enable = "avx2")]
    fn below(a: __m256i, b: __m256i) -> __m256i {
        let sign = _mm256_set1_epi32(i32::MIN);
        _mm256_cmpgt_epi32(_mm256_xor_si256(b, sign), _mm256_xor_si256(a, sign))
    }

    /// Eight pixels (entries `e`, angles `angle`): `interpolate` and `paint`, lane by lane,
    /// the first `count` of them stored. Safety: the caller's.
    #[target_feature(enable = "avx2")]
    unsafe fn draw_eight<const INTERP: u32>(run: &Run, c: &Lanes, e: __m256i, angle: __m256i, count: usize) {
        let all = |v: u32| _mm256_set1_epi32(v as i32);
        let k = _mm256_and_si256(e, all(0xFF));
        let ring = _mm256_srli_epi32::<8>(e);
        // Past a sweep's samples it has no data: the other's is drawn, or none.
        let has_a = _mm256_cmpgt_epi32(c.rings_a, ring);
        let has_b = _mm256_cmpgt_epi32(c.rings_b, ring);
        // A ring's word in the tile's blocks (below `BLOCK_WORDS`: `TileOrder::blocks_hold_rings`).
        let word = _mm256_sub_epi32(_mm256_srli_epi32::<2>(ring), c.first_word);
        let byte = _mm256_slli_epi32::<3>(_mm256_and_si256(ring, all(3)));
        let a_word = _mm256_permutevar8x32_epi32(c.a_block, word);
        let b_word = _mm256_permutevar8x32_epi32(c.b_block, word);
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
        let row = _mm256_mullo_epi32(_mm256_srli_epi32::<4>(k), all(run.pitch));
        let at = _mm256_add_epi32(all(run.tile_at), _mm256_add_epi32(row, _mm256_and_si256(k, all(15))));
        // SAFETY: the caller's.
        unsafe { store(run, at, word, index, count) };
    }

    /// The first `count` pixels' words into the raster and their colours into the picture, a
    /// lane at a time. Safety: the caller's.
    #[target_feature(enable = "avx2")]
    unsafe fn store(run: &Run, at: __m256i, word: __m256i, index: __m256i, count: usize) {
        let lanes = |v: __m256i| {
            let mut out = [0u32; LANES];
            // SAFETY: `out` holds the eight lanes.
            unsafe { _mm256_storeu_si256(out.as_mut_ptr() as *mut __m256i, v) };
            out
        };
        let (at, word, index) = (lanes(at), lanes(word), lanes(index));
        for lane in 0..count.min(LANES) {
            // SAFETY: at most the tile's last pixel, within both (the caller's check).
            let (raster, image) =
                unsafe { (run.raster.get_unchecked(at[lane] as usize), run.image.get_unchecked(at[lane] as usize)) };
            raster.store(word[lane], Relaxed);
            image.store(run.palette[(index[lane] as usize).min(NO_DATA)], Relaxed);
        }
    }
}
