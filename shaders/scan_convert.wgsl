// Azimuth-interpolated scan conversion (seed 002). One thread per pixel of each sector: the
// pixel's own angle, quantised to the δ grid from β, picks the drawn sweep i of N, and its
// data is b + i·(a−b)/N (linear), b (hold) or (a+b)/2 (average), in integers so the CPU twin
// (src/cpu/scan_convert.rs) agrees bit for bit. The word is kept in the raster and painted
// into the display texture at once, with its trail if trails are on (one pass instead of two: on lavapipe a second pass over
// the same pixels cost as much as the conversion itself).
//#import common
//#import chunk
//#import paint

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(5) var<storage, read> despeckled: array<u32>;
@group(0) @binding(6) var<storage, read_write> raster: array<u32>;

fn interpolate(s: Sector, angle: u32, radius: f32) -> u32 {
    // The nearest drawn sweep i: β + i·δ for i < N, or the real sweep α = β + span for i = N.
    let d = angle - s.beta;
    // δ is a power of two: i = round(d / δ) by shifts.
    let last = (s.divisions - 1u) << s.shift;
    var i = s.divisions;
    if 2u * d < last + s.span {
        i = (d >> s.shift) + ((d >> (s.shift - 1u)) & 1u);
        i = min(i, s.divisions - 1u);
    }
    let ring = u32(radius);
    var a = despeckled[s.slot_a * params.rings + ring];
    var b = despeckled[s.slot_b * params.rings + ring];
    if a == NO_SAMPLE && b == NO_SAMPLE {
        return 0u;
    }
    if a == NO_SAMPLE {
        a = b;
    }
    if b == NO_SAMPLE {
        b = a;
    }
    let n = s.divisions;
    var v: u32;
    switch params.interp {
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
            let t = i32(b) + (((i32(a) - i32(b)) * i32(i * s.weight) + 32768) >> 16u);
            v = u32(clamp(t, i32(min(a, b)), i32(max(a, b))));
        }
    }
    return RASTER_VALID | v;
}

// Trails: where the new word is weaker than what this pixel showed a rotation ago (its level
// or its trail), it keeps that, faded by the persistence, as its trail.
fn with_trail(word: u32, old: u32) -> u32 {
    if params.trails == 0u || (word & RASTER_VALID) == 0u {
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

@compute @workgroup_size(256)
fn main(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    let w = work_of(wid, nwg, lid);
    if !w.valid {
        return;
    }
    let s = w.sector;
    let e = w.entry;
    let x = e.pixel & 0xFFFFu;
    let y = e.pixel >> 16u;
    var word = 0u;
    if s.kind != SECTOR_NO_DATA {
        word = interpolate(s, e.angle, e.radius);
    }
    let at = y * params.size + x;
    word = with_trail(word, raster[at]);
    raster[at] = word;
    paint(x, y, word);
}
