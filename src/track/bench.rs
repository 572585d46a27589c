//! `radar-ppi bench-track`: runs the measurements of `msc` — plot-level Monte Carlo and
//! end-to-end runs through the simulated video — for the four scenarios with and without
//! Doppler aiding, and reports them as a text table or JSON; `--plot DIR` draws each
//! scenario's 95th-percentile errors against time (`chart`).

use super::msc::{self, Passing, RunErrors, SCENARIOS, TestScenario};
use super::report::TrackReport;
use super::simulate;
use super::tracker::TrackState;
use std::path::Path;

/// How much to run.
#[derive(Clone, Copy, Debug)]
pub struct BenchTrackConfig {
    /// Plot-level runs per scenario and mode.
    pub runs: u32,
    /// End-to-end runs (simulated video) per scenario and mode; 0 for none.
    pub video_runs: u32,
    /// Minutes each run tracks.
    pub minutes: f64,
}

impl Default for BenchTrackConfig {
    fn default() -> Self {
        BenchTrackConfig { runs: 500, video_runs: 10, minutes: 3.5 }
    }
}

/// The figures of one scenario in one mode.
#[derive(Clone, Debug)]
pub struct Figures {
    /// Runs.
    pub runs: u32,
    /// 95th-percentile errors 1 minute after acquisition (`msc::ERROR_NAMES`).
    pub at_1min: [f64; 6],
    /// … and 3 minutes after.
    pub at_3min: [f64; 6],
    /// Seconds after acquisition from which each stays inside its 3-minute limit.
    pub settles_s: [Option<f64>; 6],
    /// The 95th-percentile curve, scan by scan.
    pub curve: Vec<[f64; 6]>,
}

/// One scenario: plot level and end to end, each without and with Doppler.
#[derive(Clone, Debug)]
pub struct ScenarioFigures {
    /// The scenario.
    pub scenario: TestScenario,
    /// Plot level: [without, with] Doppler.
    pub plots: [Figures; 2],
    /// End to end: [without, with] Doppler, when run.
    pub video: Option<[Figures; 2]>,
}

/// Everything `bench-track` measured.
#[derive(Clone, Debug)]
pub struct BenchTrack {
    /// What it ran.
    pub config: BenchTrackConfig,
    /// Per scenario.
    pub scenarios: Vec<ScenarioFigures>,
    /// Two targets passing 150 m apart, plot level: (swaps, tracks lost) of `runs`, head on
    /// and overtaking, each [without, with] Doppler.
    pub passing: [[(u32, u32); 2]; 2],
    /// 95th-percentile seconds to follow a 60° turn to 5°, [without, with].
    pub turn_s: [Option<f64>; 2],
    /// Share of one core the tracker takes with 100 tracks at 24 rpm.
    pub cost_100: f64,
}

fn figures(s: &TestScenario, runs: &[RunErrors]) -> Figures {
    let curve = msc::p95(runs);
    let (_, three) = msc::limits(s);
    let at = |seconds: f64| {
        let k = ((seconds / msc::scan_s()).round() as usize).min(curve.len().saturating_sub(1));
        curve.get(k).copied().unwrap_or([f64::NAN; 6])
    };
    Figures {
        runs: runs.len() as u32,
        at_1min: at(60.0),
        at_3min: at(180.0),
        settles_s: std::array::from_fn(|e| msc::settles(&curve, e, three[e])),
        curve,
    }
}

/// One end-to-end run: the errors of the track on the scenario's target, scan by scan.
pub fn video_run(s: &TestScenario, doppler: bool, seed: u64, minutes: f64) -> Result<RunErrors, String> {
    let scenario = s.scenario(seed);
    let mut config = simulate::engine_config(&scenario, doppler);
    if let Some(t) = config.tracking.as_mut() {
        t.tracker = msc::tracker_config(doppler);
    }
    let (reports, _) = simulate::run(&scenario, minutes, config, &[])?;
    Ok(target_errors(s, &reports))
}

/// The errors of the track that holds the target (the one acquired nearest it), scan by
/// scan from its acquisition.
fn target_errors(s: &TestScenario, reports: &[TrackReport]) -> RunErrors {
    let near = |r: &TrackReport| {
        let o = s.offset(r.time_s);
        (r.offset_m[0] - o[0]).hypot(r.offset_m[1] - o[1])
    };
    let Some(first) = reports.iter().filter(|r| near(r) < 500.0).min_by(|a, b| a.acquired_s.total_cmp(&b.acquired_s))
    else {
        return Vec::new();
    };
    let (id, acquired) = (first.id, first.acquired_s);
    let (true_v, own_v) = (s.target_velocity(), s.own_velocity());
    let rel_v = [true_v[0] - own_v[0], true_v[1] - own_v[1]];
    reports
        .iter()
        .filter(|r| r.id == first.id && r.acquired_s == acquired)
        .map(|r| {
            (r.id == id && r.state != TrackState::Dropped).then(|| msc::errors(r, s.offset(r.time_s), rel_v, true_v))
        })
        .collect()
}

/// Runs `jobs` on the machine's cores, results in order.
fn parallel<T: Send>(jobs: Vec<Box<dyn FnOnce() -> T + Send + '_>>) -> Vec<T> {
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).max(1);
    let queue = std::sync::Mutex::new(jobs.into_iter().enumerate().collect::<Vec<_>>());
    let results = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let Some((i, job)) = queue.lock().ok().and_then(|mut q| q.pop()) else { break };
                    let out = job();
                    if let Ok(mut r) = results.lock() {
                        r.push((i, out));
                    }
                }
            });
        }
    });
    let mut results = results.into_inner().unwrap_or_default();
    results.sort_by_key(|(i, _)| *i);
    results.into_iter().map(|(_, r)| r).collect()
}

/// Runs the benchmark; `progress(done, total)` after each scenario and mode.
pub fn run(config: BenchTrackConfig, mut progress: impl FnMut(u64, u64)) -> Result<BenchTrack, String> {
    let total = SCENARIOS.len() as u64 * 2;
    let mut scenarios = Vec::new();
    for (i, s) in SCENARIOS.iter().enumerate() {
        let mode = |doppler: bool| {
            let runs: Vec<RunErrors> = (0..config.runs)
                .map(|run| msc::plot_run(s, doppler, 1000 * i as u64 + run as u64, config.minutes))
                .collect();
            figures(s, &runs)
        };
        let plots = [mode(false), mode(true)];
        let video = if config.video_runs > 0 {
            let mut both = Vec::new();
            for doppler in [false, true] {
                let jobs: Vec<Box<dyn FnOnce() -> Result<RunErrors, String> + Send>> = (0..config.video_runs)
                    .map(|run| {
                        let s = *s;
                        Box::new(move || video_run(&s, doppler, 77 + run as u64, config.minutes))
                            as Box<dyn FnOnce() -> Result<RunErrors, String> + Send>
                    })
                    .collect();
                let runs = parallel(jobs).into_iter().collect::<Result<Vec<_>, _>>()?;
                both.push(figures(s, &runs));
                progress(2 * i as u64 + both.len() as u64, total);
            }
            let [a, b]: [Figures; 2] = both.try_into().map_err(|_| "two modes".to_string())?;
            Some([a, b])
        } else {
            progress(2 * i as u64 + 2, total);
            None
        };
        scenarios.push(ScenarioFigures { scenario: *s, plots, video });
    }
    Ok(BenchTrack {
        config,
        scenarios,
        passing: [Passing::Crossing, Passing::Overtaking]
            .map(|p| [msc::passing_swaps(config.runs, false, p), msc::passing_swaps(config.runs, true, p)]),
        turn_s: [msc::turn_follow_s(config.runs, false), msc::turn_follow_s(config.runs, true)],
        cost_100: msc::cost_share(100),
    })
}

fn cell(v: f64) -> String {
    if v.is_finite() { format!("{v:.2}") } else { "—".into() }
}

fn settle(v: Option<f64>) -> String {
    v.map_or("never".into(), |s| format!("{s:.0} s"))
}

impl BenchTrack {
    /// The figures as Markdown tables (what docs/BENCHMARKS.md holds).
    pub fn text(&self) -> String {
        let mut out = String::new();
        let header = format!("| scenario, mode | {} |\n|---|{}\n", msc::ERROR_NAMES.join(" | "), "---|".repeat(6));
        for (label, pick) in [("1 minute", 0usize), ("3 minutes", 1)] {
            out += &format!("\n95th-percentile errors {label} after acquisition (limit in brackets):\n\n{header}");
            for (i, sf) in self.scenarios.iter().enumerate() {
                let limits = msc::limits(&sf.scenario);
                let limit = if pick == 0 { limits.0 } else { limits.1 };
                let mut rows = vec![("plots", &sf.plots)];
                if let Some(v) = &sf.video {
                    rows.push(("video", v));
                }
                for (level, figs) in rows {
                    for (m, f) in ["no Doppler", "Doppler"].iter().zip(figs.iter()) {
                        let v = if pick == 0 { f.at_1min } else { f.at_3min };
                        let cells: Vec<String> = (0..6)
                            .map(|e| {
                                let mark = if v[e] <= limit[e] { "" } else { " ✗" };
                                let lim =
                                    if limit[e].is_finite() { format!(" ({})", cell(limit[e])) } else { String::new() };
                                format!("{}{lim}{mark}", cell(v[e]))
                            })
                            .collect();
                        out += &format!("| {} {level} {m} ({} runs) | {} |\n", i + 1, f.runs, cells.join(" | "));
                    }
                }
            }
        }
        out += &format!(
            "\nSeconds after acquisition from which the 95th percentile stays inside its 3-minute limit:\n\n{header}"
        );
        for (i, sf) in self.scenarios.iter().enumerate() {
            let mut rows = vec![("plots", &sf.plots)];
            if let Some(v) = &sf.video {
                rows.push(("video", v));
            }
            for (level, figs) in rows {
                for (m, f) in ["no Doppler", "Doppler"].iter().zip(figs.iter()) {
                    let cells: Vec<String> = f.settles_s.iter().map(|s| settle(*s)).collect();
                    out += &format!("| {} {level} {m} | {} |\n", i + 1, cells.join(" | "));
                }
            }
        }
        let p = &self.passing;
        out += &format!(
            "\nTwo targets passing 150 m apart ({} runs each; swaps, then tracks lost): head on without Doppler {} and {}, with {} and {}; overtaking without {} and {}, with {} and {}.\n\
             60° turn, 95th percentile time to true course within 5°: without Doppler {}, with {}.\n\
             100 tracks at 24 rpm: {:.2} % of one core.\n",
            self.config.runs,
            p[0][0].0,
            p[0][0].1,
            p[0][1].0,
            p[0][1].1,
            p[1][0].0,
            p[1][0].1,
            p[1][1].0,
            p[1][1].1,
            settle(self.turn_s[0]),
            settle(self.turn_s[1]),
            100.0 * self.cost_100
        );
        out
    }

    /// The figures as JSON.
    pub fn json(&self) -> String {
        let arr = |v: &[f64; 6]| {
            format!(
                "[{}]",
                v.iter()
                    .map(|x| if x.is_finite() { format!("{x:.4}") } else { "null".into() })
                    .collect::<Vec<_>>()
                    .join(",")
            )
        };
        let figs = |f: &Figures| {
            let settles: Vec<String> =
                f.settles_s.iter().map(|s| s.map_or("null".into(), |s| format!("{s:.1}"))).collect();
            format!(
                "{{\"runs\":{},\"at_1min\":{},\"at_3min\":{},\"settles_s\":[{}]}}",
                f.runs,
                arr(&f.at_1min),
                arr(&f.at_3min),
                settles.join(",")
            )
        };
        let scenarios: Vec<String> = self
            .scenarios
            .iter()
            .enumerate()
            .map(|(i, sf)| {
                let (one, three) = msc::limits(&sf.scenario);
                let video = sf
                    .video
                    .as_ref()
                    .map_or("null".into(), |v| format!("{{\"no_doppler\":{},\"doppler\":{}}}", figs(&v[0]), figs(&v[1])));
                format!(
                    "{{\"scenario\":{},\"limits_1min\":{},\"limits_3min\":{},\"plots\":{{\"no_doppler\":{},\"doppler\":{}}},\"video\":{video}}}",
                    i + 1,
                    arr(&one),
                    arr(&three),
                    figs(&sf.plots[0]),
                    figs(&sf.plots[1])
                )
            })
            .collect();
        let opt = |v: Option<f64>| v.map_or("null".into(), |s| format!("{s:.1}"));
        let pair =
            |r: [(u32, u32); 2]| format!("{{\"swaps\":[{},{}],\"lost\":[{},{}]}}", r[0].0, r[1].0, r[0].1, r[1].1);
        format!(
            "{{\"errors\":{:?},\"scenarios\":[{}],\"passing\":{{\"runs\":{},\"head_on\":{},\"overtaking\":{}}},\"turn_60_s\":[{},{}],\"cost_100_tracks\":{:.5}}}\n",
            msc::ERROR_NAMES,
            scenarios.join(","),
            self.config.runs,
            pair(self.passing[0]),
            pair(self.passing[1]),
            opt(self.turn_s[0]),
            opt(self.turn_s[1]),
            self.cost_100
        )
    }

    /// Draws each scenario's plot-level curves into `dir` (track_scenario_N.png); the paths.
    pub fn plot(&self, dir: &Path) -> Result<Vec<std::path::PathBuf>, String> {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
        let mut written = Vec::new();
        for (i, sf) in self.scenarios.iter().enumerate() {
            let image =
                super::chart::draw(&sf.plots[0].curve, &sf.plots[1].curve, &msc::limits(&sf.scenario), msc::scan_s());
            let path = dir.join(format!("track_scenario_{}.png", i + 1));
            image.save(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            written.push(path);
        }
        Ok(written)
    }
}
