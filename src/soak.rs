//! `radar-ppi soak`: hours of simulated radar time, as fast as they run, through one engine
//! with a live display — the check that nothing grows with the length of a watch. The
//! process's peak memory is taken after the first radar minute and at the end (flat: the end
//! within 5 % of the first minute's), and the counters are checked for drift: every sweep
//! drawn, a whole rotation at every pass of the bow, the same sweeps in each.

use crate::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig, EngineError};
use crate::event::Event;
use crate::ppi::SweepCounters;
use crate::scenario::Scenario;
use crate::sim::{ScenarioEvents, Simulator};
use std::time::Instant;

/// The share the peak memory may grow by after the first minute and still be flat.
pub const FLAT_TOLERANCE: f64 = 0.05;

/// What a soak measured.
#[derive(Clone, Debug)]
pub struct SoakReport {
    /// Radar seconds simulated.
    pub radar_s: f64,
    /// Whole rotations the engine counted, and how many the scenario's rpm makes.
    pub rotations: u64,
    /// Whole rotations expected from the scenario's rpm and the time run.
    pub expected_rotations: u64,
    /// Fewest and most seconds between passes of the bow (drift shows as a spread).
    pub period_s: (f64, f64),
    /// The display's counters at the end.
    pub counters: SweepCounters,
    /// Peak resident memory after the first radar minute, and at the end, MiB.
    pub peak_rss_mib: (f64, f64),
    /// Wall-clock seconds the soak took.
    pub wall_s: f64,
}

impl SoakReport {
    /// True when the peak memory at the end is within `FLAT_TOLERANCE` of the first minute's.
    pub fn memory_flat(&self) -> bool {
        self.peak_rss_mib.1 <= self.peak_rss_mib.0 * (1.0 + FLAT_TOLERANCE)
    }

    /// True when every sweep was drawn and every rotation was whole and the same length
    /// (to one sweep: a pass falls on the first sweep past the bow).
    pub fn counters_steady(&self, sweep_s: f64) -> bool {
        self.counters.skipped() == 0
            && self.counters.accepted == self.counters.received
            && self.rotations + 1 >= self.expected_rotations
            && self.period_s.1 - self.period_s.0 <= 2.0 * sweep_s
    }

    /// The report, a few lines.
    pub fn lines(&self) -> String {
        format!(
            "{:.0} s of radar time in {:.1} s ({:.0}× real time)\n\
             rotations: {} of {} expected; seconds between bow passes {:.4}..{:.4}\n\
             display: {}\n\
             peak memory: {:.1} MiB after the first minute, {:.1} MiB at the end ({})",
            self.radar_s,
            self.wall_s,
            self.radar_s / self.wall_s,
            self.rotations,
            self.expected_rotations,
            self.period_s.0,
            self.period_s.1,
            self.counters.summary(),
            self.peak_rss_mib.0,
            self.peak_rss_mib.1,
            if self.memory_flat() { "flat" } else { "GREW" }
        )
    }
}

/// Runs `scenario` for `radar_s` seconds through an engine drawing a `size` display on
/// `backend`; `progress` is told the radar seconds done now and then.
pub fn run(
    scenario: Scenario,
    radar_s: f64,
    size: u32,
    backend: DisplayBackend,
    mut progress: impl FnMut(f64),
) -> Result<SoakReport, EngineError> {
    let (prf, rpm) = (scenario.radar.prf_hz, scenario.radar.rpm);
    let sweeps = (radar_s * prf).ceil() as u64;
    let events = ScenarioEvents::new(Simulator::new(scenario), Some(sweeps), Some(radar_s));
    let mut engine = Engine::new(EngineConfig::default()).with_display(DisplaySetup::new(size, backend));
    let start = Instant::now();
    let (mut first_minute_mib, mut period_s, mut last_report) = (None, (f64::INFINITY, 0.0f64), 0.0);
    for event in events {
        let t = if let Event::Sweep(s) = &event { Some(s.time_s) } else { None };
        let step = engine.push(event)?;
        if let Some(p) = step.bow.filter(|b| b.closed_rotation).and_then(|b| b.period_s) {
            period_s = (period_s.0.min(p), period_s.1.max(p));
        }
        let Some(t) = t else { continue };
        if t >= 60.0 && first_minute_mib.is_none() {
            first_minute_mib = Some(crate::bench::peak_rss_mib());
        }
        if t - last_report >= 60.0 {
            last_report = t;
            progress(t);
        }
    }
    engine.finish()?;
    let counters = engine.display().map(|p| p.counters()).unwrap_or_default();
    let end_mib = crate::bench::peak_rss_mib();
    Ok(SoakReport {
        radar_s,
        rotations: engine.rotation().rotations(),
        expected_rotations: (radar_s * rpm / 60.0).floor() as u64,
        period_s,
        counters,
        peak_rss_mib: (first_minute_mib.unwrap_or(end_mib), end_mib),
        wall_s: start.elapsed().as_secs_f64(),
    })
}
