// Solitary-data removal (seed 002, FIG. 5-8), then range resampling to the raster's rings.
// CPU twin: src/cpu/despeckle.rs.
//
// A sample at or above the threshold whose neighbours n1 towards and n2 away from the antenna
// (and, in along-azimuth mode, the same cell of the previous and next sweep) are all below it
// becomes the smaller of its two adjacent samples. Ring ρ of the output (pixel radii
// [ρ, ρ+1)) then takes, where several samples fall in one ring (scale ≥ 1), the strongest
// despeckled sample under it, so a small echo survives a display range much longer than the
// sample cell; where one sample spans more than a ring (magnified), the value at the ring's
// centre interpolated linearly between the two nearest sample centres, so a magnified echo
// has a smooth edge instead of steps (with scan_convert's azimuth interpolation: bilinear in
// polar). scan_convert reads one word per sweep per pixel. One thread per ring of each job's
// sweep.
//#import common

@group(0) @binding(0) var<uniform> params: Params;
// A window of the batch's jobs at the dispatch's dynamic offset: a uniform buffer, which
// lavapipe reads almost for free (a storage buffer costs a scalar load per lane and word).
@group(0) @binding(1) var<uniform> jobs: array<DespeckleJob, DESPECKLE_JOBS>;
@group(0) @binding(2) var<storage, read> raw: array<u32>;
@group(0) @binding(3) var<storage, read_write> despeckled: array<u32>;

fn raw_sample(slot: u32, n: u32) -> u32 {
    let word = raw[slot * params.sweep_words + n / 4u];
    return (word >> (8u * (n % 4u))) & 0xFFu;
}

fn despeckle_sample(job: DespeckleJob, n: u32) -> u32 {
    let v = raw_sample(job.slot, n);
    if params.despeckle_mode == DESPECKLE_OFF || v < params.threshold {
        return v;
    }
    for (var k = 1u; k <= params.n1; k++) {
        if k <= n && raw_sample(job.slot, n - k) >= params.threshold {
            return v;
        }
    }
    for (var k = 1u; k <= params.n2; k++) {
        if n + k < job.samples && raw_sample(job.slot, n + k) >= params.threshold {
            return v;
        }
    }
    if params.despeckle_mode == DESPECKLE_RANGE_AZIMUTH {
        if job.prev_slot != NO_SLOT && raw_sample(job.prev_slot, n) >= params.threshold {
            return v;
        }
        if job.next_slot != NO_SLOT && raw_sample(job.next_slot, n) >= params.threshold {
            return v;
        }
    }
    // Solitary: the smaller adjacent sample; past either end of the sweep there is nothing (0).
    var left = 0u;
    var right = 0u;
    if n > 0u {
        left = raw_sample(job.slot, n - 1u);
    }
    if n + 1u < job.samples {
        right = raw_sample(job.slot, n + 1u);
    }
    return min(left, right);
}

// The strongest sample whose cell meets ring ρ.
fn peak(job: DespeckleJob, ring: u32, first: u32) -> u32 {
    let end = min(max(u32(ceil(f32(ring + 1u) * job.scale)), first + 1u), job.samples);
    var out = 0u;
    for (var n = first; n < end; n++) {
        out = max(out, despeckle_sample(job, n));
    }
    return out;
}

// The ring's centre ρ + ½ is at (ρ + ½)·scale − ½ in sample centres; in 1/256 of a sample it
// is one product, (2ρ + 1)·scale·128, so no fused multiply-add can round it otherwise than the
// CPU twin does (the ×128 is exact).
fn interpolated(job: DespeckleJob, ring: u32) -> u32 {
    let t = u32(f32(2u * ring + 1u) * job.scale * 128.0);
    var at = 0u;
    if t > 128u {
        at = t - 128u;
    }
    let n0 = min(at >> 8u, job.samples - 1u);
    let n1 = min(n0 + 1u, job.samples - 1u);
    let f = at & 0xFFu;
    let v0 = despeckle_sample(job, n0);
    let v1 = despeckle_sample(job, n1);
    return (v0 * (256u - f) + v1 * f + 128u) >> 8u;
}

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let ring = id.x;
    if ring >= params.rings {
        return;
    }
    let job = jobs[id.y];
    let first = u32(f32(ring) * job.scale);
    var out = NO_SAMPLE;
    if first < job.samples {
        if job.scale < 1.0 {
            out = interpolated(job, ring);
        } else {
            out = peak(job, ring, first);
        }
    }
    despeckled[job.slot * params.rings + ring] = out;
}
