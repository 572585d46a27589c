//! CPU twin of shaders/scan_convert.wgsl: azimuth-interpolated scan conversion of one group,
//! tile by tile, each pixel of a tile finding its sector (trying the previous pixel's and its
//! neighbours', and whether the angle is past the run, before the search), painted as it is
//! written (with its trail when trails are on), drawn where true motion places it, its trail
//! from the ground memory with true trails.

use super::colorize::paint;
use super::place::{ground_cell, place};
use super::tile::tile_pixels;
use super::words::Words;
use super::words::dispatch;
use crate::layout::{
    Group, MOTION_TRUE_TRAILS, NO_SAMPLE, Params, RASTER_VALID, SECTOR_NO_DATA, Sector, TILE_H, TILE_W, TRAIL_SHIFT,
    TileWork,
};
use crate::raster::PixelTable;

/// Tiles from which a dispatch runs on every core (about 10 ms of work on one).
const PARALLEL_TILES: u32 = 1024;

pub(crate) const INTERP_HOLD: u32 = 1;
pub(crate) const INTERP_AVERAGE: u32 = 2;

#[allow(clippy::manual_div_ceil)] // written as the WGSL is
fn interpolate(params: &Params, s: &Sector, angle: u32, ring: u32, despeckled: &Words) -> u32 {
    // The nearest drawn sweep i: β + i·δ for i < N, or the real sweep α = β + span for i = N.
    let d = angle.wrapping_sub(s.beta);
    // δ is a power of two: i = round(d / δ) by shifts.
    let last = (s.divisions - 1) << s.shift;
    let mut i = s.divisions;
    if 2 * d < last + s.span {
        i = (d >> s.shift) + ((d >> (s.shift - 1)) & 1);
        i = i.min(s.divisions - 1);
    }
    let mut a = despeckled.get((s.slot_a * params.rings + ring) as usize);
    let mut b = despeckled.get((s.slot_b * params.rings + ring) as usize);
    if a == NO_SAMPLE && b == NO_SAMPLE {
        return 0;
    }
    if a == NO_SAMPLE {
        a = b;
    }
    if b == NO_SAMPLE {
        b = a;
    }
    let n = s.divisions;
    // The GPU's pipeline constant SCAN_INTERP.
    let v = match params.interp {
        INTERP_HOLD => {
            if i == n {
                a
            } else {
                b
            }
        }
        INTERP_AVERAGE => {
            if i == 0 {
                b
            } else if i == n {
                a
            } else {
                (a + b + 1) / 2
            }
        }
        _ => {
            // b + i·(a−b)/N in 16-bit fixed point, kept between a and b.
            let t = b as i32 + (((a as i32 - b as i32) * (i * s.weight) as i32 + 32768) >> 16);
            t.clamp(a.min(b) as i32, a.max(b) as i32) as u32
        }
    };
    RASTER_VALID | v
}

// Trails (on): where the new word is weaker than what this pixel showed a rotation ago (its
// level or its trail), it keeps that, faded by the persistence, as its trail.
fn with_trail(params: &Params, word: u32, old: u32) -> u32 {
    if word & RASTER_VALID == 0 {
        return word;
    }
    let mut old_level = 0;
    if old & RASTER_VALID != 0 {
        old_level = old & 0xFF;
    }
    let old_trail = (old >> TRAIL_SHIFT) & 0xFF;
    let faded = (old_level.max(old_trail) * params.trails) >> 8;
    if faded > word & 0xFF {
        return word | (faded << TRAIL_SHIFT);
    }
    word
}

// Sector m of the tile's run: the group's sector w.first + m, wrapping past its last.
fn run_sector(g: &Group, w: &TileWork, m: u32) -> u32 {
    let mut k = w.first + m;
    if k >= g.sector_count {
        k -= g.sector_count;
    }
    k
}

// The sector of the tile's run holding `angle` (none where none does). Clockwise from the
// run's first sector's start, the last sector starting at or before the angle is the only one
// that can hold it. The loop runs ⌈log2 count⌉ times for every thread alike.
fn sector_of(g: &Group, sectors: &[Sector], w: &TileWork, angle: u32) -> Option<u32> {
    if w.count == 0 {
        return None;
    }
    let start = sectors[run_sector(g, w, 0) as usize].start;
    let rel = angle.wrapping_sub(start).wrapping_sub(1);
    let mut base = 0;
    let mut len = w.count;
    while len > 1 {
        let half = len / 2;
        if sectors[run_sector(g, w, base + half) as usize].start.wrapping_sub(start) <= rel {
            base += half;
        }
        len -= half;
    }
    let index = run_sector(g, w, base);
    let s = &sectors[index as usize];
    (rel.wrapping_sub(s.start.wrapping_sub(start)) <= s.reach).then_some(index)
}

// The sector holding `angle` among the previous pixel's sector `last` and the two beside it in
// the tile's run (CPU only: along a row the angle moves through the run a sector at a time).
// The run's sectors do not overlap, so one that holds the angle is the one the search finds.
fn nearby_sector(g: &Group, sectors: &[Sector], w: &TileWork, last: Option<u32>, angle: u32) -> Option<u32> {
    let k = last?;
    let m = if k >= w.first { k - w.first } else { k + g.sector_count - w.first };
    [m, m + 1, m.wrapping_sub(1)]
        .into_iter()
        .filter(|&c| c < w.count)
        .map(|c| run_sector(g, w, c))
        .find(|&c| sectors[c as usize].holds(angle))
}

// Whether `angle` lies past the tile's whole run, where the search would find nothing (CPU
// only: of the pixels a display's frame visits, about a quarter lie in tiles on the batch's
// edges but outside it). Measured from the run's first sector's start, the run ends where its
// last sector does.
fn beyond_run(g: &Group, sectors: &[Sector], w: &TileWork, angle: u32) -> bool {
    if w.count == 0 {
        return true;
    }
    let start = sectors[run_sector(g, w, 0) as usize].start;
    let last = &sectors[run_sector(g, w, w.count - 1) as usize];
    angle.wrapping_sub(start).wrapping_sub(1) > last.start.wrapping_sub(start).wrapping_add(last.reach)
}

// The run's sector holding `angle` (none where none does): `last` and its neighbours first,
// then an angle past the run turned away, then the shader's search.
fn find_sector(g: &Group, sectors: &[Sector], w: &TileWork, last: Option<u32>, angle: u32) -> Option<u32> {
    if let Some(k) = nearby_sector(g, sectors, w, last, angle) {
        return Some(k);
    }
    if beyond_run(g, sectors, w, angle) {
        return None;
    }
    sector_of(g, sectors, w, angle)
}

/// Touches the first word each row of tile (tx, ty) is drawn to in `words`, before the tile
/// is drawn (CPU only: a GPU hides memory latency with other threads). In a display paced at
/// 20 fps every frame's pixels are cold, and a tile's rows lie a raster row apart, where the
/// CPU's prefetcher cannot guess them; touched first, their cache misses overlap instead of
/// stalling the drawing row after row (about 5 % of the paced CPU cost, docs/BENCHMARKS.md).
fn touch_rows(params: &Params, tx: u32, ty: u32, words: &[&Words]) {
    for row in 0..TILE_H {
        let p = place(params, tx * TILE_W, ty * TILE_H + row);
        if p.inside {
            for w in words {
                w.touch((p.y * params.size + p.x) as usize);
            }
        }
    }
}

/// One dispatch: `sectors` and `tiles` are its windows of the batch's lists (from the
/// group's first sector and first tile on), as the shader binds them; its workgroups on all
/// cores when there are many (each writes its own tile's pixels).
#[allow(clippy::too_many_arguments)] // the shader's bindings, in its order
pub fn scan_convert(
    params: &Params,
    group: &Group,
    sectors: &[Sector],
    tiles: &[TileWork],
    table: &PixelTable,
    despeckled: &Words,
    raster: &Words,
    ground: &Words,
    palette: &[u32],
    image: &Words,
) {
    dispatch(group.tile_count, PARALLEL_TILES, |wid| {
        let w = &tiles[wid as usize];
        touch_rows(params, w.tile & 0xFFFF, w.tile >> 16, &[raster, image]);
        // The previous pixel's sector: it or one beside it holds the angle of nine in ten of the
        // pixels that have a sector.
        let mut last: Option<u32> = None;
        tile_pixels(params, table, w.tile & 0xFFFF, w.tile >> 16, |t| {
            if !t.inside {
                return;
            }
            let Some(index) = find_sector(group, sectors, w, last, t.angle) else {
                return;
            };
            last = Some(index);
            let s = &sectors[index as usize];
            let p = place(params, t.x, t.y);
            if !p.inside {
                return;
            }
            let mut word = 0;
            if s.kind != SECTOR_NO_DATA {
                word = interpolate(params, s, t.angle, t.ring, despeckled);
            }
            let at = (p.y * params.size + p.x) as usize;
            // The trail's memory: the ground cell (true trails) or the pixel itself.
            let true_trails = params.motion == MOTION_TRUE_TRAILS;
            let mut g = 0;
            if true_trails {
                g = ground_cell(params, t.x, t.y) as usize;
            }
            // The GPU's pipeline constant SCAN_TRAILS.
            if params.trails != 0 {
                let old = if true_trails { ground.get(g) } else { raster.get(at) };
                word = with_trail(params, word, old);
            }
            if true_trails {
                ground.set(g, word);
            }
            raster.set(at, word);
            paint(palette, image, params.size, p.x, p.y, word);
        });
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use bytemuck::Zeroable;

    /// The shortcuts find what the shader's search finds: for a run that wraps past the group's
    /// last sector and crosses angle 0, with a gap between two sectors, at every sector's edges
    /// (one unit either side) and between, from every previous pixel's sector and from none.
    #[test]
    fn shortcuts_find_the_sector_the_search_finds() {
        // (start, reach): the arc (start, start + reach + 1], sorted clockwise from the first.
        let arcs = [(1000, 499), (1500, 999), (9000, 99), (u32::MAX - 2000, 1500), (u32::MAX - 499, 1200)];
        let sectors: Vec<Sector> =
            arcs.iter().map(|&(start, reach)| Sector { start, reach, ..Sector::zeroed() }).collect();
        let g = Group { sector_count: 5, tile_count: 1, ..Group::zeroed() };
        for (first, count) in [(3, 4), (0, 5), (2, 1), (4, 3), (1, 0)] {
            let w = TileWork { first, count, ..TileWork::zeroed() };
            let edges = arcs.iter().flat_map(|&(start, reach)| [start, start.wrapping_add(reach).wrapping_add(1)]);
            let angles: Vec<u32> = edges
                .flat_map(|e| [e.wrapping_sub(1), e, e.wrapping_add(1), e.wrapping_add(250)])
                .chain((0..64).map(|k| k << 26))
                .collect();
            let lasts = (0..count).map(|m| Some(run_sector(&g, &w, m))).chain([None]);
            for last in lasts {
                for &angle in &angles {
                    let want = sector_of(&g, &sectors, &w, angle);
                    assert_eq!(
                        find_sector(&g, &sectors, &w, last, angle),
                        want,
                        "run {first}+{count}, last {last:?}, angle {angle}"
                    );
                }
            }
        }
    }
}
