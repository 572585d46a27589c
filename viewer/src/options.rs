//! `radar-ppi view` options (clap, with the input arguments `radar-ppi` takes too), and the
//! source they name: the default scene (built in, so the viewer runs from anywhere), a
//! scenario file, a recorded input or a radar live on UDP — opened, with its first rotation
//! read, before any window exists, so a bad input is a plain error.

use crate::app::{Clock, FeedInfo, View, ViewerApp};
use crate::feed::{Batch, Feed, LiveFeed, Speed};
use radar_ppi::cli::{InputArgs, ScenarioRun, parse_lever_arm, scenario_input};
use radar_ppi::engine::{DisplayBackend, DisplaySetup, DopplerSetup, Engine, EngineConfig, TrackSetup};
use radar_ppi::gpu::GpuContext;
use radar_ppi::ingest::event::Event;
use radar_ppi::ingest::input::{Input, Poll};
use radar_ppi::ship::ShipModel;
use radar_ppi::track::GuardZone;
use radar_ppi::{PaletteKind, PpiConfig, Scenario};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// The scene `radar-ppi view` shows when given no source (assets/scenarios/bridge.toml).
pub const DEFAULT_SCENE: &str = include_str!("../../assets/scenarios/bridge.toml");
/// The ship of the default scene (assets/ships/patrol_boat.obj).
pub const DEFAULT_SHIP: &str = include_str!("../../assets/ships/patrol_boat.obj");

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum SpeedArg {
    #[value(name = "1")]
    One,
    #[value(name = "4")]
    Four,
    Max,
}

/// The operator's window. Without a source it runs the built-in harbour scene live.
///
/// Keys: plus and minus change the range, o the orientation, space pauses, n steps a
/// rotation, h shows the help; a click on the PPI acquires a target.
#[derive(clap::Parser, Clone, Debug)]
#[command(name = "radar-ppi view", version)]
pub struct ViewOptions {
    #[command(flatten)]
    pub input: InputArgs,
    /// How fast a recording or scenario plays.
    #[arg(long, value_enum, default_value = "1")]
    speed: SpeedArg,
    /// The palette (default: the one saved last, else day).
    #[arg(long, value_parser = ["day", "dusk", "night"])]
    palette: Option<String>,
    /// The orientation (default: the one saved last, else north-up).
    #[arg(long, value_parser = ["north-up", "head-up", "course-up"])]
    orientation: Option<String>,
    /// Start from the defaults, not from the settings saved when the viewer last closed.
    #[arg(long)]
    pub fresh: bool,
    /// The ship's outline (and lever arm) from an OBJ model.
    #[arg(long, value_name = "MODEL.obj")]
    pub ship: Option<PathBuf>,
    /// Antenna offset from the centre of gravity (body axes, metres).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_lever_arm, allow_hyphen_values = true)]
    pub lever_arm: Option<glam::DVec3>,
    /// Window size.
    #[arg(long, value_name = "WxH", default_value = "1280x800", value_parser = parse_window)]
    pub window: WindowSize,
    /// Write the window to this PNG after --frames frames, and exit.
    #[arg(long, value_name = "OUT.png")]
    pub screenshot: Option<PathBuf>,
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u64).range(1..))]
    pub frames: u64,
    /// Print frame statistics at exit (after --frames frames).
    #[arg(long)]
    pub stats: bool,
    /// Acquire every echo automatically (else by a click, and in guard zones).
    #[arg(long)]
    pub auto_acquire: bool,
    /// A guard zone set from the start, up to two (as `radar-ppi track --guard`).
    #[arg(long, value_name = "INNER_M,OUTER_M,FROM_DEG,TO_DEG[,true][,exclude]", value_parser = GuardZone::parse)]
    pub guard: Vec<GuardZone>,
    /// CPA alarm limit, nautical miles.
    #[arg(long, value_name = "NM", default_value_t = 0.5, value_parser = limit)]
    pub cpa_limit: f64,
    /// TCPA alarm limit, minutes.
    #[arg(long, value_name = "MIN", default_value_t = 12.0, value_parser = limit)]
    pub tcpa_limit: f64,
}

/// An alarm limit: a number from 0 to 100.
fn limit(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if (0.0..=100.0).contains(&v) => Ok(v),
        _ => Err(format!("expected a number from 0 to 100, got {text}")),
    }
}

/// A window size in points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowSize(pub [f32; 2]);

fn parse_window(text: &str) -> Result<WindowSize, String> {
    let (w, h) = text.split_once('x').ok_or("expected WxH")?;
    match (w.parse::<f32>(), h.parse::<f32>()) {
        // Beyond 16384 points no GPU has a surface that large.
        (Ok(w), Ok(h)) if (320.0..=16384.0).contains(&w) && (240.0..=16384.0).contains(&h) => Ok(WindowSize([w, h])),
        _ => Err("expected WxH from 320x240 to 16384x16384".into()),
    }
}

impl ViewOptions {
    /// The options from the arguments after `radar-ppi view`.
    pub fn parse(args: &[String]) -> Result<Self, clap::Error> {
        use clap::Parser;
        Self::try_parse_from(std::iter::once("radar-ppi view".to_string()).chain(args.iter().cloned()))
    }

    pub fn speed(&self) -> Speed {
        match self.speed {
            SpeedArg::One => Speed::RealTime,
            SpeedArg::Four => Speed::Times4,
            SpeedArg::Max => Speed::Max,
        }
    }

    pub fn palette(&self) -> PaletteKind {
        self.palette.as_deref().and_then(|p| p.parse().ok()).unwrap_or(PaletteKind::Day)
    }

    pub fn view(&self) -> View {
        match self.orientation.as_deref() {
            Some("head-up") => View::HeadUp,
            Some("course-up") => View::CourseUp,
            _ => View::NorthUp,
        }
    }

    /// Whether settings are kept between runs: not for a scripted run (a screenshot, the
    /// frame statistics: they must not depend on what an operator left), nor with --fresh.
    pub fn keeps_settings(&self) -> bool {
        !self.fresh && self.screenshot.is_none() && !self.stats
    }

    /// The settings saved last, then what this command line says over them.
    pub fn restore(&self, storage: Option<&dyn eframe::Storage>, settings: &mut crate::app::Settings) {
        let Some(storage) = storage.filter(|_| self.keeps_settings()) else { return };
        crate::saved::restore(storage, settings);
        if self.palette.is_some() {
            settings.palette = self.palette();
        }
        if self.orientation.is_some() {
            settings.view = self.view();
        }
    }

    /// The source (the default scene when none is named), how its Doppler and tracking are
    /// set up, and the ship it is drawn with.
    fn open(&self) -> Result<Opened, String> {
        let ship = match &self.ship {
            Some(p) => Some(radar_ppi::ship::load(p)?),
            None => None,
        };
        if self.input.input.is_some() || self.input.udp.is_some() {
            let lever_arm = self.lever_arm.or(ship.as_ref().map(|s| s.lever_arm));
            let doppler = DopplerSetup::FromInput { lag: 1, lever_arm, threshold: None };
            let tracking = tracking(TrackSetup::default());
            return Ok(Opened { input: self.input.open(ScenarioRun::default())?, doppler, tracking, ship });
        }
        let (scenario, default_ship) = match self.input.load_scenario()? {
            Some(s) => {
                let model = match &s.ownship.ship_model {
                    Some(m) => Some(radar_ppi::ship::load(std::path::Path::new(m))?),
                    None => None,
                };
                (s, model)
            }
            None => (Scenario::parse(DEFAULT_SCENE)?, Some(radar_ppi::ship::parse(DEFAULT_SHIP, "patrol_boat.obj")?)),
        };
        let ship = ship.or(default_ship);
        let lever_arm = self.lever_arm.or(ship.as_ref().map(|s| s.lever_arm));
        let doppler = DopplerSetup::Given(radar_ppi::doppler::simulate::config_for(&scenario, 1, lever_arm));
        let tracking =
            tracking(radar_ppi::track::simulate::engine_config(&scenario, true).tracking.unwrap_or_default());
        let input = scenario_input(scenario, ScenarioRun { rotations: None, iq: true });
        Ok(Opened { input, doppler, tracking, ship })
    }
}

/// The viewer's tracking: by hand and in guard zones until the operator turns automatic
/// acquisition on (sea clutter and land would otherwise fill the screen with candidates).
fn tracking(mut setup: TrackSetup) -> TrackSetup {
    setup.tracker.auto_acquire = false;
    setup
}

/// What `ViewOptions::open` opens.
struct Opened {
    input: Input,
    doppler: DopplerSetup,
    tracking: TrackSetup,
    ship: Option<ShipModel>,
}

/// How long the first rotation from a live radar may take to arrive.
const FIRST_ROTATION_WAIT: Duration = Duration::from_secs(10);

/// A source opened, its first rotation already read (so the PPI is whole from the first
/// frame), with what the viewer is built from.
pub struct Started {
    input: Input,
    first: Vec<Event>,
    doppler: DopplerSetup,
    tracking: TrackSetup,
    ship: Option<ShipModel>,
}

/// Opens the source of `options` and reads its first rotation (before any window, so a bad
/// input is a plain error).
pub fn start(options: &ViewOptions) -> Result<Started, String> {
    let Opened { mut input, doppler, tracking, ship } = options.open()?;
    // An engine of its own tells where the first rotation ends (the window's is built on
    // eframe's device, which does not exist yet).
    let mut probe = Engine::new(EngineConfig { source: options.input.radar, ..Default::default() });
    let mut first = Vec::new();
    let mut sweeps = 0;
    let deadline = Instant::now() + FIRST_ROTATION_WAIT;
    while Instant::now() < deadline {
        let event = match input.poll(Duration::from_millis(50)) {
            Poll::Event(e) => e,
            Poll::Idle => continue,
            Poll::End => break,
        };
        let step = probe.push_ref(&event).map_err(|e| e.to_string())?;
        first.push(event);
        sweeps += step.admitted as usize;
        if step.bow.is_some() {
            break;
        }
    }
    if sweeps == 0 {
        return Err(format!("no sweeps: none in the {}, or none arrived within 10 s", input.kind.name()));
    }
    Ok(Started { input, first, doppler, tracking, ship })
}

/// A viewer for `options` on `render_state`'s device: live, or clocked by frames at
/// `frame_dt_s` of source time per frame when given (tests, reproducible pictures).
pub fn viewer(
    options: &ViewOptions,
    render_state: &eframe::egui_wgpu::RenderState,
    frame_dt_s: Option<f64>,
) -> Result<ViewerApp, String> {
    viewer_of(start(options)?, options, render_state, frame_dt_s)
}

/// `viewer`, for a source already opened: the engine on eframe's device, the first
/// rotation drawn.
pub fn viewer_of(
    started: Started,
    options: &ViewOptions,
    render_state: &eframe::egui_wgpu::RenderState,
    frame_dt_s: Option<f64>,
) -> Result<ViewerApp, String> {
    let Started { input, first, doppler, tracking, ship } = started;
    let gpu = GpuContext::from_device(
        render_state.device.clone(),
        render_state.queue.clone(),
        render_state.adapter.get_info(),
    );
    let adapter = gpu.describe();
    let mut config = PpiConfig::new(512, 1.0, 1);
    config.palette = options.palette();
    // North-up falls back to head-up while the heading has failed, with an alarm.
    let setup = DisplaySetup {
        config,
        range_from_input: true,
        backend: DisplayBackend::Gpu(Box::new(gpu)),
        auto_orientation: true,
    };
    let config = EngineConfig { source: options.input.radar, doppler, tracking: Some(tracking), ..Default::default() };
    let engine = Engine::new(config);
    let mut feed = Feed::new(input, engine.with_display(setup), first);
    let mut batch = Batch::default();
    feed.advance_rotation(&mut batch)?;
    let info = FeedInfo::of(&feed, adapter)?;
    let clock = match frame_dt_s {
        Some(dt_s) => Clock::Frames { feed: Box::new(feed), dt_s, paused: false },
        None => Clock::Live(LiveFeed::start(feed, options.speed())),
    };
    let mut app = ViewerApp::new(render_state, clock, info, ship)?;
    app.settings.palette = options.palette();
    app.settings.view = options.view();
    if options.guard.len() > app.settings.tracking.zones.len() {
        return Err("--guard: at most two zones".into());
    }
    for (slot, zone) in app.settings.tracking.zones.iter_mut().zip(&options.guard) {
        *slot = (true, *zone);
    }
    app.settings.tracking.auto_acquire = options.auto_acquire;
    app.settings.tracking.cpa_limit_nm = options.cpa_limit;
    app.settings.tracking.tcpa_limit_min = options.tcpa_limit;
    app.preload(batch);
    Ok(app)
}
