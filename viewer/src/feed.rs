//! Where the viewer's data comes from, and the clock it runs by: an input (a scenario
//! simulated as it goes, a file replayed, a radar live on UDP) pushed event by event into the
//! library's engine, which draws the PPI on eframe's device, runs the Doppler processor and
//! says when the antenna passes the bow.
//!
//! `Feed` is synchronous: `advance_to(t)` pushes everything up to source time t. The window
//! runs it on a thread (`LiveFeed`), paced by the wall clock at ×1, ×4 or as fast as the
//! display takes it; tests drive it frame by frame, so what they see is deterministic. The
//! engine is shared with the window (behind a mutex): the window shows its texture and
//! changes its settings.

use radar_ppi::doppler::processor::TargetRow;
use radar_ppi::engine::{BowPass, Engine, HeadingChange, Ownship};
use radar_ppi::ingest::event::Event;
use radar_ppi::ingest::input::{Input, Poll};
use radar_ppi::motion::Attitude;
use radar_ppi::sweep::Sweep;
use std::collections::VecDeque;
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, sync_channel};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// What the feed did since it was last asked.
#[derive(Default)]
pub struct Batch {
    /// Sweeps drawn, and the source time of the last.
    pub sweeps: usize,
    pub shown_s: Option<f64>,
    /// Passes of the bow.
    pub bows: Vec<BowPass>,
    /// The radar's own Doppler marks of the rotation that ended last, if one ended.
    pub marks: Option<Vec<Sweep>>,
    /// Attitude readings, for the motion panel.
    pub attitude: Vec<Attitude>,
    /// Doppler rows of the scans completed.
    pub rows: Vec<TargetRow>,
    /// Own ship as the sensors last said.
    pub ownship: Option<Ownship>,
    /// The display fell back to head-up as the heading failed, or went back.
    pub heading_changes: Vec<HeadingChange>,
}

impl Batch {
    pub fn is_empty(&self) -> bool {
        self.sweeps == 0 && self.bows.is_empty() && self.attitude.is_empty() && self.rows.is_empty()
    }

    fn append(&mut self, other: Batch) {
        self.sweeps += other.sweeps;
        self.shown_s = other.shown_s.or(self.shown_s);
        self.bows.extend(other.bows);
        self.marks = other.marks.or(self.marks.take());
        self.attitude.extend(other.attitude);
        self.rows.extend(other.rows);
        self.ownship = other.ownship.or(self.ownship);
        self.heading_changes.extend(other.heading_changes);
    }
}

/// How long the first rotation from a live radar may take to arrive.
const FIRST_ROTATION_WAIT: Duration = Duration::from_secs(10);

/// The engine, shared between the feed and the window.
pub type SharedEngine = Arc<Mutex<Engine>>;

/// Locks the engine (a panic elsewhere does not stop the display).
pub fn lock(engine: &SharedEngine) -> MutexGuard<'_, Engine> {
    engine.lock().unwrap_or_else(|e| e.into_inner())
}

pub struct Feed {
    input: Input,
    /// Events read before the feed was built (the first rotation), pushed first.
    first: VecDeque<Event>,
    engine: SharedEngine,
    /// The next event, read but not yet pushed.
    next: Option<Event>,
    ended: bool,
    /// The engine was told the input ended.
    finished_engine: bool,
    /// Source time pushed up to.
    pub time_s: f64,
}

impl Feed {
    /// A feed of `input` into `engine`, pushing `first` (events already read from the input)
    /// before the rest.
    pub fn new(input: Input, engine: Engine, first: Vec<Event>) -> Self {
        let live = input.is_live();
        let engine = Arc::new(Mutex::new(engine));
        let mut feed = Feed {
            input,
            first: first.into(),
            engine,
            next: None,
            ended: false,
            finished_engine: false,
            time_s: now_s(),
        };
        if !live && let Some(t) = feed.peek_time() {
            feed.time_s = t;
        }
        feed
    }

    /// The next event: one read before, or the input's (a live one waits up to `wait`).
    fn pull(&mut self, wait: Duration) -> Poll {
        match self.first.pop_front() {
            Some(e) => Poll::Event(e),
            None => self.input.poll(wait),
        }
    }

    pub fn engine(&self) -> SharedEngine {
        self.engine.clone()
    }

    pub fn input(&self) -> &Input {
        &self.input
    }

    /// True when a replay has nothing more to give (a scenario or a live radar never ends).
    pub fn finished(&self) -> bool {
        self.ended
    }

    /// The source time of the next event, None while there is none (at the end, or live
    /// with nothing arrived).
    fn peek_time(&mut self) -> Option<f64> {
        if self.next.is_none() && !self.ended {
            match self.pull(Duration::ZERO) {
                Poll::Event(e) => self.next = Some(e),
                Poll::Idle => {}
                Poll::End => self.ended = true,
            }
        }
        self.next.as_ref().map(Event::time_s)
    }

    /// Pushes one event (the engine locked for it alone, so the window never waits on the
    /// input); true when it was a sweep that passed the bow.
    fn emit(&mut self, event: Event, out: &mut Batch) -> Result<bool, String> {
        self.time_s = self.time_s.max(event.time_s());
        if let Event::Attitude(a) = &event {
            out.attitude.push(*a);
        }
        let (t, sweep) = (event.time_s(), matches!(event, Event::Sweep(_)));
        let mut engine = lock(&self.engine);
        let step = engine.push(event).map_err(|e| e.to_string())?;
        if sweep && step.admitted {
            out.sweeps += 1;
            out.shown_s = Some(t);
        }
        out.rows.extend(step.rows);
        out.heading_changes.extend(step.heading_change);
        if let Some(bow) = step.bow {
            out.bows.push(bow);
            out.marks = Some(engine.radar_marks().to_vec());
        }
        out.ownship = Some(engine.ownship());
        Ok(step.bow.is_some())
    }

    /// At the end of a replay: what the engine still holds is drawn, and the Doppler scans
    /// waiting for attitude give their rows.
    fn settle(&mut self, out: &mut Batch) -> Result<(), String> {
        let mut engine = lock(&self.engine);
        if self.ended && !self.finished_engine {
            self.finished_engine = true;
            out.rows.extend(engine.finish().map_err(|e| e.to_string())?.rows);
        }
        engine.flush_display().map_err(|e| e.to_string())
    }

    /// Everything up to source time `t_s`.
    pub fn advance_to(&mut self, t_s: f64, out: &mut Batch) -> Result<(), String> {
        while self.peek_time().is_some_and(|t| t <= t_s) {
            let Some(e) = self.next.take() else { break };
            self.emit(e, out)?;
        }
        self.settle(out)?;
        if !self.ended {
            self.time_s = self.time_s.max(t_s);
        }
        Ok(())
    }

    /// Up to and including the sweep that next passes the bow: one rotation. A live radar
    /// gets `FIRST_ROTATION_WAIT` for it, then whatever has arrived is taken.
    pub fn advance_rotation(&mut self, out: &mut Batch) -> Result<(), String> {
        let deadline = Instant::now() + FIRST_ROTATION_WAIT;
        loop {
            if self.next.is_none() && !self.ended {
                match self.pull(Duration::from_millis(50)) {
                    Poll::Event(e) => self.next = Some(e),
                    Poll::Idle if Instant::now() < deadline => continue,
                    Poll::Idle => break,
                    Poll::End => self.ended = true,
                }
            }
            let Some(e) = self.next.take() else { break };
            if self.emit(e, out)? {
                break;
            }
        }
        self.settle(out)
    }
}

fn now_s() -> f64 {
    std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

/// How fast a live feed runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Speed {
    RealTime,
    Times4,
    /// As fast as the display takes it.
    Max,
}

impl Speed {
    pub fn name(self) -> &'static str {
        match self {
            Speed::RealTime => "×1",
            Speed::Times4 => "×4",
            Speed::Max => "max",
        }
    }
}

/// What the window asks of a live feed.
#[derive(Clone, Debug)]
pub struct Control {
    pub speed: Speed,
    pub paused: bool,
    /// Rotations to step while paused.
    pub steps: u32,
    pub quit: bool,
}

/// What a live feed reports back besides its batches.
#[derive(Clone, Debug, Default)]
pub struct Progress {
    /// Source time the wall clock says should be shown by now.
    pub scheduled_s: f64,
    /// Source time handed out.
    pub produced_s: f64,
    pub finished: bool,
    pub error: Option<String>,
    /// What reading the input skipped so far, how many items were bad, the radar it named.
    pub ingest: (String, u64, Option<String>),
}

/// A `Feed` on a thread of its own, paced by the wall clock.
pub struct LiveFeed {
    rx: Receiver<Batch>,
    pub control: Arc<Mutex<Control>>,
    pub progress: Arc<Mutex<Progress>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// Batches in flight at most: the window is never more than this many behind, and a feed
/// at `Speed::Max` waits for it.
const IN_FLIGHT: usize = 4;

impl LiveFeed {
    pub fn start(mut feed: Feed, speed: Speed) -> Self {
        let (tx, rx) = sync_channel(IN_FLIGHT);
        let control = Arc::new(Mutex::new(Control { speed, paused: false, steps: 0, quit: false }));
        let progress = Arc::new(Mutex::new(Progress::default()));
        let (c, p) = (control.clone(), progress.clone());
        let thread = std::thread::spawn(move || run(&mut feed, &tx, &c, &p));
        LiveFeed { rx, control, progress, thread: Some(thread) }
    }

    /// Everything that has arrived.
    pub fn drain(&self) -> Batch {
        let mut all = Batch::default();
        loop {
            match self.rx.try_recv() {
                Ok(b) => all.append(b),
                Err(TryRecvError::Empty | TryRecvError::Disconnected) => return all,
            }
        }
    }

    pub fn with_control(&self, f: impl FnOnce(&mut Control)) {
        if let Ok(mut c) = self.control.lock() {
            f(&mut c);
        }
    }
}

impl Drop for LiveFeed {
    fn drop(&mut self) {
        self.with_control(|c| c.quit = true);
        // Unblock a send waiting for room.
        while self.rx.try_recv().is_ok() {}
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn run(feed: &mut Feed, tx: &SyncSender<Batch>, control: &Mutex<Control>, progress: &Mutex<Progress>) {
    let tick = Duration::from_millis(5);
    let mut base = (Instant::now(), feed.time_s);
    let mut last = (Speed::RealTime, true);
    loop {
        let c = match control.lock() {
            Ok(mut c) => {
                let snapshot = c.clone();
                c.steps = 0;
                snapshot
            }
            Err(_) => return,
        };
        if c.quit {
            return;
        }
        let mut batch = Batch::default();
        // A change of speed or pause starts the clock again from where the feed is.
        if (c.speed, c.paused) != last {
            base = (Instant::now(), feed.time_s);
            last = (c.speed, c.paused);
        }
        let result = if c.steps > 0 {
            let mut r = Ok(());
            for _ in 0..c.steps {
                r = r.and_then(|_| feed.advance_rotation(&mut batch));
            }
            base = (Instant::now(), feed.time_s);
            r
        } else if c.paused {
            Ok(())
        } else {
            let elapsed = base.0.elapsed().as_secs_f64();
            let target = match c.speed {
                Speed::RealTime => base.1 + elapsed,
                Speed::Times4 => base.1 + 4.0 * elapsed,
                Speed::Max => feed.time_s + 0.1,
            };
            if let Ok(mut p) = progress.lock() {
                p.scheduled_s = if c.speed == Speed::Max { feed.time_s } else { target };
            }
            feed.advance_to(target, &mut batch)
        };
        if let Ok(mut p) = progress.lock() {
            p.produced_s = feed.time_s;
            p.finished = feed.finished();
            let stats = feed.input().stats();
            p.ingest = (stats.summary(), stats.bad(), stats.radar());
            if let Err(e) = &result {
                p.error = Some(e.clone());
            }
        }
        if result.is_err() {
            return;
        }
        if !batch.is_empty() && tx.send(batch).is_err() {
            return;
        }
        if c.speed != Speed::Max || c.paused || feed.finished() {
            std::thread::sleep(tick);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use radar_ppi::cli::{ScenarioRun, scenario_input};
    use radar_ppi::engine::{DopplerSetup, EngineConfig};

    fn scene() -> Feed {
        let s = radar_ppi::Scenario::parse(crate::options::DEFAULT_SCENE).unwrap();
        let doppler = DopplerSetup::Given(radar_ppi::doppler::simulate::config_for(&s, 1, None));
        let engine = Engine::new(EngineConfig { doppler, ..Default::default() });
        Feed::new(scenario_input(s, ScenarioRun { rotations: None, iq: true }), engine, Vec::new())
    }

    #[test]
    fn the_scene_gives_sweeps_in_time_and_doppler_rows_within_a_few_rotations() {
        let mut feed = scene();
        let mut batch = Batch::default();
        feed.advance_to(12.0, &mut batch).unwrap();
        // 2048 sweeps a rotation at 24 rpm: 819.2 a second.
        assert_eq!(batch.sweeps, (12.0f64 * 819.2).floor() as usize + 1);
        assert_eq!(batch.bows.len(), 4, "a pass of the bow every 2.5 s");
        let valid = batch.rows.iter().filter(|r| r.valid).count();
        assert!(valid >= 3, "{valid} valid rows of {}", batch.rows.len());
        let mut times = batch.attitude.iter().map(|a| a.t_s);
        let mut last = f64::MIN;
        assert!(times.all(|t| std::mem::replace(&mut last, t) <= t), "readings in time order");
    }

    #[test]
    fn a_live_feed_keeps_to_the_wall_clock_and_pauses() {
        let live = LiveFeed::start(scene(), Speed::Times4);
        // A display taking what arrived every 50 ms, for 3 s: 12 s of source time at ×4.
        let mut all = Batch::default();
        let start = Instant::now();
        while start.elapsed() < Duration::from_secs(3) {
            std::thread::sleep(Duration::from_millis(50));
            all.append(live.drain());
        }
        let produced = live.progress.lock().unwrap().produced_s;
        assert!((11.0..13.5).contains(&produced), "{produced}");
        let valid = all.rows.iter().filter(|r| r.valid).count();
        assert!(valid >= 3, "{valid} valid rows of {}", all.rows.len());
        live.with_control(|c| c.paused = true);
        std::thread::sleep(Duration::from_millis(100));
        live.drain();
        let at = live.progress.lock().unwrap().produced_s;
        std::thread::sleep(Duration::from_millis(300));
        assert_eq!(live.progress.lock().unwrap().produced_s, at, "paused");
    }
}
