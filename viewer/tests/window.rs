//! The real window: `radar-ppi view --screenshot OUT --frames N` under Xvfb on lavapipe runs N
//! frames, writes the window's picture and exits 0. Needs xvfb-run; without it the test is a
//! skip, unless RADAR_PPI_REQUIRE_XVFB=1 (CI), where it fails.

use std::path::PathBuf;
use std::process::Command;

fn xvfb() -> bool {
    let found = Command::new("xvfb-run").arg("--help").output().is_ok();
    if !found {
        if std::env::var("RADAR_PPI_REQUIRE_XVFB").as_deref() == Ok("1") {
            panic!("RADAR_PPI_REQUIRE_XVFB=1 but xvfb-run cannot be run");
        }
        eprintln!("SKIPPED, no xvfb-run");
    }
    found
}

#[test]
fn screenshot_after_n_frames_under_xvfb() {
    if !xvfb() {
        return;
    }
    // Removed with the screenshot in it when the test ends, pass or fail.
    let dir = tempfile::Builder::new().prefix("radar-ppi-view-").tempdir().unwrap();
    let out = dir.path().join("view.png");
    // Through `radar-ppi view` when the main binary is beside this one (a workspace build).
    let viewer = PathBuf::from(env!("CARGO_BIN_EXE_radar-ppi-view"));
    let main = viewer.with_file_name("radar-ppi");
    let mut cmd = Command::new("xvfb-run");
    cmd.args(["-a", "-s", "-screen 0 1280x800x24"]);
    if main.exists() {
        cmd.arg(&main).arg("view");
    } else {
        cmd.arg(&viewer);
    }
    let run = cmd.args(["--frames", "12", "--screenshot"]).arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "exit {:?}: {err}", run.status.code());
    let image = image::open(&out).unwrap().to_rgba8();
    assert_eq!(image.dimensions(), (1280, 800));
    // The PPI in the middle: the harbour's land, drawn green-yellow by the day palette.
    let land = image.pixels().filter(|p| p.0[1] > 120 && p.0[2] < 80 && p.0[0] < 200).count();
    assert!(land > 10_000, "{land} land pixels in the screenshot");
}

#[test]
fn bad_options_exit_2_with_the_reason() {
    let run = Command::new(env!("CARGO_BIN_EXE_radar-ppi-view")).args(["--speed", "7"]).output().unwrap();
    assert_eq!(run.status.code(), Some(2));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.starts_with("radar-ppi view: invalid value '7' for '--speed <SPEED>' [possible values: 1, 4, max]"),
        "{err}"
    );
    // The same input arguments as radar-ppi's, and help is an answer.
    let help = Command::new(env!("CARGO_BIN_EXE_radar-ppi-view")).arg("--help").output().unwrap();
    assert_eq!(help.status.code(), Some(0));
    let text = String::from_utf8_lossy(&help.stdout);
    assert!(["--input", "--udp", "--nmea", "--radar", "--attitude-signs"].iter().all(|f| text.contains(f)), "{text}");
    // A missing input is said before any window is opened.
    let run =
        Command::new(env!("CARGO_BIN_EXE_radar-ppi-view")).args(["--input", "/nonexistent.pcap"]).output().unwrap();
    assert_eq!(run.status.code(), Some(1));
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(err.contains("/nonexistent.pcap"), "{err}");
}
