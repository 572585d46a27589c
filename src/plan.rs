//! The planner: turns a stream of sweeps into the work of one batch, the same for both backends
//! but for where the GPU's window of the despeckled ring cuts a group of sectors (`SlotRing`).
//!
//! For every accepted sweep it picks a ring slot, a despeckle job (in a `JobGroup` whose sweeps
//! lie in one window of the raw ring, as a GPU dispatch binds it), and the sectors (arcs of
//! pixel angles) that the sweep rewrites (seed 002: the interpolated sweeps between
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
//! (`Planner::clock`). Sectors of one dispatch group never overlap, so their pixels can be
//! written in parallel in any order; a sector that overlaps one already in the group starts the
//! next group, which the backends run after it: a later sweep always wins. Each group lists the
//! raster tiles its sectors cross (`PixelTable::tiles_meeting`), one workgroup a tile, and
//! keeps its sectors sorted clockwise, with a table from angle to sector (`lookup_table`)
//! through which a pixel finds its own. Bad sweeps are counted and skipped here, before any
//! backend sees them.

use crate::config::{MAX_RANGE_M, Orientation, PpiConfig};
use crate::cpu::despeckle::{ring_samples, rings_reached};
use crate::layout::{
    DISPATCH_TILES, DespeckleJob, GROUP_SECTORS, Group, LUT_BINS, LUT_STEP, NO_SLOT, SECTOR_BORROWED, Sector, TileWork,
    WINDOW_STEP, divisions_weight, raw_slot_words, raw_window_slots, rings_shift, window_pair,
};
use crate::raster::{PixelTable, RasterGeometry, deg_to_fixed};
use crate::sweep::Sweep;
use bytemuck::Zeroable;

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
/// one run, or two where it wraps, each one copy; and the copies of slots 0 and 1 after the
/// ring's last slot (`Planner::copy_first_slots`).
#[derive(Clone, Debug, PartialEq)]
pub struct Upload {
    pub slot: u32,
    pub words: Vec<u32>,
}

/// Consecutive despeckle jobs, `first_job .. + job_count`, whose sweeps and neighbours all lie
/// in the raw ring's window from slot `raw_base` (`layout::raw_window_slots` slots; after the
/// ring's last slot it holds copies of slots 0 and 1): one GPU dispatch binds that window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JobGroup {
    pub first_job: u32,
    pub job_count: u32,
    pub raw_base: u32,
}

/// The work of one batch, in execution order: uploads, despeckle jobs, then the groups, each
/// its sectors and the tiles (one workgroup each) they cross.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchPlan {
    pub uploads: Vec<Upload>,
    pub jobs: Vec<DespeckleJob>,
    /// The jobs in groups of one raw window each.
    pub job_groups: Vec<JobGroup>,
    pub sectors: Vec<Sector>,
    /// The tiles of each group in turn.
    pub tiles: Vec<TileWork>,
    /// Each group's sector lookup table (`Group::first_lut`), each starting at a multiple of
    /// `LUT_STEP`.
    pub luts: Vec<u32>,
    pub groups: Vec<Group>,
    /// The most samples a ring of any of the batch's sweeps takes (`ring_samples`): the GPU's
    /// despeckle unrolls its loop over a ring's samples to this count.
    pub ring_samples: u32,
}

/// The despeckled ring as groups read it: `capacity` slots and slot 0's copy after them, a
/// group's sectors all within a window of `window` consecutive slots from its first. A window
/// holding the whole ring and the copy (the CPU twin's) starts at slot 0 for every group.
#[derive(Clone, Copy)]
struct SlotRing {
    capacity: u32,
    window: u32,
}

/// Why a sector cannot join the open group.
#[derive(PartialEq)]
enum Cut {
    /// Its sweeps lie past the group's windows: the next group may borrow the open one's last
    /// sectors (`Marks`).
    Window,
    /// The ring wrapped, the group is full, or the sector overlaps one of the group's.
    Other,
}

/// A sector of the open group as the planner pushed it: the next group may borrow it.
#[derive(Clone, Copy)]
struct Owned {
    sector: Sector,
    /// Its sweeps' slots, counted on from b (`onward`).
    a: u32,
    b: u32,
    /// Its number among the batch's own sectors, in the order pushed.
    number: u32,
}

/// What the batch's groups have listed, so that a tile on the edge between two groups is
/// drawn once where it can be. A group cut by its windows borrows the last sectors of the group
/// before (those whose sweeps its windows also hold, up to a quarter of them). A tile both
/// groups' own sectors cross is then handed over to the new group when every sector of the
/// group before that crosses it is one it borrowed: the new group draws all of its pixels, and
/// the group before drops it. Otherwise both list it, the new group drawing its own sectors
/// only (`TileWork::own_only`). At 2048² that takes 7 % of a rotation's tiles and 3–5 % of
/// its CPU time on lavapipe (docs/BENCHMARKS.md).
///
/// `seen[t]` is the stamp of the last group to list tile t, at `at[t]` of the tile list, and
/// `lowest[t]` the number of the first own sector to cross it since the group before that one.
/// Each group takes a new stamp, so nothing is cleared between groups.
#[derive(Default)]
struct Marks {
    seen: Vec<u32>,
    at: Vec<usize>,
    lowest: Vec<u32>,
    stamp: u32,
    /// The group before's stamp (0: none in this batch).
    before: u32,
    /// Whether the batch has opened a group.
    opened: bool,
    /// The number of the open group's first borrowed sector (`u32::MAX`: it borrowed none).
    borrowed_from: u32,
    /// The open group's own sectors.
    own: Vec<Owned>,
    /// Own sectors numbered so far in the batch.
    numbered: u32,
}

impl Marks {
    /// A new batch: no group before its first.
    fn begin(&mut self) {
        (self.before, self.opened, self.numbered, self.borrowed_from) = (0, false, 0, u32::MAX);
        self.own.clear();
    }

    /// Stamps a new group, the open one becoming the group before.
    fn next(&mut self, tiles: usize) {
        if self.seen.len() != tiles || self.stamp == u32::MAX {
            (self.seen, self.at, self.lowest) = (vec![0; tiles], vec![0; tiles], vec![0; tiles]);
            self.stamp = 0;
        }
        self.before = if self.opened { self.stamp } else { 0 };
        self.opened = true;
        self.stamp += 1;
    }
}

impl BatchPlan {
    pub fn is_empty(&self) -> bool {
        self.uploads.is_empty() && self.jobs.is_empty() && self.sectors.is_empty()
    }

    /// Adds a sector whose sweeps a and b are in ring slots `slots` (a, b), in the open group
    /// or a new one.
    fn push_sector(
        &mut self,
        sector: Sector,
        slots: (u32, u32),
        table: &PixelTable,
        marks: &mut Marks,
        ring: SlotRing,
    ) {
        // The sweeps' slots as a window holds them: slot 0 after the ring's last is its copy.
        let b = slots.1;
        let a = onward(slots.0, b, ring.capacity);
        if let Some(cut) = self.groups.last().map_or(Some(Cut::Other), |g| self.cut(g, &sector, a, b, ring)) {
            self.open_group(cut, a, b, table, marks, ring);
        }
        let number = marks.numbered;
        marks.numbered += 1;
        marks.own.push(Owned { sector, a, b, number });
        self.add_sector(sector, a, b, 0);
        let (before, tiles) = (self.tiles.len(), &mut self.tiles);
        table.tiles_meeting(sector.start.wrapping_add(1), sector.reach, |t| list_tile(tiles, marks, table, t, number));
        let group = self.groups.last_mut().expect("a group is open");
        group.tile_count += (self.tiles.len() - before) as u32;
    }

    /// Why a sector with sweeps in slots a and b cannot join group g, if it cannot.
    fn cut(&self, g: &Group, sector: &Sector, a: u32, b: u32, ring: SlotRing) -> Option<Cut> {
        let group = &self.sectors[g.first_sector as usize..];
        if g.sector_count == GROUP_SECTORS
            || b < g.first_slot
            || group.iter().any(|s| s.holds(sector.start.wrapping_add(1)) || sector.holds(s.start.wrapping_add(1)))
        {
            Some(Cut::Other)
        } else if a - g.first_slot >= ring.window {
            Some(Cut::Window)
        } else {
            None
        }
    }

    /// Opens a group for a sector with sweeps in slots a and b; cut by the windows, it borrows
    /// the open group's last sectors whose sweeps its windows can hold too.
    fn open_group(&mut self, cut: Cut, a: u32, b: u32, table: &PixelTable, marks: &mut Marks, ring: SlotRing) {
        // Each group's sectors and tiles start a uniform window (filler between them).
        self.sectors.resize(self.sectors.len().next_multiple_of(WINDOW_STEP), Sector::zeroed());
        self.tiles.resize(self.tiles.len().next_multiple_of(WINDOW_STEP), TileWork::zeroed());
        // A window holding the whole ring (the CPU twin's) starts at slot 0: its groups are
        // not cut where the ring wraps, nor by their windows.
        let mut first_slot = if ring.window > ring.capacity { 0 } else { b };
        let own = std::mem::take(&mut marks.own);
        let mut borrowed: &[Owned] = &[];
        if cut == Cut::Window {
            // The open group's last sectors within a quarter of the windows back from b.
            let from = b.saturating_sub(ring.window / 4);
            let kept = own.iter().rev().take_while(|o| o.b >= from).count();
            borrowed = &own[own.len() - kept..];
            if let Some(o) = borrowed.first().filter(|o| a - o.b < ring.window) {
                first_slot = o.b;
            } else {
                borrowed = &[];
            }
        }
        let (first_sector, first_tile) = (self.sectors.len() as u32, self.tiles.len() as u32);
        self.groups.push(Group { first_sector, first_tile, first_slot, ..Group::zeroed() });
        marks.next(table.tiles() as usize);
        marks.borrowed_from = borrowed.first().map_or(u32::MAX, |o| o.number);
        for o in borrowed {
            self.add_sector(o.sector, o.a, o.b, SECTOR_BORROWED);
        }
    }

    /// Adds a sector to the open group, its slots counted from the group's first, `borrowed`
    /// `SECTOR_BORROWED` or 0.
    fn add_sector(&mut self, mut sector: Sector, a: u32, b: u32, borrowed: u32) {
        let group = self.groups.last_mut().expect("a group is open");
        sector.slots = window_pair(a - group.first_slot, b - group.first_slot);
        sector.rings_shift |= borrowed;
        group.sector_count += 1;
        self.sectors.push(sector);
    }

    /// Drops the tiles handed over to the group after theirs (`Marks`), and closes the gaps
    /// they leave.
    fn drop_handed_over(&mut self) {
        let listed = std::mem::take(&mut self.tiles);
        for g in &mut self.groups {
            self.tiles.resize(self.tiles.len().next_multiple_of(WINDOW_STEP), TileWork::zeroed());
            let first = self.tiles.len();
            let own = &listed[g.first_tile as usize..(g.first_tile + g.tile_count) as usize];
            self.tiles.extend(own.iter().filter(|w| w.tile != HANDED_OVER));
            (g.first_tile, g.tile_count) = (first as u32, (self.tiles.len() - first) as u32);
        }
    }

    /// Sorts each group's sectors clockwise from its first and makes its lookup table, and cuts
    /// a group of more tiles than a dispatch takes into several dispatches.
    fn finish(&mut self) {
        self.drop_handed_over();
        let mut dispatches = Vec::with_capacity(self.groups.len());
        for g in &mut self.groups {
            let group = &mut self.sectors[g.first_sector as usize..(g.first_sector + g.sector_count) as usize];
            let start = group[0].start;
            group.sort_unstable_by_key(|s| s.start.wrapping_sub(start));
            g.first_lut = self.luts.len() as u32;
            (g.lut_bins, g.lut_shift) = lookup_table(group, &mut self.luts);
            for from in (0..g.tile_count).step_by(DISPATCH_TILES as usize) {
                let tile_count = (g.tile_count - from).min(DISPATCH_TILES);
                dispatches.push(Group { first_tile: g.first_tile + from, tile_count, ..*g });
            }
        }
        self.groups = dispatches;
    }
}

/// A tile listed by the open group, crossed by its own sector `number`: listed once in it, and
/// taken from the group before where that one's sectors crossing it are all borrowed (`Marks`).
/// Inlined into the loop over a bin's tiles: most calls find the tile listed already, and the
/// call was most of their cost.
#[inline(always)]
fn list_tile(tiles: &mut Vec<TileWork>, marks: &mut Marks, table: &PixelTable, t: u32, number: u32) {
    let i = t as usize;
    if marks.seen[i] == marks.stamp {
        return;
    }
    let mut own_only = 0;
    if marks.before != 0 && marks.seen[i] == marks.before {
        if marks.lowest[i] >= marks.borrowed_from {
            tiles[marks.at[i]].tile = HANDED_OVER;
        } else {
            own_only = 1;
        }
    } else {
        marks.lowest[i] = number;
    }
    (marks.seen[i], marks.at[i]) = (marks.stamp, tiles.len());
    tiles.push(TileWork { tile: table.tile_place(t), own_only, ..TileWork::zeroed() });
}

/// Appends the lookup table of a group's `sectors` (disjoint, sorted clockwise from the first,
/// whose start is the origin) to `out`; returns its bins and shift. Bin b holds the last sector
/// starting at or before b·2^shift past the origin, so the sector an angle's bin names, or one
/// of the few after it, is the last one starting at or before the angle: the only one that can
/// hold it. Eight bins a sector and a shift that spreads the group's arc over them leave a
/// step or none to take where the sectors are spaced about evenly, as a rotation's are; where
/// they crowd, the pixel takes more.
pub(crate) fn lookup_table(sectors: &[Sector], out: &mut Vec<u32>) -> (u32, u32) {
    // A multiple of LUT_STEP, so the next group's table starts at one too.
    let bins = (8 * sectors.len()).next_multiple_of(LUT_STEP).min(LUT_BINS as usize);
    let origin = sectors[0].start;
    let last = sectors[sectors.len() - 1];
    let extent = last.start.wrapping_sub(origin) as u64 + last.reach as u64 + 1;
    // extent ≤ 2³² and bins ≥ 64: a shift of 27 at most (2³² >> 26 is 64 itself).
    let shift = (0..32).find(|&s| extent >> s < bins as u64).unwrap_or(31);
    let mut m = 0;
    for b in 0..bins as u64 {
        while m + 1 < sectors.len() && (sectors[m + 1].start.wrapping_sub(origin) as u64) <= b << shift {
            m += 1;
        }
        out.push(m as u32);
    }
    (bins as u32, shift)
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
    /// Its own sample count.
    samples: u32,
    /// The raster rings its samples reach (`rings_reached`).
    rings: u32,
    /// The most samples one of its rings takes (`ring_samples`).
    ring_samples: u32,
    /// Slot of the sweep accepted before this one, for along-azimuth despeckle.
    prev_slot: u32,
}

/// Seconds a sweep may be ahead of the last one and still be believed at once: several
/// rotations of the slowest antenna, far more than spokes lost in a burst.
const TIME_JUMP_S: f64 = 10.0;

/// A listed tile handed over to the group after its own (`Marks`), dropped when the batch is
/// finished: no tile of a raster of at most 4096² has this place.
const HANDED_OVER: u32 = u32::MAX;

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
    /// Raw slots a despeckle dispatch's window holds (unbounded where the GPU reads the
    /// storage buffer instead).
    raw_window: u32,
    /// Slots of the despeckled ring a group's sectors may span (`SlotRing::window`).
    window_slots: u32,
    counters: SweepCounters,
    marks: Marks,
    /// `ring_samples` of the last scale and sample count seen (a stream's sweeps share them,
    /// and working it out takes a pass over the rings).
    last_feed: Option<(u32, u32, u32)>,
}

impl Planner {
    /// A planner for a display whose backend reads at most `window_slots` consecutive slots
    /// of the despeckled ring in one dispatch (`layout::window_slots`).
    pub fn new(config: &PpiConfig, window_slots: u32) -> Self {
        let geometry = RasterGeometry { size: config.size, display_range_m: config.display_range_m };
        Planner {
            config: config.clone(),
            geometry,
            delta: geometry.delta(),
            shift: geometry.delta_shift(),
            capacity: Self::ring_capacity(config),
            raw_window: raw_window_slots(&crate::ppi::params(config)).unwrap_or(u32::MAX),
            window_slots,
            next_slot: 0,
            last_time: None,
            candidate_time: None,
            last_heading: None,
            pending: None,
            drawn: None,
            last_slot: NO_SLOT,
            counters: SweepCounters::default(),
            marks: Marks::default(),
            last_feed: None,
        }
    }

    /// Ring slots: a whole batch, the pending sweep and the last drawn one, and room for three
    /// batches more (of at most 256): a batch that wraps the ring cuts a GPU group where it
    /// wraps, and that group borrows no sectors (`Marks`), so its edge tiles are drawn twice.
    /// With the room, one batch in four wraps instead of nearly every one.
    pub fn ring_capacity(config: &PpiConfig) -> u32 {
        config.max_batch + 4 + 3 * config.max_batch.min(256)
    }

    pub fn counters(&self) -> SweepCounters {
        self.counters
    }

    pub fn set_counters(&mut self, counters: SweepCounters) {
        self.counters = counters;
    }

    /// Tile workgroups a batch may reach before it is closed: one raster's worth.
    pub fn tile_limit(table: &PixelTable) -> u32 {
        table.tiles()
    }

    /// Tile list size: the limit plus what one sweep can add on top (a whole-circle no-data
    /// gap and its own sector, each in a group of its own, after filler), and the last
    /// dispatch's uniform window past the end.
    pub fn tile_capacity(table: &PixelTable) -> u32 {
        3 * Self::tile_limit(table) + 2 * WINDOW_STEP as u32 + DISPATCH_TILES
    }

    /// Sector list size: at most two sectors a sweep, each perhaps opening a group after
    /// filler, and the last group's uniform window past the end.
    pub fn sector_capacity(max_batch: u32) -> u32 {
        2 * WINDOW_STEP as u32 * (max_batch + 1) + GROUP_SECTORS
    }

    /// Lookup-table words a batch may hold: at most two sectors a sweep, each perhaps a group of
    /// its own, whose table is eight words a sector rounded up to `LUT_STEP`.
    pub fn lut_capacity(max_batch: u32) -> u32 {
        LUT_STEP as u32 * 2 * (max_batch + 1)
    }

    /// Dispatches a batch may hold: one a group (at most one a sector) and one more for each
    /// `DISPATCH_TILES` tiles.
    pub fn dispatch_capacity(max_batch: u32, table: &PixelTable) -> u32 {
        Self::sector_capacity(max_batch) + Self::tile_capacity(table) / DISPATCH_TILES + 1
    }

    /// Plans a batch from the front of `sweeps` (at most `max_batch` of them, fewer when the
    /// batch reaches the tile limit, as after a heading jump). Returns the plan and how many
    /// sweeps it consumed.
    pub fn plan(&mut self, table: &PixelTable, sweeps: &[Sweep]) -> (BatchPlan, usize) {
        let limit = Self::tile_limit(table) as usize;
        let mut plan = BatchPlan::default();
        self.marks.begin();
        let mut consumed = 0;
        for sweep in sweeps.iter().take(self.config.max_batch as usize) {
            if plan.tiles.len() >= limit {
                break;
            }
            consumed += 1;
            self.counters.received += 1;
            let Some(placed) = self.accept(sweep) else {
                continue;
            };
            let width = raw_slot_words(self.config.samples) as usize;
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
                    self.push_job(
                        &mut plan,
                        DespeckleJob::new(p.slot, p.prev_slot, placed.slot, p.scale, p.samples),
                        p.ring_samples,
                    );
                    self.draw(table, &mut plan, p);
                }
            } else {
                self.push_job(
                    &mut plan,
                    DespeckleJob::new(placed.slot, NO_SLOT, NO_SLOT, placed.scale, placed.samples),
                    placed.ring_samples,
                );
                self.draw(table, &mut plan, placed);
            }
        }
        self.copy_first_slots(&mut plan);
        plan.finish();
        (plan, consumed)
    }

    /// Uploads slots 0 and 1 a second time, after the ring's last slot, where the batch has
    /// them: a sweep's neighbours across the ring's end are then consecutive slots, so a job
    /// there reads them through one window like any other (`push_job`).
    fn copy_first_slots(&self, plan: &mut BatchPlan) {
        let width = raw_slot_words(self.config.samples) as usize;
        let mut copies = Vec::new();
        for run in &plan.uploads {
            for (i, words) in run.words.chunks(width).enumerate() {
                let slot = run.slot + i as u32;
                if slot < 2 {
                    copies.push(Upload { slot: self.capacity + slot, words: words.to_vec() });
                }
            }
        }
        plan.uploads.extend(copies);
    }

    /// Adds a job to the batch's last job group, or a new one where its window does not hold
    /// the job's sweep and neighbours; its slots become the window's. For slot 0, a second job
    /// writes its copy.
    fn push_job(&self, plan: &mut BatchPlan, mut job: DespeckleJob, ring_samples: u32) {
        plan.ring_samples = plan.ring_samples.max(ring_samples);
        // Its first slot, and the others after it: past the ring's end they are the copies.
        let first = if job.raw_prev == NO_SLOT { job.raw_slot } else { job.raw_prev };
        let after = |s: u32| if s == NO_SLOT { s } else { onward(s, first, self.capacity) };
        let (slot, prev, next) = (after(job.raw_slot), after(job.raw_prev), after(job.raw_next));
        let last = if next == NO_SLOT { slot } else { next };
        let holds = |g: &&mut JobGroup| first >= g.raw_base && last - g.raw_base < self.raw_window;
        let group = match plan.job_groups.last_mut().filter(holds) {
            Some(g) => g,
            None => {
                plan.job_groups.push(JobGroup { first_job: plan.jobs.len() as u32, job_count: 0, raw_base: first });
                plan.job_groups.last_mut().expect("a group was just pushed")
            }
        };
        let base = group.raw_base;
        let in_window = |s: u32| if s == NO_SLOT { s } else { s - base };
        (job.raw_slot, job.raw_prev, job.raw_next, job.raw_base) =
            (in_window(slot), in_window(prev), in_window(next), base);
        group.job_count += 1;
        plan.jobs.push(job);
        // Slot 0's despeckled rings a second time, after the ring's last slot: scan_convert reads
        // a group's sweeps through one window of consecutive slots too, and the sector from the
        // ring's last slot to slot 0 reads this copy (`BatchPlan::push_sector`).
        if job.slot == 0 {
            group.job_count += 1;
            plan.jobs.push(DespeckleJob { slot: self.capacity, ..job });
        }
    }

    /// Draws the sweep still waiting for a successor (along-azimuth mode); empty otherwise.
    pub fn flush(&mut self, table: &PixelTable) -> BatchPlan {
        let mut plan = BatchPlan::default();
        self.marks.begin();
        if let Some(p) = self.pending.take() {
            self.push_job(
                &mut plan,
                DespeckleJob::new(p.slot, p.prev_slot, NO_SLOT, p.scale, p.samples),
                p.ring_samples,
            );
            self.draw(table, &mut plan, p);
        }
        plan.finish();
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
        // Its own scale: sample n of its N at n·L/N of its own L (the ring pads the rest).
        let scale = self.geometry.sample_scale(sweep.amplitude.len() as u32, sweep.range_m);
        let samples = sweep.amplitude.len() as u32;
        let ring_samples = self.ring_samples(scale, samples);
        let placed = Placed {
            slot,
            display: deg_to_fixed(antenna_deg + heading_deg),
            antenna_deg,
            heading_deg,
            scale,
            samples,
            rings: rings_reached(scale, samples, self.config.size / 2),
            ring_samples,
            prev_slot: self.last_slot,
        };
        self.last_slot = slot;
        Some(placed)
    }

    /// `ring_samples` at a sweep's scale and sample count, worked out again only when they change.
    fn ring_samples(&mut self, scale: f32, samples: u32) -> u32 {
        match self.last_feed {
            Some((bits, n, k)) if bits == scale.to_bits() && n == samples => k,
            _ => {
                let k = ring_samples(scale, samples, self.config.size / 2);
                self.last_feed = Some((scale.to_bits(), samples, k));
                k
            }
        }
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
        let marks = &mut self.marks;
        let ring = SlotRing { capacity: self.capacity, window: self.window_slots };
        // Each sector starts at its β (`from` for a's own, b's azimuth for the others) and ends
        // at α, its span reach + 1.
        let mut push = |plan: &mut BatchPlan, arc: Option<(u32, u32)>, data, divisions, b: &Placed| {
            if let Some((from, reach)) = arc {
                let s = sector(from, reach, data, shift, divisions, &a, b);
                plan.push_sector(s, (a.slot, b.slot), table, marks, ring);
            }
        };
        let from = a.display.wrapping_sub(delta);
        let own = arc(from, a.display);
        match self.drawn {
            None => push(plan, own, true, 1, &a),
            Some(b) => {
                let forward = wrap180(a.antenna_deg - b.antenna_deg) + wrap180(a.heading_deg - b.heading_deg);
                let span = a.display.wrapping_sub(b.display);
                if forward <= 0.0 || span == 0 {
                    if forward < 0.0 {
                        self.counters.backward_swings += 1;
                    }
                    push(plan, own, true, 1, &a);
                } else if forward > self.config.max_gap_deg as f64 {
                    self.counters.gaps_no_data += 1;
                    let gap = if forward >= 360.0 { Some((b.display, u32::MAX)) } else { arc(b.display, from) };
                    push(plan, gap, false, 1, &b);
                    push(plan, own, true, 1, &a);
                } else {
                    let divisions = span.div_ceil(delta);
                    push(plan, arc(b.display, a.display), true, divisions, &b);
                }
            }
        }
        self.drawn = Some(a);
    }
}

/// Slot `slot` counted on round the ring from slot `from`: itself, or past the ring's last slot
/// where it wrapped (where slots 0 and 1 have their copies).
fn onward(slot: u32, from: u32, capacity: u32) -> u32 {
    if slot >= from { slot } else { slot + capacity }
}

/// The arc (from, to] as a sector's (from, reach); none when it is empty.
fn arc(from: u32, to: u32) -> Option<(u32, u32)> {
    (from != to).then(|| (from, to.wrapping_sub(from) - 1))
}

/// The sector (from, from + reach + 1] between real sweeps b and a, at β = `from`; drawn as no
/// data (its sweeps reaching no ring) where `data` is false.
fn sector(from: u32, reach: u32, data: bool, shift: u32, divisions: u32, a: &Placed, b: &Placed) -> Sector {
    let (rings_a, rings_b) = if data { (a.rings, b.rings) } else { (0, 0) };
    Sector {
        start: from,
        reach,
        divisions_weight: divisions_weight(divisions),
        rings_shift: rings_shift(rings_a, rings_b, shift),
        ..Sector::zeroed()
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
    packed(samples).collect()
}

/// Packs a sweep into a ring slot of `width` words, zeros after its own samples.
fn pack_slot(words: &mut Vec<u32>, samples: &[u8], width: usize) {
    let end = words.len() + width;
    words.extend(packed(samples));
    words.resize(end, 0);
}

/// `samples` four to a word, low byte first, the last word's bytes past them 0. Whole words as
/// one little-endian load each (byte by byte, the packing was about a tenth of a CPU rotation's
/// time on one core), then the last samples, if their count is not a multiple of four.
pub(crate) fn packed(samples: &[u8]) -> impl Iterator<Item = u32> + '_ {
    let fours = samples.chunks_exact(4);
    let rest = fours.remainder();
    let last = (!rest.is_empty()).then(|| rest.iter().rev().fold(0, |w, &v| w << 8 | u32::from(v)));
    fours.map(|four| u32::from_le_bytes([four[0], four[1], four[2], four[3]])).chain(last)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::TILE_PIXELS;

    /// The sector a pixel is drawn from as the shaders find it: its tile listed in the group,
    /// then the group's lookup table, and not a borrowed sector where the tile is the group's
    /// for its own sectors only.
    fn through_tiles(plan: &BatchPlan, g: &Group, tile: u32, angle: u32) -> Option<usize> {
        let group = &plan.sectors[g.first_sector as usize..(g.first_sector + g.sector_count) as usize];
        let tiles = &plan.tiles[g.first_tile as usize..(g.first_tile + g.tile_count) as usize];
        let w = tiles.iter().find(|w| w.tile == tile)?;
        let lut = &plan.luts[g.first_lut as usize..(g.first_lut + g.lut_bins) as usize];
        let unpacked = crate::cpu::scan_convert::unpack(group, 1, (0, 0));
        let k = crate::cpu::scan_convert::sector_of(g, &unpacked, group[0].start, lut, angle)? as usize;
        (w.own_only == 0 || !borrowed(&group[k])).then_some(k)
    }

    /// Samples pack four to a word, sample 4w + i in byte i of word w, and the last word's
    /// bytes past the samples are 0: every count up to three words, so every remainder.
    #[test]
    fn samples_pack_four_to_a_word_low_byte_first() {
        for count in 0..=12usize {
            let samples: Vec<u8> = (0..count).map(|n| 0xA0 + n as u8).collect();
            let words = pack_samples(&samples);
            assert_eq!(words.len(), count.div_ceil(4), "{count} samples");
            for n in 0..4 * words.len() {
                let byte = (words[n / 4] >> (8 * (n % 4))) as u8;
                assert_eq!(byte, samples.get(n).copied().unwrap_or(0), "{count} samples, sample {n}");
            }
        }
    }

    fn borrowed(s: &Sector) -> bool {
        s.rings_shift & SECTOR_BORROWED != 0
    }

    /// Random arcs — narrow and wide, across 0°, the whole turn — through the planner's tile
    /// lists and lookup tables: every pixel inside the circle is found in exactly the sector
    /// that holds its angle (so none is missed and none written that no sector holds), and
    /// each group's sectors are sorted and its tiles listed once.
    #[test]
    fn every_pixel_finds_the_sector_holding_its_angle_through_its_tile() {
        let mut seed = 0x2545_F491_4F6C_DD1Du64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        for size in [64u32, 100, 333] {
            let table = PixelTable::new(&RasterGeometry { size, display_range_m: 1000.0 });
            for _ in 0..40 {
                let (mut plan, mut marks) = (BatchPlan::default(), Marks::default());
                marks.begin();
                let mut at = next() as u32;
                for _ in 0..(next() % 40 + 1) {
                    let width = match next() % 4 {
                        0 => (next() % 1000 + 1) as u32,
                        1 => (next() % (1 << 26) + 1) as u32,
                        2 => (next() % (1 << 31)) as u32 + 1,
                        _ => u32::MAX,
                    };
                    let s = Sector { start: at, reach: width - 1, ..Sector::zeroed() };
                    plan.push_sector(s, (0, 0), &table, &mut marks, SlotRing { capacity: 4, window: 2 });
                    at = at.wrapping_add(width).wrapping_add((next() % 3 * 5000) as u32);
                }
                plan.finish();
                for g in &plan.groups {
                    let group = &plan.sectors[g.first_sector as usize..(g.first_sector + g.sector_count) as usize];
                    let key = |s: &Sector| s.start.wrapping_sub(group[0].start);
                    assert!(group.windows(2).all(|p| key(&p[0]) < key(&p[1])), "sorted clockwise");
                    let tiles = &plan.tiles[g.first_tile as usize..(g.first_tile + g.tile_count) as usize];
                    let mut listed: Vec<u32> = tiles.iter().map(|w| w.tile).collect();
                    listed.sort_unstable();
                    assert!(listed.windows(2).all(|p| p[0] != p[1]), "a tile listed twice");
                }
                check_every_pixel(&plan, &table, size);
            }
        }
    }

    /// Every pixel inside the circle is drawn, group after group, from exactly the batch's own
    /// sectors that hold its angle, each once and in turn (a later sweep wins), whichever group
    /// draws it: none missed, none drawn twice, none written that no sector holds.
    fn check_every_pixel(plan: &BatchPlan, table: &PixelTable, size: u32) {
        let (across, _) = table.grid();
        // Dispatches of one group share its sectors: judge each group once, over all its tiles.
        let mut groups: Vec<Group> = Vec::new();
        for g in &plan.groups {
            match groups.last_mut() {
                Some(last) if last.first_sector == g.first_sector => last.tile_count += g.tile_count,
                _ => groups.push(*g),
            }
        }
        let sectors = |g: &Group| &plan.sectors[g.first_sector as usize..(g.first_sector + g.sector_count) as usize];
        for (i, &angle) in table.angles.iter().enumerate() {
            let (tile, lid) = (i as u32 / TILE_PIXELS, i as u32 % TILE_PIXELS);
            let (x, y) = PixelTable::position(across, tile, lid);
            let c = size as f64 / 2.0;
            let (dx, dy) = (x as f64 + 0.5 - c, y as f64 + 0.5 - c);
            if x >= size || y >= size || (dx * dx + dy * dy).sqrt() >= c {
                continue;
            }
            let place = table.tile_place(tile);
            let arc = |s: &Sector| (s.start, s.reach);
            let drawn: Vec<_> = groups
                .iter()
                .filter_map(|g| through_tiles(plan, g, place, angle).map(|k| arc(&sectors(g)[k])))
                .collect();
            let held = |s: &&Sector| !borrowed(s) && s.holds(angle);
            let want: Vec<_> = groups.iter().flat_map(|g| sectors(g).iter().filter(held).map(arc)).collect();
            assert_eq!(drawn, want, "pixel ({x}, {y})");
        }
    }

    /// Two batches, a turn and a half of sweeps in consecutive slots, through windows of 32
    /// slots: groups cut by their windows borrow the last sectors of the group before and take
    /// over tiles on the edge between them (never from the batch before). Every pixel is still
    /// drawn from each sector holding it, once, and fewer tiles are listed than each group's own
    /// sectors cross.
    #[test]
    fn groups_cut_by_their_windows_hand_over_the_tiles_on_their_edge() {
        for (size, spokes) in [(100u32, 128u32), (333, 512), (333, 96)] {
            let table = PixelTable::new(&RasterGeometry { size, display_range_m: 1000.0 });
            let mut marks = Marks::default();
            let width = (1u64 << 32) / spokes as u64;
            let batch = |marks: &mut Marks, sweeps: std::ops::Range<u32>| {
                let mut plan = BatchPlan::default();
                marks.begin();
                for k in sweeps {
                    let s = Sector { start: (k as u64 * width) as u32, reach: width as u32 - 1, ..Sector::zeroed() };
                    plan.push_sector(s, (k + 1, k), &table, marks, SlotRing { capacity: 4096, window: 32 });
                }
                plan.finish();
                check_every_pixel(&plan, &table, size);
                plan
            };
            batch(&mut marks, 0..spokes / 3);
            let plan = batch(&mut marks, spokes / 3..spokes * 3 / 2);
            let mut crossed = 0;
            for g in &plan.groups {
                let mut tiles = Vec::new();
                for s in plan.sectors[g.first_sector as usize..(g.first_sector + g.sector_count) as usize].iter() {
                    if !borrowed(s) {
                        table.tiles_meeting(s.start.wrapping_add(1), s.reach, |t| tiles.push(t));
                    }
                }
                tiles.sort_unstable();
                tiles.dedup();
                crossed += tiles.len() as u32;
            }
            let listed: u32 = plan.groups.iter().map(|g| g.tile_count).sum();
            assert!(plan.sectors.iter().any(borrowed), "size {size}: no group borrowed");
            assert!(listed < crossed, "size {size}: {listed} tiles listed, {crossed} crossed");
        }
    }
}
