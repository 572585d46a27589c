//! The planner: turns a stream of sweeps into the work of one batch, the same for both backends.
//!
//! For every accepted sweep it picks a ring slot, a despeckle job, and the sectors of the
//! angle-sorted pixel table that the sweep rewrites (seed 002: the interpolated sweeps between
//! the previous real sweep at β and this one at α):
//!
//! * forward by at most `max_gap_deg`: one sector (β, α] with N = ⌈(α−β)/δ⌉ divisions;
//! * forward by more (a heading jump, lost spokes): (β, α−δ] becomes no-data, never stale,
//!   and the sweep itself is drawn one δ wide;
//! * backwards (the heading swung back faster than the antenna turns): only the sweep's own
//!   δ-wide sector is drawn, so nothing is smeared across the swing and nothing is left behind —
//!   the antenna is about to rewrite that arc anyway;
//! * the very first sweep: its own δ-wide sector.
//!
//! A sweep's time is judged against a clock that one damaged timestamp cannot move
//! (`Planner::clock`). Sectors of one dispatch group never overlap, so their pixels can be written in parallel in
//! any order; a sector that overlaps one already in the group starts the next group, which the
//! backends run after it: a later sweep always wins. Bad sweeps are counted and skipped here,
//! before any backend sees them.

use crate::config::{MAX_RANGE_M, Orientation, PpiConfig};
use crate::layout::{Chunk, DespeckleJob, Group, NO_SLOT, SECTOR_INTERPOLATE, SECTOR_NO_DATA, Sector, WORKGROUP};
use crate::raster::{PixelTable, RasterGeometry, deg_to_fixed};
use crate::sweep::Sweep;

/// What happened to the sweeps pushed so far. Nothing is dropped without being counted here.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SweepCounters {
    /// Sweeps handed to the pipeline.
    pub received: u64,
    /// Sweeps accepted and drawn (or waiting for their successor in along-azimuth mode).
    pub accepted: u64,
    /// Skipped: no samples, or more than the display's ring holds.
    pub wrong_samples: u64,
    /// Skipped: NaN or infinite time, azimuth or range, or a range ≤ 0 or beyond `MAX_RANGE_M`.
    pub bad_values: u64,
    /// Skipped: north-up without any heading seen yet.
    pub no_heading: u64,
    /// Skipped: time earlier than the clock (the last believed sweep's time).
    pub time_backwards: u64,
    /// Drawn while their time was off the clock: more than 10 s ahead of it, before a later
    /// sweep agreed (one damaged timestamp; or the first sweeps of a real jump). A time less
    /// than 10 s ahead is believed at once.
    pub time_outliers: u64,
    /// Accepted sweeps whose display azimuth went backwards (drawn without interpolation).
    pub backward_swings: u64,
    /// Gaps wider than the maximum that were drawn as no-data.
    pub gaps_no_data: u64,
}

impl SweepCounters {
    /// Sweeps skipped for any reason.
    pub fn skipped(&self) -> u64 {
        self.wrong_samples + self.bad_values + self.no_heading + self.time_backwards
    }

    /// One line for the end of a run.
    pub fn summary(&self) -> String {
        format!(
            "{} sweeps: {} drawn, {} skipped (wrong sample count {}, bad values {}, no heading {}, time backwards {}); {} with a time off the clock drawn; {} backward swings, {} gaps drawn as no-data",
            self.received,
            self.accepted,
            self.skipped(),
            self.wrong_samples,
            self.bad_values,
            self.no_heading,
            self.time_backwards,
            self.time_outliers,
            self.backward_swings,
            self.gaps_no_data
        )
    }
}

/// Raw sweeps for consecutive ring slots from `slot` on: samples packed four to a u32, low
/// byte first, `sweep_words` words a sweep. Slots run round the ring in order, so a batch has
/// one run, or two where it wraps: one copy each.
#[derive(Clone, Debug, PartialEq)]
pub struct Upload {
    pub slot: u32,
    pub words: Vec<u32>,
}

/// The work of one batch, in execution order: uploads, despeckle jobs, then the groups, each
/// a list of chunks (one workgroup each) over its sectors.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchPlan {
    pub uploads: Vec<Upload>,
    pub jobs: Vec<DespeckleJob>,
    pub sectors: Vec<Sector>,
    pub chunks: Vec<Chunk>,
    pub groups: Vec<Group>,
}

impl BatchPlan {
    pub fn is_empty(&self) -> bool {
        self.uploads.is_empty() && self.jobs.is_empty() && self.sectors.is_empty()
    }

    fn push_sector(&mut self, sector: Sector) {
        // Sectors of the current group: those its chunks point at, from its first chunk's on.
        let overlaps = self.groups.last().is_some_and(|g| {
            let from = self.chunks[g.first_chunk as usize].sector as usize;
            self.sectors[from..]
                .iter()
                .any(|s| s.first < sector.first + sector.count && sector.first < s.first + s.count)
        });
        if overlaps || self.groups.is_empty() {
            self.groups.push(Group { first_chunk: self.chunks.len() as u32, chunk_count: 0, _pad0: 0, _pad1: 0 });
        }
        let index = self.sectors.len() as u32;
        self.sectors.push(sector);
        let group = self.groups.last_mut().expect("a group was just ensured");
        for start in (0..sector.count).step_by(WORKGROUP as usize) {
            self.chunks.push(Chunk { sector: index, start });
            group.chunk_count += 1;
        }
    }
}

/// An accepted sweep as the planner remembers it.
#[derive(Clone, Copy, Debug)]
struct Placed {
    slot: u32,
    /// Display azimuth, fixed point.
    display: u32,
    antenna_deg: f64,
    /// Heading used for the display azimuth (0 in head-up).
    heading_deg: f64,
    /// Ring radius (px) → sample index for this sweep's range.
    scale: f32,
    /// Slot of the sweep accepted before this one, for along-azimuth despeckle.
    prev_slot: u32,
}

/// Seconds a sweep may be ahead of the last one and still be believed at once: several
/// rotations of the slowest antenna, far more than spokes lost in a burst.
const TIME_JUMP_S: f64 = 10.0;

enum Clock {
    Believed,
    Ahead,
    Behind,
}

/// Stateful planner for one display.
pub struct Planner {
    config: PpiConfig,
    geometry: RasterGeometry,
    delta: u32,
    shift: u32,
    capacity: u32,
    next_slot: u32,
    /// The clock: the time of the last sweep believed.
    last_time: Option<f64>,
    /// A time off the clock, believed if the next sweep agrees with it.
    candidate_time: Option<f64>,
    last_heading: Option<f64>,
    /// Along-azimuth mode: the newest sweep, waiting for its successor.
    pending: Option<Placed>,
    /// The last real sweep drawn: β for the next sector.
    drawn: Option<Placed>,
    last_slot: u32,
    counters: SweepCounters,
}

impl Planner {
    pub fn new(config: &PpiConfig) -> Self {
        let geometry = RasterGeometry { size: config.size, display_range_m: config.display_range_m };
        Planner {
            config: config.clone(),
            geometry,
            delta: geometry.delta(),
            shift: geometry.delta_shift(),
            capacity: Self::ring_capacity(config),
            next_slot: 0,
            last_time: None,
            candidate_time: None,
            last_heading: None,
            pending: None,
            drawn: None,
            last_slot: NO_SLOT,
            counters: SweepCounters::default(),
        }
    }

    /// Ring slots needed: a whole batch plus the pending sweep and the last drawn one.
    pub fn ring_capacity(config: &PpiConfig) -> u32 {
        config.max_batch + 4
    }

    pub fn counters(&self) -> SweepCounters {
        self.counters
    }

    pub fn set_counters(&mut self, counters: SweepCounters) {
        self.counters = counters;
    }

    /// Chunks a batch may reach before it is closed: one rotation's worth of pixels.
    pub fn chunk_limit(table: &PixelTable) -> u32 {
        (table.len() as u32).div_ceil(WORKGROUP) + 1
    }

    /// Chunk buffer size: the limit plus what one sweep can add on top (a whole-circle
    /// no-data gap and its own sector, each split at the 0° seam).
    pub fn chunk_capacity(table: &PixelTable) -> u32 {
        2 * Self::chunk_limit(table) + 8
    }

    /// Plans a batch from the front of `sweeps` (at most `max_batch` of them, fewer when the
    /// batch reaches the chunk limit, as after a heading jump). Returns the plan and how many
    /// sweeps it consumed.
    pub fn plan(&mut self, table: &PixelTable, sweeps: &[Sweep]) -> (BatchPlan, usize) {
        let limit = Self::chunk_limit(table) as usize;
        let mut plan = BatchPlan::default();
        let mut consumed = 0;
        for sweep in sweeps.iter().take(self.config.max_batch as usize) {
            if plan.chunks.len() >= limit {
                break;
            }
            consumed += 1;
            self.counters.received += 1;
            let Some(placed) = self.accept(sweep) else {
                continue;
            };
            let width = self.config.samples.div_ceil(4) as usize;
            match plan.uploads.last_mut() {
                Some(run) if placed.slot > 0 => pack_slot(&mut run.words, &sweep.amplitude, width),
                _ => {
                    let mut words = Vec::with_capacity(self.config.max_batch as usize * width);
                    pack_slot(&mut words, &sweep.amplitude, width);
                    plan.uploads.push(Upload { slot: placed.slot, words });
                }
            }
            if self.config.despeckle.along_azimuth {
                if let Some(p) = self.pending.replace(placed) {
                    plan.jobs.push(DespeckleJob {
                        slot: p.slot,
                        prev_slot: p.prev_slot,
                        next_slot: placed.slot,
                        scale: p.scale,
                    });
                    self.draw(table, &mut plan, p);
                }
            } else {
                plan.jobs.push(DespeckleJob {
                    slot: placed.slot,
                    prev_slot: NO_SLOT,
                    next_slot: NO_SLOT,
                    scale: placed.scale,
                });
                self.draw(table, &mut plan, placed);
            }
        }
        (plan, consumed)
    }

    /// Draws the sweep still waiting for a successor (along-azimuth mode); empty otherwise.
    pub fn flush(&mut self, table: &PixelTable) -> BatchPlan {
        let mut plan = BatchPlan::default();
        if let Some(p) = self.pending.take() {
            plan.jobs.push(DespeckleJob { slot: p.slot, prev_slot: p.prev_slot, next_slot: NO_SLOT, scale: p.scale });
            self.draw(table, &mut plan, p);
        }
        plan
    }

    /// A plan that recolours every pixel (after a palette change): one sector over the table,
    /// for colorize only (which reads just the raster).
    pub fn whole_table(table: &PixelTable) -> BatchPlan {
        let mut plan = BatchPlan::default();
        if !table.is_empty() {
            plan.push_sector(Sector {
                first: 0,
                count: table.len() as u32,
                kind: SECTOR_NO_DATA,
                beta: 0,
                span: 0,
                shift: 0,
                divisions: 1,
                weight: 65536,
                slot_a: 0,
                slot_b: 0,
            });
        }
        plan
    }

    fn accept(&mut self, sweep: &Sweep) -> Option<Placed> {
        if sweep.amplitude.is_empty() || sweep.amplitude.len() > self.config.samples as usize {
            self.counters.wrong_samples += 1;
            return None;
        }
        if !sound(sweep) {
            self.counters.bad_values += 1;
            return None;
        }
        let believed = match self.clock(sweep.time_s) {
            Clock::Believed => true,
            Clock::Ahead => false,
            Clock::Behind => {
                self.counters.time_backwards += 1;
                return None;
            }
        };
        if let Some(h) = sweep.heading_deg.filter(|h| h.is_finite()) {
            self.last_heading = Some(h as f64);
        }
        let heading_deg = match self.config.orientation {
            Orientation::HeadUp => 0.0,
            Orientation::NorthUp => match self.last_heading {
                Some(h) => h,
                None => {
                    self.counters.no_heading += 1;
                    return None;
                }
            },
        };
        if believed {
            self.last_time = Some(sweep.time_s);
        } else {
            self.counters.time_outliers += 1;
        }
        self.counters.accepted += 1;
        let slot = self.next_slot;
        self.next_slot = (self.next_slot + 1) % self.capacity;
        let antenna_deg = sweep.azimuth_deg as f64;
        let placed = Placed {
            slot,
            display: deg_to_fixed(antenna_deg + heading_deg),
            antenna_deg,
            heading_deg,
            // Its own scale: sample n of its N at n·L/N of its own L (the ring pads the rest).
            scale: self.geometry.sample_scale(sweep.amplitude.len() as u32, sweep.range_m),
            prev_slot: self.last_slot,
        };
        self.last_slot = slot;
        Some(placed)
    }

    /// Judges a sweep's time against the clock. One damaged timestamp must not become the
    /// clock (every sweep after it would then be "backwards"), yet a real jump — a recording
    /// resumed, a clock reset — must be followed: a time off the clock (behind it, or more
    /// than `TIME_JUMP_S` ahead) is believed when a later sweep agrees with it.
    fn clock(&mut self, t: f64) -> Clock {
        let Some(clock) = self.last_time else { return Clock::Believed };
        // The sweeps of one datagram share its time: only a later one confirms a candidate.
        let confirms = self.candidate_time.is_some_and(|k| t > k && t - k <= TIME_JUMP_S);
        if (t >= clock && t - clock <= TIME_JUMP_S) || confirms {
            self.candidate_time = None;
            return Clock::Believed;
        }
        if self.candidate_time != Some(t) {
            self.candidate_time = Some(t);
        }
        if t < clock { Clock::Behind } else { Clock::Ahead }
    }

    fn draw(&mut self, table: &PixelTable, plan: &mut BatchPlan, a: Placed) {
        let (delta, shift) = (self.delta, self.shift);
        let own_sector = |plan: &mut BatchPlan| {
            let from = a.display.wrapping_sub(delta);
            for (first, end) in table.arc(from, a.display) {
                plan.push_sector(sector(first, end, SECTOR_INTERPOLATE, from, delta, shift, 1, &a, &a));
            }
        };
        match self.drawn {
            None => own_sector(plan),
            Some(b) => {
                let forward = wrap180(a.antenna_deg - b.antenna_deg) + wrap180(a.heading_deg - b.heading_deg);
                let span = a.display.wrapping_sub(b.display);
                if forward <= 0.0 || span == 0 {
                    if forward < 0.0 {
                        self.counters.backward_swings += 1;
                    }
                    own_sector(plan);
                } else if forward > self.config.max_gap_deg as f64 {
                    self.counters.gaps_no_data += 1;
                    let ranges = if forward >= 360.0 {
                        vec![(0, table.len() as u32)]
                    } else {
                        table.arc(b.display, a.display.wrapping_sub(delta))
                    };
                    for (first, end) in ranges {
                        plan.push_sector(sector(first, end, SECTOR_NO_DATA, b.display, span, shift, 1, &a, &b));
                    }
                    own_sector(plan);
                } else {
                    let divisions = span.div_ceil(delta);
                    for (first, end) in table.arc(b.display, a.display) {
                        plan.push_sector(sector(
                            first,
                            end,
                            SECTOR_INTERPOLATE,
                            b.display,
                            span,
                            shift,
                            divisions,
                            &a,
                            &b,
                        ));
                    }
                }
            }
        }
        self.drawn = Some(a);
    }
}

#[allow(clippy::too_many_arguments)]
fn sector(
    first: u32,
    end: u32,
    kind: u32,
    beta: u32,
    span: u32,
    shift: u32,
    divisions: u32,
    a: &Placed,
    b: &Placed,
) -> Sector {
    Sector {
        first,
        count: end - first,
        kind,
        beta,
        span,
        shift,
        divisions,
        weight: (65536 + divisions / 2) / divisions,
        slot_a: a.slot,
        slot_b: b.slot,
    }
}

/// True when a sweep's time, azimuth and range are usable: finite, and a range in
/// (0, `MAX_RANGE_M`] (the engine's display asks the same before it grows for a sweep).
pub(crate) fn sound(s: &Sweep) -> bool {
    s.time_s.is_finite() && s.azimuth_deg.is_finite() && s.range_m > 0.0 && s.range_m <= MAX_RANGE_M
}

/// Degrees wrapped into (−180, 180].
fn wrap180(d: f64) -> f64 {
    let w = d.rem_euclid(360.0);
    if w > 180.0 { w - 360.0 } else { w }
}

/// Packs u8 samples four to a word, low byte first (the ring layout `raw_sample` reads).
pub fn pack_samples(samples: &[u8]) -> Vec<u32> {
    let mut words = Vec::with_capacity(samples.len().div_ceil(4));
    pack_into(&mut words, samples);
    words
}

/// Packs a sweep into a ring slot of `width` words, zeros after its own samples.
fn pack_slot(words: &mut Vec<u32>, samples: &[u8], width: usize) {
    let end = words.len() + width;
    pack_into(words, samples);
    words.resize(end, 0);
}

fn pack_into(words: &mut Vec<u32>, samples: &[u8]) {
    words.extend(samples.chunks(4).map(|c| c.iter().enumerate().fold(0u32, |w, (i, &v)| w | (v as u32) << (8 * i))));
}
