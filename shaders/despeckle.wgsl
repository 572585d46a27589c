// Solitary-data removal (seed 002, FIG. 5-8), then range resampling to the raster's rings.
// CPU twin: src/cpu/despeckle.rs.
//
// A sample at or above the threshold whose neighbours n1 towards and n2 away from the antenna
// (and, in along-azimuth mode, the same cell of the previous and next sweep) are all below it
// becomes the smaller of its two adjacent samples. Ring ρ of the output (pixel radii
// [ρ, ρ+1)) then takes the strongest despeckled sample under it, so a small echo survives a
// display range much longer than the sample cell, and scan_convert reads one word per sweep
// per pixel. One thread per ring of each job's sweep.
//#import common

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> jobs: array<DespeckleJob>;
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
        if n + k < params.samples && raw_sample(job.slot, n + k) >= params.threshold {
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
    if n + 1u < params.samples {
        right = raw_sample(job.slot, n + 1u);
    }
    return min(left, right);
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
    if first < params.samples {
        let end = min(max(u32(ceil(f32(ring + 1u) * job.scale)), first + 1u), params.samples);
        out = 0u;
        for (var n = first; n < end; n++) {
            out = max(out, despeckle_sample(job, n));
        }
    }
    despeckled[job.slot * params.rings + ring] = out;
}
