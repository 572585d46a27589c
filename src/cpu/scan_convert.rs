//! CPU twin of shaders/scan_convert.wgsl: azimuth-interpolated scan conversion of one group,
//! tile by tile, each pixel of a tile drawn from the sector holding its angle, painted as it is
//! written (with its trail when trails are on), drawn where true motion places it (in rows
//! `pitch::row_pitch` apart, where the shader's are the display's width apart), its trail
//! from the ground memory with true trails. What the shader works out at every pixel and is the
//! same for many, the CPU works out once: a dispatch's sectors unpacked (`Unpacked`), and
//! whether a tile lands wholly inside the raster (`placed_inside`). Where each shader thread
//! looks its pixel's sector up in the group's table, the CPU walks a tile's pixels in angle
//! order (`TileOrder`), stepping from sector to sector (`Cursor`), and draws each sector's run
//! of them eight at a time where it can (`simd`); the picture is the same bit for bit.

mod simd;

use super::colorize::{Palette, paint};
use super::pitch::row_pitch;
use super::place::{ground_cell, place};
use super::prefetch;
use super::tile_order::TileOrder;
use super::words::Words;
use super::words::dispatch;
use crate::layout::{
    Group, MOTION_TRUE_TRAILS, Params, RASTER_VALID, SECTOR_BORROWED, Sector, TILE_H, TILE_W, TRAIL_SHIFT, TileWork,
};

/// Tiles from which a dispatch runs on every core; fewer, as a paced frame's are, stay on one
/// (`words::dispatch` says why).
const PARALLEL_TILES: u32 = 1024;

pub(crate) const INTERP_LINEAR: u32 = 0;
pub(crate) const INTERP_HOLD: u32 = 1;
pub(crate) const INTERP_AVERAGE: u32 = 2;

/// A group's two windows of the despeckled ring, the shader's bindings 5 and 11: every other
/// slot from its first slot (its even slots, counted from there), and every other from the next,
/// here as the words where each window starts.
pub(crate) struct Windows<'a> {
    pub(crate) words: &'a Words,
    pub(crate) even: u32,
    pub(crate) odd: u32,
}

/// A sector's fields as the pixel loop reads them, unpacked once a dispatch where the shader
/// unpacks them at every pixel (`Sector`'s packed words): the masks, shifts and products
/// were about a tenth of a CPU rotation's instructions (docs/BENCHMARKS.md).
pub(crate) struct Unpacked {
    /// The arc's start clockwise from the group's first sector's, the lookup's key.
    from: u32,
    start: u32,
    reach: u32,
    /// Ring 0's word of sweep a and of sweep b in the despeckled ring: the shader reads the
    /// even sweep's word from the even window and the odd's from the odd, then takes a and b
    /// from them; found once here, a pixel reads a's and b's alone.
    a_at: u32,
    b_at: u32,
    rings_a: u32,
    rings_b: u32,
    n: u32,
    weight: u32,
    shift: u32,
    /// 2·d below this: past halfway from β + (N−1)·δ to α the pixel takes a.
    halfway: u32,
    borrowed: bool,
}

/// The dispatch's sectors unpacked (`Unpacked`), in their order, their sweeps read through
/// `windows`.
pub(crate) fn unpack(sectors: &[Sector], slot_words: u32, windows: (u32, u32)) -> Vec<Unpacked> {
    let first = sectors.first().map_or(0, |s| s.start);
    let unpacked = sectors.iter().map(|s| {
        let n = s.divisions_weight & 0x7FFF;
        let shift = (s.rings_shift >> 24) & 0x7F;
        // The even sweep's ring 0 in the even window, the odd's in the odd (`Sector::slots`).
        let even = windows.0 + (s.slots & 0x7FFF) * slot_words;
        let odd = windows.1 + ((s.slots >> 16) & 0x7FFF) * slot_words;
        Unpacked {
            from: s.start.wrapping_sub(first),
            start: s.start,
            reach: s.reach,
            a_at: if s.slots & 0x8000 != 0 { odd } else { even },
            b_at: if s.slots >> 31 != 0 { odd } else { even },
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
fn interpolate<const INTERP: u32>(s: &Unpacked, angle: u32, ring: u32, despeckled: &Words) -> u32 {
    // Past a sweep's samples it has no data: the other's is drawn, or none (a gap's sweeps
    // reach no ring).
    let has_a = ring < s.rings_a;
    let has_b = ring < s.rings_b;
    if !has_a && !has_b {
        return 0;
    }
    let mut a = ring_byte(despeckled.get((s.a_at + ring / 4) as usize), ring);
    let mut b = ring_byte(despeckled.get((s.b_at + ring / 4) as usize), ring);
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
// hold it (`last_starting`). The shader looks it up at every pixel; the CPU walks a tile's
// pixels in angle order (`draw_tile`), so this is the reference its walk is tested against.
#[cfg(test)]
pub(crate) fn sector_of(g: &Group, sectors: &[Unpacked], first: u32, lut: &[u32], angle: u32) -> Option<u32> {
    let rel = angle.wrapping_sub(first).wrapping_sub(1);
    let m = last_starting(g, sectors, lut, rel);
    let s = &sectors[m];
    (rel.wrapping_sub(s.from) <= s.reach).then_some(m as u32)
}

// The last of the group's sectors starting at or before `rel` (clockwise from the first's
// start): the one the angle's bin of the lookup table `lut` names, or one of the few after it.
fn last_starting(g: &Group, sectors: &[Unpacked], lut: &[u32], rel: u32) -> usize {
    let bin = (rel >> g.lut_shift).min(g.lut_bins - 1);
    let mut m = lut[bin as usize] as usize;
    while u64::from(rel) >= next_from(sectors, m) {
        m += 1;
    }
    m
}

// Where the sector after sector m starts (as `Unpacked::from`), widened so that past the
// group's last sector none does.
#[inline(always)]
fn next_from(sectors: &[Unpacked], m: usize) -> u64 {
    sectors.get(m + 1).map_or(u64::MAX, |next| next.from.into())
}

/// Asks for what tile `w` will read and write (`prefetch`): its pixel order, its angles and its
/// rows in the raster and the picture. In a display paced at 20 fps every frame's pixels are
/// cold.
fn prefetch_tile(b: &Bindings, w: &TileWork) {
    let (tx, ty) = (w.tile & 0xFFFF, w.tile >> 16);
    if let Some(tile) = b.order.tile(tx, ty) {
        prefetch::lines(tile.entries);
        prefetch::lines(tile.angles);
    }
    let (size, pitch) = (b.params.size, row_pitch(b.params.size));
    if placed_inside(b.params, tx, ty) {
        // Nearly every tile: its rows a raster row apart from its first pixel, no row tested.
        let at = tile_origin(b.params, tx, ty) as usize;
        prefetch::rows(b.raster.cells(), at, TILE_H as usize, pitch as usize, TILE_W as usize);
        prefetch::rows(b.image.cells(), at, TILE_H as usize, pitch as usize, TILE_W as usize);
        return;
    }
    for row in 0..TILE_H {
        let p = place(b.params, tx * TILE_W, ty * TILE_H + row);
        if p.inside {
            // The row to the raster's edge, where it ends inside the tile.
            let at = (p.y * pitch + p.x) as usize;
            let end = at + (TILE_W.min(size - p.x)) as usize;
            if let (Some(raster), Some(image)) = (b.raster.cells().get(at..end), b.image.cells().get(at..end)) {
                prefetch::lines(raster);
                prefetch::lines(image);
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
    pub(crate) order: &'a TileOrder,
    /// Whether runs of pixels may go to the SIMD loop (`simd`).
    pub(crate) simd: bool,
    pub(crate) despeckled: Windows<'a>,
    pub(crate) raster: &'a Words,
    pub(crate) ground: &'a Words,
    pub(crate) palette: &'a Palette,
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

/// Whether this CPU draws runs of pixels eight at a time (`simd`), for the test that compares
/// that loop with the scalar one.
#[cfg(test)]
pub(crate) fn simd_available() -> bool {
    simd::available()
}

/// A dispatch's sectors as its tiles walk them: unpacked, and the key of each pixel's angle
/// (clockwise from the first sector's start, `Unpacked::from`) past which none holds it.
struct Walk {
    sectors: Vec<Unpacked>,
    /// The first sector's start + 1: an angle's key is the angle less this.
    key_of: u32,
    end: u32,
    /// Whether runs of pixels go to the SIMD loop (`simd::available`; the tiles' rings in
    /// their blocks, `TileOrder::blocks_hold_rings`).
    simd: bool,
}

impl Walk {
    fn new(b: &Bindings) -> Option<Self> {
        let windows = (b.despeckled.even, b.despeckled.odd);
        let sectors = unpack(&b.sectors[..b.group.sector_count as usize], b.params.slot_words, windows);
        let first = sectors.first()?.start;
        Some(Walk {
            key_of: first.wrapping_add(1),
            end: end_of(&sectors),
            sectors,
            simd: b.simd && simd::available() && b.order.blocks_hold_rings(),
        })
    }
}

// The last key any of `sectors` holds. A sector reaching round past the first's start (the
// whole turn) leaves no end.
fn end_of(sectors: &[Unpacked]) -> u32 {
    sectors.iter().map(|s| s.from.saturating_add(s.reach)).max().unwrap_or(0)
}

/// The shader's workgroups, on all cores when there are many (each writes its own tile's
/// pixels).
fn draw_tiles<const INTERP: u32, const TRAILS: bool, const TRUE_TRAILS: bool>(b: &Bindings) {
    let Some(walk) = Walk::new(b) else {
        return; // no sector holds any angle
    };
    dispatch(b.group.tile_count, PARALLEL_TILES, |wid| {
        let w = &b.tiles[wid as usize];
        let (tx, ty) = (w.tile & 0xFFFF, w.tile >> 16);
        // The next tile of the group, most often drawn next on this core.
        if let Some(next) = b.tiles.get(wid as usize + 1).filter(|_| wid + 1 < b.group.tile_count) {
            prefetch_tile(b, next);
        }
        if placed_inside(b.params, tx, ty) {
            simd::compiled_for_simd(|| draw_tile::<INTERP, TRAILS, TRUE_TRAILS, true>(b, &walk, w));
        } else {
            draw_tile::<INTERP, TRAILS, TRUE_TRAILS, false>(b, &walk, w);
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

/// The raster word where tile (tx, ty)'s first pixel is drawn, for a tile drawn inside the
/// raster (`placed_inside`).
fn tile_origin(params: &Params, tx: u32, ty: u32) -> u32 {
    let (x0, y0) = ((tx * TILE_W) as i32 + params.origin_x, (ty * TILE_H) as i32 + params.origin_y);
    (y0 * row_pitch(params.size) as i32 + x0) as u32
}

/// A tile's pixels drawn in angle order (`TileOrder`): each pixel's sector is the one before's
/// or one of the few after it (`Cursor`), where the shader looks it up in the group's table at
/// every pixel, and past the group's last sector the tile is done. Inlined, so that a tile
/// drawn inside the raster is compiled for the SIMD loop (`simd::compiled_for_simd`).
#[inline(always)]
fn draw_tile<const INTERP: u32, const TRAILS: bool, const TRUE_TRAILS: bool, const PLACED_INSIDE: bool>(
    b: &Bindings,
    walk: &Walk,
    w: &TileWork,
) {
    let (tx, ty) = (w.tile & 0xFFFF, w.tile >> 16);
    let Some(tile) = b.order.tile(tx, ty) else {
        return;
    };
    let (entries, angles) = (tile.entries, tile.angles);
    // By key, the pixels run from the first whose angle is past the first sector's start, on
    // round the turn: keys rise through each part.
    let past = angles.partition_point(|&a| a < walk.key_of);
    let Some(first) = angles.get(past).or(angles.first()) else {
        return;
    };
    let m = last_starting(b.group, &walk.sectors, b.lut, first.wrapping_sub(walk.key_of));
    let mut cursor = Cursor::at(&walk.sectors, m, w.own_only != 0);
    let (params, pitch) = (b.params, row_pitch(b.params.size));
    // Where the tile's first pixel is drawn, if the tile is drawn inside the raster.
    let tile_at = tile_origin(params, tx, ty);
    let one = |j: usize, s: &Unpacked| {
        let e = entries[j];
        let (x, y) = e.position(tx, ty);
        let at = if PLACED_INSIDE {
            tile_at + e.offset(pitch)
        } else {
            let p = place(params, x, y);
            if !p.inside {
                return;
            }
            p.y * pitch + p.x
        };
        draw::<INTERP, TRAILS, TRUE_TRAILS>(b, s, x, y, at as usize, angles[j], e.ring());
    };
    // Without trails, a tile drawn inside the raster draws its runs eight pixels at a time
    // where the CPU can (`simd`).
    let lanes = (!TRAILS && !TRUE_TRAILS && PLACED_INSIDE && walk.simd).then(|| simd::Run {
        despeckled: b.despeckled.words.cells(),
        palette: b.palette,
        raster: b.raster.cells(),
        image: b.image.cells(),
        tile_at,
        pitch,
        first_word: tile.first_word,
    });
    for part in [past..entries.len(), 0..past] {
        let mut j = part.start;
        while j < part.end {
            let key = angles[j].wrapping_sub(walk.key_of);
            if key > walk.end {
                return;
            }
            let Some(s) = cursor.holding(key) else {
                j += 1;
                continue;
            };
            if let Some(run) = &lanes {
                let span = simd::Span { from: j, end: part.end, key_of: walk.key_of, last_key: cursor.last_key() };
                let drawn = simd::draw_span::<INTERP>(run, s, tile.readable, span);
                if drawn > 0 {
                    j += drawn;
                    continue;
                }
            }
            one(j, s);
            j += 1;
        }
    }
}

/// Where a tile's walk through the group's sectors is: sector m, the keys it draws, and where
/// the next sector starts. In a tile the group before drew too (`own_only`), the sectors
/// borrowed from it are that group's to draw, and this one draws none of their keys.
struct Cursor<'a> {
    sectors: &'a [Unpacked],
    m: usize,
    own_only: bool,
    /// Sector m draws keys lo ..= lo + reach (widened: `NONE_DRAWN` draws none).
    lo: u64,
    next: u64,
}

/// A `Cursor::lo` past every key.
const NONE_DRAWN: u64 = 1 << 63;

impl<'a> Cursor<'a> {
    fn at(sectors: &'a [Unpacked], m: usize, own_only: bool) -> Self {
        let s = &sectors[m];
        let lo = if own_only && s.borrowed { NONE_DRAWN } else { s.from.into() };
        Cursor { sectors, m, own_only, lo, next: next_from(sectors, m) }
    }

    /// The sector holding `key`, if this tile draws it: keys come in order, so it is this
    /// cursor's or one after it.
    #[inline(always)]
    fn holding(&mut self, key: u32) -> Option<&'a Unpacked> {
        while u64::from(key) >= self.next {
            *self = Cursor::at(self.sectors, self.m + 1, self.own_only);
        }
        let s = &self.sectors[self.m];
        (u64::from(key).wrapping_sub(self.lo) <= u64::from(s.reach)).then_some(s)
    }

    /// The last key this cursor's sector draws, where it draws one: its end, or the key before
    /// the next sector's start.
    fn last_key(&self) -> u32 {
        let end = self.lo + u64::from(self.sectors[self.m].reach);
        end.min(self.next - 1).min(u32::MAX.into()) as u32
    }
}

// A pixel at (x, y) of the raster, its angle in sector `s`, drawn at word `at` (where true
// motion places it).
#[inline(always)]
fn draw<const INTERP: u32, const TRAILS: bool, const TRUE_TRAILS: bool>(
    b: &Bindings,
    s: &Unpacked,
    x: u32,
    y: u32,
    at: usize,
    angle: u32,
    ring: u32,
) {
    let params = b.params;
    let mut word = interpolate::<INTERP>(s, angle, ring, b.despeckled.words);
    // The trail's memory: the ground cell (true trails) or the pixel itself.
    let mut g = 0;
    if TRUE_TRAILS {
        g = ground_cell(params, x, y) as usize;
    }
    if TRAILS {
        let old = if TRUE_TRAILS { b.ground.get(g) } else { b.raster.get(at) };
        word = with_trail(params, word, old);
    }
    if TRUE_TRAILS {
        b.ground.set(g, word);
    }
    b.raster.set(at, word);
    paint(b.palette, b.image, at, word);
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

    /// Groups spaced evenly round the whole turn, crossing angle 0 with gaps, one sector alone,
    /// and fifty narrow sectors crowded into one bin before a wide one (where the walk takes
    /// many steps), as (start, reach): the arc (start, start + reach + 1], sorted clockwise
    /// from the first.
    fn groups() -> [Vec<(u32, u32)>; 4] {
        let step = 1u32 << 21; // 2048 sectors round the turn
        let turn = (0..2048).map(|k| (k * step + 7, step - 1)).collect();
        let mut crowded: Vec<(u32, u32)> = (0..50).map(|k| (100 + 10 * k, 9)).collect();
        crowded.push((600, 1 << 31));
        let across_0 = vec![(1000, 499), (1500, 999), (9000, 99), (u32::MAX - 2000, 1500), (u32::MAX - 499, 1200)];
        [turn, across_0.clone(), across_0[2..3].to_vec(), crowded]
    }

    /// The lookup table finds the one sector holding an angle, or none, for each of `groups`.
    #[test]
    fn the_lookup_finds_the_sector_holding_the_angle() {
        for arcs in &groups() {
            let sectors = sectors_of(arcs);
            let (g, lut) = group_of(&sectors);
            let unpacked = unpack(&sectors, 1, (0, 0));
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

    /// Walked in key order as a tile's pixels are, the cursor finds the sector the lookup
    /// finds for every angle of the lookup test's groups (their first sector borrowed), and
    /// where the tile is the group's for its own sectors only, none in a borrowed sector; past
    /// the groups' end (`end_of`) the lookup finds none.
    #[test]
    fn the_walk_in_key_order_finds_the_sectors_the_lookup_finds() {
        for arcs in &groups() {
            let mut sectors = sectors_of(arcs);
            sectors[0].rings_shift |= SECTOR_BORROWED;
            let (g, lut) = group_of(&sectors);
            let unpacked = unpack(&sectors, 1, (0, 0));
            let key_of = sectors[0].start.wrapping_add(1);
            let mut keys: Vec<u32> = angles_near(&sectors).iter().map(|a| a.wrapping_sub(key_of)).collect();
            keys.sort_unstable();
            for own_only in [false, true] {
                let mut cursor = Cursor::at(&unpacked, last_starting(&g, &unpacked, &lut, keys[0]), own_only);
                for &key in &keys {
                    let found = sector_of(&g, &unpacked, sectors[0].start, &lut, key.wrapping_add(key_of));
                    let want = found.filter(|&m| !(own_only && unpacked[m as usize].borrowed));
                    let got = cursor.holding(key).map(|s| s.start);
                    assert_eq!(got, want.map(|m| sectors[m as usize].start), "{} sectors, key {key}", arcs.len());
                    assert!(key <= end_of(&unpacked) || found.is_none(), "{} sectors, key {key}", arcs.len());
                }
            }
        }
    }
}
