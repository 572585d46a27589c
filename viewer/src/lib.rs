//! radar-ppi-viewer: the operator's interactive PPI (`radar-ppi view`), on eframe/egui.
//!
//! # How it works
//!
//! The compute pipeline of the `radar-ppi` library renders the PPI into its Rgba8Unorm
//! texture on **eframe's own wgpu device** (`GpuContext::from_device`); that texture is
//! registered with egui's renderer as a native texture and painted in the central panel,
//! so no raster is copied through the CPU per frame. The overlays (range rings, bearing
//! scale, heading line, own ship, EBLs/VRMs, Doppler targets, tracks with their vectors and
//! past positions, guard zones) are egui shapes drawn over it. The engine tracks targets
//! (`radar_ppi::track`); the window shows its reports and alarms and sets its zones.
//!
//! Data comes from a [`feed::Feed`]: the scenario simulated as it goes (sweeps with I/Q,
//! attitude and log readings) or a recorded input replayed, with the Doppler processor run on
//! sweeps that carry I/Q. In the window a [`feed::LiveFeed`] runs it on its own thread, paced
//! by the wall clock (×1, ×4, or as fast as the display takes it), and hands batches of
//! events over a bounded channel; each frame drains what arrived into the PPI. Tests and
//! screenshots clock the feed by frames instead, so what they see is deterministic.
//!
//! A change of range, orientation, despeckle or interpolation builds a new PPI and draws the
//! last rotation (kept in the app) into it at once; palette, gain and trails apply to the
//! running one.
//!
//! Modules: [`app`] (state and the frame), [`scope`] (the PPI and its overlays), [`panels`]
//! (controls, targets, motion, status, help), [`legend`], [`heading`] (a failed or magnetic
//! heading as the operator is told of it), [`saved`] (settings kept between runs), [`feed`],
//! [`scales`], [`options`].

pub mod app;
pub mod feed;
pub mod heading;
pub mod legend;
pub mod options;
pub mod panels;
pub mod saved;
pub mod scales;
pub mod scope;

/// Widths of the side panels, points: with the top and status bars, the PPI of a 1280×800
/// window is at least 740 px across.
const CONTROLS_WIDTH: f32 = 220.0;
const INFO_WIDTH: f32 = 300.0;

use app::ViewerApp;
use eframe::egui;
use radar_ppi::PaletteKind;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

impl ViewerApp {
    /// One frame of the whole screen: keys, new data, panels, the PPI.
    pub fn ui_contents(&mut self, ui: &mut egui::Ui) {
        if self.ctx.is_none() {
            self.ctx = Some(ui.ctx().clone());
        }
        self.frame_tick();
        self.keys(ui.ctx());
        self.update_data();
        self.apply_theme(ui.ctx());
        // Slim bars: the height they leave is the PPI's.
        let bar = egui::Frame::side_top_panel(ui.style()).inner_margin(egui::Margin::symmetric(6, 2));
        egui::Panel::top("source and display").frame(bar).show(ui, |ui| panels::top_bar(self, ui));
        egui::Panel::bottom("status").frame(bar).show(ui, |ui| panels::status_bar(self, ui));
        // Side panels of a fixed width (the PPI does not move as the table fills), narrow
        // enough that at 1280×800 the PPI is 740 px; each collapses from the top bar.
        if self.settings.show_controls {
            egui::Panel::left("controls").exact_size(CONTROLS_WIDTH).show(ui, |ui| {
                ui.spacing_mut().slider_width = 80.0;
                egui::ScrollArea::vertical().id_salt("controls").show(ui, |ui| {
                    panels::controls(self, ui);
                    ui.separator();
                    panels::tracking_controls(self, ui);
                });
            });
        }
        if self.settings.show_info {
            egui::Panel::right("targets and motion").exact_size(INFO_WIDTH).show(ui, |ui| {
                egui::ScrollArea::both().id_salt("right").show(ui, |ui| {
                    panels::tracks(self, ui);
                    legend::legend(self, ui);
                    ui.separator();
                    panels::targets(self, ui);
                    ui.separator();
                    panels::motion(self, ui);
                });
            });
        }
        // No frame: the window's clear colour is the panel's background already, and on a
        // CPU rasteriser every layer of fill costs a pass over the pixels (lavapipe: ~30 %
        // of the frame at 1280×800).
        let ppi = egui::CentralPanel::no_frame().show(ui, |ui| scope::show(self, ui)).response.rect;
        panels::help(self, ui.ctx(), ppi);
    }

    /// The keys of `panels::KEYS`, taken before any widget can see them (space would press
    /// a focused button).
    fn keys(&mut self, ctx: &egui::Context) {
        use egui::{Key, Modifiers};
        let pressed = |key: Key| ctx.input_mut(|i| i.consume_key(Modifiers::NONE, key));
        if pressed(Key::Plus) || pressed(Key::Equals) {
            self.change_range(1);
        }
        if pressed(Key::Minus) {
            self.change_range(-1);
        }
        if pressed(Key::O) {
            self.settings.view = self.settings.view.next();
        }
        if pressed(Key::Space) {
            let paused = self.paused();
            self.set_paused(!paused);
        }
        if pressed(Key::N) {
            self.step();
        }
        if pressed(Key::H) {
            self.settings.help = !self.settings.help;
        }
    }

    /// Day is light around the PPI, dusk and night dark; night dims the text too.
    fn apply_theme(&mut self, ctx: &egui::Context) {
        if self.themed == Some(self.settings.palette) {
            return;
        }
        self.themed = Some(self.settings.palette);
        let mut visuals = match self.settings.palette {
            PaletteKind::Day => egui::Visuals::light(),
            _ => egui::Visuals::dark(),
        };
        if self.settings.palette == PaletteKind::Night {
            // Everything in dim reds no brighter than the picture (scope::NIGHT_MAX_LUMINANCE).
            let text = egui::Color32::from_rgb(200, 80, 45);
            visuals.override_text_color = Some(text);
            for w in [
                &mut visuals.widgets.noninteractive,
                &mut visuals.widgets.inactive,
                &mut visuals.widgets.hovered,
                &mut visuals.widgets.active,
                &mut visuals.widgets.open,
            ] {
                w.fg_stroke.color = text;
                w.bg_stroke.color = scope::tone(PaletteKind::Night, w.bg_stroke.color);
                w.bg_fill = scope::tone(PaletteKind::Night, w.bg_fill);
                w.weak_bg_fill = scope::tone(PaletteKind::Night, w.weak_bg_fill);
            }
            visuals.selection.bg_fill = egui::Color32::from_rgb(90, 25, 10);
            visuals.selection.stroke.color = text;
            visuals.hyperlink_color = text;
            visuals.warn_fg_color = text;
            visuals.error_fg_color = text;
        }
        ctx.set_visuals(visuals);
    }
}

/// `--screenshot FILE --frames N`: after N frames, the window's picture to FILE, then exit.
pub struct Screenshot {
    pub path: PathBuf,
    pub frames: u64,
}

/// `--stats`: frame times and what the display kept up with, printed at exit.
#[derive(Default)]
pub struct FrameStats {
    started: Option<(std::time::Instant, f64)>,
    frame_ms: Vec<f64>,
    last: Option<std::time::Instant>,
    max_lag_s: f64,
    lag_s: Vec<f64>,
}

impl FrameStats {
    fn tick(&mut self, app: &ViewerApp) {
        let now = std::time::Instant::now();
        if let Some(l) = self.last {
            self.frame_ms.push(now.duration_since(l).as_secs_f64() * 1000.0);
        }
        self.last = Some(now);
        if self.started.is_none() {
            self.started = Some((now, app.stats.sweeps as f64));
        }
        self.max_lag_s = self.max_lag_s.max(app.stats.lag_s);
        self.lag_s.push(app.stats.lag_s);
    }

    /// One line: frames, frame time (mean, median, 95th percentile), sweeps drawn per second,
    /// lag behind the schedule (mean of the first and last quarter, max), CPU time per
    /// wall second (from /proc: all threads, so up to the core count).
    pub fn summary(&self, app: &ViewerApp) -> String {
        let mut ms = self.frame_ms.clone();
        ms.sort_by(f64::total_cmp);
        let pick = |q: f64| ms.get(((ms.len() as f64 - 1.0) * q).round() as usize).copied().unwrap_or(0.0);
        let mean = ms.iter().sum::<f64>() / ms.len().max(1) as f64;
        let (wall, sweeps) =
            self.started.map_or((0.0, 0.0), |(t, s)| (t.elapsed().as_secs_f64(), app.stats.sweeps as f64 - s));
        let quarter = (self.lag_s.len() / 4).max(1);
        let avg = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let (early, late) = (
            avg(&self.lag_s[..quarter.min(self.lag_s.len())]),
            avg(&self.lag_s[self.lag_s.len().saturating_sub(quarter)..]),
        );
        format!(
            "view stats: {} frames in {wall:.1} s; frame ms mean {mean:.1} median {:.1} p95 {:.1}; {:.0} sweeps/s drawn; lag s first quarter {early:.3} last quarter {late:.3} max {:.3}; CPU {:.2} s per s",
            ms.len() + 1,
            pick(0.5),
            pick(0.95),
            sweeps / wall.max(1e-9),
            self.max_lag_s,
            cpu_seconds() / wall.max(1e-9),
        )
    }
}

/// CPU time of this process so far (user + system, all threads), from /proc/self/stat.
fn cpu_seconds() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else { return 0.0 };
    // Fields after the command name (which may hold spaces) in parentheses; utime and stime
    // are the 14th and 15th fields, in clock ticks of 1/100 s on Linux.
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = |k: usize| f.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (ticks(11) + ticks(12)) / 100.0
}

/// The eframe application: the viewer, plus the screenshot-and-exit and stats modes.
pub struct Window {
    pub app: ViewerApp,
    pub screenshot: Option<Screenshot>,
    /// With `--stats`, the run ends after this many frames and prints them.
    pub stats: Option<(u64, FrameStats)>,
    frames: u64,
    requested: bool,
    shot: Arc<Mutex<Option<Arc<egui::ColorImage>>>>,
    /// What went wrong writing the screenshot, for main to report.
    pub outcome: Arc<Mutex<Option<Result<(), String>>>>,
    /// Save the settings for the next run (not in a scripted one).
    pub keep_settings: bool,
}

impl Window {
    pub fn new(app: ViewerApp, screenshot: Option<Screenshot>) -> Self {
        Window {
            app,
            screenshot,
            stats: None,
            frames: 0,
            requested: false,
            shot: Default::default(),
            outcome: Default::default(),
            keep_settings: false,
        }
    }
}

impl eframe::App for Window {
    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if self.keep_settings {
            saved::save(storage, &self.app.settings);
        }
    }

    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.app.ui_contents(ui);
        self.frames += 1;
        // The feed runs on: keep frames coming.
        ui.ctx().request_repaint();
        if let Some((frames, stats)) = &mut self.stats {
            stats.tick(&self.app);
            if self.frames == *frames && self.screenshot.is_none() {
                eprintln!("{}", stats.summary(&self.app));
                ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
            }
        }
        let Some(plan) = &self.screenshot else { return };
        if self.frames >= plan.frames && !self.requested {
            self.requested = true;
            let (slot, ctx) = (self.shot.clone(), ui.ctx().clone());
            ui.ctx().request_screenshot(move |image| {
                if let Ok(mut s) = slot.lock() {
                    *s = Some(image);
                }
                ctx.request_repaint();
            });
        }
        let image = self.shot.lock().ok().and_then(|mut s| s.take());
        if let Some(image) = image {
            let [w, h] = image.size;
            let result = image::RgbaImage::from_raw(w as u32, h as u32, image.as_raw().to_vec())
                .ok_or_else(|| "screenshot of the wrong size".to_string())
                .and_then(|img| img.save(&plan.path).map_err(|e| format!("{}: {e}", plan.path.display())));
            if let Ok(mut o) = self.outcome.lock() {
                *o = Some(result);
            }
            if let Some((_, stats)) = &self.stats {
                eprintln!("{}", stats.summary(&self.app));
            }
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }
}
