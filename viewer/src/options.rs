//! `radar-ppi view` options, and the source they name: the default scene (built in, so the
//! viewer runs from anywhere), a scenario file, or a recorded input.

use crate::app::{Clock, FeedInfo, View, ViewerApp};
use crate::feed::{Batch, Feed, LiveFeed, Origin, Speed};
use radar_ppi::ingest::input;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::ship::ShipModel;
use radar_ppi::{PaletteKind, Scenario};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::path::PathBuf;

pub const USAGE: &str = "usage:
  radar-ppi view [--scenario FILE | --input FILE [--nmea LOG] | --udp ADDR:PORT[,…] [--interface IP]]
                 [--speed 1|4|max]
                 [--palette day|dusk|night] [--orientation north-up|head-up|course-up]
                 [--ship MODEL.obj] [--lever-arm X,Y,Z] [--window 1280x800]
                 [--screenshot OUT.png --frames N] [--stats --frames N]
  Without a source it runs the built-in harbour scene live. Keys: + - range, o orientation,
  space pause, n step a rotation, h help; click the PPI to acquire a target.";

/// The scene `radar-ppi view` shows when given no source (assets/scenarios/bridge.toml).
pub const DEFAULT_SCENE: &str = include_str!("../../assets/scenarios/bridge.toml");
/// The ship of the default scene (assets/ships/patrol_boat.obj).
pub const DEFAULT_SHIP: &str = include_str!("../../assets/ships/patrol_boat.obj");

pub struct ViewOptions {
    pub scenario: Option<PathBuf>,
    pub input: Option<PathBuf>,
    pub nmea: Option<PathBuf>,
    /// Live: endpoints to listen on, and the interface to join multicast groups on.
    pub udp: Option<Vec<SocketAddrV4>>,
    pub interface: Ipv4Addr,
    pub speed: Speed,
    pub palette: PaletteKind,
    pub view: View,
    pub ship: Option<PathBuf>,
    pub lever_arm: Option<glam::DVec3>,
    pub window: [f32; 2],
    pub screenshot: Option<PathBuf>,
    pub frames: u64,
    /// Print frame statistics at exit (after `frames` frames).
    pub stats: bool,
}

impl ViewOptions {
    pub fn parse(args: &[String]) -> Result<Self, String> {
        let mut o = ViewOptions {
            scenario: None,
            input: None,
            nmea: None,
            udp: None,
            interface: Ipv4Addr::LOCALHOST,
            speed: Speed::RealTime,
            palette: PaletteKind::Day,
            view: View::NorthUp,
            ship: None,
            lever_arm: None,
            window: [1280.0, 800.0],
            screenshot: None,
            frames: 60,
            stats: false,
        };
        let mut it = args.iter();
        while let Some(arg) = it.next() {
            let mut value = || it.next().cloned().ok_or_else(|| format!("{arg} needs a value"));
            match arg.as_str() {
                "--scenario" => o.scenario = Some(value()?.into()),
                "--input" => o.input = Some(value()?.into()),
                "--nmea" => o.nmea = Some(value()?.into()),
                "--udp" => o.udp = Some(radar_ppi::ingest::udp::parse_endpoints(&value()?)?),
                "--interface" => {
                    let v = value()?;
                    o.interface = v.parse().map_err(|e| format!("--interface {v}: {e}"))?;
                }
                "--speed" => {
                    o.speed = match value()?.as_str() {
                        "1" => Speed::RealTime,
                        "4" => Speed::Times4,
                        "max" => Speed::Max,
                        v => return Err(format!("--speed {v}: expected 1|4|max")),
                    }
                }
                "--palette" => o.palette = value()?.parse()?,
                "--orientation" => {
                    o.view = match value()?.as_str() {
                        "north-up" => View::NorthUp,
                        "head-up" => View::HeadUp,
                        "course-up" => View::CourseUp,
                        v => return Err(format!("--orientation {v}: expected north-up|head-up|course-up")),
                    }
                }
                "--ship" => o.ship = Some(value()?.into()),
                "--lever-arm" => {
                    let text = value()?;
                    match radar_ppi::cli::numbers(&text).map_err(|e| format!("--lever-arm {text}: {e}"))?[..] {
                        [x, y, z] => o.lever_arm = Some(glam::DVec3::new(x, y, z)),
                        _ => return Err(format!("--lever-arm {text}: expected X,Y,Z in metres")),
                    }
                }
                "--window" => {
                    let text = value()?;
                    let (w, h) = text.split_once('x').ok_or_else(|| format!("--window {text}: expected WxH"))?;
                    let (w, h) = (w.parse::<f32>(), h.parse::<f32>());
                    match (w, h) {
                        (Ok(w), Ok(h)) if w >= 320.0 && h >= 240.0 => o.window = [w, h],
                        _ => return Err(format!("--window {text}: expected WxH of at least 320x240")),
                    }
                }
                "--screenshot" => o.screenshot = Some(value()?.into()),
                "--stats" => o.stats = true,
                "--frames" => {
                    let v = value()?;
                    o.frames =
                        v.parse().ok().filter(|n| *n > 0).ok_or_else(|| format!("--frames {v}: expected N ≥ 1"))?;
                }
                other => return Err(format!("unknown option {other}")),
            }
        }
        if [o.scenario.is_some(), o.input.is_some(), o.udp.is_some()].iter().filter(|&&b| b).count() > 1 {
            return Err("give one of --scenario, --input or --udp".into());
        }
        if o.nmea.is_some() && o.input.is_none() {
            return Err("--nmea goes with --input".into());
        }
        Ok(o)
    }

    /// The source and the ship it is drawn with.
    pub fn origin(&self) -> Result<(Origin, Option<ShipModel>), String> {
        let ship = match &self.ship {
            Some(p) => Some(radar_ppi::ship::load(p)?),
            None => None,
        };
        if let Some(endpoints) = &self.udp {
            return Ok((Origin::Udp { endpoints: endpoints.clone(), interface: self.interface }, ship));
        }
        if let Some(path) = &self.input {
            let signs = AttitudeSigns::default();
            let mut input = input::open(path, &signs)?;
            if let Some(log) = &self.nmea {
                let extra = input::open(log, &signs)?;
                if extra.kind != input::InputKind::NmeaLog {
                    return Err(format!("--nmea {}: a {}, not an NMEA log", log.display(), extra.kind.name()));
                }
                input.merge(extra);
            }
            return Ok((Origin::Input(Box::new(input)), ship));
        }
        let (scenario, default_ship) = match &self.scenario {
            Some(path) => {
                let s = Scenario::load(path)?;
                let model = match &s.ownship.ship_model {
                    Some(m) => Some(radar_ppi::ship::load(std::path::Path::new(m))?),
                    None => None,
                };
                (s, model)
            }
            None => (Scenario::parse(DEFAULT_SCENE)?, Some(radar_ppi::ship::parse(DEFAULT_SHIP, "patrol_boat.obj")?)),
        };
        Ok((Origin::Scenario(Box::new(scenario)), ship.or(default_ship)))
    }

    /// The lever arm to compensate with: given, or the ship model's, or the source's own.
    pub fn lever_arm(&self, ship: &Option<ShipModel>) -> Option<glam::DVec3> {
        self.lever_arm.or(ship.as_ref().map(|s| s.lever_arm))
    }
}

/// A source opened, its first rotation already read (so the PPI is whole from the first
/// frame), with what the app needs to start.
pub struct Started {
    feed: Feed,
    first: Batch,
    info: FeedInfo,
    ship: Option<ShipModel>,
}

/// Opens the source of `options` (before any window, so a bad input is a plain error).
pub fn start(options: &ViewOptions) -> Result<Started, String> {
    let (origin, ship) = options.origin()?;
    let mut feed = Feed::new(origin, options.lever_arm(&ship))?;
    let mut first = Batch::default();
    feed.advance_rotation(&mut first)?;
    let info = FeedInfo::of(&feed)?;
    Ok(Started { feed, first, info, ship })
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

/// `viewer`, for a source already opened.
pub fn viewer_of(
    started: Started,
    options: &ViewOptions,
    render_state: &eframe::egui_wgpu::RenderState,
    frame_dt_s: Option<f64>,
) -> Result<ViewerApp, String> {
    let Started { feed, first, info, ship } = started;
    let clock = match frame_dt_s {
        Some(dt_s) => Clock::Frames { feed: Box::new(feed), dt_s, paused: false },
        None => Clock::Live(LiveFeed::start(feed, options.speed)),
    };
    let mut app = ViewerApp::new(render_state, clock, info, ship)?;
    app.settings.palette = options.palette;
    app.settings.view = options.view;
    app.preload(first);
    Ok(app)
}
