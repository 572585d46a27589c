//! CPU twin of shaders/chunk.wgsl: each thread's pixel, walked workgroup by workgroup.

use crate::layout::{Chunk, Group, Sector, TableEntry, WORKGROUP};
use crate::raster::PixelTable;

/// Calls `pixel` with the sector and table entry of every valid thread of the group, in
/// workgroup order (threads past their sector's end do nothing, as in `work_of`).
pub fn for_each_work(
    group: &Group,
    sectors: &[Sector],
    chunks: &[Chunk],
    table: &PixelTable,
    mut pixel: impl FnMut(&Sector, TableEntry),
) {
    for index in 0..group.chunk_count {
        let c = chunks[(group.first_chunk + index) as usize];
        let sector = &sectors[c.sector as usize];
        for lid in 0..WORKGROUP {
            let local = c.start + lid;
            if local >= sector.count {
                break;
            }
            pixel(sector, table.entries[(sector.first + local) as usize]);
        }
    }
}
