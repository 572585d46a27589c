//! The one rotation tracker: it watches the antenna azimuth of one source's sweeps and says
//! when the antenna passes the bow (the azimuth falls back by more than half a turn), whether
//! that pass closed a whole rotation, how many sweeps a rotation holds and how fast it turns.
//!
//! The span before the first pass closes a rotation only when it covered a whole turn (a
//! stream that starts at the bow, as the simulator's does); a capture that starts part-way
//! round gives a partial first turn, which is not counted.
//!
//! A whole rotation is also *complete* when no azimuth step inside it is wider than a few
//! of the radar's usual steps: one that lost packets (a frame of 32 Navico spokes is 5.6°)
//! drew a smeared or empty wedge, and `render` draws complete rotations only.

use std::collections::VecDeque;

/// A pass of the bow, as the sweep that makes it arrives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BowPass {
    /// Time of the sweep that passed the bow.
    pub time_s: f64,
    /// Whether the turn it ends was whole (false for a stream's partial first turn).
    pub closed_rotation: bool,
    /// Whole rotations completed so far, this one included.
    pub rotations: u64,
    /// Seconds since the previous pass, once there was one.
    pub period_s: Option<f64>,
    /// Whether the rotation it ends was whole and lost no sweeps worth seeing: no azimuth
    /// step in it wider than `COMPLETE_STEPS` usual steps (at least `COMPLETE_MIN_DEG`).
    pub complete: bool,
    /// The widest azimuth step inside that turn, degrees.
    pub widest_step_deg: f64,
}

/// Usual azimuth steps a step may span and the rotation still count as complete: a lost
/// spoke or two is invisible after interpolation, a lost frame of spokes is not.
const COMPLETE_STEPS: f64 = 4.0;
/// The least step that makes a rotation incomplete, degrees (for radars of few spokes).
const COMPLETE_MIN_DEG: f64 = 1.0;

/// Azimuth steps remembered for the sweeps-per-rotation estimate.
const STEPS_KEPT: usize = 512;

/// Watches azimuths; see the module docs.
#[derive(Clone, Debug, Default)]
pub struct RotationTracker {
    last_azimuth: Option<f32>,
    /// Degrees turned since the stream began, up to the first pass.
    first_turn_deg: f64,
    largest_step_deg: f64,
    /// The widest step since the last pass (the step that made it included).
    turn_widest_deg: f64,
    passes: u64,
    rotations: u64,
    complete: u64,
    first_pass_s: Option<f64>,
    last_pass_s: Option<f64>,
    steps: VecDeque<f32>,
}

impl RotationTracker {
    /// A tracker that has seen no sweep yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// One sweep's antenna azimuth (degrees from the bow) at its time; the pass of the bow
    /// it makes, if it makes one.
    pub fn observe(&mut self, azimuth_deg: f32, time_s: f64) -> Option<BowPass> {
        // A sweep with no azimuth says nothing about the rotation (the display refuses it).
        if !azimuth_deg.is_finite() {
            return None;
        }
        let azimuth_deg = azimuth_deg.rem_euclid(360.0);
        let last = self.last_azimuth.replace(azimuth_deg);
        let last = last?;
        let step = (azimuth_deg - last).rem_euclid(360.0);
        if step > 1e-4 {
            if self.steps.len() == STEPS_KEPT {
                self.steps.pop_front();
            }
            self.steps.push_back(step);
        }
        if azimuth_deg + 180.0 >= last {
            if azimuth_deg > last {
                self.turn_widest_deg = self.turn_widest_deg.max(step as f64);
            }
            if self.passes == 0 && azimuth_deg > last {
                self.first_turn_deg += (azimuth_deg - last) as f64;
                self.largest_step_deg = self.largest_step_deg.max((azimuth_deg - last) as f64);
            }
            return None;
        }
        // The first turn is whole if what it covered, with the steps into and out of it,
        // makes 360°.
        let closed = self.passes > 0 || self.first_turn_deg + 2.0 * self.largest_step_deg.max(step as f64) >= 360.0;
        self.passes += 1;
        self.rotations += closed as u64;
        // A step across the bow belongs to both turns: sweeps lost there are missing from the
        // end of this one and the start of the next.
        let widest_step_deg = self.turn_widest_deg.max(step as f64);
        self.turn_widest_deg = step as f64;
        let complete = closed && widest_step_deg <= self.complete_step_deg();
        self.complete += complete as u64;
        let period_s = self.last_pass_s.map(|t| time_s - t);
        self.first_pass_s.get_or_insert(time_s);
        self.last_pass_s = Some(time_s);
        Some(BowPass {
            time_s,
            closed_rotation: closed,
            rotations: self.rotations,
            period_s,
            complete,
            widest_step_deg,
        })
    }

    /// The widest step a complete rotation may hold, degrees.
    fn complete_step_deg(&self) -> f64 {
        let usual = self.sweeps_per_rotation().map_or(0.0, |n| 360.0 / n as f64);
        (COMPLETE_STEPS * usual).max(COMPLETE_MIN_DEG)
    }

    /// Complete rotations so far (whole, and no sweeps lost worth seeing).
    pub fn complete_rotations(&self) -> u64 {
        self.complete
    }

    /// Whole rotations completed.
    pub fn rotations(&self) -> u64 {
        self.rotations
    }

    /// Sweeps the radar sends a rotation: a turn over the median azimuth step of recent
    /// sweeps (sweeps lost on the way do not change it). None before two sweeps.
    pub fn sweeps_per_rotation(&self) -> Option<usize> {
        let mut steps: Vec<f32> = self.steps.iter().copied().collect();
        steps.sort_by(f32::total_cmp);
        let step = *steps.get(steps.len() / 2)?;
        Some((360.0 / step).round() as usize)
    }

    /// Rotations per minute, from the times of the passes of the bow; None before two.
    pub fn rotations_per_minute(&self) -> Option<f64> {
        let (first, last) = (self.first_pass_s?, self.last_pass_s?);
        (self.passes >= 2 && last > first).then(|| 60.0 * (self.passes - 1) as f64 / (last - first))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(start_deg: f32, step_deg: f32, sweeps: usize) -> (RotationTracker, Vec<BowPass>) {
        let mut t = RotationTracker::new();
        let passes = (0..sweeps)
            .filter_map(|k| t.observe((start_deg + k as f32 * step_deg).rem_euclid(360.0), k as f64))
            .collect();
        (t, passes)
    }

    #[test]
    fn a_stream_from_the_bow_closes_a_rotation_at_its_first_pass() {
        let (t, passes) = run(0.0, 360.0 / 2048.0, 2 * 2048 + 1);
        assert_eq!(passes.len(), 2);
        assert!(passes[0].closed_rotation);
        assert_eq!(t.rotations(), 2);
        assert_eq!(t.sweeps_per_rotation(), Some(2048));
        assert_eq!(passes[1].period_s, Some(2048.0));
    }

    #[test]
    fn a_sweep_without_an_azimuth_makes_no_pass_of_the_bow() {
        let mut t = RotationTracker::new();
        let passes: Vec<_> = [10.0, 20.0, f32::NAN, 30.0, 370.0 + 5.0, 40.0]
            .iter()
            .enumerate()
            .filter_map(|(k, &a)| t.observe(a, k as f64))
            .collect();
        // 375° is 15°: one step back, not a turn; the NaN is passed over.
        assert!(passes.is_empty(), "{passes:?}");
    }

    #[test]
    fn a_rotation_that_lost_a_frame_of_spokes_is_whole_but_not_complete() {
        let step = 360.0 / 2048.0;
        let mut t = RotationTracker::new();
        let mut passes = Vec::new();
        for k in 0..5 * 2048 + 1 {
            // The second turn loses 32 spokes (5.6°) at 100°, the third two (0.35°) at 200°;
            // 32 spokes lost across the bow belong to the end of the fourth and the start
            // of the fifth.
            let lost = [2048 + 569..2048 + 601, 2 * 2048 + 1138..2 * 2048 + 1140, 4 * 2048 - 16..4 * 2048 + 16];
            if lost.iter().any(|r| r.contains(&k)) {
                continue;
            }
            passes.extend(t.observe((k as f32 * step).rem_euclid(360.0), k as f64));
        }
        let complete: Vec<bool> = passes.iter().map(|p| p.complete).collect();
        assert_eq!(complete, [true, false, true, false, false], "{passes:?}");
        assert!((passes[1].widest_step_deg - 33.0 * step as f64).abs() < 1e-3);
        assert_eq!((t.rotations(), t.complete_rotations()), (5, 2));
    }

    #[test]
    fn a_stream_from_part_way_round_does_not_count_its_first_turn() {
        let (t, passes) = run(53.0, 360.0 / 2048.0, 3 * 2048);
        assert!(!passes[0].closed_rotation);
        assert!(passes[1].closed_rotation);
        assert_eq!(t.rotations(), passes.len() as u64 - 1);
        // One pass a 2048 sweeps at one sweep a second: 60/2048 rpm.
        assert!((t.rotations_per_minute().unwrap() - 60.0 / 2048.0).abs() < 1e-9);
    }
}
