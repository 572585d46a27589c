//! CPU twin of shaders/despeckle.wgsl: solitary-data removal along range (and azimuth).

use crate::layout::{DespeckleJob, NO_SLOT, Params};

const DESPECKLE_OFF: u32 = 0;
const DESPECKLE_RANGE_AZIMUTH: u32 = 2;

fn raw_sample(params: &Params, raw: &[u32], slot: u32, n: u32) -> u32 {
    let word = raw[(slot * params.sweep_words + n / 4) as usize];
    (word >> (8 * (n % 4))) & 0xFF
}

/// Runs every job: `despeckled[slot·samples + n]` for each sample n of each job's sweep.
pub fn despeckle(params: &Params, jobs: &[DespeckleJob], raw: &[u32], despeckled: &mut [u32]) {
    for job in jobs {
        for n in 0..params.samples {
            let v = raw_sample(params, raw, job.slot, n);
            let mut out = v;
            if params.despeckle_mode != DESPECKLE_OFF && v >= params.threshold {
                let mut solitary = true;
                for k in 1..=params.n1 {
                    if k <= n && raw_sample(params, raw, job.slot, n - k) >= params.threshold {
                        solitary = false;
                    }
                }
                for k in 1..=params.n2 {
                    if n + k < params.samples
                        && raw_sample(params, raw, job.slot, n + k) >= params.threshold
                    {
                        solitary = false;
                    }
                }
                if params.despeckle_mode == DESPECKLE_RANGE_AZIMUTH {
                    if job.prev_slot != NO_SLOT
                        && raw_sample(params, raw, job.prev_slot, n) >= params.threshold
                    {
                        solitary = false;
                    }
                    if job.next_slot != NO_SLOT
                        && raw_sample(params, raw, job.next_slot, n) >= params.threshold
                    {
                        solitary = false;
                    }
                }
                if solitary {
                    // The smaller adjacent sample; past either end of the sweep there is nothing (0).
                    let mut left = 0;
                    let mut right = 0;
                    if n > 0 {
                        left = raw_sample(params, raw, job.slot, n - 1);
                    }
                    if n + 1 < params.samples {
                        right = raw_sample(params, raw, job.slot, n + 1);
                    }
                    out = left.min(right);
                }
            }
            despeckled[(job.slot * params.samples + n) as usize] = out;
        }
    }
}
