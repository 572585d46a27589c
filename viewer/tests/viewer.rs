//! The viewer, headless (egui_kittest with its wgpu renderer on the same device as the
//! compute pipeline): the main screen as a snapshot, and what an operator does — change the
//! range, turn the orientation, pause and step, acquire and select a target, open the help.
//!
//! The feed is clocked by frames here, so every run sees the same picture. Snapshots live in
//! tests/snapshots; `UPDATE_SNAPSHOTS=1 cargo test -p radar-ppi-viewer` re-blesses them.

use eframe::egui;
use eframe::egui_wgpu::{RenderState, RendererOptions};
use egui_kittest::kittest::Queryable;
use egui_kittest::wgpu::{WgpuTestRenderer, create_render_state, default_wgpu_setup};
use egui_kittest::{Harness, SnapshotOptions};
use radar_ppi_viewer::app::{View, ViewerApp};
use radar_ppi_viewer::options::{ViewOptions, viewer};

/// The harness's device, or None (a skip) without an adapter, unless RADAR_PPI_REQUIRE_GPU=1
/// (CI), where it fails: "skipped" must never pass for "ran".
fn render_state() -> Option<RenderState> {
    if let Err(e) = radar_ppi::gpu::GpuContext::new() {
        if std::env::var("RADAR_PPI_REQUIRE_GPU").as_deref() == Ok("1") {
            panic!("RADAR_PPI_REQUIRE_GPU=1 but {e}");
        }
        eprintln!("SKIPPED, no GPU: {e}");
        return None;
    }
    Some(create_render_state(default_wgpu_setup(), RendererOptions::PREDICTABLE))
}

/// The default scene at `dt_s` of source time a frame, in a 1100×700 window.
fn harness(rs: &RenderState, dt_s: f64, args: &[&str]) -> Harness<'static, ViewerApp> {
    let args: Vec<String> = args.iter().map(|a| a.to_string()).collect();
    let options = ViewOptions::parse(&args).unwrap();
    let app = viewer(&options, rs, Some(dt_s)).unwrap();
    Harness::builder()
        .with_size(egui::vec2(1100.0, 700.0))
        .renderer(WgpuTestRenderer::from_render_state(rs.clone()))
        .build_ui_state(|ui, app: &mut ViewerApp| app.ui_contents(ui), app)
}

/// Frames until the Doppler table has rows (a few rotations), at most `frames`.
fn until_targets(h: &mut Harness<'static, ViewerApp>, frames: usize) {
    for _ in 0..frames {
        h.step();
        if h.state().targets.values().filter(|t| t.valid).count() >= 2 {
            return;
        }
    }
    panic!("no Doppler targets after {frames} frames");
}

#[test]
fn main_screen_snapshot() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.25, &[]);
    until_targets(&mut h, 80);
    h.run_steps(2);
    let app = h.state();
    assert!(app.engine().display().is_some(), "the PPI is drawn");
    assert!(app.stats.sweeps > 2048, "at least a rotation drawn: {}", app.stats.sweeps);
    assert_eq!(app.dropped_sweeps(), 0);
    // The window shows what an operator reads off it.
    for label in ["1.5 NM", "Targets", "Ship motion", "Gain threshold", "clocked by frames"] {
        assert!(h.query_all_by_label_contains(label).next().is_some(), "'{label}' on screen");
    }
    // The radar's own range beside the scale, and a scale that fits it (MSC.192(79) scales).
    let app = h.state();
    let radar = format!("radar {}", radar_ppi_viewer::scales::range_text(app.settings.units, app.radar_range_m));
    assert!(h.query_by_label(&radar).is_some(), "'{radar}' on screen");
    assert!(app.settings.range_m() <= app.radar_range_m * 1.5, "the scale fits the radar's range");
    h.snapshot_options("main_screen", &SnapshotOptions::new().threshold(1.0));
}

#[test]
fn range_keys_and_buttons_change_the_scale() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.1, &[]);
    h.run_steps(2);
    assert_eq!(h.state().settings.range_m(), 1.5 * 1852.0);
    // A VRM the operator set at 1.2 NM stays there through every scale change (MSC.192(79):
    // a range set by the user does not change automatically), though 0.5 NM cannot show it.
    h.state_mut().settings.vrm[0] =
        radar_ppi_viewer::app::Marker { on: true, ..radar_ppi_viewer::app::Marker::new(1.2 * 1852.0) };
    h.key_press(egui::Key::Plus);
    h.run_steps(1);
    assert_eq!(h.state().settings.range_m(), 3.0 * 1852.0, "+ is a longer range");
    assert!(h.query_by_label("3.0 NM").is_some(), "the scale label follows");
    assert!(h.query_by_label("rings 0.50 NM").is_some(), "and the ring spacing is stated");
    h.get_by_label("−").click();
    h.run_steps(2);
    h.get_by_label("−").click();
    h.run_steps(2);
    assert_eq!(h.state().settings.range_m(), 0.75 * 1852.0, "the − button is shorter");
    h.key_press(egui::Key::Minus);
    h.run_steps(1);
    assert_eq!(h.state().settings.range_m(), 0.5 * 1852.0);
    // The PPI was rebuilt for the new range and still has the picture (from its history).
    let engine = h.state().engine();
    let ppi = engine.display().unwrap();
    assert_eq!(ppi.config().display_range_m, 0.5 * 1852.0);
    drop(engine);
    assert_eq!(h.state().settings.vrm[0].value, 1.2 * 1852.0, "the VRM was moved by a scale change");
    let engine = h.state().engine();
    let ppi = engine.display().unwrap();
    let image = ppi.image().unwrap();
    let drawn = image.pixels().filter(|p| p.0[3] == 255).count() as f64;
    assert!(drawn > 0.7 * std::f64::consts::PI / 4.0 * (image.width() as f64).powi(2), "{drawn} pixels");
}

#[test]
fn orientation_key_turns_the_picture_head_up_then_course_up() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.1, &[]);
    h.run_steps(3);
    let heading = h.state().ownship.heading_deg.unwrap();
    assert_eq!(h.state().up_deg(), 0.0);
    h.key_press(egui::Key::O);
    h.run_steps(2);
    assert_eq!(h.state().settings.view, View::HeadUp);
    assert_eq!(h.state().up_deg(), heading, "head-up: the bow is up");
    assert_eq!(h.state().engine().display().unwrap().config().orientation, radar_ppi::Orientation::HeadUp);
    h.key_press(egui::Key::O);
    h.run_steps(2);
    assert_eq!(h.state().settings.view, View::CourseUp);
    // The scene steams 020° at 6 kn: course-up is 020° up.
    assert!((h.state().up_deg() - 20.0).abs() < 0.5, "{}", h.state().up_deg());
    // A point on the screen's up line is at the course's true bearing.
    let scope = h.state().last_scope.unwrap();
    let (_, bearing) = scope.polar(scope.centre - egui::vec2(0.0, scope.radius / 2.0));
    assert!((bearing - 20.0).abs() < 0.5, "{bearing}");
}

#[test]
fn space_pauses_and_n_steps_one_rotation() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.1, &[]);
    h.run_steps(2);
    h.key_press(egui::Key::Space);
    h.run_steps(1);
    assert!(h.state().paused());
    let (sweeps, shown) = (h.state().stats.sweeps, h.state().shown_s);
    h.run_steps(5);
    assert_eq!(h.state().stats.sweeps, sweeps, "nothing arrives while paused");
    h.key_press(egui::Key::N);
    h.run_steps(1);
    let stepped = h.state().stats.sweeps - sweeps;
    // 2048 sweeps a rotation (the step ends at the next pass of the bow).
    assert!((1..=2048).contains(&stepped) && h.state().shown_s > shown, "{stepped} sweeps stepped");
    assert!(h.state().paused(), "a step leaves it paused");
    h.get_by_label("Run").click();
    h.run_steps(2);
    assert!(!h.state().paused());
}

#[test]
fn clicking_acquires_a_target_and_selects_it_in_the_table_and_on_the_ppi() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.25, &["--auto-acquire"]);
    until_targets(&mut h, 80);
    // With automatic acquisition on, the tracker acquires the echoes; a click on a track
    // selects it and shows its data.
    for _ in 0..80 {
        h.step();
        if h.state().tracks.iter().any(|t| t.state == radar_ppi::track::TrackState::Tracking) {
            break;
        }
    }
    let scope = h.state().last_scope.unwrap();
    let (id, pos) = {
        let t = h.state().tracks.iter().find(|t| t.range_m < scope.range_m * 0.9).expect("a track").clone();
        (t.id, scope.point(t.range_m, t.bearing_deg))
    };
    click(&mut h, pos);
    assert_eq!(h.state().selected_track, Some(id));
    h.run_steps(1);
    assert!(h.query_all_by_label_contains(&format!("Track {id:02}")).next().is_some(), "its data block");
    // Click where there is nothing: an operator target is acquired there and selected, and
    // the next scans measure it.
    let at = scope.point(1200.0, 200.0);
    click(&mut h, at);
    let (range, bearing) = h.state().last_scope.unwrap().polar(at);
    assert!((range - 1200.0).abs() < 5.0 && (bearing - 200.0).abs() < 0.5, "the PPI stays put: {range} {bearing}");
    let acquired = h.state().selected.unwrap();
    assert!(acquired >= radar_ppi::doppler::processor::OPERATOR_IDS, "{acquired}");
    for _ in 0..40 {
        h.step();
        if h.state().targets.contains_key(&acquired) {
            break;
        }
    }
    let row = h.state().targets.get(&acquired).expect("the acquired target is measured").clone();
    eprintln!("acquired at {range} m {bearing}°: row at {:.1} m {:.2}°", row.range_m, row.bearing_deg);
    assert!((row.range_m - range).abs() < 30.0 && ((row.bearing_deg - bearing + 540.0) % 360.0 - 180.0).abs() < 2.0);
    // Nothing to track there: within the tracker's three scans the operator is told so.
    for _ in 0..60 {
        if h.state().notice.is_some() {
            break;
        }
        h.step();
    }
    assert!(h.query_by_label_contains("no echo where you clicked").is_some(), "{:?}", h.state().notice);
    // It is in the Doppler table as the operator's first mark; a row clicked there is selected.
    assert!(h.query_by_label("M1").is_some());
    let first = h.state().targets.values().find(|t| t.valid).unwrap().id;
    h.get_by_label(&radar_ppi_viewer::scales::target_name(first)).click();
    h.run_steps(1);
    assert_eq!(h.state().selected, Some(first), "selected from the table");
}

fn click(h: &mut Harness<'static, ViewerApp>, pos: egui::Pos2) {
    h.hover_at(pos);
    for pressed in [true, false] {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
    }
    h.run_steps(1);
}

#[test]
fn help_lists_the_keys() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.1, &[]);
    h.run_steps(1);
    assert!(h.query_by_label("step one rotation (pauses)").is_none());
    h.key_press(egui::Key::H);
    h.run_steps(1);
    for (key, what) in radar_ppi_viewer::panels::KEYS {
        assert!(h.query_by_label(key).is_some() && h.query_by_label(what).is_some(), "{key}: {what}");
    }
    // Over the picture, not over the controls beside it.
    let help = h.get_by_label("step one rotation (pauses)").rect();
    let controls = h.get_all_by_label("Gain threshold").map(|n| n.rect().right()).fold(0.0, f32::max);
    assert!(help.left() > controls, "help at {help:?}, controls to {controls}");
    h.snapshot_options("help", &SnapshotOptions::new().threshold(1.0));
}

fn capture(name: &str) -> String {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/data/navico").join(name);
    assert!(p.exists(), "the Navico capture is needed at {}", p.display());
    p.to_string_lossy().into_owned()
}

#[test]
fn a_capture_replays_with_its_doppler_marks_and_the_table_says_n_a() {
    let Some(rs) = render_state() else { return };
    let vt = capture("halo-velocitytrack-away.pcap.gz");
    // 0.5 s of capture a frame: a rotation (~2 s) every few frames.
    let mut h = harness(&rs, 0.5, &["--input", &vt]);
    h.run_steps(8);
    let app = h.state();
    assert!(app.doppler_note.as_deref().is_some_and(|n| n.contains("no I/Q")), "{:?}", app.doppler_note);
    assert!(app.marks.is_some(), "the radar's own Doppler marks are an overlay");
    assert!(app.stats.sweeps > 2048);
    assert!(h.query_all_by_label_contains("Doppler n/a").next().is_some());
    // The heading comes in the spokes alone (no NMEA log): the status bar shows it.
    assert!(app_heading_shown(&h), "HDG in the status bar");
    // A click marks a position; its velocities say n/a.
    let scope = h.state().last_scope.unwrap();
    click(&mut h, scope.point(scope.range_m / 2.0, 90.0));
    h.run_steps(1);
    assert!(h.query_by_label("M1").is_some());
    assert!(h.query_all_by_label("n/a").count() >= 4, "raw, comp, ground, SQI");
}

#[test]
fn a_live_radar_on_udp_multicast_is_drawn_as_it_arrives() {
    let Some(rs) = render_state() else { return };
    // 150 frames of the HALO capture (4 800 spokes, over two rotations) sent to a group on
    // loopback, as the radar would send them.
    let bytes = std::fs::read(capture("halo_and_0183.pcap")).unwrap();
    let (datagrams, _) = radar_ppi::ingest::capture::parse(&bytes).unwrap();
    let frames: Vec<Vec<u8>> = datagrams
        .into_iter()
        .filter(|d| radar_ppi::ingest::navico::is_spoke_frame(&d.payload))
        .map(|d| d.payload)
        .take(150)
        .collect();
    let group = format!("239.254.52.1:{}", 49_000 + std::process::id() % 1000);
    let to: std::net::SocketAddrV4 = group.parse().unwrap();
    let sender = std::thread::spawn(move || {
        std::thread::sleep(std::time::Duration::from_millis(300));
        let socket = radar_ppi::ingest::udp::multicast_sender(std::net::Ipv4Addr::LOCALHOST).unwrap();
        for f in &frames {
            socket.send_to(f, to).unwrap();
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
    });
    let mut h = harness(&rs, 0.1, &["--udp", &group, "--interface", "127.0.0.1"]);
    sender.join().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(200));
    h.run_steps(3);
    let app = h.state();
    assert_eq!(app.stats.sweeps, 150 * 32, "every spoke sent was drawn");
    assert!(app.ingest_summary.contains("navico: 4800 spokes, 0 bad"), "{}", app.ingest_summary);
    assert!(app.doppler_note.as_deref().is_some_and(|n| n.contains("no I/Q")));
    assert_eq!(app.dropped_sweeps(), 0);
    assert_eq!(app.ownship.heading_deg.map(|h| h.round()), Some(296.0), "north-up from the spokes' heading");
}

/// A window no surface can have (`--window 100000x100000` was accepted, and the device then
/// refused it) is a bad argument, said before any window opens; 16384 points still are.
#[test]
fn an_impossible_window_size_is_a_bad_argument() {
    let args = |w: &str| vec!["--window".to_string(), w.to_string()];
    let err = ViewOptions::parse(&args("100000x100000")).expect_err("refused");
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("16384x16384"), "{err}");
    assert!(ViewOptions::parse(&args("16384x800")).is_ok());
}

/// A guard zone set on the command line acquires what enters it (automatic acquisition off)
/// and raises its alarm in the list; "Ack all" acknowledges it; the relative-vector choice
/// and the zone's switch take effect; "Cancel all" clears the tracks.
#[test]
fn a_guard_zone_alarm_is_listed_acknowledged_and_its_tracks_cancelled() {
    let Some(rs) = render_state() else { return };
    let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/scenarios/arpa.toml");
    let mut h = harness(&rs, 0.5, &["--scenario", scene, "--guard", "1000,4000,20,70"]);
    for _ in 0..120 {
        h.step();
        if h.state().alarms.iter().any(|a| a.kind == radar_ppi::track::AlarmKind::Guard(1)) {
            break;
        }
    }
    let app = h.state();
    assert!(app.alarms.iter().any(|a| !a.acknowledged), "a guard alarm: {:?}", app.alarms);
    // Only what entered the zone (20°–70° off the bow, 1–4 km) was acquired.
    assert!(app.tracks.iter().all(|t| (15.0..75.0).contains(&t.bearing_deg)), "{:?}", app.tracks);
    h.get_by_label("Ack all").click();
    h.run_steps(2);
    assert!(h.state().alarms.iter().all(|a| a.acknowledged));
    h.get_by_label("relative").click();
    h.run_steps(1);
    assert!(!h.state().settings.tracking.true_vectors);
    // The zone turned off, "Cancel all" leaves no track, and none comes back.
    h.get_by_label("Guard zone 1").click();
    h.run_steps(1);
    assert!(!h.state().settings.tracking.zones[0].0);
    h.get_by_label("Cancel all").click();
    h.run_steps(12);
    assert!(h.state().tracks.is_empty(), "{:?}", h.state().tracks);
}

/// A replay that has ended says so in the status bar (instead of a lag that would grow
/// without end), and the picture stays.
#[test]
fn the_end_of_a_replay_is_said() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 5.0, &["--input", &capture("halo-velocitytrack-away.pcap.gz")]);
    for _ in 0..200 {
        if h.state().finished {
            break;
        }
        h.step();
    }
    assert!(h.state().finished, "the capture ended within 1000 s of frames");
    h.run_steps(2);
    assert!(h.query_by_label("end of input").is_some(), "the status bar says the input ended");
    assert!(h.state().engine().display().is_some(), "the picture stays");
}

/// Whether the status bar reads "HDG …°".
fn app_heading_shown(h: &Harness<'static, ViewerApp>) -> bool {
    h.state().ownship.heading_deg.is_some() && h.query_all_by_label_contains("HDG ").next().is_some()
}

/// The BR24 capture has no heading at all: north-up (the default) falls back to head-up at
/// once, says so in red beside the orientation, lists the alarm to acknowledge and reads
/// bearings as relative; the 4G capture's magnetic heading is drawn said to be magnetic.
#[test]
fn a_failed_heading_is_an_alarm_and_a_magnetic_one_is_labelled_magnetic() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.5, &["--input", &capture("br24_davy.pcapng.gz")]);
    h.run_steps(6);
    assert!(h.state().heading.failed);
    assert_eq!(h.state().settings.view, View::NorthUp, "the operator's choice stands");
    assert!(h.query_by_label_contains("HEADING FAILED: head-up, bearings relative").is_some());
    assert!(h.query_by_label_contains("HDG FAIL").is_some());
    assert!(h.query_by_label_contains("HDG: no heading").is_some(), "the alarm is listed");
    assert_eq!(h.state().heading.unacknowledged(), 1);
    h.get_by_label("Ack all").click();
    h.run_steps(2);
    assert_eq!(h.state().heading.unacknowledged(), 0);

    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.5, &["--input", &capture("4g-heading.pcap.gz")]);
    h.run_steps(6);
    assert!(!h.state().heading.failed);
    assert_eq!(h.state().heading.orientation_text("north-up"), "north-up (magnetic)");
    let hdg = format!("HDG {:05.1}°M", h.state().ownship.heading_deg.unwrap());
    assert!(h.query_by_label(&hdg).is_some(), "{hdg} in the status bar");
}

/// The night palette dims everything: no pixel of the whole screen (picture, overlays,
/// symbols, text, plots) brighter than the night palette's own strongest echo
/// (`NIGHT_MAX_LUMINANCE`, relative luminance); and in the day palette the labels on the
/// picture reach WCAG AA contrast (4.5:1) on their backing.
#[test]
fn night_is_all_dim_and_day_labels_are_readable() {
    use radar_ppi_viewer::scope::{NIGHT_MAX_LUMINANCE, luminance, overlay_colour};
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.25, &["--palette", "night"]);
    until_targets(&mut h, 80);
    h.run_steps(2);
    let image = h.render().expect("the screen");
    let (worst, at) = image
        .enumerate_pixels()
        .map(|(x, y, p)| (luminance(egui::Color32::from_rgb(p[0], p[1], p[2])), (x, y)))
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    assert!(worst <= NIGHT_MAX_LUMINANCE, "a pixel of luminance {worst:.3} at {at:?}");
    for palette in [radar_ppi::PaletteKind::Day, radar_ppi::PaletteKind::Dusk, radar_ppi::PaletteKind::Night] {
        let [r, g, b, _] = radar_ppi::palette::palette(palette)[0].to_le_bytes();
        let (text, back) = (luminance(overlay_colour(palette)), luminance(egui::Color32::from_rgb(r, g, b)));
        let contrast = (text.max(back) + 0.05) / (text.min(back) + 0.05);
        assert!(contrast >= 4.5, "{palette:?}: labels at {contrast:.1}:1");
    }
}

/// At 1280×800 with both side panels open the PPI is at least 740 px across; with the
/// controls collapsed it grows no smaller (the picture takes what the panels give up).
#[test]
fn at_1280_by_800_the_ppi_is_740_px_and_panels_collapse() {
    let Some(rs) = render_state() else { return };
    let args: Vec<String> = Vec::new();
    let options = ViewOptions::parse(&args).unwrap();
    let app = viewer(&options, &rs, Some(0.25)).unwrap();
    // The harness keeps an 8 px margin round the app: 16 px more is a 1280×800 window.
    let mut h = Harness::builder()
        .with_size(egui::vec2(1296.0, 816.0))
        .renderer(WgpuTestRenderer::from_render_state(rs.clone()))
        .build_ui_state(|ui, app: &mut ViewerApp| app.ui_contents(ui), app);
    h.run_steps(4);
    let across = 2.0 * h.state().last_scope.unwrap().radius;
    assert!(across >= 740.0, "the PPI is {across} px across: {:?}", h.state().last_scope);
    assert!(h.query_all_by_label("Gain threshold").next().is_some(), "the controls are open");
    h.get_by_label("Controls").click();
    h.run_steps(2);
    assert!(h.query_all_by_label("Gain threshold").next().is_none(), "the controls collapsed");
    assert!(2.0 * h.state().last_scope.unwrap().radius >= across);
}

/// The legend names every symbol the PPI draws.
#[test]
fn the_legend_explains_every_symbol() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.25, &[]);
    h.run_steps(2);
    h.get_by_label("Legend").click();
    h.run_steps(2);
    for what in [
        "own ship, heading line",
        "track acquiring",
        "track, with its true or relative vector",
        "track inside the CPA/TCPA limits (alarm)",
        "track lost",
        "selected track or target",
        "Doppler target approaching 10 kn",
        "operator's mark (clicked, no echo tracked)",
        "EBL1 / VRM1",
        "guard zone",
        "echo, weak to strong",
        "trail (where an echo was)",
    ] {
        assert!(h.query_by_label(what).is_some(), "'{what}' in the legend");
    }
}

/// Presses at `from`, moves to `to` in steps, releases.
fn drag(h: &mut Harness<'static, ViewerApp>, from: egui::Pos2, to: egui::Pos2) {
    let button = |h: &mut Harness<'static, ViewerApp>, pos, pressed| {
        h.event(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        })
    };
    h.hover_at(from);
    button(h, from, true);
    h.run_steps(1);
    for k in 1..=6 {
        h.hover_at(from + (to - from) * (k as f32 / 6.0));
        h.run_steps(1);
    }
    button(h, to, false);
    h.run_steps(1);
}

/// EBLs and VRMs are set by dragging them on the picture; an EBL can read relative to the
/// bow (its line stays put, its bearing reads the other way) and float from another origin.
#[test]
fn markers_are_dragged_on_the_picture_and_ebls_read_true_or_relative() {
    let Some(rs) = render_state() else { return };
    let mut h = harness(&rs, 0.25, &[]);
    h.run_steps(3);
    h.get_by_label("EBL1").click();
    h.get_by_label("VRM1").click();
    h.run_steps(2);
    let scope = h.state().last_scope.unwrap();
    let range = scope.range_m;
    // EBL1 from 045° to 100°, at two thirds of the radius (clear of the VRM at half of it).
    drag(&mut h, scope.point(range * 0.66, 45.0), scope.point(range * 0.66, 100.0));
    let ebl = h.state().settings.ebl[0].value;
    assert!((ebl - 100.0).abs() < 1.0, "EBL1 at {ebl}°");
    // VRM1 from half the range out to 0.8 of it, on a bearing no EBL is on.
    drag(&mut h, scope.point(range * 0.5, 200.0), scope.point(range * 0.8, 200.0));
    let vrm = h.state().settings.vrm[0].value;
    assert!((vrm / range - 0.8).abs() < 0.02, "VRM1 at {vrm} m of {range}");
    // Relative: the line stays on 100° true, its bearing reads 100° − heading.
    let heading = h.state().ownship.heading_deg.unwrap();
    h.get_all_by_label("R").next().unwrap().click(); // EBL1's
    h.run_steps(2);
    let m = h.state().settings.ebl[0];
    assert!(m.relative && (m.value - (100.0 - heading).rem_euclid(360.0)).abs() < 1.0, "{m:?}");
    assert!((m.true_bearing(Some(heading)) - ebl).abs() < 1e-6);
}
