//! Cache-line prefetches for the CPU's scan conversion: while one tile draws, the next tile's
//! pixel order, angles and raster rows are asked for, so that their misses (the tables are
//! read once a rotation, from memory, and a tile's rows lie a raster row apart, where the
//! CPU's own prefetcher cannot guess them) overlap the drawing instead of stalling it. A GPU
//! hides the same latency with other threads. On x86-64 a prefetch instruction; elsewhere
//! nothing.

/// A cache line's bytes.
const LINE: usize = 64;

/// Asks for every cache line `data` lies in (its first need not start one).
pub(crate) fn lines<T>(data: &[T]) {
    let first = data.as_ptr() as *const u8;
    let skew = first as usize % LINE;
    // From the first line's start, a line at a time while one starts within the data (a
    // plain loop: with `step_by` the loop cost as much again as the prefetches).
    let (mut offset, end) = (0, skew + std::mem::size_of_val(data));
    while offset < end {
        line(first.wrapping_add(offset).wrapping_sub(skew));
        offset += LINE;
    }
}

/// Asks for the lines of `count` rows of `data`, `width` items each, `stride` items apart from
/// item `first` (a tile's rows in the raster), where a row's bytes fit in a line: its first and
/// last byte's lines are all it lies in. Addresses only are formed, none checked against
/// `data` (a prefetch cannot fault): a row past it is asked for and never read.
pub(crate) fn rows<T>(data: &[T], first: usize, count: usize, stride: usize, width: usize) {
    let bytes = width * std::mem::size_of::<T>();
    debug_assert!(bytes <= LINE, "a row of {bytes} bytes is longer than a line");
    let base = data.as_ptr() as *const u8;
    for row in 0..count {
        let at = base.wrapping_add((first + row * stride) * std::mem::size_of::<T>());
        line(at);
        line(at.wrapping_add(bytes.saturating_sub(1)));
    }
}

/// Asks for the cache line holding `at`. A prefetch reads nothing and cannot fault, whatever
/// the address.
fn line(at: *const u8) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE is part of x86-64, and a prefetch has no effect but on the caches.
    unsafe {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>(at as *const i8)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let _ = at;
}
