// Azimuth-interpolated scan conversion (seed 002). One thread per pixel of each sector: the
// pixel's own angle, quantised to the δ grid from β, picks the drawn sweep i of N, and its
// data is b + i·(a−b)/N (linear), b (hold) or (a+b)/2 (average), in integers so the CPU twin
// (src/cpu/scan_convert.rs) agrees bit for bit. The word is kept in the raster and painted
// into the display texture at once (one pass instead of two: on lavapipe a second pass over
// the same pixels cost as much as the conversion itself).
//#import common
//#import sector_walk
//#import paint

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<storage, read> table_pixel: array<u32>;
@group(0) @binding(4) var<storage, read> table_angle: array<u32>;
@group(0) @binding(5) var<storage, read> table_radius: array<f32>;
@group(0) @binding(6) var<storage, read> despeckled: array<u32>;
@group(0) @binding(7) var<storage, read_write> raster: array<u32>;

// Marks "beyond the sweep's last sample" (real samples are 0-255).
const NO_SAMPLE: u32 = 0xFFFFFFFFu;

// The strongest despeckled sample under the pixel: its ring [radius − ½, radius + ½) px can
// cover many sample cells at long display ranges, and a small echo must not fall between
// pixels. NO_SAMPLE beyond the sweep's last sample.
fn peak(slot: u32, radius: f32, scale: f32) -> u32 {
    let first = u32(max(radius - 0.5, 0.0) * scale);
    if first >= params.samples {
        return NO_SAMPLE;
    }
    let end = min(max(u32(ceil((radius + 0.5) * scale)), first + 1u), params.samples);
    var v = 0u;
    for (var n = first; n < end; n++) {
        v = max(v, despeckled[slot * params.samples + n]);
    }
    return v;
}

fn interpolate(s: Sector, angle: u32, radius: f32) -> u32 {
    // The nearest drawn sweep i: β + i·δ for i < N, or the real sweep α = β + span for i = N.
    let d = angle - s.beta;
    let last = (s.divisions - 1u) * s.delta;
    var i = s.divisions;
    if 2u * d < last + s.span {
        i = d / s.delta;
        if (d - i * s.delta) * 2u >= s.delta {
            i += 1u;
        }
        i = min(i, s.divisions - 1u);
    }
    var a = peak(s.slot_a, radius, s.scale_a);
    var b = peak(s.slot_b, radius, s.scale_b);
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
            v = (b * (n - i) + a * i + n / 2u) / n;
        }
    }
    return RASTER_VALID | v;
}

@compute @workgroup_size(256)
fn main(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    let gid = thread_index(wid, nwg, lid);
    if gid >= dispatch_group.thread_count {
        return;
    }
    let s = sectors[find_sector(gid)];
    let k = s.first + (gid - s.offset);
    let pix = table_pixel[k];
    let x = pix & 0xFFFFu;
    let y = pix >> 16u;
    var word = 0u;
    if s.kind != SECTOR_NO_DATA {
        word = interpolate(s, table_angle[k], table_radius[k]);
    }
    raster[y * params.size + x] = word;
    paint(x, y, word);
}
