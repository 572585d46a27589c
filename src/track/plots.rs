//! Plots: the detections of one rotation of video that the tracker associates. Each sweep is
//! despeckled along range (the CPU twin of the display's first pass) and kept until the
//! antenna passes the bow; then the samples at or above the threshold are joined into
//! 4-connected components in (sweep, range cell), and each component becomes a plot: its
//! centroid in range and true bearing (weighted by the square of each sample's height above
//! the threshold), its time, its extent and peak. An echo reaching into the scan's last
//! `CARRIED_DEG` waits: those sweeps begin the next scan, so an echo across the bow — a
//! vessel dead ahead — is one plot, not two halves a rotation apart. Land and other extended echoes are not plots: a component longer than
//! `max_size_m` in range, or wider across the beam than that plus the beam's own spread, is
//! counted and dropped. The Doppler processor's radial velocity is attached to a plot later
//! (`engine::tracking`), where the input has I/Q.

use crate::config::DespeckleConfig;
use crate::cpu::despeckle::along_range;

/// One detection of one rotation.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    /// When the beam crossed its centroid, seconds.
    pub time_s: f64,
    /// Centroid range from the antenna, metres.
    pub range_m: f64,
    /// Centroid true bearing, degrees.
    pub bearing_deg: f64,
    /// Extent in range, metres.
    pub range_extent_m: f64,
    /// Extent in azimuth, degrees.
    pub azimuth_extent_deg: f64,
    /// The strongest sample.
    pub peak: u8,
    /// Samples above threshold.
    pub samples: usize,
    /// Length of a range cell where it lies, metres.
    pub cell_m: f64,
    /// Its radial velocity, where the input gives Doppler.
    pub radial: Option<Radial>,
}

/// A plot's radial velocity as the Doppler processor measured it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Radial {
    /// Compensated: relative to own ship's centre of gravity, m/s, + receding; folded into
    /// ±`v_max_mps`.
    pub v_mps: f64,
    /// The estimate's quality index |R(Δm)|/R(0).
    pub sqi: f64,
    /// Sweeps in the dwell.
    pub sweeps: u32,
    /// The velocity at which estimates fold, m/s.
    pub v_max_mps: f64,
}

/// How plots are made.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotConfig {
    /// Video level at which a sample belongs to an echo.
    pub threshold: u8,
    /// Smallest echo, in samples above threshold (smaller ones are clutter specks).
    pub min_samples: usize,
    /// Largest echo that is a target, metres, in range and across the beam (beyond the
    /// beam's own spread): land and large extended echoes are bigger.
    pub max_size_m: f64,
    /// Two-way beamwidth, degrees: a point echo spreads over about twice it.
    pub beamwidth_deg: f64,
    /// Solitary-data removal before extraction.
    pub despeckle: DespeckleConfig,
}

impl Default for PlotConfig {
    fn default() -> Self {
        PlotConfig {
            threshold: 40,
            min_samples: 6,
            max_size_m: 500.0,
            beamwidth_deg: 2.0,
            despeckle: DespeckleConfig::default(),
        }
    }
}

/// Sweeps one rotation may hold before it is ended anyway (as the Doppler processor's).
const MAX_SCAN_SWEEPS: usize = 16_384;
/// Video bytes one rotation may hold before it is ended anyway.
const MAX_SCAN_BYTES: usize = 64 << 20;
/// Plots one rotation gives at most; the rest are counted.
pub const MAX_PLOTS: usize = 4096;
/// The last degrees of antenna azimuth before the scan ends whose echoes wait for the next
/// scan: an echo across the bow is then extracted whole, in one piece, from the sweeps on
/// both sides (wider than any target's echo: a 200 m ship abeam at 1 NM and the beam's
/// spread make about 10°).
pub const CARRIED_DEG: f64 = 15.0;

struct ScanSweep {
    time_s: f64,
    azimuth_deg: f64,
    bearing_deg: f64,
    cell_m: f64,
    video: Vec<u8>,
}

/// What the extractor dropped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PlotCounters {
    /// Components too big to be a target (land, extended echoes).
    pub too_big: u64,
    /// Components beyond `MAX_PLOTS` in a rotation.
    pub over_limit: u64,
    /// Rotations ended early because they held too much.
    pub split_scans: u64,
}

/// Sweeps in, plots out at each pass of the bow (module docs).
pub struct PlotExtractor {
    config: PlotConfig,
    /// The sweeps carried over from the last scan's end, then this scan's.
    scan: Vec<ScanSweep>,
    bytes: usize,
    counters: PlotCounters,
}

impl PlotExtractor {
    /// An extractor with these settings.
    pub fn new(config: PlotConfig) -> Self {
        PlotExtractor { config, scan: Vec::new(), bytes: 0, counters: PlotCounters::default() }
    }

    /// Its settings.
    pub fn config(&self) -> &PlotConfig {
        &self.config
    }

    /// What it dropped so far.
    pub fn counters(&self) -> PlotCounters {
        self.counters
    }

    /// One sweep of the rotation in progress (its true bearing from its heading, or from
    /// the bow when it has none). A rotation that would hold too much is ended first; its
    /// plots are returned.
    pub fn push(&mut self, sweep: &crate::Sweep) -> Option<Vec<Plot>> {
        let full = self.scan.len() >= MAX_SCAN_SWEEPS || self.bytes + sweep.amplitude.len() > MAX_SCAN_BYTES;
        let out = (full && !self.scan.is_empty()).then(|| {
            self.counters.split_scans += 1;
            self.end_scan()
        });
        let azimuth_deg = sweep.azimuth_deg as f64;
        let bearing_deg = (azimuth_deg + sweep.heading_deg.unwrap_or(0.0) as f64).rem_euclid(360.0);
        let n = sweep.amplitude.len().max(1);
        self.bytes += sweep.amplitude.len();
        self.scan.push(ScanSweep {
            time_s: sweep.time_s,
            azimuth_deg,
            bearing_deg,
            cell_m: sweep.range_m as f64 / n as f64,
            video: along_range(&sweep.amplitude, &self.config.despeckle),
        });
        out
    }

    /// The antenna passed the bow: the plots of the scan that ended — every echo but those
    /// reaching into its last `CARRIED_DEG`, whose sweeps are kept to start the next scan
    /// (so an echo across the bow is seen whole, one scan late).
    pub fn end_scan(&mut self) -> Vec<Plot> {
        let mut scan = std::mem::take(&mut self.scan);
        let tail = tail_start(&scan);
        let (plots, too_big, over) = extract(&scan, tail, &self.config);
        self.counters.too_big += too_big;
        self.counters.over_limit += over;
        self.scan = scan.split_off(tail);
        self.bytes = self.scan.iter().map(|s| s.video.len()).sum();
        plots
    }
}

/// Index of the first sweep within `CARRIED_DEG` of antenna azimuth before the last one (the
/// scan's whole length when it is shorter than that: nothing then is carried twice).
fn tail_start(scan: &[ScanSweep]) -> usize {
    let Some(last) = scan.last() else { return 0 };
    let mut k = scan.len();
    while k > 1 && (last.azimuth_deg - scan[k - 1].azimuth_deg).rem_euclid(360.0) <= CARRIED_DEG {
        k -= 1;
    }
    // A scan that is all tail (a sector, a stopped antenna) carries nothing.
    if k <= 1 { scan.len() } else { k }
}

/// Sums over one component's samples, weighted by the square of their height above the
/// threshold (the beam's centre counts most).
#[derive(Default)]
struct Moments {
    weight: f64,
    range: f64,
    sin: f64,
    cos: f64,
    dt: f64,
    samples: usize,
    peak: u8,
    peak_sweep: usize,
    r_min: f64,
    r_max: f64,
    off_min: f64,
    off_max: f64,
    /// It reaches into the carried tail.
    in_tail: bool,
}

/// The plots of one scan but those reaching sweep `tail` or later, and counts of the
/// components too big and beyond the limit.
fn extract(scan: &[ScanSweep], tail: usize, config: &PlotConfig) -> (Vec<Plot>, u64, u64) {
    let k_n = scan.len();
    if k_n == 0 {
        return (Vec::new(), 0, 0);
    }
    let offsets: Vec<usize> =
        scan.iter().scan(0, |acc, s| Some(std::mem::replace(acc, *acc + s.video.len()))).collect();
    let total = offsets[k_n - 1] + scan[k_n - 1].video.len();
    let mut labelled = vec![false; total];
    let above = |k: usize, n: usize| scan[k].video.get(n).is_some_and(|&v| v >= config.threshold);
    let (mut plots, mut too_big, mut over) = (Vec::new(), 0u64, 0u64);
    let mut stack = Vec::new();
    for k0 in 0..k_n {
        for n0 in 0..scan[k0].video.len() {
            if !above(k0, n0) || labelled[offsets[k0] + n0] {
                continue;
            }
            labelled[offsets[k0] + n0] = true;
            stack.push((k0, n0));
            let mut m = Moments {
                off_min: f64::MAX,
                off_max: f64::MIN,
                r_min: f64::MAX,
                r_max: f64::MIN,
                ..Default::default()
            };
            let origin = (scan[k0].bearing_deg, scan[k0].time_s);
            while let Some((k, n)) = stack.pop() {
                accumulate(&mut m, &scan[k], k, n, origin, config.threshold);
                m.in_tail |= k >= tail;
                let neighbours = [(k.wrapping_sub(1), n), (k + 1, n), (k, n.wrapping_sub(1)), (k, n + 1)];
                for (kk, nn) in neighbours {
                    if kk < k_n && above(kk, nn) && !labelled[offsets[kk] + nn] {
                        labelled[offsets[kk] + nn] = true;
                        stack.push((kk, nn));
                    }
                }
            }
            if m.samples < config.min_samples || m.in_tail {
                continue;
            }
            match plot_of(&m, &scan[m.peak_sweep], origin, config) {
                None => too_big += 1,
                Some(_) if plots.len() >= MAX_PLOTS => over += 1,
                Some(p) => plots.push(p),
            }
        }
    }
    (plots, too_big, over)
}

/// Adds sample n of sweep k to a component's moments (bearings and times relative to its
/// first sample, so a component across north averages as one).
fn accumulate(m: &mut Moments, s: &ScanSweep, k: usize, n: usize, origin: (f64, f64), threshold: u8) {
    let v = s.video[n];
    let w = ((v - threshold) as f64 + 1.0).powi(2);
    let range = (n as f64 + 0.5) * s.cell_m;
    let (sin, cos) = s.bearing_deg.to_radians().sin_cos();
    let off = wrap180(s.bearing_deg - origin.0);
    m.weight += w;
    m.range += w * range;
    m.sin += w * sin;
    m.cos += w * cos;
    m.dt += w * (s.time_s - origin.1);
    m.samples += 1;
    m.r_min = m.r_min.min(range - s.cell_m / 2.0);
    m.r_max = m.r_max.max(range + s.cell_m / 2.0);
    m.off_min = m.off_min.min(off);
    m.off_max = m.off_max.max(off);
    if v > m.peak {
        m.peak = v;
        m.peak_sweep = k;
    }
}
/// The plot a component makes, or None when it is too big to be a target.
fn plot_of(m: &Moments, peak: &ScanSweep, origin: (f64, f64), config: &PlotConfig) -> Option<Plot> {
    let range_m = m.range / m.weight;
    let range_extent_m = m.r_max - m.r_min;
    let azimuth_extent_deg = m.off_max - m.off_min;
    let across_m = range_m * (azimuth_extent_deg - 2.0 * config.beamwidth_deg).max(0.0).to_radians();
    if range_extent_m > config.max_size_m || across_m > config.max_size_m {
        return None;
    }
    Some(Plot {
        time_s: origin.1 + m.dt / m.weight,
        range_m,
        bearing_deg: m.sin.atan2(m.cos).to_degrees().rem_euclid(360.0),
        range_extent_m,
        azimuth_extent_deg,
        peak: m.peak,
        samples: m.samples,
        cell_m: peak.cell_m,
        radial: None,
    })
}

/// Degrees wrapped into [−180, 180).
pub(crate) fn wrap180(d: f64) -> f64 {
    (d + 180.0).rem_euclid(360.0) - 180.0
}
