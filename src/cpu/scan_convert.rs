//! CPU twin of shaders/scan_convert.wgsl: azimuth-interpolated scan conversion of one group,
//! tile by tile, each pixel of a tile finding its sector through the group's lookup table,
//! painted as it is written (with its trail when trails are on), drawn where true motion
//! places it, its trail from the ground memory with true trails. What the shader works out at
//! every pixel and is the same for many, the CPU works out once: a dispatch's sectors unpacked
//! (`Unpacked`), and whether a tile lands wholly inside the raster (`placed_inside`).

use super::colorize::paint;
use super::place::{Place, ground_cell, place};
use super::tile::{TilePixel, tile_pixels};
use super::words::dispatch;
use super::words::{Window, Words};
use crate::layout::{
    Group, MOTION_TRUE_TRAILS, Params, RASTER_VALID, SECTOR_BORROWED, Sector, TILE_H, TILE_W, TRAIL_SHIFT, TileWork,
};
use crate::raster::PixelTable;

/// Tiles from which a dispatch runs on every core (about 10 ms of work on one).
const PARALLEL_TILES: u32 = 1024;

pub(crate) const INTERP_LINEAR: u32 = 0;
pub(crate) const INTERP_HOLD: u32 = 1;
pub(crate) const INTERP_AVERAGE: u32 = 2;

/// A group's two windows of the despeckled ring, the shader's bindings 5 and 11: every other
/// slot from its first slot (its even slots, counted from there), and every other from the next.
pub(crate) struct Windows<'a> {
    pub(crate) even: Window<'a>,
    pub(crate) odd: Window<'a>,
}

/// A sector's fields as the pixel loop reads them, unpacked once a dispatch where the shader
/// unpacks them at every pixel (`Sector`'s packed words): the masks, shifts and products
/// were about a tenth of a CPU rotation's instructions (docs/BENCHMARKS.md).
pub(crate) struct Unpacked {
    /// The arc's start clockwise from the group's first sector's, the lookup's key.
    from: u32,
    start: u32,
    reach: u32,
    /// Ring 0's word of the even sweep in the even window, of the odd sweep in the odd.
    even: u32,
    odd: u32,
    a_odd: bool,
    b_odd: bool,
    rings_a: u32,
    rings_b: u32,
    n: u32,
    weight: u32,
    shift: u32,
    /// 2·d below this: past halfway from β + (N−1)·δ to α the pixel takes a.
    halfway: u32,
    borrowed: bool,
}

/// The dispatch's sectors unpacked (`Unpacked`), in their order.
pub(crate) fn unpack(sectors: &[Sector], slot_words: u32) -> Vec<Unpacked> {
    let first = sectors.first().map_or(0, |s| s.start);
    let unpacked = sectors.iter().map(|s| {
        let n = s.divisions_weight & 0x7FFF;
        let shift = (s.rings_shift >> 24) & 0x7F;
        Unpacked {
            from: s.start.wrapping_sub(first),
            start: s.start,
            reach: s.reach,
            even: (s.slots & 0x7FFF) * slot_words,
            odd: ((s.slots >> 16) & 0x7FFF) * slot_words,
            a_odd: s.slots & 0x8000 != 0,
            b_odd: s.slots >> 31 != 0,
            rings_a: s.rings_shift & 0xFFF,
            rings_b: (s.rings_shift >> 12) & 0xFFF,
            n,
            weight: s.divisions_weight >> 15,
            shift,
            // Wrapping where N is 0: only a test's sector, made for the lookup alone, has none.
            halfway: (n.wrapping_sub(1) << shift).wrapping_add(s.reach).wrapping_add(1),
            borrowed: s.rings_shift & SECTOR_BORROWED != 0,
        }
    });
    unpacked.collect()
}

#[inline(always)]
fn ring_byte(word: u32, ring: u32) -> u32 {
    (word >> (8 * (ring % 4))) & 0xFF
}

#[allow(clippy::manual_div_ceil)] // written as the WGSL is
#[inline(always)] // in the pixel loop, as `sector_of` says
fn interpolate<const INTERP: u32>(s: &Unpacked, angle: u32, ring: u32, despeckled: &Windows) -> u32 {
    // Past a sweep's samples it has no data: the other's is drawn, or none (a gap's sweeps
    // reach no ring).
    let has_a = ring < s.rings_a;
    let has_b = ring < s.rings_b;
    if !has_a && !has_b {
        return 0;
    }
    // The even sweep's ring and the odd sweep's, each from its window (`Sector::slots`).
    let even = ring_byte(despeckled.even.get((s.even + ring / 4) as usize), ring);
    let odd = ring_byte(despeckled.odd.get((s.odd + ring / 4) as usize), ring);
    let mut a = if s.a_odd { odd } else { even };
    let mut b = if s.b_odd { odd } else { even };
    if !has_a {
        a = b;
    }
    if !has_b {
        b = a;
    }
    // The nearest drawn sweep i: β + i·δ for i < N, or the real sweep α = β + span for i = N.
    let d = angle.wrapping_sub(s.start);
    let (n, shift) = (s.n, s.shift);
    // δ is a power of two: i = round(d / δ) by shifts. Past halfway from the last interpolated
    // sweep, β + (N−1)·δ, to α = β + reach + 1, the pixel takes a (i = N).
    let mut i = n;
    if 2 * d < s.halfway {
        i = (d >> shift) + ((d >> (shift - 1)) & 1);
        i = i.min(n - 1);
    }
    // The GPU's pipeline constant SCAN_INTERP (`scan_convert`'s const parameter).
    let v = match INTERP {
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
            // b + i·(a−b)/N in 16-bit fixed point, kept between a and b (by max and min, as
            // WGSL's clamp is: `i32::clamp`'s own check of its bounds took a CPU rotation 4 %
            // more instructions).
            let t = b as i32 + (((a as i32 - b as i32) * (i * s.weight) as i32 + 32768) >> 16);
            t.max(a.min(b) as i32).min(a.max(b) as i32) as u32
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

// The group's sector holding `angle` (none where none does). Clockwise from the group's first
// sector's start, the last sector starting at or before the angle is the only one that can
// hold it: the one the angle's bin of the lookup table `lut` names, or one of the few after it.
// Inlined, with `interpolate`, into the pixel loop: left to the compiler, both became calls,
// 15 % of a paced frame.
#[inline(always)]
pub(crate) fn sector_of(g: &Group, sectors: &[Unpacked], first: u32, lut: &[u32], angle: u32) -> Option<u32> {
    let rel = angle.wrapping_sub(first).wrapping_sub(1);
    let bin = (rel >> g.lut_shift).min(g.lut_bins - 1);
    let mut m = lut[bin as usize];
    // `sectors` are the group's: past its last there is none.
    while sectors.get((m + 1) as usize).is_some_and(|next| next.from <= rel) {
        m += 1;
    }
    let s = &sectors[m as usize];
    (rel.wrapping_sub(s.from) <= s.reach).then_some(m)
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

/// One dispatch's bindings, the shader's: `sectors` and `tiles` are its windows of the
/// batch's lists (from the group's first sector and first tile on), `lut` the group's lookup
/// table.
pub(crate) struct Bindings<'a> {
    pub(crate) params: &'a Params,
    pub(crate) group: &'a Group,
    pub(crate) sectors: &'a [Sector],
    pub(crate) tiles: &'a [TileWork],
    pub(crate) lut: &'a [u32],
    pub(crate) table: &'a PixelTable,
    pub(crate) despeckled: Windows<'a>,
    pub(crate) raster: &'a Words,
    pub(crate) ground: &'a Words,
    pub(crate) palette: &'a [u32],
    pub(crate) image: &'a Words,
}

/// One dispatch, drawn by the pixel loop made for the display's interpolation, trails and
/// motion: the shader's pipeline constants SCAN_INTERP, SCAN_TRAILS and SCAN_MOTION (whether
/// trails are true) as const parameters, so a display's loop, like its pipeline, has no tests
/// of modes it does not use. Tested at every pixel, they took 4 % more instructions a CPU
/// rotation (docs/BENCHMARKS.md).
pub(crate) fn scan_convert(b: &Bindings) {
    match b.params.interp {
        INTERP_HOLD => with_interp::<INTERP_HOLD>(b),
        INTERP_AVERAGE => with_interp::<INTERP_AVERAGE>(b),
        _ => with_interp::<INTERP_LINEAR>(b),
    }
}

// The loop of one interpolation, for the display's trails and motion.
fn with_interp<const INTERP: u32>(b: &Bindings) {
    match (b.params.trails != 0, b.params.motion == MOTION_TRUE_TRAILS) {
        (false, false) => draw_tiles::<INTERP, false, false>(b),
        (true, false) => draw_tiles::<INTERP, true, false>(b),
        (false, true) => draw_tiles::<INTERP, false, true>(b),
        (true, true) => draw_tiles::<INTERP, true, true>(b),
    }
}

/// The shader's workgroups, on all cores when there are many (each writes its own tile's
/// pixels).
fn draw_tiles<const INTERP: u32, const TRAILS: bool, const TRUE_TRAILS: bool>(b: &Bindings) {
    let sectors = unpack(&b.sectors[..b.group.sector_count as usize], b.params.slot_words);
    let Some(first) = sectors.first().map(|s| s.start) else {
        return; // no sector holds any angle
    };
    dispatch(b.group.tile_count, PARALLEL_TILES, |wid| {
        let w = &b.tiles[wid as usize];
        let (tx, ty) = (w.tile & 0xFFFF, w.tile >> 16);
        let own_only = w.own_only != 0;
        touch_rows(b.params, tx, ty, &[b.raster, b.image]);
        if placed_inside(b.params, tx, ty) {
            tile_pixels(b.params, b.table, tx, ty, |t| {
                draw::<INTERP, TRAILS, TRUE_TRAILS, true>(b, &sectors, first, &t, own_only)
            });
        } else {
            tile_pixels(b.params, b.table, tx, ty, |t| {
                draw::<INTERP, TRAILS, TRUE_TRAILS, false>(b, &sectors, first, &t, own_only)
            });
        }
    });
}

/// Whether every pixel of tile (tx, ty) is drawn inside the raster: all of a centred display's
/// tiles, nearly all of one in true motion. Their pixels skip `place`'s tests, which were 5 %
/// of a CPU rotation's instructions (docs/BENCHMARKS.md).
fn placed_inside(params: &Params, tx: u32, ty: u32) -> bool {
    let first = place(params, tx * TILE_W, ty * TILE_H);
    let last = place(params, tx * TILE_W + TILE_W - 1, ty * TILE_H + TILE_H - 1);
    first.inside && last.inside
}

// A pixel of a tile drawn (or left as it is). In a tile the group before drew too
// (`own_only`), the sectors borrowed from it are its to draw. `PLACED_INSIDE`: the tile is
// drawn inside the raster (`placed_inside`), so the pixel is, with no test.
#[inline(always)]
fn draw<const INTERP: u32, const TRAILS: bool, const TRUE_TRAILS: bool, const PLACED_INSIDE: bool>(
    b: &Bindings,
    sectors: &[Unpacked],
    first: u32,
    t: &TilePixel,
    own_only: bool,
) {
    if !t.inside {
        return;
    }
    let Some(index) = sector_of(b.group, sectors, first, b.lut, t.angle) else {
        return;
    };
    let s = &sectors[index as usize];
    if own_only && s.borrowed {
        return;
    }
    let params = b.params;
    let p = if PLACED_INSIDE {
        Place { inside: true, x: (t.x as i32 + params.origin_x) as u32, y: (t.y as i32 + params.origin_y) as u32 }
    } else {
        place(params, t.x, t.y)
    };
    if !p.inside {
        return;
    }
    let mut word = interpolate::<INTERP>(s, t.angle, t.ring, &b.despeckled);
    let at = (p.y * params.size + p.x) as usize;
    // The trail's memory: the ground cell (true trails) or the pixel itself.
    let mut g = 0;
    if TRUE_TRAILS {
        g = ground_cell(params, t.x, t.y) as usize;
    }
    if TRAILS {
        let old = if TRUE_TRAILS { b.ground.get(g) } else { b.raster.get(at) };
        word = with_trail(params, word, old);
    }
    if TRUE_TRAILS {
        b.ground.set(g, word);
    }
    b.raster.set(at, word);
    paint(b.palette, b.image, params.size, p.x, p.y, word);
}

#[cfg(test)]
mod tests {
    use super::*;
    use bytemuck::Zeroable;

    fn sectors_of(arcs: &[(u32, u32)]) -> Vec<Sector> {
        arcs.iter().map(|&(start, reach)| Sector { start, reach, ..Sector::zeroed() }).collect()
    }

    /// A group as the planner makes it: its sectors and lookup table.
    fn group_of(sectors: &[Sector]) -> (Group, Vec<u32>) {
        let mut lut = Vec::new();
        let (lut_bins, lut_shift) = crate::plan::lookup_table(sectors, &mut lut);
        (Group { sector_count: sectors.len() as u32, tile_count: 1, lut_bins, lut_shift, ..Group::zeroed() }, lut)
    }

    /// Each sector's edges, one unit either side and a little inside, and angles round the turn.
    fn angles_near(sectors: &[Sector]) -> Vec<u32> {
        let edges = sectors.iter().flat_map(|s| [s.start, s.start.wrapping_add(s.reach).wrapping_add(1)]);
        edges
            .flat_map(|e| [e.wrapping_sub(1), e, e.wrapping_add(1), e.wrapping_add(5)])
            .chain((0..256).map(|k| k << 24))
            .collect()
    }

    /// The lookup table finds the one sector holding an angle, or none, for groups spaced
    /// evenly round the whole turn, crossing angle 0 with gaps, one sector alone, and fifty
    /// narrow sectors crowded into one bin before a wide one (where the walk takes many steps).
    #[test]
    fn the_lookup_finds_the_sector_holding_the_angle() {
        let step = 1u32 << 21; // 2048 sectors round the turn
        let turn: Vec<(u32, u32)> = (0..2048).map(|k| (k * step + 7, step - 1)).collect();
        let mut crowded: Vec<(u32, u32)> = (0..50).map(|k| (100 + 10 * k, 9)).collect();
        crowded.push((600, 1 << 31));
        // (start, reach): the arc (start, start + reach + 1], sorted clockwise from the first.
        let across_0 = [(1000, 499), (1500, 999), (9000, 99), (u32::MAX - 2000, 1500), (u32::MAX - 499, 1200)];
        for arcs in [&turn[..], &across_0[..], &across_0[2..3], &crowded[..]] {
            let sectors = sectors_of(arcs);
            let (g, lut) = group_of(&sectors);
            let unpacked = unpack(&sectors, 1);
            for angle in angles_near(&sectors) {
                let want = sectors.iter().position(|s| s.holds(angle)).map(|k| k as u32);
                assert_eq!(
                    sector_of(&g, &unpacked, sectors[0].start, &lut, angle),
                    want,
                    "{} sectors, angle {angle}",
                    arcs.len()
                );
            }
        }
    }
}
