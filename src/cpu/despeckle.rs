//! CPU twin of shaders/despeckle.wgsl: solitary-data removal along range (and azimuth), then
//! range resampling to the raster's rings.

use crate::config::DespeckleConfig;
use crate::layout::{DespeckleJob, NO_SAMPLE, NO_SLOT, Params};
use crate::plan::pack_samples;

const DESPECKLE_OFF: u32 = 0;
const DESPECKLE_RANGE_AZIMUTH: u32 = 2;

fn raw_sample(params: &Params, raw: &[u32], slot: u32, n: u32) -> u32 {
    let word = raw[(slot * params.sweep_words + n / 4) as usize];
    (word >> (8 * (n % 4))) & 0xFF
}

fn despeckle_sample(params: &Params, raw: &[u32], job: &DespeckleJob, n: u32) -> u32 {
    let v = raw_sample(params, raw, job.slot, n);
    if params.despeckle_mode == DESPECKLE_OFF || v < params.threshold {
        return v;
    }
    for k in 1..=params.n1 {
        if k <= n && raw_sample(params, raw, job.slot, n - k) >= params.threshold {
            return v;
        }
    }
    for k in 1..=params.n2 {
        if n + k < params.samples && raw_sample(params, raw, job.slot, n + k) >= params.threshold {
            return v;
        }
    }
    if params.despeckle_mode == DESPECKLE_RANGE_AZIMUTH {
        if job.prev_slot != NO_SLOT && raw_sample(params, raw, job.prev_slot, n) >= params.threshold {
            return v;
        }
        if job.next_slot != NO_SLOT && raw_sample(params, raw, job.next_slot, n) >= params.threshold {
            return v;
        }
    }
    // Solitary: the smaller adjacent sample; past either end of the sweep there is nothing (0).
    let mut left = 0;
    let mut right = 0;
    if n > 0 {
        left = raw_sample(params, raw, job.slot, n - 1);
    }
    if n + 1 < params.samples {
        right = raw_sample(params, raw, job.slot, n + 1);
    }
    left.min(right)
}

/// Runs every job: `despeckled[slot·rings + ρ]` for each ring ρ of each job's sweep.
pub fn despeckle(params: &Params, jobs: &[DespeckleJob], raw: &[u32], despeckled: &mut [u32]) {
    for job in jobs {
        for ring in 0..params.rings {
            let first = (ring as f32 * job.scale) as u32;
            let mut out = NO_SAMPLE;
            if first < params.samples {
                let end = (((ring + 1) as f32 * job.scale).ceil() as u32).max(first + 1).min(params.samples);
                out = 0;
                for n in first..end {
                    out = out.max(despeckle_sample(params, raw, job, n));
                }
            }
            despeckled[(job.slot * params.rings + ring) as usize] = out;
        }
    }
}

/// One sweep despeckled along range on its own, at its own sample count (no raster, no
/// neighbouring sweeps): the video the Doppler processor and the plot extractor read.
pub(crate) fn along_range(amplitude: &[u8], d: &DespeckleConfig) -> Vec<u8> {
    let n = amplitude.len() as u32;
    let params = Params {
        samples: n,
        sweep_words: n.div_ceil(4),
        size: 0,
        interp: 0,
        despeckle_mode: if d.enabled { 1 } else { 0 },
        threshold: d.threshold as u32,
        n1: d.n1,
        n2: d.n2,
        rings: n,
        trails: 0,
        _pad1: 0,
        _pad2: 0,
    };
    let mut out = vec![0u32; n as usize];
    let job = DespeckleJob { slot: 0, prev_slot: NO_SLOT, next_slot: NO_SLOT, scale: 1.0 };
    despeckle(&params, &[job], &pack_samples(amplitude), &mut out);
    out.into_iter().map(|v| v as u8).collect()
}
