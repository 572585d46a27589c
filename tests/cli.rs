//! The `radar-ppi` command as a user runs it.

mod common;

use std::process::Command;

fn radar_ppi(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_radar-ppi")).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

fn temp_png(name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("radar-ppi-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name).to_string_lossy().into_owned()
}

fn harbour() -> String {
    common::repo("assets/scenarios/harbour.toml").to_string_lossy().into_owned()
}

#[test]
fn bad_arguments_exit_2_with_a_one_line_reason() {
    for (args, reason) in [
        (vec!["render", "--bogus", "1"], "unknown option --bogus"),
        (vec!["render", "--scenario"], "--scenario needs a value"),
        (vec!["render", "--out", "x.png"], "--scenario or --input is required"),
        (vec!["frobnicate"], "unknown command 'frobnicate'"),
    ] {
        let (code, _, err) = radar_ppi(&args);
        assert_eq!(code, 2, "{args:?}");
        assert_eq!(err.lines().next().unwrap(), format!("radar-ppi: {reason}"), "{args:?}");
    }
    let s = harbour();
    for (flag, value, reason) in [
        ("--orientation", "sideways", "unknown orientation 'sideways'"),
        ("--size", "-5", "--size -5"),
        ("--despeckle", "maybe", "expected on|off"),
        ("--backend", "fpga", "expected gpu|cpu"),
        ("--size", "8", "size must be 16..=4096"),
    ] {
        let (code, _, err) = radar_ppi(&["render", "--scenario", &s, "--out", &temp_png("x.png"), flag, value]);
        assert_eq!(code, 2, "{flag} {value}: {err}");
        assert!(err.lines().next().unwrap().contains(reason), "{flag} {value}: {err}");
    }
}

#[test]
fn a_missing_scenario_names_the_file() {
    let (code, _, err) = radar_ppi(&["render", "--scenario", "no/such.toml", "--out", &temp_png("y.png")]);
    assert_eq!(code, 1);
    assert!(err.contains("no/such.toml"), "{err}");
}

#[test]
fn render_cpu_writes_the_png_and_says_where() {
    let out = temp_png("cpu.png");
    let (code, stdout, err) = radar_ppi(&[
        "render",
        "--scenario",
        &harbour(),
        "--out",
        &out,
        "--size",
        "128",
        "--backend",
        "cpu",
        "--palette",
        "night",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("cpu.png"), "{stdout}");
    let img = image::open(&out).unwrap().to_rgba8();
    assert_eq!(img.dimensions(), (128, 128));
    assert_eq!(img.get_pixel(0, 0).0[3], 0, "outside the circle is transparent");
    assert_eq!(img.get_pixel(64, 64).0[3], 255, "own ship's position is drawn");
}

#[test]
fn render_gpu_names_the_adapter_and_matches_cpu() {
    if common::gpu().is_none() {
        return;
    }
    let (gpu_png, cpu_png) = (temp_png("gpu.png"), temp_png("cpu2.png"));
    let (code, _, err) = radar_ppi(&[
        "render",
        "--scenario",
        &harbour(),
        "--out",
        &gpu_png,
        "--size",
        "128",
        "--verbose",
        "--orientation",
        "head-up",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("adapter:"), "{err}");
    let (code, _, err) = radar_ppi(&[
        "render",
        "--scenario",
        &harbour(),
        "--out",
        &cpu_png,
        "--size",
        "128",
        "--backend",
        "cpu",
        "--orientation",
        "head-up",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(image::open(&gpu_png).unwrap().to_rgba8(), image::open(&cpu_png).unwrap().to_rgba8());
}

#[test]
fn without_an_adapter_render_falls_back_to_the_cpu_and_says_so() {
    let out = temp_png("fallback.png");
    let output = Command::new(env!("CARGO_BIN_EXE_radar-ppi"))
        .args(["render", "--scenario", &harbour(), "--out", &out, "--size", "64"])
        .env("WGPU_ADAPTER_NAME", "no adapter has this name")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{err}");
    assert!(err.contains("rendering with the CPU backend instead"), "{err}");
    assert!(std::path::Path::new(&out).exists());
}

#[test]
fn render_input_draws_a_real_capture_and_refuses_what_it_does_not_know() {
    let capture = common::repo("../shared/data/navico/halo_and_0183.pcap");
    assert!(capture.exists(), "the Navico capture is needed at {}", capture.display());
    let out = temp_png("halo.png");
    let (code, _, err) = radar_ppi(&[
        "render",
        "--input",
        &capture.to_string_lossy(),
        "--out",
        &out,
        "--size",
        "128",
        "--backend",
        "cpu",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("6528 spokes"), "{err}");
    let img = image::open(&out).unwrap().to_rgba8();
    let drawn = img.pixels().filter(|p| p.0[3] == 255).count();
    assert!(drawn > 128 * 128 * 3 / 4 - 500, "{drawn} pixels drawn");
    let (code, _, err) = radar_ppi(&["render", "--input", &harbour(), "--out", &out]);
    assert_eq!(code, 1);
    assert!(err.contains("not a recognised input"), "{err}");
}
