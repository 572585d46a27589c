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
/// Echoes one rotation holds at most while plots are made of them (a pathological scan of
/// countless specks keeps its memory bounded; those beyond are not plots).
const MAX_COMPONENTS: usize = 4 * MAX_PLOTS;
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
    /// reaching into its last `CARRIED_DEG`, whose sweeps (from the first sweep of each such
    /// echo) are kept to start the next scan, so an echo across the bow is seen whole, one
    /// scan late.
    pub fn end_scan(&mut self) -> Vec<Plot> {
        let mut scan = std::mem::take(&mut self.scan);
        let components = components(&scan, &self.config);
        let start = carry_start(&scan, &components);
        let mut plots = Vec::new();
        for c in components.iter().filter(|c| c.last < start) {
            match plot_of(&c.moments, &scan[c.moments.peak_sweep], c.origin, &self.config) {
                None => self.counters.too_big += 1,
                Some(_) if plots.len() >= MAX_PLOTS => self.counters.over_limit += 1,
                Some(p) => plots.push(p),
            }
        }
        self.scan = scan.split_off(start);
        self.bytes = self.scan.iter().map(|s| s.video.len()).sum();
        plots
    }
}

/// Index of the first sweep within `degrees` of antenna azimuth before the last one (the
/// scan's whole length when it is all within that: a sector scan, a stopped antenna, carry
/// nothing).
fn tail_start(scan: &[ScanSweep], degrees: f64) -> usize {
    let Some(last) = scan.last() else { return 0 };
    let mut k = scan.len();
    while k > 1 && (last.azimuth_deg - scan[k - 1].azimuth_deg).rem_euclid(360.0) <= degrees {
        k -= 1;
    }
    if k <= 1 { scan.len() } else { k }
}

/// Where the sweeps carried to the next scan begin: the last `CARRIED_DEG`, moved back to the
/// first sweep of every echo reaching into them (so none is cut in two), but never more than
/// twice `CARRIED_DEG` back (an echo wider than that is land, too big to be a plot anyway).
fn carry_start(scan: &[ScanSweep], components: &[Component]) -> usize {
    let floor = tail_start(scan, 2.0 * CARRIED_DEG);
    let mut start = tail_start(scan, CARRIED_DEG);
    loop {
        let first = components.iter().filter(|c| c.last >= start).map(|c| c.first).min().unwrap_or(start);
        let next = first.max(floor);
        if next >= start {
            return start;
        }
        start = next;
    }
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
}

/// One echo: its sweeps (first, last, as indices into the scan), its first sample's bearing
/// and time, and its moments.
struct Component {
    first: usize,
    last: usize,
    origin: (f64, f64),
    moments: Moments,
}

/// The 4-connected components of at least `min_samples` samples at or above the threshold.
fn components(scan: &[ScanSweep], config: &PlotConfig) -> Vec<Component> {
    let k_n = scan.len();
    let offsets: Vec<usize> =
        scan.iter().scan(0, |acc, s| Some(std::mem::replace(acc, *acc + s.video.len()))).collect();
    let total = offsets.last().map_or(0, |o| o + scan[k_n - 1].video.len());
    let mut labelled = vec![false; total];
    let above = |k: usize, n: usize| scan[k].video.get(n).is_some_and(|&v| v >= config.threshold);
    let mut out = Vec::new();
    let mut stack = Vec::new();
    for k0 in 0..k_n {
        for n0 in 0..scan[k0].video.len() {
            if !above(k0, n0) || labelled[offsets[k0] + n0] {
                continue;
            }
            labelled[offsets[k0] + n0] = true;
            stack.push((k0, n0));
            let origin = (scan[k0].bearing_deg, scan[k0].time_s);
            let mut c = Component {
                first: k0,
                last: k0,
                origin,
                moments: Moments {
                    off_min: f64::MAX,
                    off_max: f64::MIN,
                    r_min: f64::MAX,
                    r_max: f64::MIN,
                    ..Default::default()
                },
            };
            while let Some((k, n)) = stack.pop() {
                accumulate(&mut c.moments, &scan[k], k, n, origin, config.threshold);
                (c.first, c.last) = (c.first.min(k), c.last.max(k));
                let neighbours = [(k.wrapping_sub(1), n), (k + 1, n), (k, n.wrapping_sub(1)), (k, n + 1)];
                for (kk, nn) in neighbours {
                    if kk < k_n && above(kk, nn) && !labelled[offsets[kk] + nn] {
                        labelled[offsets[kk] + nn] = true;
                        stack.push((kk, nn));
                    }
                }
            }
            if c.moments.samples >= config.min_samples && out.len() < MAX_COMPONENTS {
                out.push(c);
            }
        }
    }
    out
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Scans of 720 sweeps (0.5° apart) of 100 cells of 10 m, heading 0, with an echo at
    /// `range_m` over the antenna azimuths `from_deg..to_deg` (clockwise, across the bow when
    /// to < from), scan by scan: the plots of each.
    fn scans(n: usize, range_m: f64, from_deg: f64, to_deg: f64) -> Vec<Vec<Plot>> {
        let config = PlotConfig {
            threshold: 40,
            despeckle: DespeckleConfig { enabled: false, ..Default::default() },
            ..Default::default()
        };
        let mut x = PlotExtractor::new(config);
        let mut out = Vec::new();
        for k in 0..n * 720 {
            let az = (k % 720) as f64 * 0.5;
            if k % 720 == 0 && k > 0 {
                out.push(x.end_scan());
            }
            let inside =
                if from_deg <= to_deg { (from_deg..=to_deg).contains(&az) } else { az >= from_deg || az <= to_deg };
            let cell = (range_m / 10.0) as usize;
            let amplitude = (0..100).map(|c| if inside && (cell..cell + 3).contains(&c) { 200 } else { 0 }).collect();
            let sweep = crate::Sweep {
                time_s: k as f64 * 0.01,
                azimuth_deg: az as f32,
                heading_deg: Some(0.0),
                range_m: 1000.0,
                selected_range_m: None,
                amplitude,
                iq: None,
                doppler: Vec::new(),
                source: Default::default(),
            };
            assert!(x.push(&sweep).is_none());
        }
        out.push(x.end_scan());
        out
    }

    #[test]
    fn an_echo_across_the_bow_is_one_plot_where_it_is() {
        // 356° to 4°: the first scan has only its start (and holds it back), then one whole
        // plot a scan, centred on the bow.
        let s = scans(4, 500.0, 356.0, 4.0);
        for plots in &s[1..] {
            assert_eq!(plots.len(), 1, "{plots:?}");
            assert!(wrap180(plots[0].bearing_deg).abs() < 0.3, "{plots:?}");
            assert!((plots[0].range_m - 515.0).abs() < 1.0, "{plots:?}");
        }
    }

    #[test]
    fn an_echo_across_the_carried_edge_is_not_cut() {
        // 340° to 350° reaches the last 15° before the bow: it waits whole for the next scan,
        // so 4 scans give 3 plots (the last is still waiting when the input ends), each whole.
        let s = scans(4, 300.0, 340.0, 350.0);
        let all: Vec<&Plot> = s.iter().flatten().collect();
        assert_eq!(all.len(), 3, "{all:?}");
        assert!(s[0].is_empty() && all.iter().all(|p| p.samples == 63), "{s:?}");
        assert!(all.iter().all(|p| (p.bearing_deg - 345.0).abs() < 0.3), "{all:?}");
        // Elsewhere, one plot in the scan it is in.
        let s = scans(3, 300.0, 90.0, 95.0);
        assert!(s.iter().all(|p| p.len() == 1 && (p[0].bearing_deg - 92.5).abs() < 0.3), "{s:?}");
    }

    #[test]
    fn land_is_not_a_plot() {
        // 60° wide at 900 m (880 m across beyond the beam's spread, 30 m deep): a coast.
        let mut s = scans(2, 900.0, 100.0, 160.0);
        assert!(s.iter_mut().all(|p| p.is_empty()), "{s:?}");
    }
}
