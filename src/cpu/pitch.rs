//! The CPU's raster and picture rows: `row_pitch` words apart, a few more than the display is
//! wide, where the GPU's are `size` apart. A tile's sixteen rows are drawn pixel by pixel in
//! angle order, so all sixteen are written at once. At a width of a power of two they lie
//! 8 KiB apart (2048 words) and fall in one set of the first-level cache, more rows than it
//! has ways: each pixel's store missed, and a 2048² rotation on one core took 32.6 ms against
//! 24.4 ms with the rows padded (docs/BENCHMARKS.md). The padding holds no pixel and is never
//! read: `unpitched` gives the rows without it, as the GPU's raster and picture are laid out.

/// Words from one row's first pixel to the next's in a display `size` pixels across: a whole
/// number of 64-byte lines, an odd one, so that the rows of a tile fall in different sets of
/// a cache whose sets are 64-byte lines at most 4 KiB apart (x86's and ARM's first levels).
pub(crate) fn row_pitch(size: u32) -> u32 {
    const LINE_WORDS: u32 = 16;
    let lines = size.div_ceil(LINE_WORDS);
    (lines | 1) * LINE_WORDS
}

/// The `size` × `size` pixels of `words` laid out `row_pitch(size)` apart, row by row.
pub(crate) fn unpitched(words: &[u32], size: u32) -> Vec<u32> {
    let (size, pitch) = (size as usize, row_pitch(size) as usize);
    words.chunks(pitch).take(size).flat_map(|row| &row[..size.min(row.len())]).copied().collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every width's rows are whole lines apart and at least as long as the width, with less
    /// than two lines of padding, and the sixteen rows of a tile fall in sixteen different
    /// sets of a 64-set cache of 64-byte lines.
    #[test]
    fn a_tiles_rows_fall_in_different_cache_sets() {
        for size in 1..=4096 {
            let pitch = row_pitch(size);
            assert!(pitch >= size && pitch - size < 32 && pitch.is_multiple_of(16), "size {size}: pitch {pitch}");
            let mut sets: Vec<u32> = (0..16).map(|row| row * pitch / 16 % 64).collect();
            sets.sort_unstable();
            sets.dedup();
            assert_eq!(sets.len(), 16, "size {size}: pitch {pitch}");
        }
    }

    /// The rows come back without their padding, in order.
    #[test]
    fn unpitched_rows_leave_the_padding_out() {
        let size = 3;
        let pitch = row_pitch(size) as usize;
        let words: Vec<u32> =
            (0..size as usize * pitch).map(|i| if i % pitch < 3 { i as u32 } else { u32::MAX }).collect();
        let want: Vec<u32> = (0..3).flat_map(|row| (0..3).map(move |x| (row * pitch + x) as u32)).collect();
        assert_eq!(unpitched(&words, size), want);
    }
}
