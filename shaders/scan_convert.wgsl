// Azimuth-interpolated scan conversion (seed 002). A workgroup a tile of the raster that the
// group's sectors cross, a thread four neighbouring pixels of a row of it: each pixel finds
// the sector holding its own angle (its angle's bin of the group's lookup table names the
// sector to start from), and that angle, quantised to the δ grid from β, picks the drawn sweep
// i of N, whose data is b + i·(a−b)/N (linear), b (hold) or (a+b)/2 (average), in integers so
// the CPU twin (src/cpu/scan_convert.rs) agrees bit for bit. A pixel no sector holds is left as
// it is. The word is kept in the raster and painted into the display texture at once, with its
// trail if trails are on (one pass instead of two). In true motion the pixel is drawn off the
// centre as place.wgsl says; with true trails its trail comes from the ground memory.
//
// The dispatch's sectors, tiles and lookup table, and the despeckled sweeps its sectors read,
// are uniform buffers, windows of the batch's lists and of the despeckled ring at the
// dispatch's dynamic offsets: lavapipe reads a uniform buffer almost for free, while every
// word a thread reads from a storage buffer costs it a scalar load per lane
// (docs/BENCHMARKS.md).
//#import common
//#import tile
//#import place
//#import paint

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<uniform> dispatch_group: Group;
@group(0) @binding(2) var<uniform> sectors: array<Sector, GROUP_SECTORS>;
@group(0) @binding(3) var<uniform> tiles: array<TileWork, DISPATCH_TILES>;
// The group's windows of the despeckled ring: every other slot from its first slot (its even
// slots, counted from there), and every other from the next (its odd). Uniform too: read from
// the storage buffer, the two words a pixel cost a rotation on lavapipe about 45 ms. A
// sector's two sweeps are consecutive slots, one in each window, so a pixel reads each window
// once, and a group may span twice the slots one 64 KiB window holds (src/layout.rs,
// `despeckled_half_words`).
@group(0) @binding(5) var<uniform> despeckled_even: array<vec4<u32>, DESPECKLED_VEC4S>;
@group(0) @binding(11) var<uniform> despeckled_odd: array<vec4<u32>, DESPECKLED_VEC4S>;
@group(0) @binding(6) var<storage, read_write> raster: array<u32>;
@group(0) @binding(7) var<storage, read_write> ground: array<u32>;
@group(0) @binding(10) var<uniform> lut: array<vec4<u32>, LUT_BINS / 4u>;

// The display's interpolation and motion, and whether trails are on, fixed when the pipeline is
// built (src/gpu/backend.rs passes the Params fields the CPU twin reads; a display keeps a
// pipeline with trails and one without, and each batch binds the one its params' trails ask
// for). lavapipe runs every branch of a shader for every thread and every load in it for every
// lane (docs/BENCHMARKS.md): the interpolations and motions a display does not use, and the
// trail's reads while trails are off, are compiled out.
override SCAN_INTERP: u32 = INTERP_LINEAR;
override SCAN_MOTION: u32 = MOTION_RELATIVE;
override SCAN_TRAILS: bool = false;

// The group's sector holding `angle` (`found` false where none does). Clockwise from the
// group's first sector's start, the last sector starting at or before the angle is the only
// one that can hold it: the one the angle's bin of the lookup table names, or one of the few
// after it (src/plan.rs, `lookup_table`). The table replaced a binary search of the tile's run
// of sectors, whose loop of ⌈log2 count⌉ turns cost a rotation on lavapipe 10 % more
// (docs/BENCHMARKS.md).
struct Found {
    found: bool,
    index: u32,
}

fn sector_of(angle: u32) -> Found {
    let start = sectors[0].start;
    let rel = angle - start - 1u;
    let bin = min(rel >> dispatch_group.lut_shift, dispatch_group.lut_bins - 1u);
    var m = lut[bin / 4u][bin % 4u];
    loop {
        if m + 1u >= dispatch_group.sector_count || sectors[m + 1u].start - start > rel {
            break;
        }
        m += 1u;
    }
    var f: Found;
    f.index = m;
    f.found = rel - (sectors[m].start - start) <= sectors[m].reach;
    return f;
}

// The word of ring `ring` of a window's slot `slot`, and the ring's byte of it.
fn ring_word(slot: u32, ring: u32) -> u32 {
    return slot * params.slot_words + ring / 4u;
}

fn ring_byte(word: u32, ring: u32) -> u32 {
    return (word >> (8u * (ring % 4u))) & 0xFFu;
}

fn interpolate(s: Sector, angle: u32, ring: u32) -> u32 {
    // The even sweep's ring and the odd sweep's, each from its window (`Sector::slots`).
    let e = ring_word(s.slots & 0x7FFFu, ring);
    let o = ring_word((s.slots >> 16u) & 0x7FFFu, ring);
    let even = ring_byte(despeckled_even[e / 4u][e % 4u], ring);
    let odd = ring_byte(despeckled_odd[o / 4u][o % 4u], ring);
    var a = select(even, odd, (s.slots & 0x8000u) != 0u);
    var b = select(even, odd, (s.slots >> 31u) != 0u);
    // Past a sweep's samples it has no data: the other's is drawn, or none (a gap's sweeps
    // reach no ring).
    let has_a = ring < (s.rings_shift & 0xFFFu);
    let has_b = ring < ((s.rings_shift >> 12u) & 0xFFFu);
    if !has_a && !has_b {
        return 0u;
    }
    if !has_a {
        a = b;
    }
    if !has_b {
        b = a;
    }
    // The nearest drawn sweep i: β + i·δ for i < N, or the real sweep α = β + span for i = N.
    let d = angle - s.start;
    let n = s.divisions_weight & 0x7FFFu;
    let weight = s.divisions_weight >> 15u;
    let shift = (s.rings_shift >> 24u) & 0x7Fu;
    // δ is a power of two: i = round(d / δ) by shifts. Past halfway from the last interpolated
    // sweep, β + (N−1)·δ, to α = β + reach + 1, the pixel takes a (i = N).
    var i = n;
    if 2u * d < ((n - 1u) << shift) + s.reach + 1u {
        i = (d >> shift) + ((d >> (shift - 1u)) & 1u);
        i = min(i, n - 1u);
    }
    var v: u32;
    switch SCAN_INTERP {
        case INTERP_HOLD: {
            v = select(b, a, i == n);
        }
        case INTERP_AVERAGE: {
            if i == 0u {
                v = b;
            } else if i == n {
                v = a;
            } else {
                v = (a + b + 1u) / 2u;
            }
        }
        default: {
            // b + i·(a−b)/N in 16-bit fixed point, kept between a and b.
            let t = i32(b) + (((i32(a) - i32(b)) * i32(i * weight) + 32768) >> 16u);
            v = u32(clamp(t, i32(min(a, b)), i32(max(a, b))));
        }
    }
    return RASTER_VALID | v;
}

// Trails (on): where the new word is weaker than what this pixel showed a rotation ago (its level
// or its trail), it keeps that, faded by the persistence, as its trail.
fn with_trail(word: u32, old: u32) -> u32 {
    if (word & RASTER_VALID) == 0u {
        return word;
    }
    var old_level = 0u;
    if (old & RASTER_VALID) != 0u {
        old_level = old & 0xFFu;
    }
    let old_trail = (old >> TRAIL_SHIFT) & 0xFFu;
    let faded = (max(old_level, old_trail) * params.trails) >> 8u;
    if faded > (word & 0xFFu) {
        return word | (faded << TRAIL_SHIFT);
    }
    return word;
}

// Pixel k of tile (tx, ty), `angle` its entry of the table, drawn (or left as it is). In a tile
// the group before drew too (`own_only`), the sectors borrowed from it are its to draw.
fn draw(tx: u32, ty: u32, k: u32, angle: u32, own_only: bool) {
    let t = tile_pixel(tx, ty, k, angle);
    if !t.inside {
        return;
    }
    let f = sector_of(t.angle);
    if !f.found {
        return;
    }
    let s = sectors[f.index];
    if own_only && (s.rings_shift & SECTOR_BORROWED) != 0u {
        return;
    }
    let p = place(t.x, t.y);
    if !p.inside {
        return;
    }
    var word = interpolate(s, t.angle, t.ring);
    let at = p.y * params.size + p.x;
    // The trail's memory: the ground cell (true trails) or the pixel itself.
    let true_trails = SCAN_MOTION == MOTION_TRUE_TRAILS;
    var g = 0u;
    if true_trails {
        g = ground_cell(t.x, t.y);
    }
    if SCAN_TRAILS {
        var old: u32;
        if true_trails {
            old = ground[g];
        } else {
            old = raster[at];
        }
        word = with_trail(word, old);
    }
    if true_trails {
        ground[g] = word;
    }
    raster[at] = word;
    paint(p.x, p.y, word);
}

// A thread draws pixels 4·lid … 4·lid + 3 of its tile, written out rather than looped: on
// lavapipe the loop cost more than the four calls (docs/BENCHMARKS.md).
@compute @workgroup_size(TILE_THREADS)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    if wid.x >= dispatch_group.tile_count {
        return;
    }
    let w = tiles[wid.x];
    let tx = w.tile & 0xFFFFu;
    let ty = w.tile >> 16u;
    let own_only = w.own_only != 0u;
    let a = tile_angles(tx, ty, lid);
    draw(tx, ty, 4u * lid, a.x, own_only);
    draw(tx, ty, 4u * lid + 1u, a.y, own_only);
    draw(tx, ty, 4u * lid + 2u, a.z, own_only);
    draw(tx, ty, 4u * lid + 3u, a.w, own_only);
}
