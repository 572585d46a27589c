//! The panels round the PPI: the source and display bar on top, the operator's controls on
//! the left (picture, markers, tracking and guard zones), tracks with the selected one's data
//! block and the alarm list, Doppler targets and ship motion on the right, the status bar,
//! and the help overlay.

use crate::app::{MOTION_WINDOW_S, View, ViewerApp};
use crate::feed::Speed;
use crate::scales::{self, Units};
use crate::scope;
use eframe::egui::{self, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoints, Points};
use radar_ppi::motion::{along_azimuth, antenna_velocity};
use radar_ppi::track::{ZoneKind, ZoneReference};
use radar_ppi::{Interpolation, Motion, PaletteKind};

/// Unacknowledged alarms, and a failed heading (dimmed at night, as everything is).
fn alarm_red(app: &ViewerApp) -> egui::Color32 {
    scope::tone(app.settings.palette, egui::Color32::from_rgb(255, 90, 60))
}

/// The keys, for the help overlay (and the README).
pub const KEYS: [(&str, &str); 6] = [
    ("+ / −", "longer / shorter range scale"),
    ("o", "orientation: north-up, head-up, course-up"),
    ("space", "pause / run"),
    ("n", "step one rotation (pauses)"),
    ("h", "this help"),
    ("click", "select a track or target, or acquire one where none is"),
];

pub fn top_bar(app: &mut ViewerApp, ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        let paused = app.paused();
        if ui.button(if paused { "Run" } else { "Pause" }).clicked() {
            app.set_paused(!paused);
        }
        if ui.button("Step").on_hover_text("one rotation, then paused").clicked() {
            app.step();
        }
        if let Some(speed) = app.speed() {
            for s in [Speed::RealTime, Speed::Times4, Speed::Max] {
                if ui.selectable_label(speed == s, s.name()).clicked() {
                    app.set_speed(s);
                }
            }
        }
        ui.separator();
        if ui.button("−").on_hover_text("shorter range").clicked() {
            app.change_range(-1);
        }
        ui.label(RichText::new(scales::range_text(app.settings.units, app.settings.range_m())).strong());
        if ui.button("+").on_hover_text("longer range").clicked() {
            app.change_range(1);
        }
        let s = scales::scale(app.settings.units, app.settings.scale);
        ui.label(format!("rings {}", scales::range_text(app.settings.units, s.ring_m)));
        if app.radar_range_m > 0.0 {
            ui.label(format!("radar {}", scales::range_text(app.settings.units, app.radar_range_m)))
                .on_hover_text("the range the radar itself is set to");
        }
        let metric = app.settings.units == Units::Metric;
        if ui.selectable_label(metric, "km").on_hover_text("metric range scales").clicked() {
            let range = app.settings.range_m();
            app.settings.units = if metric { Units::Nautical } else { Units::Metric };
            app.settings.scale = (0..scales::SCALES)
                .min_by_key(|&k| (scales::scale(app.settings.units, k).range_m - range).abs() as i64)
                .unwrap_or(0);
        }
        ui.separator();
        let drawn = app.heading.orientation_text(app.settings.view.name());
        egui::ComboBox::from_label("Up").selected_text(drawn).show_ui(ui, |ui| {
            for v in [View::NorthUp, View::HeadUp, View::CourseUp] {
                ui.selectable_value(&mut app.settings.view, v, v.name());
            }
        });
        if app.heading.failed {
            ui.label(RichText::new("HEADING FAILED: head-up, bearings relative").strong().color(alarm_red(app)));
        }
        egui::ComboBox::from_label("Colours").selected_text(palette_name(app.settings.palette)).show_ui(ui, |ui| {
            for p in [PaletteKind::Day, PaletteKind::Dusk, PaletteKind::Night] {
                ui.selectable_value(&mut app.settings.palette, p, palette_name(p));
            }
        });
        ui.separator();
        ui.toggle_value(&mut app.settings.show_controls, "Controls").on_hover_text("show or hide the controls");
        ui.toggle_value(&mut app.settings.show_info, "Info").on_hover_text("show or hide tracks, targets, motion");
        ui.toggle_value(&mut app.settings.help, "Help (h)");
    });
}

fn palette_name(p: PaletteKind) -> &'static str {
    match p {
        PaletteKind::Gray => "gray",
        PaletteKind::Day => "day",
        PaletteKind::Dusk => "dusk",
        PaletteKind::Night => "night",
    }
}

pub fn controls(app: &mut ViewerApp, ui: &mut egui::Ui) {
    let s = &mut app.settings;
    ui.heading("Picture");
    ui.add(egui::Slider::new(&mut s.gain, 0..=128).text("Gain threshold"));
    ui.checkbox(&mut s.despeckle, "Remove solitary data");
    ui.add_enabled_ui(s.despeckle, |ui| {
        ui.add(egui::Slider::new(&mut s.despeckle_threshold, 1..=255).text("Level"));
        ui.add(egui::Slider::new(&mut s.n1, 1..=4).text("n1 (inward)"));
        ui.add(egui::Slider::new(&mut s.n2, 1..=4).text("n2 (outward)"));
    });
    ui.label("Between sweeps:");
    ui.horizontal(|ui| {
        for (i, name) in
            [(Interpolation::Linear, "linear"), (Interpolation::Hold, "hold"), (Interpolation::Average, "average")]
        {
            ui.radio_value(&mut s.interpolation, i, name);
        }
    });
    ui.add(egui::Slider::new(&mut s.trails_s, 0.0..=30.0).text("Trails (s)").suffix(" s"));
    ui.horizontal(|ui| {
        ui.label("Motion:").on_hover_text("true trails and true motion need north-up or course-up");
        // The standard's names: relative motion with relative or true trails, true motion.
        for (m, name, what) in [
            (Motion::Relative, "RM(R)", "relative motion, relative trails"),
            (Motion::TrueTrails, "RM(T)", "relative motion, true trails"),
            (Motion::True, "TM", "true motion: own ship moves across the picture"),
        ] {
            ui.radio_value(&mut s.motion, m, name).on_hover_text(what);
        }
    });
    ui.checkbox(&mut s.doppler_overlay, "Doppler overlay");
    ui.separator();
    ui.heading("Markers");
    let range = s.range_m();
    let unit = app.heading.bearing_unit(app.ownship.heading_deg.is_some());
    let heading = app.ownship.heading_deg;
    for k in 0..2 {
        ui.horizontal(|ui| {
            let e = &mut s.ebl[k];
            ui.checkbox(&mut e.on, format!("EBL{}", k + 1));
            let was = e.relative;
            ui.toggle_value(&mut e.relative, "R").on_hover_text("bearing relative to the bow");
            // The line stays where it is: its bearing is read the other way.
            if let (true, Some(h)) = (e.relative != was, heading) {
                e.value = scales::wrap360(if e.relative { e.value - h } else { e.value + h });
            }
            let mut float = e.origin.is_some();
            if ui
                .toggle_value(&mut float, "F")
                .on_hover_text("floating origin: right-click the picture to place it")
                .changed()
            {
                e.origin = float.then_some([0.0, 0.0]);
            }
            let shown = if e.relative { "°R" } else { unit };
            // Narrower than the others: the row holds the R and F switches too.
            ui.spacing_mut().slider_width = 40.0;
            ui.add_enabled(e.on, egui::Slider::new(&mut e.value, 0.0..=359.9).text(shown));
        });
    }
    for k in 0..2 {
        ui.horizontal(|ui| {
            ui.checkbox(&mut s.vrm[k].on, format!("VRM{}", k + 1));
            // A range the user set stays when the scale changes (MSC.192(79)): the slider
            // keeps a value beyond it, the picture just does not reach it.
            // In the scale's own unit (NM, or km), as the range scale reads.
            let units = s.units;
            let slider = egui::Slider::new(&mut s.vrm[k].value, 0.0..=range)
                .clamping(egui::SliderClamping::Edits)
                .custom_formatter(move |v, _| scales::range_text(units, v))
                .custom_parser(move |t| scales::parse_range(units, t));
            ui.add_enabled(s.vrm[k].on, slider.text("range"));
        });
    }
}

pub fn tracking_controls(app: &mut ViewerApp, ui: &mut egui::Ui) {
    let t = &mut app.settings.tracking;
    ui.heading("Tracking");
    ui.checkbox(&mut t.auto_acquire, "Acquire automatically");
    ui.add(egui::Slider::new(&mut t.vector_min, 1.0..=30.0).text("Vectors (min)"));
    ui.horizontal(|ui| {
        ui.radio_value(&mut t.true_vectors, true, "true");
        ui.radio_value(&mut t.true_vectors, false, "relative");
        ui.checkbox(&mut t.past_positions, "past positions");
    });
    ui.add(egui::Slider::new(&mut t.cpa_limit_nm, 0.1..=3.0).text("CPA limit (NM)"));
    ui.add(egui::Slider::new(&mut t.tcpa_limit_min, 1.0..=30.0).text("TCPA limit (min)"));
    for (k, (on, z)) in t.zones.iter_mut().enumerate() {
        ui.checkbox(on, format!("Guard zone {}", k + 1));
        ui.add_enabled_ui(*on, |ui| {
            let mut inner = z.inner_m / 1852.0;
            let mut outer = z.outer_m / 1852.0;
            ui.add(egui::Slider::new(&mut inner, 0.0..=12.0).text("inner NM"));
            ui.add(egui::Slider::new(&mut outer, 0.1..=12.0).text("outer NM"));
            ui.add(egui::Slider::new(&mut z.from_deg, 0.0..=359.0).text("from °"));
            ui.add(egui::Slider::new(&mut z.to_deg, 0.0..=359.0).text("to °"));
            z.inner_m = inner.min(outer - 0.05).max(0.0) * 1852.0;
            z.outer_m = outer * 1852.0;
            let mut bow = z.reference == ZoneReference::Bow;
            let mut exclude = z.kind == ZoneKind::Exclusion;
            ui.horizontal(|ui| {
                ui.checkbox(&mut bow, "from the bow");
                ui.checkbox(&mut exclude, "exclusion");
            });
            z.reference = if bow { ZoneReference::Bow } else { ZoneReference::North };
            z.kind = if exclude { ZoneKind::Exclusion } else { ZoneKind::Acquisition };
        });
    }
}

/// The tracks table, the selected track's data block, and the alarm list.
pub fn tracks(app: &mut ViewerApp, ui: &mut egui::Ui) {
    ui.heading("Tracks");
    track_table(app, ui);
    data_block(app, ui);
    ui.horizontal(|ui| {
        if ui.add_enabled(app.selected_track.is_some(), egui::Button::new("Cancel track")).clicked() {
            app.cancel_tracks(false);
        }
        if ui.button("Cancel all").clicked() {
            app.cancel_tracks(true);
        }
    });
    if let Some(n) = &app.notice {
        ui.label(RichText::new(n).color(alarm_red(app)));
    }
    alarm_list(app, ui);
}

/// A row a track: number (click to select), state, range, bearing, course, speed, CPA, TCPA.
fn track_table(app: &mut ViewerApp, ui: &mut egui::Ui) {
    let units = app.settings.units;
    let mut clicked = None;
    egui::ScrollArea::vertical().id_salt("tracks").max_height(150.0).show(ui, |ui| {
        egui::Grid::new("track table").striped(true).num_columns(8).spacing([8.0, 2.0]).show(ui, |ui| {
            for h in ["no", "state", "range", "brg °", "crs °", "spd kn", "CPA NM", "TCPA min"] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            for t in &app.tracks {
                if ui.selectable_label(app.selected_track == Some(t.id), format!("{:02}", t.id)).clicked() {
                    clicked = Some(t.id);
                }
                ui.label(t.state.name());
                ui.label(scales::range_text(units, t.range_m));
                ui.label(format!("{:05.1}", t.bearing_deg));
                ui.label(format!("{:05.1}", t.course_deg));
                ui.label(scales::knots(t.speed_mps));
                ui.label(format!("{:.2}", t.cpa_m / 1852.0));
                ui.label(format!("{:.1}", t.tcpa_s / 60.0));
                ui.end_row();
            }
        });
    });
    if let Some(id) = clicked {
        app.selected_track = Some(id);
    }
}

/// The selected track's data, on one line, or how to get tracks.
fn data_block(app: &ViewerApp, ui: &mut egui::Ui) {
    let units = app.settings.units;
    if let Some(t) = app.selected_track.and_then(|id| app.tracks.iter().find(|t| t.id == id)) {
        let text = format!(
            "Track {:02} {}: {} {:05.1}{}, course {:05.1}° {} kn, CPA {:.2} NM in {:.1} min",
            t.id,
            t.state.name(),
            scales::range_text(units, t.range_m),
            t.bearing_deg,
            app.heading.bearing_unit(app.ownship.heading_deg.is_some()),
            t.course_deg,
            scales::knots(t.speed_mps),
            t.cpa_m / 1852.0,
            t.tcpa_s / 60.0
        );
        ui.label(RichText::new(text).strong());
    } else if app.tracks.is_empty() {
        ui.label("No tracks: click an echo to acquire it, or set a guard zone.");
    }
}

/// The alarms, newest first, unacknowledged in red with their Ack; Ack all. The heading's
/// (lost, back) come first: the picture's orientation depends on them.
fn alarm_list(app: &mut ViewerApp, ui: &mut egui::Ui) {
    let red = alarm_red(app);
    ui.horizontal(|ui| {
        let open = app.alarms.iter().filter(|a| !a.acknowledged).count() + app.heading.unacknowledged();
        ui.label(RichText::new(format!("Alarms ({open} unacknowledged)")).strong());
        if ui.add_enabled(open > 0, egui::Button::new("Ack all")).clicked() {
            app.acknowledge(None);
            app.heading.acknowledge_all();
        }
    });
    let mut ack = None;
    egui::ScrollArea::vertical().id_salt("alarms").max_height(80.0).show(ui, |ui| {
        for h in app.heading.alarms.iter_mut().rev() {
            ui.horizontal(|ui| {
                let text = RichText::new(format!("{:>7.1} s  HDG: {}", h.change.t_s, h.change));
                ui.label(if h.acknowledged { text } else { text.color(red) });
                if !h.acknowledged && ui.small_button("Ack").clicked() {
                    h.acknowledged = true;
                }
            });
        }
        for a in app.alarms.iter().rev() {
            ui.horizontal(|ui| {
                let text = format!("{:>7.1} s  {:02} {}: {}", a.time_s, a.track, a.kind.name(), a.detail);
                let text = match a.acknowledged {
                    true => RichText::new(text),
                    false => RichText::new(text).color(red),
                };
                ui.label(text);
                if !a.acknowledged && ui.small_button("Ack").clicked() {
                    ack = Some(a.serial);
                }
            });
        }
    });
    if ack.is_some() {
        app.acknowledge(ack);
    }
}

pub fn targets(app: &mut ViewerApp, ui: &mut egui::Ui) {
    ui.heading("Targets");
    if let Some(note) = &app.doppler_note {
        ui.label(RichText::new(format!("Doppler n/a: {note}")).small());
    }
    let na = app.doppler_note.is_some();
    ui.checkbox(&mut app.show_invalid, "Show invalid estimates (land, low SQI)");
    egui::ScrollArea::vertical().id_salt("targets").max_height(220.0).show(ui, |ui| {
        egui::Grid::new("target table").striped(true).num_columns(8).spacing([8.0, 2.0]).show(ui, |ui| {
            for h in ["id", "range", "brg °", "raw kn", "comp kn", "gnd kn", "SQI", "comp."] {
                ui.label(RichText::new(h).strong());
            }
            ui.end_row();
            let mut clicked = None;
            let shown = app.targets.values().filter(|t| {
                t.valid
                    || app.show_invalid
                    || app.selected == Some(t.id)
                    || t.id >= radar_ppi::doppler::processor::OPERATOR_IDS
            });
            for t in shown {
                let selected = app.selected == Some(t.id);
                if ui.selectable_label(selected, scales::target_name(t.id)).clicked() {
                    clicked = Some(t.id);
                }
                ui.label(scales::range_text(app.settings.units, t.range_m));
                ui.label(format!("{:05.1}", t.bearing_deg));
                let v = |x: f64| if na || !t.valid { "n/a".to_string() } else { scales::knots(x) };
                ui.label(v(t.v_raw_mps));
                ui.label(v(t.v_comp_mps));
                ui.label(v(t.v_ground_mps));
                ui.label(if t.sqi.is_nan() { "n/a".to_string() } else { format!("{:.2}", t.sqi) });
                ui.label(t.compensation.name()).on_hover_text(t.reason.clone().unwrap_or_default());
                ui.end_row();
            }
            if let Some(id) = clicked {
                app.selected = Some(id);
            }
        });
    });
    if app.targets.is_empty() {
        ui.label(if na {
            "No Doppler for this input: click the PPI to mark a position."
        } else {
            "Click an echo to acquire it."
        });
    }
}

/// The motion plots' series colours (egui_plot's own are too bright at night).
const SERIES: [egui::Color32; 4] = [
    egui::Color32::from_rgb(220, 80, 60),
    egui::Color32::from_rgb(70, 130, 220),
    egui::Color32::from_rgb(140, 180, 60),
    egui::Color32::from_rgb(190, 90, 200),
];

pub fn motion(app: &ViewerApp, ui: &mut egui::Ui) {
    let c = SERIES.map(|s| scope::tone(app.settings.palette, s));
    ui.heading("Ship motion");
    let now = app.attitude.back().map_or(0.0, |a| a.t_s);
    let from = now - MOTION_WINDOW_S;
    let raw_roll: Vec<[f64; 2]> = app.attitude.iter().map(|a| [a.t_s - now, a.roll_deg]).collect();
    let raw_pitch: Vec<[f64; 2]> = app.attitude.iter().map(|a| [a.t_s - now, a.pitch_deg]).collect();
    // The interpolated curve the compensation uses, at 10 Hz.
    let steps = (MOTION_WINDOW_S * 10.0) as usize;
    let curve: Vec<(f64, radar_ppi::motion::Attitude)> = (0..=steps)
        .filter_map(|i| {
            let t = from + i as f64 / 10.0;
            app.series.at(t).map(|a| (t - now, a))
        })
        .collect();
    motion_plot("attitude", 130.0).show(ui, |p| {
        p.line(Line::new("roll °", curve.iter().map(|(t, a)| [*t, a.roll_deg]).collect::<PlotPoints>()).color(c[0]));
        p.line(Line::new("pitch °", curve.iter().map(|(t, a)| [*t, a.pitch_deg]).collect::<PlotPoints>()).color(c[1]));
        p.points(Points::new("roll readings", raw_roll).radius(2.0).color(c[2]));
        p.points(Points::new("pitch readings", raw_pitch).radius(2.0).color(c[3]));
    });
    // The antenna's velocity about the centre of gravity (body axes), and towards the
    // selected target.
    let velocity: Vec<(f64, glam::DVec3)> = (0..=steps)
        .filter_map(|i| {
            let t = from + i as f64 / 10.0;
            antenna_velocity(&app.series, app.lever_arm, t, 0.05).map(|v| (t - now, v))
        })
        .collect();
    let target_azimuth = app.selected.and_then(|id| app.targets.get(&id)).map(|t| t.azimuth_deg);
    motion_plot("antenna velocity", 110.0).show(ui, |p| {
        p.line(Line::new("vx fwd m/s", velocity.iter().map(|(t, v)| [*t, v.x]).collect::<PlotPoints>()).color(c[0]));
        p.line(Line::new("vy stbd m/s", velocity.iter().map(|(t, v)| [*t, v.y]).collect::<PlotPoints>()).color(c[1]));
        if let Some(az) = target_azimuth {
            let along: PlotPoints = velocity.iter().map(|(t, v)| [*t, along_azimuth(*v, az)]).collect();
            p.line(Line::new("towards selected m/s", along).color(c[2]));
        }
    });
    // The state of the latest scan (the same for all its targets), and why, when it is not
    // applied.
    let latest = app.targets.values().filter(|r| r.valid).max_by(|a, b| a.time_s.total_cmp(&b.time_s));
    match (latest, &app.doppler_note) {
        (_, Some(note)) => ui.label(format!("Compensation: n/a ({note})")),
        (Some(r), None) => {
            let why = r.reason.as_ref().filter(|_| !r.compensation.applies()).map(|m| format!(" — {m}"));
            ui.label(format!("Compensation: {}{}", r.compensation.name(), why.unwrap_or_default()))
        }
        (None, None) => ui.label("Compensation: waiting for the first scan"),
    };
    let a = app.lever_arm;
    ui.label(format!("Lever arm (x fwd, y stbd, z down): ({:.1}, {:.1}, {:.1}) m", a.x, a.y, a.z));
}

/// A plot of the last `MOTION_WINDOW_S` seconds (time axis in seconds before now), fixed in
/// place.
fn motion_plot(id: &str, height: f32) -> Plot<'_> {
    Plot::new(id).height(height).x_axis_label("s").legend(Legend::default()).allow_drag(false).allow_zoom(false)
}

pub fn status_bar(app: &ViewerApp, ui: &mut egui::Ui) {
    ui.horizontal(|ui| {
        ui.label(format!("GPU: {}", app.adapter.split(" (").next().unwrap_or(&app.adapter)));
        ui.separator();
        ui.label(format!("{:.0} spokes/s", app.stats.spokes_per_s));
        ui.separator();
        if app.live() {
            ui.label(format!("frame {:.1} ms", app.stats.frame_ms));
            // Once a replay has ended there is nothing to lag behind.
            if !app.finished {
                ui.separator();
                ui.label(format!("lag {:.2} s", app.stats.lag_s));
            }
        } else {
            ui.label("clocked by frames");
        }
        ui.separator();
        ui.label(format!("dropped {}", app.dropped_sweeps() + app.ingest_bad)).on_hover_text(&app.ingest_summary);
        if let Some(radar) = &app.radar {
            ui.separator();
            ui.label(radar);
        }
        if let Some((range, bearing)) = app.cursor {
            ui.separator();
            let unit = app.heading.bearing_unit(app.ownship.heading_deg.is_some());
            ui.label(format!("cursor {} {bearing:05.1}{unit}", scales::range_text(app.settings.units, range)));
        }
        // Each as soon as it is known, whatever its source (the spokes' own heading included).
        if app.heading.failed {
            ui.separator();
            ui.colored_label(alarm_red(app), "HDG FAIL");
        } else if let Some(h) = app.ownship.heading_deg {
            ui.separator();
            let north = if app.heading.north == Some(radar_ppi::engine::North::Magnetic) { "°M" } else { "°T" };
            ui.label(format!("HDG {h:05.1}{north}"));
        }
        if let (Some(c), Some(s)) = (app.ownship.course_deg, app.ownship.speed_mps) {
            ui.label(format!("COG {c:05.1}° SOG {:.1} kn", s / scales::KNOT));
        }
        if app.finished {
            ui.separator();
            ui.label("end of input");
        }
        if let Some(e) = &app.error {
            ui.separator();
            ui.colored_label(alarm_red(app), e);
        }
    });
}

/// The keys, over the PPI's top-left corner: never over the controls.
pub fn help(app: &mut ViewerApp, ctx: &egui::Context, ppi: egui::Rect) {
    let mut open = app.settings.help;
    let window = egui::Window::new("Keys").open(&mut open).collapsible(false).resizable(false);
    window.fixed_pos(ppi.left_top() + egui::vec2(8.0, 8.0)).show(ctx, |ui| {
        egui::Grid::new("keys").show(ui, |ui| {
            for (key, what) in KEYS {
                ui.label(RichText::new(key).monospace().strong());
                ui.label(what);
                ui.end_row();
            }
        });
    });
    app.settings.help = open;
}
