//! Where the viewer's data comes from: a scenario simulated as it goes, a recorded input
//! (capture, recording) replayed, or a radar live on UDP, as one stream of events in source
//! time, with the Doppler processor run on the sweeps that carry I/Q.
//!
//! `Feed` is synchronous: `advance_to(t)` hands out everything up to source time t. The
//! window runs it on a thread (`LiveFeed`), paced by the wall clock at ×1, ×4 or as fast as
//! the display takes it; tests drive it frame by frame, so what they see is deterministic.

use radar_ppi::doppler::processor::{DopplerProcessor, OPERATOR_IDS, TargetRow};
use radar_ppi::doppler::replay::config_for_input;
use radar_ppi::doppler::simulate::config_for;
use radar_ppi::ingest::decoder::Decoder;
use radar_ppi::ingest::decoder::IngestStats;
use radar_ppi::ingest::event::{Event, merge};
use radar_ppi::ingest::input::Input;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::ingest::udp::Listener;
use radar_ppi::{Scenario, Simulator, Sweep};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::sync::mpsc::{Receiver, SyncSender, TryRecvError, sync_channel};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// What the feed reads.
pub enum Origin {
    Scenario(Box<Scenario>),
    Input(Box<Input>),
    /// Live: these endpoints, multicast groups joined on the interface.
    Udp {
        endpoints: Vec<SocketAddrV4>,
        interface: Ipv4Addr,
    },
}

/// What the feed handed out since it was last asked.
#[derive(Default)]
pub struct Batch {
    /// Events in source order; sweeps without their I/Q (the display does not need it).
    pub events: Vec<Event>,
    /// Doppler rows of the scans completed.
    pub rows: Vec<TargetRow>,
}

impl Batch {
    pub fn is_empty(&self) -> bool {
        self.events.is_empty() && self.rows.is_empty()
    }

    fn append(&mut self, other: Batch) {
        self.events.extend(other.events);
        self.rows.extend(other.rows);
    }
}

enum Source {
    Scenario {
        sim: Box<Simulator>,
        next_sweep: u64,
        /// Sensor readings (attitude, log) made up to `sensors_until`, not yet handed out.
        sensors: std::collections::VecDeque<Event>,
        sensors_until: f64,
    },
    Replay {
        events: Vec<Event>,
        next: usize,
    },
    Udp {
        listener: Listener,
        decoder: Box<Decoder>,
        /// Decoded, not yet handed out.
        arrived: std::collections::VecDeque<Event>,
        /// The first sweep seen: its sample count and range describe the radar.
        first: Option<Sweep>,
    },
}

/// How long the first rotation from a live radar may take to arrive.
const FIRST_ROTATION_WAIT: Duration = Duration::from_secs(10);

/// Seconds of sensor readings simulated at a time.
const SENSOR_CHUNK_S: f64 = 60.0;

pub struct Feed {
    source: Source,
    doppler: Option<DopplerProcessor>,
    /// Why there are no Doppler rows, when there are none.
    pub doppler_note: Option<String>,
    /// Antenna offset the compensation uses.
    pub lever_arm: glam::DVec3,
    /// Source time handed out up to.
    pub time_s: f64,
    /// What reading the input skipped (empty for a scenario).
    pub ingest: IngestStats,
    last_azimuth: Option<f32>,
    operator_targets: u32,
}

impl Feed {
    /// A feed of `origin`; `lever_arm` overrides the scenario's (or the default for inputs).
    pub fn new(origin: Origin, lever_arm: Option<glam::DVec3>) -> Result<Self, String> {
        match origin {
            Origin::Scenario(scenario) => {
                let config = config_for(&scenario, 1, lever_arm);
                let lever = config.lever_arm;
                let sim = Simulator::new(*scenario).with_iq(true);
                let per_rotation = sim.sweeps_per_rotation() as usize;
                let samples = sim.scenario().radar.samples as usize;
                let doppler = DopplerProcessor::new(config, samples, per_rotation + 2, None);
                let mut feed = Feed {
                    source: Source::Scenario {
                        sim: Box::new(sim),
                        next_sweep: 0,
                        sensors: Default::default(),
                        sensors_until: -1.0,
                    },
                    doppler: Some(doppler),
                    doppler_note: None,
                    lever_arm: lever,
                    time_s: 0.0,
                    ingest: IngestStats::default(),
                    last_azimuth: None,
                    operator_targets: 0,
                };
                feed.refill_sensors(0.0);
                Ok(feed)
            }
            Origin::Input(input) => {
                let (doppler, note, lever) = match config_for_input(&input, 1, lever_arm, None) {
                    Ok((config, samples, max_scan)) => {
                        let lever = config.lever_arm;
                        (Some(DopplerProcessor::new(config, samples, max_scan + 2, None)), None, lever)
                    }
                    Err(e) => (None, Some(e), lever_arm.unwrap_or(radar_ppi::doppler::replay::DEFAULT_LEVER_ARM)),
                };
                let time_s = input.events.first().map_or(0.0, Event::time_s);
                Ok(Feed {
                    source: Source::Replay { events: input.events, next: 0 },
                    doppler,
                    doppler_note: note,
                    lever_arm: lever,
                    time_s,
                    ingest: input.stats,
                    last_azimuth: None,
                    operator_targets: 0,
                })
            }
            Origin::Udp { endpoints, interface } => Ok(Feed {
                source: Source::Udp {
                    listener: Listener::open(&endpoints, interface)?,
                    decoder: Box::new(Decoder::new(AttitudeSigns::default())),
                    arrived: Default::default(),
                    first: None,
                },
                doppler: None,
                doppler_note: Some("a live Navico or CAT240 radar sends no I/Q".into()),
                lever_arm: lever_arm.unwrap_or(radar_ppi::doppler::replay::DEFAULT_LEVER_ARM),
                time_s: now_s(),
                ingest: IngestStats::default(),
                last_azimuth: None,
                operator_targets: 0,
            }),
        }
    }

    /// Decodes every datagram that has arrived (waiting up to `wait` for the first).
    fn receive(&mut self, wait: Duration) {
        let Source::Udp { listener, decoder, arrived, first } = &mut self.source else { return };
        let mut events = Vec::new();
        let mut timeout = wait;
        while let Some(d) = listener.next(timeout) {
            decoder.datagram(d.time_s, &d.payload, &mut events);
            timeout = Duration::ZERO;
        }
        if first.is_none() {
            *first = events.iter().find_map(|e| if let Event::Sweep(s) = e { Some(s.clone()) } else { None });
        }
        arrived.extend(events);
        self.ingest = decoder.stats.clone();
    }

    /// True when a replay has nothing more to give (a scenario never ends).
    pub fn finished(&self) -> bool {
        match &self.source {
            Source::Scenario { .. } | Source::Udp { .. } => false,
            Source::Replay { events, next } => *next >= events.len(),
        }
    }

    /// Sweeps a rotation, roughly: what the display's history keeps.
    pub fn sweeps_per_rotation(&self) -> usize {
        match &self.source {
            Source::Scenario { sim, .. } => sim.sweeps_per_rotation() as usize,
            Source::Replay { events, .. } => radar_ppi::doppler::replay::longest_rotation(
                events.iter().filter_map(|e| if let Event::Sweep(s) = e { Some(s) } else { None }),
            )
            .max(1),
            Source::Udp { .. } => 2048,
        }
    }

    /// The sample count of the sweeps, if any are known.
    pub fn samples(&self) -> Option<usize> {
        match &self.source {
            Source::Scenario { sim, .. } => Some(sim.scenario().radar.samples as usize),
            Source::Replay { events, .. } => events.iter().find_map(|e| match e {
                Event::Sweep(s) => Some(s.amplitude.len()),
                _ => None,
            }),
            Source::Udp { first, .. } => first.as_ref().map(|s| s.amplitude.len()),
        }
    }

    /// Range of the radar's last sample, metres.
    pub fn radar_range_m(&self) -> Option<f32> {
        match &self.source {
            Source::Scenario { sim, .. } => Some(sim.scenario().radar.range_m as f32),
            Source::Replay { events, .. } => events.iter().find_map(|e| match e {
                Event::Sweep(s) => Some(s.range_m),
                _ => None,
            }),
            Source::Udp { first, .. } => first.as_ref().map(|s| s.range_m),
        }
    }

    /// Measures a target where the operator points (range m, true bearing °) every scan from
    /// now on; its id. None when this input has no Doppler.
    pub fn add_operator_target(&mut self, range_m: f64, bearing_deg: f64) -> Option<u32> {
        let p = self.doppler.as_mut()?;
        self.operator_targets += 1;
        Some(p.add_operator_target(range_m, bearing_deg))
    }

    /// The id the next operator target will get.
    pub fn next_operator_id(&self) -> u32 {
        OPERATOR_IDS + self.operator_targets
    }

    fn refill_sensors(&mut self, upto: f64) {
        let Source::Scenario { sim, sensors, sensors_until, .. } = &mut self.source else { return };
        if upto + 10.0 < *sensors_until {
            return;
        }
        // The simulator's readings are a fixed sequence: recompute to further on, keep the new.
        let until = *sensors_until + SENSOR_CHUNK_S;
        let old = *sensors_until;
        let fresh = merge(sim.velocity_readings(until), sim.attitude_readings(until).into_iter().map(Event::Attitude))
            .filter(|e| e.time_s() > old);
        sensors.extend(fresh);
        *sensors_until = until;
    }

    /// The next event in source order, None at the end of a replay (or, live, when nothing
    /// more has arrived).
    fn next_event(&mut self) -> Option<Event> {
        self.receive_if_drained();
        let next_sweep_time = match &self.source {
            Source::Scenario { sim, next_sweep, .. } => *next_sweep as f64 / sim.scenario().radar.prf_hz,
            Source::Replay { .. } | Source::Udp { .. } => 0.0,
        };
        self.refill_sensors(next_sweep_time);
        match &mut self.source {
            Source::Scenario { sim, next_sweep, sensors, .. } => {
                // A reading made by the time of the sweep arrives before it.
                if sensors.front().is_some_and(|e| e.time_s() <= next_sweep_time) {
                    return sensors.pop_front();
                }
                let sweep = sim.sweep(*next_sweep);
                *next_sweep += 1;
                Some(Event::Sweep(sweep))
            }
            Source::Replay { events, next } => {
                let e = events.get(*next).cloned();
                *next += 1;
                e
            }
            Source::Udp { arrived, .. } => arrived.pop_front(),
        }
    }

    /// Live: when everything decoded has been handed out, what has arrived since.
    fn receive_if_drained(&mut self) {
        if matches!(&self.source, Source::Udp { arrived, .. } if arrived.is_empty()) {
            self.receive(Duration::ZERO);
        }
    }

    /// The source time of the next event, None at the end.
    fn peek_time(&mut self) -> Option<f64> {
        self.receive_if_drained();
        match &self.source {
            Source::Scenario { sim, next_sweep, sensors, .. } => {
                let t = *next_sweep as f64 / sim.scenario().radar.prf_hz;
                Some(sensors.front().map_or(t, |e| e.time_s().min(t)))
            }
            Source::Replay { events, next } => events.get(*next).map(Event::time_s),
            Source::Udp { arrived, .. } => arrived.front().map(Event::time_s),
        }
    }

    /// Hands out one event; true when it was a sweep that passed the bow.
    fn emit(&mut self, event: Event, out: &mut Batch) -> Result<bool, String> {
        let mut bow = false;
        match &event {
            Event::Sweep(s) => {
                bow = self.last_azimuth.is_some_and(|l| s.azimuth_deg + 180.0 < l);
                self.last_azimuth = Some(s.azimuth_deg);
                if let Some(p) = &mut self.doppler
                    && let Some(rows) = p.push(s)?
                {
                    out.rows.extend(rows);
                }
            }
            Event::Attitude(a) => {
                if let Some(p) = &mut self.doppler {
                    p.push_attitude(*a);
                }
            }
            Event::Velocity { speed_mps, course_deg, .. } => {
                if let Some(p) = &mut self.doppler {
                    p.set_ownship(*speed_mps, *course_deg);
                }
            }
            Event::Heading { .. } | Event::Radar(_) => {}
        }
        self.time_s = self.time_s.max(event.time_s());
        out.events.push(match event {
            Event::Sweep(s) => Event::Sweep(Sweep { iq: None, ..s }),
            other => other,
        });
        Ok(bow)
    }

    /// Everything up to source time `t_s`.
    pub fn advance_to(&mut self, t_s: f64, out: &mut Batch) -> Result<(), String> {
        while self.peek_time().is_some_and(|t| t <= t_s) {
            let e = self.next_event().expect("peeked");
            self.emit(e, out)?;
        }
        if !self.finished() {
            self.time_s = self.time_s.max(t_s);
        }
        Ok(())
    }

    /// Up to and including the sweep that next passes the bow: one rotation. A live radar
    /// gets `FIRST_ROTATION_WAIT` for it, then whatever has arrived is taken.
    pub fn advance_rotation(&mut self, out: &mut Batch) -> Result<(), String> {
        let live = matches!(self.source, Source::Udp { .. });
        let deadline = Instant::now() + FIRST_ROTATION_WAIT;
        loop {
            match self.next_event() {
                Some(e) => {
                    if self.emit(e, out)? {
                        return Ok(());
                    }
                }
                None if live && Instant::now() < deadline => self.receive(Duration::from_millis(50)),
                None => return Ok(()),
            }
        }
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
    /// Operator targets to add (range m, true bearing °).
    pub acquire: Vec<(f64, f64)>,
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
    /// What reading the input skipped so far, and how many items were bad.
    pub ingest: (String, u64),
}

/// A `Feed` on a thread of its own, paced by the wall clock.
pub struct LiveFeed {
    rx: Receiver<Batch>,
    pub control: Arc<Mutex<Control>>,
    pub progress: Arc<Mutex<Progress>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

/// Batches in flight at most: the display is never more than this many behind, and a feed
/// at `Speed::Max` waits for it.
const IN_FLIGHT: usize = 4;

impl LiveFeed {
    pub fn start(mut feed: Feed, speed: Speed) -> Self {
        let (tx, rx) = sync_channel(IN_FLIGHT);
        let control =
            Arc::new(Mutex::new(Control { speed, paused: false, steps: 0, acquire: Vec::new(), quit: false }));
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
                c.acquire.clear();
                c.steps = 0;
                snapshot
            }
            Err(_) => return,
        };
        if c.quit {
            return;
        }
        let mut batch = Batch::default();
        for &(range, bearing) in &c.acquire {
            feed.add_operator_target(range, bearing);
        }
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
            p.ingest = (feed.ingest.summary(), feed.ingest.bad());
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

    fn scene() -> Feed {
        let s = Scenario::parse(crate::options::DEFAULT_SCENE).unwrap();
        Feed::new(Origin::Scenario(Box::new(s)), None).unwrap()
    }

    #[test]
    fn the_scene_gives_sweeps_in_time_and_doppler_rows_within_a_few_rotations() {
        let mut feed = scene();
        let mut batch = Batch::default();
        feed.advance_to(12.0, &mut batch).unwrap();
        let sweeps = batch.events.iter().filter(|e| matches!(e, Event::Sweep(_))).count();
        // 2048 sweeps a rotation at 24 rpm: 819.2 a second.
        assert_eq!(sweeps, (12.0f64 * 819.2).floor() as usize + 1);
        assert!(batch.events.iter().all(|e| !matches!(e, Event::Sweep(s) if s.iq.is_some())), "I/Q stays in the feed");
        let valid = batch.rows.iter().filter(|r| r.valid).count();
        assert!(valid >= 3, "{valid} valid rows of {}", batch.rows.len());
        let mut times = batch.events.iter().map(Event::time_s);
        let mut last = f64::MIN;
        assert!(times.all(|t| std::mem::replace(&mut last, t) <= t), "events in time order");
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
