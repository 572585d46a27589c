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
// polar). scan_convert reads one word per sweep per pixel. One thread per four rings of each
// job's sweep.
//#import common

@group(0) @binding(0) var<uniform> params: Params;
// A window of the batch's jobs at the dispatch's dynamic offset: a uniform buffer, which
// lavapipe reads almost for free (a storage buffer costs a scalar load per lane and word).
@group(0) @binding(1) var<uniform> jobs: array<DespeckleJob, DESPECKLE_JOBS>;
@group(0) @binding(2) var<storage, read> raw: array<u32>;
@group(0) @binding(3) var<storage, read_write> despeckled: array<u32>;
// The raw ring again, as a uniform window from the dispatch's raw_base: each sample a thread
// reads from the storage buffer costs lavapipe a scalar load per lane, from a uniform buffer
// almost nothing (docs/BENCHMARKS.md).
@group(0) @binding(4) var<uniform> raw_window: array<vec4<u32>, RAW_WINDOW_VEC4S>;

// Whether the window holds the dispatch's sweeps (src/gpu/backend.rs: sweeps of more than
// 21 760 samples are read from the storage buffer, the window too small for three of them).
override DESPECKLE_RAW_WINDOW: bool = true;

// Sample n of the job's window slot `slot`: the same word either way.
fn raw_sample(job: DespeckleJob, slot: u32, n: u32) -> u32 {
    var word: u32;
    if DESPECKLE_RAW_WINDOW {
        let i = slot * params.sweep_words + n / 4u;
        word = raw_window[i / 4u][i % 4u];
    } else {
        word = raw[(job.raw_base + slot) * params.sweep_words + n / 4u];
    }
    return (word >> (8u * (n % 4u))) & 0xFFu;
}

// The window and the mode, fixed when the pipeline is built (src/gpu/backend.rs passes the
// display's n1, n2 and despeckle mode, the Params fields the CPU twin reads): loops of a
// constant count are unrolled and a mode's unused reads compiled out. lavapipe runs every branch of a
// shader for every thread and every load in it for every lane, and a loop of a count that
// differs by thread costs more than its loads (docs/BENCHMARKS.md).
override DESPECKLE_N1: u32 = 1u;
override DESPECKLE_N2: u32 = 1u;
override DESPECKLE_MODE: u32 = DESPECKLE_RANGE;

// Sample n despeckled: it and its window, the adjacent samples always read (a solitary
// sample becomes the smaller of them); past either end of the sweep there is nothing (0).
fn despeckle_sample(job: DespeckleJob, n: u32) -> u32 {
    let last = job.samples - 1u;
    let v = raw_sample(job, job.raw_slot, n);
    // Most samples are below the threshold: done (a GPU thread's early exit; lavapipe reads
    // on anyway, but the window's reads are unrolled and cheap).
    if DESPECKLE_MODE == DESPECKLE_OFF || v < params.threshold {
        return v;
    }
    var left = 0u;
    var right = 0u;
    var neighbour = false;
    for (var k = 1u; k <= max(DESPECKLE_N1, 1u); k++) {
        // Read at the clamped index by every lane, used where it is in the sweep.
        let s = raw_sample(job, job.raw_slot, max(n, k) - k);
        if k <= n {
            if k == 1u {
                left = s;
            }
            neighbour = neighbour || (k <= DESPECKLE_N1 && s >= params.threshold);
        }
    }
    for (var k = 1u; k <= max(DESPECKLE_N2, 1u); k++) {
        let s = raw_sample(job, job.raw_slot, min(n + k, last));
        if n + k <= last {
            if k == 1u {
                right = s;
            }
            neighbour = neighbour || (k <= DESPECKLE_N2 && s >= params.threshold);
        }
    }
    if DESPECKLE_MODE == DESPECKLE_RANGE_AZIMUTH {
        if job.raw_prev != NO_SLOT && raw_sample(job, job.raw_prev, n) >= params.threshold {
            neighbour = true;
        }
        if job.raw_next != NO_SLOT && raw_sample(job, job.raw_next, n) >= params.threshold {
            neighbour = true;
        }
    }
    if neighbour {
        return v;
    }
    return min(left, right);
}

// The most samples a ring of the batch takes, fixed when the pipeline is built
// (src/gpu/backend.rs picks the pipeline for each batch from `BatchPlan::ring_samples`), so
// the loop over a ring's samples has a constant count and is unrolled; 0 for a loop of each
// ring's own count, where that is more than the backend unrolls. A loop of a count that
// differs by thread cost lavapipe about 11 ms a 2048² rotation (docs/BENCHMARKS.md).
override DESPECKLE_RING_SAMPLES: u32 = 0u;

// The samples of a ring taken so far: the strongest, the first (v0) and the last (v1).
struct Peak {
    strongest: u32,
    v0: u32,
    v1: u32,
}

// Sample n of the ring's lo … hi taken into `p`.
fn taken(p: Peak, job: DespeckleJob, n: u32, lo: u32) -> Peak {
    var q = p;
    let v = despeckle_sample(job, n);
    q.strongest = max(q.strongest, v);
    if n == lo {
        q.v0 = v;
    }
    q.v1 = v;
    return q;
}

// Ring ρ from the samples that feed it, lo … hi, despeckled in one loop: where several samples
// fall in the ring (scale ≥ 1) the strongest whose cell meets it; where one sample spans more
// than a ring, the two nearest sample centres' values interpolated at the ring's centre. That
// centre, ρ + ½, is at (ρ + ½)·scale − ½ in sample centres; in 1/256 of a sample it is one
// product, (2ρ + 1)·scale·128, so no fused multiply-add can round it otherwise than the CPU
// twin does (the ×128 is exact).
fn resampled(job: DespeckleJob, ring: u32, first: u32) -> u32 {
    let magnified = job.scale < 1.0;
    var lo = first;
    var hi = min(max(u32(ceil(f32(ring + 1u) * job.scale)), first + 1u), job.samples) - 1u;
    var f = 0u;
    if magnified {
        let t = u32(f32(2u * ring + 1u) * job.scale * 128.0);
        var at = 0u;
        if t > 128u {
            at = t - 128u;
        }
        lo = min(at >> 8u, job.samples - 1u);
        hi = min(lo + 1u, job.samples - 1u);
        f = at & 0xFFu;
    }
    var p: Peak;
    if DESPECKLE_RING_SAMPLES == 0u {
        for (var n = lo; n <= hi; n++) {
            p = taken(p, job, n, lo);
        }
    } else {
        for (var j = 0u; j < DESPECKLE_RING_SAMPLES; j++) {
            if lo + j <= hi {
                p = taken(p, job, lo + j, lo);
            }
        }
    }
    if magnified {
        return (p.v0 * (256u - f) + p.v1 * f + 128u) >> 8u;
    }
    return p.strongest;
}

// The word where despeckled slot `slot`'s rings begin: the even slots fill the ring's first
// half, the odd its second, from params.odd_slots (src/layout.rs, `despeckled_slot`), so that
// scan_convert reads a sector's two sweeps, one even and one odd, through two windows.
fn despeckled_slot(slot: u32) -> u32 {
    return (slot & 1u) * params.odd_slots + (slot >> 1u) * params.slot_words;
}

// Four rings a thread, one word of the despeckled slot: scan_convert reads the ring as a uniform
// window, which holds four times the slots packed, and a thread stores a word, not four. A
// ring past the sweep's samples is 0 (the sector's `rings` say where they end).
@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= params.slot_words {
        return;
    }
    let job = jobs[id.y];
    var word = 0u;
    for (var k = 0u; k < 4u; k++) {
        let ring = 4u * id.x + k;
        let first = u32(f32(ring) * job.scale);
        if ring < params.rings && first < job.samples {
            word |= resampled(job, ring, first) << (8u * k);
        }
    }
    despeckled[despeckled_slot(job.slot) + id.x] = word;
}
