//! The CPU's raster and picture rows: `row_pitch` words apart, a few more than the display is
//! wide, where the GPU's are `size` apart. A tile's sixteen rows are drawn pixel by pixel in
//! angle order, so all sixteen are written at once. At a width of a power of two they lie
//! 8 KiB apart (2048 words) and fall in one set of the first-level cache, more rows than it
//! has ways: each pixel's store missed, and a 2048² rotation on one core took 32.6 ms against
//! 24.4 ms with the rows padded (docs/BENCHMARKS.md). The padding holds no pixel: `unpitched`
//! gives the rows without it, as the GPU's raster and picture are laid out.

use super::words::Words;
use std::sync::atomic::Ordering::Relaxed;

/// Words from one row's first pixel to the next's in a display `size` pixels across: a whole
/// number of 64-byte lines, an odd one, so that a tile's rows spread over the sets of a cache
/// whose sets are 64-byte lines at most 4 KiB apart (x86's and ARM's first levels) instead of
/// falling in one.
pub(crate) fn row_pitch(size: u32) -> u32 {
    const LINE_WORDS: u32 = 16;
    let lines = size.div_ceil(LINE_WORDS);
    (lines | 1) * LINE_WORDS
}

/// The `size` × `size` pixels of `words`, laid out `row_pitch(size)` apart, row by row.
pub(crate) fn unpitched(words: &Words, size: u32) -> Vec<u32> {
    let (size, pitch) = (size as usize, row_pitch(size) as usize);
    let rows = words.cells().chunks(pitch).take(size);
    rows.flat_map(|row| &row[..size.min(row.len())]).map(|w| w.load(Relaxed)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every width's rows are whole lines apart, at least as long as the width and padded by
    /// less than two lines; and the lines a tile's sixteen rows lie in, from a row start on a
    /// line or 16, 32 or 48 bytes into one (as a large allocation's start may be), fall at
    /// most two in a set of a 64-set cache of 64-byte lines, where an unpadded 2048 put all
    /// of them in one or two sets.
    #[test]
    fn a_tiles_rows_spread_over_the_cache_sets() {
        let most_in_a_set = |pitch: u32, skew: u32| {
            let mut sets = [0; 64];
            for row in 0..16 {
                let first = skew + row * pitch;
                for word in [first, first + 15] {
                    sets[(word / 16 % 64) as usize] += 1;
                }
            }
            // A row whose first and last words share a line counted it twice.
            let aligned = skew == 0;
            sets.iter().map(|&n| if aligned { n / 2 } else { n }).max().unwrap_or(0)
        };
        assert!(most_in_a_set(2048, 4) >= 16, "the unpadded width this is for");
        for size in 1..=4096 {
            let pitch = row_pitch(size);
            assert!(pitch >= size && pitch - size < 32 && pitch.is_multiple_of(16), "size {size}: pitch {pitch}");
            for skew in [0, 4, 8, 12] {
                let most = most_in_a_set(pitch, skew);
                assert!(most <= 2, "size {size}, pitch {pitch}, skew {skew}: {most} lines in a set");
            }
        }
    }

    /// The rows come back without their padding, in order.
    #[test]
    fn unpitched_rows_leave_the_padding_out() {
        for size in [3, 16, 17] {
            let pitch = row_pitch(size) as usize;
            let words = Words::zeroed(size as usize * pitch);
            for i in 0..size as usize * pitch {
                words.set(i, if i % pitch < size as usize { i as u32 } else { u32::MAX });
            }
            let want: Vec<u32> =
                (0..size as usize).flat_map(|row| (0..size as usize).map(move |x| (row * pitch + x) as u32)).collect();
            assert_eq!(unpitched(&words, size), want, "size {size}");
        }
    }
}
