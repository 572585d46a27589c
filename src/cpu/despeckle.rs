//! CPU twin of shaders/despeckle.wgsl: solitary-data removal along range (and azimuth), then
//! range resampling to the raster's rings (the peak where samples are denser than rings,
//! linear interpolation where a sample spans more than a ring).

use super::words::{Words, dispatch};
use crate::config::DespeckleConfig;
use crate::layout::{DespeckleJob, NO_SLOT, Params, despeckled_slot};
use crate::plan::{pack_samples, packed};

pub(crate) const DESPECKLE_OFF: u32 = 0;
pub(crate) const DESPECKLE_RANGE_AZIMUTH: u32 = 2;

/// Samples 0 … count − 1 of a job's sweep despeckled: the shader's `despeckle_sample` for
/// each, worked out for the whole sweep at once where each shader thread works out its own
/// samples one by one. A sample at or above the threshold is kept where a sample of its window
/// is too (its adjacent samples always read; with along-azimuth, the same sample of the sweep
/// before or after), else it becomes the smaller of its adjacent samples; past either end of
/// the sweep there is nothing (0). As whole-sweep masks the loops have no branch a sample, and
/// the compiler makes them vector code: tested one by one, the samples at or above the
/// threshold were about 15 % of a CPU rotation's instructions (docs/BENCHMARKS.md).
fn despeckled_samples(params: &Params, raw: &[u32], job: &DespeckleJob, count: u32) -> Vec<u8> {
    let mut sweep = slot_bytes(params, raw, job, job.raw_slot);
    if params.despeckle_mode == DESPECKLE_OFF {
        sweep.truncate(count as usize);
        return sweep;
    }
    let above = |v: u8| u8::from(u32::from(v) >= params.threshold);
    // Whether each sample is at or above the threshold, none past the sweep's ends (`pad`).
    let pad = params.n1.max(params.n2).max(1) as usize;
    let mut strong = vec![0; sweep.len() + 2 * pad];
    strong[pad..pad + sweep.len()].iter_mut().zip(&sweep).for_each(|(a, &v)| *a = above(v));
    // Whether a sample's window has one: k = 1 … n1 before it, 1 … n2 after.
    let mut neighbour = vec![0; count as usize];
    for k in 1..=params.n1 as usize {
        neighbour.iter_mut().zip(&strong[pad - k..]).for_each(|(n, &a)| *n |= a);
    }
    for k in 1..=params.n2 as usize {
        neighbour.iter_mut().zip(&strong[pad + k..]).for_each(|(n, &a)| *n |= a);
    }
    if params.despeckle_mode == DESPECKLE_RANGE_AZIMUTH {
        for slot in [job.raw_prev, job.raw_next].into_iter().filter(|&slot| slot != NO_SLOT) {
            let beside = slot_bytes(params, raw, job, slot);
            neighbour.iter_mut().zip(&beside).for_each(|(n, &v)| *n |= above(v));
        }
    }
    // The adjacent samples: sample n − 1 is `padded[n]`, n + 1 is `padded[n + 2]`.
    let mut padded = vec![0; sweep.len() + 2];
    padded[1..=sweep.len()].copy_from_slice(&sweep);
    let adjacent = padded.iter().zip(&padded[2..]).map(|(&left, &right)| left.min(right));
    let tested = sweep.iter().zip(&neighbour).zip(adjacent);
    tested.map(|((&v, &n), smaller)| if above(v) == 1 && n == 0 { smaller } else { v }).collect()
}

/// A sweep of the job's raw window, slot `slot` of it, its samples a byte each: the job's
/// sample count of them, as the shader's `raw_sample` reads them (the slot's words, low byte
/// first).
fn slot_bytes(params: &Params, raw: &[u32], job: &DespeckleJob, slot: u32) -> Vec<u8> {
    let first = ((job.raw_base + slot) * params.sweep_words) as usize;
    let words = &raw[first..];
    let mut sweep = vec![0; job.samples as usize];
    let mut fours = sweep.chunks_exact_mut(4);
    for (four, word) in (&mut fours).zip(words) {
        four.copy_from_slice(&word.to_le_bytes());
    }
    // The last word's first samples, where the count is not a multiple of four.
    let rest = fours.into_remainder();
    if let Some(word) = words.get(job.samples as usize / 4) {
        let len = rest.len();
        rest.copy_from_slice(&word.to_le_bytes()[..len]);
    }
    sweep
}

/// WGSL's u32(ceil(x)), saturating as it does: the integer part, and one more where x has a
/// fraction. Without SSE4.1 (x86-64's baseline) `f32::ceil` is a call into libm, about a tenth
/// of despeckle's time. Exact: x's integer part is an f32 (below 2²⁴ every integer is; above,
/// x is itself an integer).
fn ceil_u32(x: f32) -> u32 {
    let t = x as u32;
    if (t as f32) < x { t.saturating_add(1) } else { t }
}

/// The samples that feed ring ρ of a sweep of `samples` at `scale`: lo ..= hi, and where one
/// sample spans more than a ring (magnified), the ring centre's place between lo and hi in
/// 1/256 of a sample. That centre, ρ + ½, is at (ρ + ½)·scale − ½ in sample centres; in 1/256
/// of a sample it is one product, (2ρ + 1)·scale·128, so no fused multiply-add can round it
/// otherwise than the shader does (the ×128 is exact). `first` is ⌊ρ·scale⌋, below `samples`.
struct Feed {
    lo: u32,
    hi: u32,
    f: u32,
}

fn feed(scale: f32, samples: u32, ring: u32, first: u32) -> Feed {
    let magnified = scale < 1.0;
    let mut lo = first;
    let mut hi = ceil_u32((ring + 1) as f32 * scale).max(first + 1).min(samples) - 1;
    let mut f = 0;
    if magnified {
        let t = ((2 * ring + 1) as f32 * scale * 128.0) as u32;
        let mut at = 0;
        if t > 128 {
            at = t - 128;
        }
        lo = (at >> 8).min(samples - 1);
        hi = (lo + 1).min(samples - 1);
        f = at & 0xFF;
    }
    Feed { lo, hi, f }
}

/// The most samples any of a sweep's `rings` takes (hi − lo + 1): the GPU backend runs each
/// batch on the despeckle pipeline whose loop over a ring's samples is unrolled to the fewest
/// enough for the batch's sweeps (`DESPECKLE_RING_SAMPLES`).
pub(crate) fn ring_samples(scale: f32, samples: u32, rings: u32) -> u32 {
    let reached = rings_reached(scale, samples, rings);
    (0..reached)
        .map(|ring| {
            let Feed { lo, hi, .. } = feed(scale, samples, ring, (ring as f32 * scale) as u32);
            hi - lo + 1
        })
        .max()
        .unwrap_or(0)
}

// Ring ρ from its sweep's samples despeckled (`clean`), those that feed it (`c`): the
// strongest whose cell meets the ring (scale ≥ 1), or, magnified, the two nearest sample
// centres interpolated at the ring's centre.
fn resampled<const MAGNIFIED: bool>(clean: &[u8], c: &Feed) -> u32 {
    let feeding = &clean[c.lo as usize..=c.hi as usize];
    if MAGNIFIED {
        let (v0, v1) = (feeding[0] as u32, feeding[feeding.len() - 1] as u32);
        return (v0 * (256 - c.f) + v1 * c.f + 128) >> 8;
    }
    feeding.iter().fold(0, |peak, &v| peak.max(v)) as u32
}

/// The feeds of the rings a sweep's samples reach, for the sweeps of one range (scale and
/// sample count). They are the same for every sweep at that range, so the CPU works them out
/// once a dispatch, where the shader works out each thread's own: ring by ring, the float
/// products and conversions were about a fifth of despeckle's time (docs/BENCHMARKS.md).
struct RangeFeeds {
    scale: f32,
    samples: u32,
    /// Ring ρ's feed, for the rings whose first sample ⌊ρ·scale⌋ is one of the sweep's.
    rings: Vec<Feed>,
    /// The samples that feed any of them: 0 up to the last ring's last.
    feeding: u32,
    /// Whether each ring is fed by its own sample alone (ring ρ by sample ρ: a scale of 1, the
    /// radar's range the display's, a sample a pixel), so that the rings are the samples.
    one_to_one: bool,
}

impl RangeFeeds {
    fn new(params: &Params, job: &DespeckleJob) -> Self {
        let reached = rings_reached(job.scale, job.samples, params.rings);
        let rings = (0..reached).map(|ring| feed(job.scale, job.samples, ring, (ring as f32 * job.scale) as u32));
        let rings: Vec<Feed> = rings.collect();
        let feeding = rings.last().map_or(0, |c| c.hi + 1);
        let own = |(ring, c): (usize, &Feed)| c.lo as usize == ring && c.hi as usize == ring;
        let one_to_one = job.scale >= 1.0 && rings.iter().enumerate().all(own);
        RangeFeeds { scale: job.scale, samples: job.samples, rings, feeding, one_to_one }
    }

    fn of(&self, job: &DespeckleJob) -> bool {
        self.scale.to_bits() == job.scale.to_bits() && self.samples == job.samples
    }
}

/// The feeds of every range among `jobs` (nearly always one).
fn range_feeds(params: &Params, jobs: &[DespeckleJob]) -> Vec<RangeFeeds> {
    let mut ranges: Vec<RangeFeeds> = Vec::new();
    for job in jobs {
        if !ranges.iter().any(|r| r.of(job)) {
            ranges.push(RangeFeeds::new(params, job));
        }
    }
    ranges
}

/// Jobs from which despeckle runs on every core.
const PARALLEL_JOBS: u32 = 128;

/// Runs every job: word w of its despeckled slot packs rings 4w … 4w + 3 of its sweep, a byte each,
/// 0 past the sweep's samples (many jobs on all cores, as the shader's rows of workgroups;
/// each writes its own slot).
pub fn despeckle(params: &Params, jobs: &[DespeckleJob], raw: &[u32], despeckled: &Words) {
    let ranges = range_feeds(params, jobs);
    dispatch(jobs.len() as u32, PARALLEL_JOBS, |k| {
        let job = &jobs[k as usize];
        let Some(range) = ranges.iter().find(|r| r.of(job)) else {
            return; // every job's range is among them
        };
        let clean = despeckled_samples(params, raw, job, range.feeding);
        // Magnified or not is the range's (scale < 1), so it is chosen once a job.
        if range.one_to_one {
            write_samples(params, job, &clean, despeckled);
        } else if range.scale < 1.0 {
            write_rings(params, job, range, despeckled, |c| resampled::<true>(&clean, c));
        } else {
            write_rings(params, job, range, despeckled, |c| resampled::<false>(&clean, c));
        }
    });
}

// The job's slot where each ring is its own sample (`RangeFeeds::one_to_one`): its clean
// samples four to a word, as `write_rings` packs them, without a feed a ring.
fn write_samples(params: &Params, job: &DespeckleJob, clean: &[u8], out: &Words) {
    let slot = despeckled_slot(params, job.slot) as usize;
    let mut words = packed(clean);
    for w in 0..params.slot_words as usize {
        out.set(slot + w, words.next().unwrap_or(0));
    }
}

// The job's slot from its rings, `ring(feed)` each: word w packs rings 4w … 4w + 3, and a ring
// past the sweep's samples (or the raster's) has none.
fn write_rings(params: &Params, job: &DespeckleJob, range: &RangeFeeds, out: &Words, ring: impl Fn(&Feed) -> u32) {
    let slot = despeckled_slot(params, job.slot) as usize;
    let mut words = range.rings.chunks(4).map(|four| (0..4).zip(four).fold(0, |w, (k, c)| w | ring(c) << (8 * k)));
    for w in 0..params.slot_words as usize {
        out.set(slot + w, words.next().unwrap_or(0));
    }
}

/// The rings of a sweep of `samples` samples at `scale` that its samples reach, of `rings`:
/// those whose first sample, ⌊ρ·scale⌋ in f32 as despeckle takes it, is one of the sweep's.
/// ⌊ρ·scale⌋ never falls as ρ grows, so they are the rings below the first that misses.
pub(crate) fn rings_reached(scale: f32, samples: u32, rings: u32) -> u32 {
    let reaches = |ring: u32| ((ring as f32 * scale) as u32) < samples;
    let (mut lo, mut hi) = (0, rings);
    // Invariant: rings below lo reach, rings from hi on do not.
    while lo < hi {
        let mid = lo + (hi - lo) / 2;
        if reaches(mid) { lo = mid + 1 } else { hi = mid }
    }
    lo
}

/// One sweep despeckled along range on its own, at its own sample count (no raster, no
/// neighbouring sweeps): the video the Doppler processor and the plot extractor read.
pub(crate) fn along_range(amplitude: &[u8], d: &DespeckleConfig) -> Vec<u8> {
    let n = amplitude.len() as u32;
    let params = Params {
        samples: n,
        sweep_words: n.div_ceil(4),
        despeckle_mode: if d.enabled { 1 } else { 0 },
        threshold: d.threshold as u32,
        n1: d.n1,
        n2: d.n2,
        rings: n,
        slot_words: n.div_ceil(4),
        // No raster: no trails, no own-ship offsets.
        ..bytemuck::Zeroable::zeroed()
    };
    let out = Words::zeroed(params.slot_words as usize);
    let job = DespeckleJob::new(0, NO_SLOT, NO_SLOT, 1.0, n);
    despeckle(&params, &[job], &pack_samples(amplitude), &out);
    out.to_vec().into_iter().flat_map(u32::to_le_bytes).take(n as usize).collect()
}

#[cfg(test)]
mod tests {
    use super::{ceil_u32, despeckle, ring_samples, rings_reached};
    use crate::cpu::words::Words;
    use crate::layout::{DespeckleJob, NO_SLOT, Params};

    /// The whole-sweep masks against the shader's rule, on sweeps from the simulator's generator.
    #[cfg(feature = "sim")]
    mod whole_sweep {
        use super::super::{DESPECKLE_OFF, DESPECKLE_RANGE_AZIMUTH, despeckled_samples};
        use crate::layout::{DespeckleJob, NO_SLOT, Params};

        /// Sample n of sweep `slot` (`raw_sample`), and sample n despeckled as the shader's
        /// `despeckle_sample` finds it, one sample alone: the reference the whole-sweep masks are
        /// tested against.
        fn sample(p: &Params, raw: &[u32], job: &DespeckleJob, slot: u32, n: u32) -> u32 {
            (raw[((job.raw_base + slot) * p.sweep_words + n / 4) as usize] >> (8 * (n % 4))) & 0xFF
        }

        fn despeckle_sample(p: &Params, raw: &[u32], job: &DespeckleJob, n: u32) -> u32 {
            let (last, v) = (job.samples - 1, sample(p, raw, job, job.raw_slot, n));
            if p.despeckle_mode == DESPECKLE_OFF || v < p.threshold {
                return v;
            }
            let (mut left, mut right, mut neighbour) = (0, 0, false);
            for k in 1..=p.n1.max(1) {
                let s = sample(p, raw, job, job.raw_slot, n.max(k) - k);
                if k <= n {
                    left = if k == 1 { s } else { left };
                    neighbour |= k <= p.n1 && s >= p.threshold;
                }
            }
            for k in 1..=p.n2.max(1) {
                let s = sample(p, raw, job, job.raw_slot, (n + k).min(last));
                if n + k <= last {
                    right = if k == 1 { s } else { right };
                    neighbour |= k <= p.n2 && s >= p.threshold;
                }
            }
            if p.despeckle_mode == DESPECKLE_RANGE_AZIMUTH {
                for slot in [job.raw_prev, job.raw_next].into_iter().filter(|&s| s != NO_SLOT) {
                    neighbour |= sample(p, raw, job, slot, n) >= p.threshold;
                }
            }
            if neighbour { v } else { left.min(right) }
        }

        /// The whole-sweep masks despeckle every sample as the shader's per-sample rule does:
        /// sparse and dense echoes, windows from none to past the sweep's length, thresholds 0
        /// (every sample strong, where only the sweep's own samples count as neighbours) to 255,
        /// along range and along azimuth with a sweep on either side or one, sample counts not a
        /// multiple of four, and a count of samples despeckled short of the sweep's.
        #[test]
        fn the_whole_sweep_masks_are_the_shaders_rule_sample_by_sample() {
            let mut rng = crate::sim::rng::Rng::new(13);
            let mut next = move || rng.next_u64();
            for case in 0..400 {
                let samples = 1 + (next() % 40) as u32;
                let sweep_words = samples.div_ceil(4);
                let density = next() % 4;
                let raw: Vec<u32> = (0..3 * sweep_words)
                    .map(|_| if next() % 4 < density { next() as u32 } else { 0x0105_0300 })
                    .collect();
                let mode = (next() % 3) as u32;
                let p = Params {
                    sweep_words,
                    despeckle_mode: mode,
                    threshold: [0, 1, 32, 200, 255][(next() % 5) as usize],
                    n1: (next() % 6) as u32,
                    n2: (next() % 6) as u32,
                    ..bytemuck::Zeroable::zeroed()
                };
                let prev = if next() % 2 == 0 { 0 } else { NO_SLOT };
                let job = DespeckleJob {
                    raw_base: 0,
                    raw_slot: 1,
                    raw_prev: prev,
                    raw_next: 2,
                    samples,
                    ..DespeckleJob::new(0, 0, 0, 1.0, samples)
                };
                let count = samples - (next() % 2) as u32 * (samples / 3);
                let want: Vec<u8> = (0..count).map(|n| despeckle_sample(&p, &raw, &job, n) as u8).collect();
                assert_eq!(despeckled_samples(&p, &raw, &job, count), want, "case {case}: {p:?} {job:?}");
            }
        }
    }

    /// Sweeps of three ranges in one dispatch (a radar changing range mid-batch) are each
    /// resampled at their own scale and sample count: every slot as when its job is
    /// dispatched alone, where the feeds of another range would move its echoes.
    #[test]
    fn jobs_of_different_ranges_in_one_dispatch_each_take_their_own_feeds() {
        let params = Params {
            samples: 64,
            sweep_words: 16,
            rings: 48,
            slot_words: 12,
            odd_slots: 24,
            ..bytemuck::Zeroable::zeroed()
        };
        let raw: Vec<u32> = (0..48u32).map(|w| w.wrapping_mul(2_654_435_761)).collect();
        let jobs = [
            DespeckleJob::new(0, NO_SLOT, NO_SLOT, 1.0, 64),
            DespeckleJob::new(1, NO_SLOT, NO_SLOT, 0.5, 40),
            DespeckleJob::new(2, NO_SLOT, NO_SLOT, 2.5, 64),
        ];
        let together = Words::zeroed(48);
        despeckle(&params, &jobs, &raw, &together);
        for job in jobs {
            let alone = Words::zeroed(48);
            despeckle(&params, &[job], &raw, &alone);
            let slot = |w: &Words| {
                let at = crate::layout::despeckled_slot(&params, job.slot) as usize;
                w.to_vec()[at..at + 12].to_vec()
            };
            assert_eq!(slot(&together), slot(&alone), "slot {} at scale {}", job.slot, job.scale);
            assert_ne!(slot(&alone), vec![0; 12], "slot {} has echoes", job.slot);
        }
    }

    /// The rings a sweep reaches are the rings whose first sample, as despeckle takes it, is
    /// one of the sweep's: counted ring by ring, at scales either side of one and on the edge.
    #[test]
    fn rings_reached_are_the_rings_with_a_sample() {
        for scale in [0.001f32, 0.37, 1.0, 1.5, 3.999, 4.0, 1e6] {
            for samples in [1, 7, 1024] {
                for rings in [0, 1, 100, 2048] {
                    let want = (0..rings).filter(|&r| ((r as f32 * scale) as u32) < samples).count() as u32;
                    assert_eq!(
                        rings_reached(scale, samples, rings),
                        want,
                        "scale {scale} samples {samples} rings {rings}"
                    );
                }
            }
        }
    }

    /// Ring ρ covers samples [ρ·s, (ρ + 1)·s): at a whole scale it takes exactly s cells (its
    /// edges on theirs), at 2.5 three (a ring starting on a cell's edge), magnified the two
    /// nearest centres, and at one sample a ring one.
    #[test]
    fn ring_samples_are_the_cells_a_ring_meets() {
        for (scale, want) in [(1.0, 1), (0.5, 2), (0.25, 2), (2.0, 2), (2.5, 3), (8.0, 8)] {
            assert_eq!(ring_samples(scale, 1 << 16, 1024), want, "scale {scale}");
        }
        assert_eq!(ring_samples(1.0, 0, 1024), 0, "no samples, no ring");
    }

    /// The integer ceiling is the float one: every 251st f32 (every exponent, both signs, NaNs
    /// and infinities) and the edges where the integer part stops being exact.
    #[test]
    fn ceil_u32_is_ceil() {
        let edges = [0.0, -0.0, 0.5, 1.0, 1.000_000_1, 16_777_215.5, 16_777_216.0, 4_294_967_040.0, 4.3e9, -2.5];
        let strided = (0..=u32::MAX).step_by(251).map(f32::from_bits);
        for x in edges.into_iter().chain(strided) {
            assert_eq!(ceil_u32(x), x.ceil() as u32, "x = {x:e} ({:#x})", x.to_bits());
        }
    }
}
