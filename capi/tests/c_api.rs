//! The C API as a C program uses it: the committed header is what cbindgen makes of the
//! crate today, and a C program (c/render_spokes.c), built with the system C compiler
//! against the library, draws the HALO capture's spokes exactly as the Rust engine does.

use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig};
use radar_ppi::ingest::event::Event;
use radar_ppi::ingest::input::Input;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::{PaletteKind, PpiConfig, Sweep};
use std::path::{Path, PathBuf};
use std::process::Command;

fn crate_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn the_committed_header_is_what_cbindgen_makes() {
    let config = cbindgen::Config::from_file(crate_dir().join("cbindgen.toml")).unwrap();
    let header = crate_dir().join("include/radar_ppi.h");
    let made = cbindgen::generate_with_config(crate_dir(), config).unwrap();
    if std::env::var("UPDATE_SNAPSHOTS").as_deref() == Ok("1") {
        made.write_to_file(&header);
    }
    let mut text = Vec::new();
    made.write(&mut text);
    let committed = std::fs::read(&header).unwrap_or_default();
    assert!(committed == text, "{} is out of date: UPDATE_SNAPSHOTS=1 cargo test -p radar-ppi-capi", header.display());
}

/// The sweeps of the capture's first whole rotation, and the picture the engine draws of
/// them (`size` px, north-up, day palette, CPU reference).
fn rust_picture(capture: &Path, size: u32) -> (Vec<Sweep>, image::RgbaImage) {
    let mut config = PpiConfig::new(size, 1.0, 1);
    config.palette = PaletteKind::Day;
    let setup = DisplaySetup { config, ..DisplaySetup::new(size, DisplayBackend::Cpu) };
    let mut engine = Engine::new(EngineConfig::default()).with_display(setup);
    let mut sweeps = Vec::new();
    for event in Input::open(capture, &AttitudeSigns::default()).unwrap() {
        let sweep = if let Event::Sweep(s) = &event { Some(s.clone()) } else { None };
        let step = engine.push(event).unwrap();
        if step.admitted {
            sweeps.extend(sweep);
        }
        if step.bow.is_some_and(|b| b.rotations >= 1) {
            break;
        }
    }
    engine.finish().unwrap();
    (sweeps, engine.image().unwrap().unwrap())
}

/// The spoke file render_spokes.c reads.
fn spoke_file(sweeps: &[Sweep]) -> Vec<u8> {
    let mut b = b"RPPSPOKE".to_vec();
    b.extend_from_slice(&(sweeps.len() as u32).to_le_bytes());
    for s in sweeps {
        b.extend_from_slice(&s.time_s.to_le_bytes());
        b.extend_from_slice(&s.azimuth_deg.to_le_bytes());
        b.extend_from_slice(&s.heading_deg.unwrap_or(f32::NAN).to_le_bytes());
        b.extend_from_slice(&s.range_m.to_le_bytes());
        b.extend_from_slice(&(s.amplitude.len() as u32).to_le_bytes());
        b.extend_from_slice(&s.amplitude);
    }
    b
}

#[test]
fn a_c_program_draws_the_halo_capture_as_the_rust_engine_does() {
    let capture = crate_dir().join("../../shared/data/navico/halo_and_0183.pcap");
    assert!(capture.exists(), "the Navico capture is needed at {}", capture.display());
    // The C library, beside this test's binary (target/PROFILE/deps/..): built now, since
    // `cargo test` builds the crate for Rust only.
    let exe = std::env::current_exe().unwrap();
    let lib_dir = exe.parent().and_then(|d| d.parent()).unwrap().to_path_buf();
    let mut cargo = Command::new(env!("CARGO"));
    cargo.args(["build", "--locked", "-p", "radar-ppi-capi"]);
    if lib_dir.ends_with("release") {
        cargo.arg("--release");
    }
    let status = cargo.status().unwrap();
    assert!(status.success(), "building the C library failed");
    let so = lib_dir.join("libradar_ppi_capi.so");
    assert!(so.exists(), "the C library is needed at {}", so.display());
    // Removed with everything in it when the test ends, pass or fail.
    let scratch = tempfile::Builder::new().prefix("radar-ppi-capi-").tempdir().unwrap();
    let dir = scratch.path();
    let program = dir.join("render_spokes");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let built = Command::new(&cc)
        .args(["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-o"])
        .arg(&program)
        .arg(crate_dir().join("c/render_spokes.c"))
        .arg("-I")
        .arg(crate_dir().join("include"))
        .arg("-L")
        .arg(&lib_dir)
        .arg(format!("-Wl,-rpath,{}", lib_dir.display()))
        .arg("-lradar_ppi_capi")
        .output()
        .unwrap_or_else(|e| panic!("the system C compiler ({cc}) is needed: {e}"));
    assert!(built.status.success(), "{}", String::from_utf8_lossy(&built.stderr));

    let size = 256;
    let (sweeps, rust) = rust_picture(&capture, size);
    let spokes = dir.join("halo.spokes");
    std::fs::write(&spokes, spoke_file(&sweeps)).unwrap();
    let rgba = dir.join("halo.rgba");
    let run = Command::new(&program).arg(&spokes).arg(size.to_string()).arg(&rgba).output().unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{err}");
    let said = String::from_utf8_lossy(&run.stdout);
    assert!(
        said.contains(&format!("{} spokes, {} drawn, 0 skipped, 1 rotations", sweeps.len(), sweeps.len())),
        "{said}"
    );
    let c = std::fs::read(&rgba).unwrap();
    assert_eq!(c.len(), rust.as_raw().len());
    let same = c.iter().zip(rust.as_raw()).filter(|(a, b)| a == b).count();
    assert!(c == *rust.as_raw(), "{same} of {} bytes the same", c.len());
}

#[test]
fn a_setting_changed_before_the_first_spoke_keeps_the_range_from_the_spokes() {
    use radar_ppi_capi::*;
    let config = RppConfig { size: 64, range_m: 0.0, orientation: RPP_NORTH_UP, palette: RPP_PALETTE_DAY, use_gpu: 0 };
    let mut display = std::ptr::null_mut();
    // SAFETY: the pointers are to locals that outlive the calls; the display is freed once.
    unsafe {
        assert_eq!(rpp_display_new(&config, &mut display), RPP_OK);
        assert_eq!(rpp_set_orientation(display, RPP_HEAD_UP), RPP_OK);
        let samples = [255u8; 32];
        for k in 0..=512 {
            let azimuth = (k % 512) as f32 * 360.0 / 512.0;
            let code = rpp_push_spoke(display, k as f64 * 1e-3, azimuth, f32::NAN, 1000.0, samples.as_ptr(), 32);
            assert_eq!(code, RPP_OK);
        }
        assert_eq!(rpp_push_spoke(display, 1.0, f32::NAN, 0.0, 1000.0, samples.as_ptr(), 32), RPP_ERROR_ARGUMENT);
        let mut rgba = vec![0u8; 64 * 64 * 4];
        assert_eq!(rpp_read_rgba(display, rgba.as_mut_ptr(), rgba.len()), RPP_OK);
        let mut counters = RppCounters::default();
        assert_eq!(rpp_counters(display, &mut counters), RPP_OK);
        rpp_display_free(display);
        // Every spoke drawn, head-up without a heading, at the spokes' own 1000 m: an echo of
        // full strength fills the circle (not a 1 m display with everything beyond its edge).
        assert_eq!((counters.received, counters.drawn, counters.skipped), (513, 513, 0));
        let centre_row: Vec<&[u8]> = rgba[32 * 64 * 4..33 * 64 * 4].chunks(4).collect();
        let echo = centre_row[8];
        assert!(centre_row[4..60].iter().all(|p| *p == echo) && echo[3] == 255, "{centre_row:?}");
        let mut message = [0 as std::ffi::c_char; 256];
        assert!(rpp_last_error(message.as_mut_ptr(), message.len()) > 0, "the NaN spoke's reason");
    }
}

/// A chart plotter's tracking through the C ABI: spokes of one vessel receding at 5 m/s on
/// a bearing of 090° (own ship at rest), tracking enabled with automatic acquisition; after
/// 20 rotations `rpp_tracks` gives one track where the vessel is (within 2 range cells and
/// 1°), at its speed (within 0.5 m/s) and course (within 5°); the alarm calls answer.
#[test]
fn tracks_come_out_through_the_c_api() {
    use radar_ppi_capi::*;
    let config = RppConfig { size: 64, range_m: 0.0, orientation: RPP_NORTH_UP, palette: RPP_PALETTE_DAY, use_gpu: 0 };
    let mut display = std::ptr::null_mut();
    let (spokes, samples, range) = (1024usize, 512usize, 2000.0f32);
    let cell = range as f64 / samples as f64;
    let mut count = 0usize;
    let mut tracks = [RppTrack::default(); 4];
    // SAFETY: the pointers are to locals that outlive the calls; the display is freed once.
    unsafe {
        assert_eq!(rpp_display_new(&config, &mut display), RPP_OK);
        assert_ne!(rpp_tracks(display, tracks.as_mut_ptr(), tracks.len(), &mut count), RPP_OK, "tracking is off");
        assert_eq!(rpp_enable_tracking(display, 1, 926.0, 720.0), RPP_OK);
        assert_eq!(rpp_push_velocity(display, 0.0, 0.0, 0.0), RPP_OK);
        let mut t = 0.0;
        for k in 0..20 * spokes + 1 {
            t = k as f64 * 2.5 / spokes as f64;
            let azimuth = (k % spokes) as f32 * 360.0 / spokes as f32;
            let at = 1000.0 + 5.0 * t;
            let on = (azimuth - 90.0).abs() <= 1.5;
            let amplitude: Vec<u8> = (0..samples)
                .map(|n| if on && ((n as f64 + 0.5) * cell - at).abs() <= 2.0 * cell { 200 } else { 0 })
                .collect();
            assert_eq!(rpp_push_spoke(display, t, azimuth, 0.0, range, amplitude.as_ptr(), samples), RPP_OK);
        }
        assert_eq!(rpp_tracks(display, tracks.as_mut_ptr(), tracks.len(), &mut count), RPP_OK);
        assert_eq!(count, 1, "{:?}", &tracks[..count.min(4)]);
        let tr = tracks[0];
        assert_eq!(tr.state, RPP_TRACK_TRACKING);
        assert!((tr.range_m - (1000.0 + 5.0 * t)).abs() < 2.0 * cell, "{tr:?}");
        assert!((tr.bearing_deg - 90.0).abs() < 1.0 && (tr.speed_mps - 5.0).abs() < 0.5, "{tr:?}");
        assert!((tr.course_deg - 90.0).abs() < 5.0, "{tr:?}");
        let mut alarms = [RppAlarm::default(); 4];
        assert_eq!(rpp_alarms(display, alarms.as_mut_ptr(), alarms.len(), &mut count), RPP_OK);
        assert_eq!(count, 0, "a receding vessel raises no alarm");
        assert_eq!(rpp_acknowledge(display, 0), RPP_OK);
        assert_eq!(rpp_acquire(display, 500.0, 10.0), RPP_OK);
        rpp_display_free(display);
    }
}

/// A plotter asks for north-up with the fall-back (`RPP_AUTO_UP`): spokes without a heading
/// are drawn head-up and `rpp_heading_failed` says so; with a heading it is north-up again;
/// plain `RPP_NORTH_UP` refuses the heading-less spokes instead.
#[test]
fn auto_orientation_falls_back_to_head_up_and_says_so() {
    use radar_ppi_capi::*;
    let run = |orientation: u32| -> (i32, i32, RppCounters) {
        let config = RppConfig { size: 64, range_m: 0.0, orientation, palette: RPP_PALETTE_DAY, use_gpu: 0 };
        let mut display = std::ptr::null_mut();
        let samples = [255u8; 32];
        // SAFETY: the pointers are to locals that outlive the calls; the display is freed once.
        unsafe {
            assert_eq!(rpp_display_new(&config, &mut display), RPP_OK);
            let spoke = |k: u32, heading: f32| {
                let azimuth = (k % 512) as f32 * 360.0 / 512.0;
                rpp_push_spoke(display, k as f64 * 1e-2, azimuth, heading, 1000.0, samples.as_ptr(), 32)
            };
            (0..=512).for_each(|k| assert_eq!(spoke(k, f32::NAN), RPP_OK));
            let failed = rpp_heading_failed(display);
            (513..=1024).for_each(|k| assert_eq!(spoke(k, 45.0), RPP_OK));
            let back = rpp_heading_failed(display);
            let mut counters = RppCounters::default();
            assert_eq!(rpp_counters(display, &mut counters), RPP_OK);
            rpp_display_free(display);
            (failed, back, counters)
        }
    };
    let (failed, back, auto) = run(RPP_AUTO_UP);
    assert_eq!((failed, back, auto.skipped), (1, 0, 0));
    let (failed, _, fixed) = run(RPP_NORTH_UP);
    assert_eq!((failed, fixed.skipped), (0, 513));
}
