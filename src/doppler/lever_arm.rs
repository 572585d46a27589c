//! Choosing the antenna's lever arm from the data (seed 000, fourth embodiment, claims 3–4):
//! of candidate offsets around the nominal one, the one under which the steady targets'
//! compensated velocities change least from scan to scan — the sum over targets of the
//! spread (max − min) of each one's ground radial velocity over the scans.
//!
//! Because the antenna's velocity is linear in the lever arm, each row carries d v/dA and a
//! candidate is scored without reprocessing any sweep.

use super::processor::TargetRow;
use glam::DVec3;
use std::collections::BTreeMap;

/// The candidates: the nominal offset ± `reach_m` on each axis in steps of `step_m`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidates {
    /// How far from the nominal offset to search on each body axis (x, y, z), metres.
    pub reach_m: [f64; 3],
    /// The grid step, metres.
    pub step_m: f64,
}

impl Default for Candidates {
    /// The height only, ±8 m in 0.1 m steps. Over tens of scans the fore-aft and athwartships
    /// offsets hardly change the spread (on the rolling scene, moving the antenna 2 m forward
    /// changed it by under 2 %, less than the targets' own scan-to-scan noise), so searching
    /// them would fit noise; widen `reach_m` where roll and pitch are large and scans many.
    fn default() -> Self {
        Candidates { reach_m: [0.0, 0.0, 8.0], step_m: 0.1 }
    }
}

/// The result of a calibration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// The lever arm chosen (body axes, metres).
    pub lever_arm: DVec3,
    /// Summed spread (m/s) with the nominal lever arm and with the chosen one.
    pub spread_nominal: f64,
    /// The summed spread with the chosen lever arm, m/s.
    pub spread_chosen: f64,
    /// Targets that took part (valid and compensated in at least `min_scans` scans).
    pub targets: usize,
}

/// Sum over steady targets of (max − min) of the ground radial velocity with the antenna at
/// `a` (over ground, a buoy's is zero and a steady ship's barely changes from scan to scan,
/// while the relative velocity drifts as own ship moves).
fn spread(targets: &BTreeMap<u32, Vec<&TargetRow>>, a: DVec3) -> f64 {
    targets
        .values()
        .map(|rows| {
            let v = rows.iter().map(|r| r.v_raw_mps + DVec3::from_array(r.antenna_gradient).dot(a) + r.ownship_mps);
            let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
            hi - lo
        })
        .sum()
}

/// Picks the lever arm among the candidates around `nominal`; None without steady targets.
pub fn calibrate(rows: &[TargetRow], nominal: DVec3, min_scans: usize, candidates: &Candidates) -> Option<Calibration> {
    let mut targets: BTreeMap<u32, Vec<&TargetRow>> = BTreeMap::new();
    for r in rows.iter().filter(|r| r.valid && r.compensation.applies()) {
        targets.entry(r.id).or_default().push(r);
    }
    targets.retain(|_, v| v.len() >= min_scans);
    if targets.is_empty() {
        return None;
    }
    let steps = |reach: f64| (reach / candidates.step_m).round() as i32;
    let (nx, ny, nz) = (steps(candidates.reach_m[0]), steps(candidates.reach_m[1]), steps(candidates.reach_m[2]));
    // Every candidate of the grid (~270 000 by default, each a few hundred multiply-adds).
    let mut best = (f64::INFINITY, nominal);
    for i in -nx..=nx {
        for j in -ny..=ny {
            for k in -nz..=nz {
                let a = nominal + DVec3::new(i as f64, j as f64, k as f64) * candidates.step_m;
                let s = spread(&targets, a);
                if s < best.0 {
                    best = (s, a);
                }
            }
        }
    }
    Some(Calibration {
        lever_arm: best.1,
        spread_nominal: spread(&targets, nominal),
        spread_chosen: best.0,
        targets: targets.len(),
    })
}
