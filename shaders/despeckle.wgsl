// Solitary-data removal (seed 002, FIG. 5-8). One thread per sample of each job's sweep.
// A sample at or above the threshold whose neighbours n1 towards and n2 away from the antenna
// (and, in along-azimuth mode, the same cell of the previous and next sweep) are all below it
// becomes the smaller of its two adjacent samples. CPU twin: src/cpu/despeckle.rs.
//#import common

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(1) var<storage, read> jobs: array<DespeckleJob>;
@group(0) @binding(2) var<storage, read> raw: array<u32>;
@group(0) @binding(3) var<storage, read_write> despeckled: array<u32>;

fn raw_sample(slot: u32, n: u32) -> u32 {
    let word = raw[slot * params.sweep_words + n / 4u];
    return (word >> (8u * (n % 4u))) & 0xFFu;
}

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = id.x;
    if n >= params.samples {
        return;
    }
    let job = jobs[id.y];
    let v = raw_sample(job.slot, n);
    var out = v;
    if params.despeckle_mode != DESPECKLE_OFF && v >= params.threshold {
        var solitary = true;
        for (var k = 1u; k <= params.n1; k++) {
            if k <= n && raw_sample(job.slot, n - k) >= params.threshold {
                solitary = false;
            }
        }
        for (var k = 1u; k <= params.n2; k++) {
            if n + k < params.samples && raw_sample(job.slot, n + k) >= params.threshold {
                solitary = false;
            }
        }
        if params.despeckle_mode == DESPECKLE_RANGE_AZIMUTH {
            if job.prev_slot != NO_SLOT && raw_sample(job.prev_slot, n) >= params.threshold {
                solitary = false;
            }
            if job.next_slot != NO_SLOT && raw_sample(job.next_slot, n) >= params.threshold {
                solitary = false;
            }
        }
        if solitary {
            // The smaller adjacent sample; past either end of the sweep there is nothing (0).
            var left = 0u;
            var right = 0u;
            if n > 0u {
                left = raw_sample(job.slot, n - 1u);
            }
            if n + 1u < params.samples {
                right = raw_sample(job.slot, n + 1u);
            }
            out = min(left, right);
        }
    }
    despeckled[job.slot * params.samples + n] = out;
}
