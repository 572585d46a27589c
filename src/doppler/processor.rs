//! Per-target Doppler, scan by scan: sweeps with I/Q in, one row per target per scan out.
//!
//! For each completed rotation: despeckle the video along range, extract targets
//! (`targets::extract`), associate them with last scan's (`targets::associate`),
//! autocorrelate each target's dwell on the GPU or the CPU reference (`pulse_pair`), and
//! turn that into velocities:
//!
//! * `v_raw` — the pulse-pair estimate, relative to the moving antenna;
//! * `v_antenna` — the antenna's own velocity about the centre of gravity towards the target,
//!   the mean over the dwell's sweeps of vx·cos α + vy·sin α, the velocity taken from the
//!   attitude interpolated to each sweep (roll and pitch, plus the yaw term ψ̇·(−ry, rx) when
//!   the heading turns);
//! * `v_comp = v_raw + v_antenna` while compensation is applied (receding-positive: an
//!   antenna moving towards the target shortens the range, making `v_raw` too low), else
//!   `v_raw`;
//! * `v_ground = v_comp + Vo·cos(αT − (θc − θh))`: own ship's velocity Vo over ground, on
//!   course θc with heading θh, seen along the target's azimuth αT from the bow. (The seed
//!   writes Voc = Vr − Vo·cos(αT − (θc − θh)) with approach positive; negating both
//!   velocities gives this form.)

use super::targets::{Detection, Track, associate, extract};
use super::validity::{Compensation, CompensationState, ValidityConfig, assess};
use super::{PulsePairConfig, VelocityEstimate, estimate};
use crate::config::DespeckleConfig;
use crate::cpu::despeckle::along_range;
use crate::cpu::pulse_pair::pulse_pair;
use crate::gpu::GpuContext;
use crate::gpu::pulse_pair::PulsePairGpu;
use crate::layout::{Autocorrelation, Dwell, PulsePairParams};
use crate::motion::{Attitude, AttitudeSeries, along_azimuth, antenna_position, antenna_velocity};
use crate::sweep::Sweep;
use glam::DVec3;
use std::collections::HashMap;

/// Everything the processor needs to know about the radar and the ship.
#[derive(Clone, Debug)]
pub struct DopplerConfig {
    /// Carrier frequency f0, Hz.
    pub frequency_hz: f64,
    /// Sweeps per second (1/T).
    pub prf_hz: f64,
    /// The estimator's lag and quality thresholds.
    pub pulse_pair: PulsePairConfig,
    /// Video level at which a sample belongs to a target.
    pub threshold: u8,
    /// Smallest target, in samples above threshold.
    pub min_samples: usize,
    /// How far a target may move between scans and keep its id, metres.
    pub gate_m: f64,
    /// Antenna offset from the centre of gravity, body axes.
    pub lever_arm: DVec3,
    /// When compensation is applied, suspended or cancelled.
    pub validity: ValidityConfig,
    /// Solitary-data removal applied to the video before extraction (along range).
    pub despeckle: DespeckleConfig,
    /// Two-way beamwidth: an operator-given target's dwell is the sweeps within half of it.
    pub beamwidth_deg: f64,
}

impl DopplerConfig {
    /// Settings for a radar (frequency Hz, PRF Hz, two-way beamwidth degrees), with the lag,
    /// video threshold and lever arm given and the rest at their defaults.
    pub fn new(radar: (f64, f64, f64), lag: u32, threshold: u8, lever_arm: DVec3) -> Self {
        DopplerConfig {
            frequency_hz: radar.0,
            prf_hz: radar.1,
            pulse_pair: PulsePairConfig { lag, ..Default::default() },
            threshold,
            min_samples: 6,
            gate_m: 150.0,
            lever_arm,
            validity: ValidityConfig::default(),
            despeckle: DespeckleConfig::default(),
            beamwidth_deg: radar.2,
        }
    }

    /// The video threshold for receiver noise of mean amplitude `noise`: well clear of it
    /// (Rayleigh: 4× the mean is passed by one sample in ~10⁵), so `min_samples` such samples
    /// joined are not taken for a target.
    pub fn threshold_for_noise(noise: f64) -> u8 {
        (4.0 * noise).clamp(8.0, 200.0) as u8
    }
}

/// One output row: a target in a scan.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetRow {
    /// The scan (rotation) the row is of, from 0.
    pub scan: u32,
    /// The target's id, kept from scan to scan while it is associated.
    pub id: u32,
    /// Time of the dwell's centre sweep, seconds.
    pub time_s: f64,
    /// Range of the target, metres.
    pub range_m: f64,
    /// True bearing, degrees.
    pub bearing_deg: f64,
    /// Antenna azimuth from the bow, degrees.
    pub azimuth_deg: f64,
    /// Pulse-pair estimate relative to the moving antenna, m/s, + receding.
    pub v_raw_mps: f64,
    /// The antenna's own velocity towards the target, m/s.
    pub v_antenna_mps: f64,
    /// Compensated: relative to own ship's centre of gravity, m/s, + receding.
    pub v_comp_mps: f64,
    /// Over ground: own ship's motion added, m/s, + receding.
    pub v_ground_mps: f64,
    /// d v_antenna / dA, so the row can be recomputed for another lever arm.
    pub antenna_gradient: [f64; 3],
    /// Own ship's velocity along the line of sight, Vo·cos(αT − (θc − θh)).
    pub ownship_mps: f64,
    /// The estimate's quality index |R(Δm)|/R(0).
    pub sqi: f64,
    /// Sweeps in the dwell (M).
    pub sweeps: u32,
    /// Whether the estimate passed its checks (else `reason` says why).
    pub valid: bool,
    /// Whether the antenna-motion compensation applies.
    pub compensation: Compensation,
    /// Why the estimate is invalid or compensation not applied, if so.
    pub reason: Option<String>,
}

impl TargetRow {
    /// The row as it would be with the antenna at `lever_arm`.
    pub fn with_lever_arm(&self, lever_arm: DVec3) -> TargetRow {
        let v_antenna = DVec3::from_array(self.antenna_gradient).dot(lever_arm);
        let v_comp = if self.compensation.applies() { self.v_raw_mps + v_antenna } else { self.v_raw_mps };
        TargetRow {
            v_antenna_mps: v_antenna,
            v_comp_mps: v_comp,
            v_ground_mps: v_comp + self.ownship_mps,
            ..self.clone()
        }
    }
}

/// Field names of a row, in order (an interface: keep them).
pub const FIELDS: [&str; 13] = [
    "scan",
    "id",
    "time_s",
    "range_m",
    "bearing_deg",
    "azimuth_deg",
    "v_raw_mps",
    "v_antenna_mps",
    "v_comp_mps",
    "v_ground_mps",
    "sqi",
    "valid",
    "compensation",
];

struct ScanSweep {
    time_s: f64,
    azimuth_deg: f64,
    heading_deg: f64,
    range_m: f64,
    video: Vec<u8>,
    iq: Vec<[f32; 2]>,
}

/// Per-target Doppler over scans: sweeps with I/Q and attitude in, rows out (module docs).
pub struct DopplerProcessor {
    config: DopplerConfig,
    /// The device, and the pulse-pair pass built on it for the longest scan so far.
    gpu: Option<(GpuContext, Option<PulsePairGpu>)>,
    samples: usize,
    scan: Vec<ScanSweep>,
    /// Completed rotations waiting for attitude readings to cover their last sweep.
    pending: std::collections::VecDeque<Vec<ScanSweep>>,
    scan_index: u32,
    /// Time of the last sweep of the latest scan processed.
    processed_until_s: Option<f64>,
    tracks: Vec<Track>,
    next_id: u32,
    attitude: AttitudeSeries,
    state: CompensationState,
    /// Last scan's (v_raw, v_antenna) by target id, for the many-target check.
    last: HashMap<u32, (f64, f64)>,
    ownship: (f64, f64),
    /// Sweeps refused: no I/Q, wrong sample count, no heading.
    pub refused: u64,
    /// Targets the operator placed: (id, range m, true bearing deg).
    operator: Vec<(u32, f64, f64)>,
}

/// Ids of operator-given targets start here, clear of extracted ones.
pub const OPERATOR_IDS: u32 = 1_000_000;

/// Completed scans held back for their attitude before they are processed regardless.
const MAX_WAITING: usize = 4;

/// Longest dwell, in sweeps: the head of the scan is repeated this far past its end, so a
/// target across the scan's start reads its sweeps in order.
const MAX_DWELL: usize = 64;

impl DopplerProcessor {
    /// A processor for sweeps of `samples` samples; on the GPU when `ctx` is given (its I/Q
    /// ring is sized by the first scan and grows with a longer one).
    pub fn new(config: DopplerConfig, samples: usize, ctx: Option<&GpuContext>) -> Self {
        DopplerProcessor {
            config,
            gpu: ctx.map(|c| (c.clone(), None)),
            samples,
            scan: Vec::new(),
            pending: Default::default(),
            scan_index: 0,
            processed_until_s: None,
            tracks: Vec::new(),
            next_id: 0,
            attitude: AttitudeSeries::new(),
            state: CompensationState::default(),
            last: HashMap::new(),
            ownship: (0.0, 0.0),
            refused: 0,
            operator: Vec::new(),
        }
    }

    /// A target the operator points at (range, true bearing): measured every scan at that
    /// place, whether or not it is extracted from the video. Returns its id.
    pub fn add_operator_target(&mut self, range_m: f64, bearing_deg: f64) -> u32 {
        let id = OPERATOR_IDS + self.operator.len() as u32;
        self.operator.push((id, range_m, bearing_deg.rem_euclid(360.0)));
        id
    }

    /// The settings it runs with.
    pub fn config(&self) -> &DopplerConfig {
        &self.config
    }

    /// An inclination reading; bad ones are counted in `attitude()` and refused.
    pub fn push_attitude(&mut self, a: Attitude) {
        let _ = self.attitude.push(a);
    }

    /// The attitude readings it has accepted (and the counts of those refused).
    pub fn attitude(&self) -> &AttitudeSeries {
        &self.attitude
    }

    /// Own ship's speed over ground (m/s) and course (degrees true).
    pub fn set_ownship(&mut self, speed_mps: f64, course_deg: f64) {
        self.ownship = (speed_mps, course_deg);
    }

    /// Time of the last sweep of the latest scan whose rows have come out: a consumer waiting
    /// for a scan's rows (the tracker) knows it has them all once this reaches the scan's end.
    pub fn processed_until_s(&self) -> Option<f64> {
        self.processed_until_s
    }

    /// Sweeps in the scan in progress.
    pub fn scan_sweeps(&self) -> usize {
        self.scan.len()
    }

    /// Bytes the scan in progress holds: each sweep's I/Q (8 bytes a sample) and video.
    pub fn scan_bytes(&self) -> usize {
        self.scan.len() * self.samples * 9
    }

    /// Ends the scan in progress: the engine's rotation tracker calls this as the antenna
    /// passes the bow, before the sweep that passed it.
    pub fn end_scan(&mut self) {
        if !self.scan.is_empty() {
            self.pending.push_back(std::mem::take(&mut self.scan));
        }
    }

    /// Feeds one sweep of the scan in progress. A completed scan's rows come out once the
    /// attitude readings reach far enough past its last sweep to interpolate there (the
    /// sensor is slower than the sweeps), or at the latest when four more scans are complete.
    pub fn push(&mut self, sweep: &Sweep) -> Result<Option<Vec<TargetRow>>, String> {
        let Some(iq) = sweep.iq.as_ref().filter(|iq| iq.len() == self.samples && sweep.amplitude.len() == self.samples)
        else {
            self.refused += 1;
            return Ok(None);
        };
        let prt = 1.0 / self.config.prf_hz;
        let covered = |p: &Vec<ScanSweep>, a: &AttitudeSeries| {
            let end = p.last().map_or(0.0, |s| s.time_s) + prt + a.support_s();
            a.samples().last().is_some_and(|l| l.t_s >= end)
        };
        // Oldest first; a scan waits for its attitude at most until four more are complete.
        let mut rows: Option<Vec<TargetRow>> = None;
        while self.pending.front().is_some_and(|p| covered(p, &self.attitude)) || self.pending.len() > MAX_WAITING {
            let Some(waiting) = self.pending.pop_front() else { break };
            let scan_rows = self.process_scan(waiting)?;
            rows.get_or_insert_with(Vec::new).extend(scan_rows);
        }
        self.scan.push(ScanSweep {
            time_s: sweep.time_s,
            azimuth_deg: sweep.azimuth_deg as f64,
            heading_deg: sweep.heading_deg.unwrap_or(0.0) as f64,
            range_m: sweep.range_m as f64,
            video: along_range(&sweep.amplitude, &self.config.despeckle),
            iq: iq.clone(),
        });
        Ok(rows)
    }

    /// Processes the rotations still waiting for attitude (at the end of a stream); the
    /// incomplete rotation in progress is dropped.
    pub fn finish(&mut self) -> Result<Vec<TargetRow>, String> {
        let mut rows = Vec::new();
        while let Some(waiting) = self.pending.pop_front() {
            rows.extend(self.process_scan(waiting)?);
        }
        Ok(rows)
    }

    fn process_scan(&mut self, scan: Vec<ScanSweep>) -> Result<Vec<TargetRow>, String> {
        let k_n = scan.len();
        let video: Vec<&[u8]> = scan.iter().map(|s| s.video.as_slice()).collect();
        let mut detections = extract(&video, self.config.threshold, self.config.min_samples);
        detections.truncate(4096 - self.operator.len().min(4096));
        let extracted = detections.len();
        // Operator targets: the cell at their range, the sweeps within half a beamwidth.
        for &(_, range_m, bearing_deg) in &self.operator {
            let off =
                |s: &ScanSweep| ((s.azimuth_deg + s.heading_deg - bearing_deg + 540.0).rem_euclid(360.0) - 180.0).abs();
            let Some(centre) = (0..k_n).min_by(|&a, &b| off(&scan[a]).total_cmp(&off(&scan[b]))) else { continue };
            let cell = (range_m / (scan[centre].range_m / self.samples as f64)) as usize;
            if cell >= self.samples {
                continue;
            }
            let half = self.config.beamwidth_deg / 2.0;
            let mut back = 0;
            while back + 1 < k_n && off(&scan[(centre + k_n - back - 1) % k_n]) <= half {
                back += 1;
            }
            let mut ahead = 0;
            while back + ahead + 1 < k_n && off(&scan[(centre + ahead + 1) % k_n]) <= half {
                ahead += 1;
            }
            detections.push(Detection {
                cell,
                first_sweep: (centre + k_n - back) % k_n,
                sweeps: back + ahead + 1,
                centre_sweep: centre,
                peak: scan[centre].video[cell],
            });
        }
        let lag = self.config.pulse_pair.lag;
        let dwells: Vec<Dwell> = detections
            .iter()
            .map(|d| Dwell {
                slot: d.first_sweep as u32,
                cell: d.cell as u32,
                count: d.sweeps.min(MAX_DWELL) as u32,
                lag,
            })
            .collect();
        // The scan as an I/Q ring, its head repeated after its end.
        let slots = k_n + MAX_DWELL.min(k_n);
        let mut ring: Vec<[f32; 2]> = Vec::with_capacity(slots * self.samples);
        for k in 0..slots {
            ring.extend_from_slice(&scan[k % k_n].iq);
        }
        let samples = self.samples as u32;
        let autocorrelations = match &mut self.gpu {
            Some((ctx, built)) => {
                if built.as_ref().is_none_or(|g| g.slots() < slots as u32) {
                    *built = Some(PulsePairGpu::new(ctx, samples, slots as u32, 4096).map_err(|e| e.to_string())?);
                }
                let Some(gpu) = built.as_mut() else { return Err("pulse pair: no GPU pass".into()) };
                gpu.write_sweeps(0, &ring);
                gpu.run(&dwells).map_err(|e| e.to_string())?
            }
            None => {
                let pp = PulsePairParams {
                    samples: self.samples as u32,
                    slots: slots as u32,
                    dwells: dwells.len() as u32,
                    _pad: 0,
                };
                let mut out = vec![Autocorrelation { r0: 0.0, r_re: 0.0, r_im: 0.0, products: 0 }; dwells.len()];
                pulse_pair(&pp, &dwells, &ring, &mut out);
                out
            }
        };
        let prt = 1.0 / self.config.prf_hz;
        let positions: Vec<(f64, f64)> = detections[..extracted]
            .iter()
            .map(|d| {
                let s = &scan[d.centre_sweep];
                let range = (d.cell as f64 + 0.5) * s.range_m / self.samples as f64;
                (range, (s.azimuth_deg + s.heading_deg).rem_euclid(360.0))
            })
            .collect();
        let mut tracks = associate(&self.tracks, &positions, self.config.gate_m, &mut self.next_id);
        self.tracks = tracks.clone();
        tracks.extend(self.operator.iter().map(|&(id, range_m, bearing_deg)| Track { id, range_m, bearing_deg }));

        // Velocities, and the antenna's share over each dwell.
        let mut rows = Vec::with_capacity(detections.len());
        let verdict = assess(&self.attitude, scan[k_n - 1].time_s, &self.config.validity);
        let mut spreads = (0.0, 0.0, 0usize);
        let mut now = HashMap::new();
        for ((d, ac), track) in detections.iter().zip(&autocorrelations).zip(&tracks) {
            let e: VelocityEstimate = estimate(ac, self.config.frequency_hz, prt, &self.config.pulse_pair);
            let gradient = self.antenna_gradient(&scan, d.first_sweep, d.sweeps.min(MAX_DWELL), prt);
            let v_antenna = gradient.map(|g| g.dot(self.config.lever_arm));
            let centre = &scan[d.centre_sweep];
            if e.valid() {
                if let (Some(v_ant), Some(&(raw0, ant0))) = (v_antenna, self.last.get(&track.id)) {
                    spreads.0 += (e.v_mps - raw0).abs();
                    spreads.1 += (e.v_mps + v_ant - (raw0 + ant0)).abs();
                    spreads.2 += 1;
                }
                if let Some(v_ant) = v_antenna {
                    now.insert(track.id, (e.v_mps, v_ant));
                }
            }
            rows.push((
                e,
                v_antenna,
                gradient,
                track,
                centre.time_s,
                centre.azimuth_deg,
                centre.heading_deg,
                d.sweeps.min(MAX_DWELL),
            ));
        }
        // A dwell the attitude does not reach is that row's problem (suspended below), not the scan's.
        let valid_attitude = verdict.is_ok();
        let state = self.state.update(valid_attitude, spreads.0, spreads.1, spreads.2, &self.config.validity);
        self.last = now;
        let (vo, course) = self.ownship;
        let out = rows
            .into_iter()
            .map(|(e, v_antenna, gradient, track, time_s, azimuth_deg, heading_deg, sweeps)| {
                // A dwell the attitude does not cover cannot be compensated whatever the scan.
                let state = if v_antenna.is_none() && state.applies() { Compensation::Suspended } else { state };
                let v_ant = v_antenna.unwrap_or(0.0);
                let v_comp = if state.applies() { e.v_mps + v_ant } else { e.v_mps };
                let ownship = vo * (azimuth_deg - (course - heading_deg)).to_radians().cos();
                let v_ground = v_comp + ownship;
                let reason = e.invalid.map(str::to_string).or_else(|| match (&verdict, state) {
                    (Err(why), _) => Some(why.clone()),
                    (Ok(()), Compensation::Improper) => Some("compensation increased scan-to-scan change".into()),
                    (Ok(()), Compensation::Suspended) => Some("attitude does not cover the dwell".into()),
                    _ => None,
                });
                TargetRow {
                    scan: self.scan_index,
                    id: track.id,
                    time_s,
                    range_m: track.range_m,
                    bearing_deg: track.bearing_deg,
                    azimuth_deg,
                    v_raw_mps: e.v_mps,
                    v_antenna_mps: v_ant,
                    v_comp_mps: v_comp,
                    v_ground_mps: v_ground,
                    antenna_gradient: gradient.unwrap_or(DVec3::ZERO).to_array(),
                    ownship_mps: ownship,
                    sqi: e.sqi,
                    sweeps: sweeps as u32,
                    valid: e.valid(),
                    compensation: state,
                    reason,
                }
            })
            .collect();
        self.scan_index += 1;
        self.processed_until_s = Some(scan[k_n - 1].time_s);
        Ok(out)
    }

    /// d v_antenna / dA for the dwell: the antenna's velocity towards the target is linear in
    /// the lever arm A (R = Θ·Φ·A, and the yaw term is linear in R), so three unit lever arms
    /// give it exactly. None where the attitude does not cover the dwell.
    fn antenna_gradient(&self, scan: &[ScanSweep], first: usize, count: usize, prt: f64) -> Option<DVec3> {
        Some(DVec3::new(
            self.antenna_share(scan, first, count, prt, DVec3::X)?,
            self.antenna_share(scan, first, count, prt, DVec3::Y)?,
            self.antenna_share(scan, first, count, prt, DVec3::Z)?,
        ))
    }

    /// Mean over the dwell's sweeps of the velocity towards the target of an antenna at
    /// `lever_arm`; None where the attitude does not cover the dwell.
    fn antenna_share(&self, scan: &[ScanSweep], first: usize, count: usize, prt: f64, lever_arm: DVec3) -> Option<f64> {
        let k_n = scan.len();
        let mut sum = 0.0;
        for m in 0..count {
            let k = (first + m) % k_n;
            let s = &scan[k];
            let mut v = antenna_velocity(&self.attitude, lever_arm, s.time_s, prt)?;
            // Yaw: a turning heading swings an antenna that is off the centre of gravity.
            let (prev, next) = (&scan[(k + k_n - 1) % k_n], &scan[(k + 1) % k_n]);
            let dt = next.time_s - prev.time_s;
            if dt > 0.0 {
                let turn = ((next.heading_deg - prev.heading_deg + 540.0).rem_euclid(360.0) - 180.0).to_radians() / dt;
                let r = antenna_position(&self.attitude.at(s.time_s)?, lever_arm);
                v += DVec3::new(-turn * r.y, turn * r.x, 0.0);
            }
            sum += along_azimuth(v, s.azimuth_deg);
        }
        Some(sum / count.max(1) as f64)
    }
}
