//! The `radar-ppi` command as a user runs it.

mod common;

use std::path::Path;
use std::process::Command;

fn radar_ppi(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_radar-ppi")).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// The file `name` of a test's scratch directory, as an argument.
fn temp_png(dir: &Path, name: &str) -> String {
    dir.join(name).to_string_lossy().into_owned()
}

fn harbour() -> String {
    common::repo("assets/scenarios/harbour.toml").to_string_lossy().into_owned()
}

#[test]
fn bad_arguments_exit_2_with_a_one_line_reason() {
    let dir = common::scratch("cli");
    for (args, reason) in [
        (vec!["render", "--bogus", "1"], "unexpected argument '--bogus' found"),
        (vec!["render", "--scenario"], "a value is required for '--scenario <FILE>' but none was supplied"),
        (vec!["render", "--out", "x.png"], "--scenario, --input or --udp is required"),
        (vec!["frobnicate"], "unrecognized subcommand 'frobnicate'"),
        (vec!["doppler", "--scenario", "x.toml", "--lever-arm", "1,2"], "--lever-arm 1,2: expected X,Y,Z in metres"),
        (
            vec!["doppler", "--scenario", "x.toml", "--lever-arm", "1,a,3"],
            "--lever-arm 1,a,3: 'a': invalid float literal",
        ),
        (
            vec!["render", "--input", "x.pcap", "--out", "x.png", "--attitude-signs", "2,1"],
            "invalid value '2,1' for '--attitude-signs <R,P>': expected R,P each 1 or -1",
        ),
        (vec!["render", "--scenario", "x.toml", "--out", "x.jpeg"], "--out x.jpeg: the picture is written as PNG"),
        (vec!["render", "--udp", "239.1.2.3:5", "--out", "x.png", "--seconds", "1e300"], "--seconds 1e300: expected"),
    ] {
        let (code, _, err) = radar_ppi(&args);
        assert_eq!(code, 2, "{args:?}");
        let line = err.lines().next().unwrap();
        assert!(line.starts_with(&format!("radar-ppi: {reason}")), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "one line: {err}");
    }
    // Help and version are answers, not errors.
    for args in [vec!["--help"], vec!["render", "--help"], vec!["doppler", "--help"], vec!["--version"]] {
        let (code, out, _) = radar_ppi(&args);
        assert_eq!(code, 0, "{args:?}");
        assert!(out.contains("radar-ppi") || out.contains("Usage"), "{out}");
    }
    // --flag=value works as --flag value does.
    let png = temp_png(&dir, "equals.png");
    let (code, _, err) = radar_ppi(&[
        "render",
        &format!("--scenario={}", harbour()),
        &format!("--out={png}"),
        "--size=64",
        "--backend=cpu",
    ]);
    assert_eq!(code, 0, "{err}");
    let s = harbour();
    for (flag, value, reason) in [
        ("--orientation", "sideways", "[possible values: auto, north-up, head-up]"),
        ("--size", "-5", "'-5'"),
        ("--despeckle", "maybe", "[possible values: on, off]"),
        ("--backend", "fpga", "[possible values: auto, gpu, cpu]"),
        ("--size", "8", "size must be 16..=4096"),
        ("--start", "5", "--start needs --input FILE"),
    ] {
        let (code, _, err) = radar_ppi(&["render", "--scenario", &s, "--out", &temp_png(&dir, "x.png"), flag, value]);
        assert_eq!(code, 2, "{flag} {value}: {err}");
        assert!(err.lines().next().unwrap().contains(reason), "{flag} {value}: {err}");
    }
}

#[test]
fn a_scenario_render_reports_a_simulated_input_not_a_fault() {
    let dir = common::scratch("cli");
    let png = temp_png(&dir, "simulated.png");
    let (code, _, err) = radar_ppi(&["render", "--scenario", &harbour(), "--out", &png, "--size", "64"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.lines().any(|l| l == "input: simulated, nothing read"), "{err}");
    assert!(err.contains("drawn, 0 skipped"), "{err}");
}

#[test]
fn a_missing_scenario_names_the_file() {
    let dir = common::scratch("cli");
    let (code, _, err) = radar_ppi(&["render", "--scenario", "no/such.toml", "--out", &temp_png(&dir, "y.png")]);
    assert_eq!(code, 1);
    assert!(err.contains("no/such.toml"), "{err}");
}

#[test]
fn render_cpu_writes_the_png_and_says_where() {
    let dir = common::scratch("cli");
    let out = temp_png(&dir, "cpu.png");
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
    let dir = common::scratch("cli");
    if common::gpu().is_none() {
        return;
    }
    let (gpu_png, cpu_png) = (temp_png(&dir, "gpu.png"), temp_png(&dir, "cpu2.png"));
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
        "--backend",
        "gpu",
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
    let dir = common::scratch("cli");
    let out = temp_png(&dir, "fallback.png");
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

/// `radar-ppi render … | head -0`, or a script that reads no answer: the reader has gone
/// before the command writes its line. That is no failure and certainly no panic (Rust's
/// `println!` panics on the broken pipe, exit 101, which is how CI's `adapter | head` failed).
#[test]
fn a_reader_that_stops_reading_is_no_failure() {
    let dir = common::scratch("cli");
    let out = temp_png(&dir, "closed_stdout.png");
    let mut child = Command::new(env!("CARGO_BIN_EXE_radar-ppi"))
        .args(["render", "--scenario", &harbour(), "--out", &out, "--size", "64", "--backend", "cpu"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take()); // closed long before the render's "wrote …" line
    let output = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(0), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(std::path::Path::new(&out).exists());
}

#[test]
fn render_input_draws_a_real_capture_and_refuses_what_it_does_not_know() {
    let dir = common::scratch("cli");
    let capture = common::repo("../shared/data/navico/halo_and_0183.pcap");
    assert!(capture.exists(), "the Navico capture is needed at {}", capture.display());
    let out = temp_png(&dir, "halo.png");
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
    // The capture is read as far as the rotation drawn: at least its 3795 spokes.
    let spokes: u64 = err.split("navico: ").nth(1).and_then(|t| t.split(' ').next()?.parse().ok()).unwrap();
    assert!(spokes >= 3795, "{err}");
    let img = image::open(&out).unwrap().to_rgba8();
    let drawn = img.pixels().filter(|p| p.0[3] == 255).count();
    assert!(drawn > 128 * 128 * 3 / 4 - 500, "{drawn} pixels drawn");
    let (code, _, err) = radar_ppi(&["render", "--input", &harbour(), "--out", &out]);
    assert_eq!(code, 1);
    assert!(err.contains("not a recognised input"), "{err}");
}

fn navico(name: &str) -> String {
    let p = common::repo(&format!("../shared/data/navico/{name}"));
    assert!(p.exists(), "the Navico capture is needed at {}", p.display());
    p.to_string_lossy().into_owned()
}

#[test]
fn a_capture_converted_to_cat240_with_nmea_heading_draws_the_same_north_up_ppi() {
    let dir = common::scratch("cli");
    let halo = navico("halo_and_0183.pcap");
    let cat = temp_png(&dir, "halo-cat240.pcap");
    let (code, out, err) = radar_ppi(&["convert", "--input", &halo, "--out", &cat, "--compress"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("6528 sweeps"), "{out}");
    let render = |input: &str, png: &str, extra: &[&str]| {
        let mut args = vec!["render", "--input", input, "--out", png, "--size", "256", "--backend", "cpu"];
        args.extend_from_slice(extra);
        let (code, _, err) = radar_ppi(&args);
        assert_eq!(code, 0, "{err}");
        (image::open(png).unwrap().to_rgba8(), err)
    };
    let (original, _) = render(&halo, &temp_png(&dir, "halo-navico.png"), &[]);
    // CAT240 has no heading: north-up comes from the $HEHDT sentences beside the video.
    let (converted, err) = render(&cat, &temp_png(&dir, "halo-cat.png"), &[]);
    assert!(err.contains("asterix: ") && err.contains("no heading 0"), "{err}");
    let same = original.pixels().zip(converted.pixels()).filter(|(a, b)| a == b).count();
    assert!(same as f64 > 0.99 * (256 * 256) as f64, "{same} of {} pixels the same", 256 * 256);
    // Video alone (a CAT240 file) is drawn head-up; north-up without a compass says why not.
    let ast = temp_png(&dir, "halo.ast");
    assert_eq!(radar_ppi(&["convert", "--input", &cat, "--out", &ast]).0, 0);
    let (head_up, _) = render(&ast, &temp_png(&dir, "halo-ast.png"), &["--orientation", "head-up"]);
    assert!(head_up.pixels().filter(|p| p.0[3] == 255).count() > 256 * 256 / 2);
    // By default (auto) it falls back to head-up and says so; north-up asked for is refused.
    let (auto, err) = render(&ast, &temp_png(&dir, "halo-ast-auto.png"), &[]);
    assert!(err.contains("no heading (north-up needs one at most 5 s old): drawing head-up"), "{err}");
    assert_eq!(auto, head_up);
    let refused = temp_png(&dir, "halo-ast-n.png");
    let (code, _, err) = radar_ppi(&["render", "--input", &ast, "--out", &refused, "--orientation", "north-up"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("north-up needs a heading") && err.contains("--orientation auto or head-up"), "{err}");
    assert!(!std::path::Path::new(&refused).exists(), "no empty picture is written");
}

#[test]
fn record_then_doppler_input_gives_the_rows_of_the_scenario() {
    let dir = common::scratch("cli");
    let rolling = common::repo("assets/scenarios/rolling.toml").to_string_lossy().into_owned();
    let rec = temp_png(&dir, "rolling.rppi");
    let (code, out, err) = radar_ppi(&["record", "--scenario", &rolling, "--rotations", "2", "--iq", "--out", &rec]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("records"), "{out}");
    let common = ["--format", "csv", "--backend", "cpu", "--threshold", "24", "--lever-arm", "0,0,-6"];
    let mut a = vec!["doppler", "--input", &rec];
    a.extend_from_slice(&common);
    let (code, replayed, err) = radar_ppi(&a);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("recording: "), "{err}");
    let mut b = vec!["doppler", "--scenario", &rolling, "--scans", "2"];
    b.extend_from_slice(&common);
    let (code, live, err) = radar_ppi(&b);
    assert_eq!(code, 0, "{err}");
    assert!(live.lines().count() > 3, "{live}");
    assert_eq!(replayed, live);
    // A capture has no I/Q: a clear refusal, not an empty table.
    let (code, _, err) = radar_ppi(&["doppler", "--input", &navico("halo_and_0183.pcap")]);
    assert_eq!(code, 1);
    assert!(err.contains("frequency") || err.contains("I/Q"), "{err}");
}

#[test]
fn velocitytrack_doppler_marks_are_drawn_as_their_own_layer() {
    let dir = common::scratch("cli");
    let vt = navico("halo-velocitytrack-away.pcap.gz");
    let png = temp_png(&dir, "vt.png");
    // Its first report naming a HALO (so that levels 14 and 15 are Doppler codes) comes 1.6 s
    // in, during the first rotation: the second is the first with every mark.
    let args = ["--size", "512", "--backend", "cpu", "--doppler", "--rotations", "2"];
    let (code, _, err) = radar_ppi(&[&["render", "--input", &vt, "--out", &png], &args[..]].concat());
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("radar-marked samples drawn"), "{err}");
    let img = image::open(&png).unwrap().to_rgba8();
    let receding = img.pixels().filter(|p| p.0[..3] == [0, 200, 255]).count();
    let approaching = img.pixels().filter(|p| p.0[..3] == [255, 200, 0]).count();
    assert!(receding > 50 && receding > 3 * approaching, "receding {receding}, approaching {approaching}");
    // The plain render has none of the layer's colours.
    let plain = temp_png(&dir, "vt-plain.png");
    assert_eq!(radar_ppi(&["render", "--input", &vt, "--out", &plain, "--size", "512", "--backend", "cpu"]).0, 0);
    let img = image::open(&plain).unwrap().to_rgba8();
    assert_eq!(img.pixels().filter(|p| p.0[..3] == [0, 200, 255]).count(), 0);
}

#[test]
fn a_raster_beyond_the_gpus_limits_is_refused_with_the_limit_named() {
    let dir = common::scratch("cli");
    if common::gpu().is_none() {
        return;
    }
    let out = temp_png(&dir, "huge.png");
    let (code, _, err) = radar_ppi(&["render", "--scenario", &harbour(), "--out", &out, "--size", "4096"]);
    // A device whose limits refuse a 4096 px display (its raster's binding, its textures) names
    // the limit; one that can hold it, lavapipe among them, draws the picture.
    assert!(!err.contains("panicked"), "{err}");
    match code {
        0 => assert!(std::path::Path::new(&out).exists()),
        1 => assert!(
            err.contains("max_storage_buffer_binding_size") || err.contains("max_texture_dimension_2d"),
            "{err}"
        ),
        other => panic!("exit {other}: {err}"),
    }
}

/// Pixels inside the range circle (2 px in from its edge) that nothing was drawn on.
fn undrawn_inside_the_circle(path: &str) -> usize {
    let img = image::open(path).unwrap().to_rgba8();
    let c = img.width() as f64 / 2.0;
    img.enumerate_pixels()
        .filter(|(x, y, p)| {
            let (dx, dy) = (*x as f64 + 0.5 - c, *y as f64 + 0.5 - c);
            (dx * dx + dy * dy).sqrt() < c - 2.0 && p.0[3] == 0
        })
        .count()
}

/// The 4G capture's first turns lost a wedge of packets (93° across the bow) while the
/// later ones are whole: `render` draws complete rotations — the last by default, the first
/// complete one from `--start` — so no wedge is left empty, and it says which it drew.
#[test]
fn render_draws_complete_rotations_and_says_which() {
    let dir = common::scratch("cli");
    let g4 = navico("4g-heading.pcap.gz");
    let out = temp_png(&dir, "4g-last.png");
    let (code, _, err) = radar_ppi(&["render", "--input", &g4, "--out", &out, "--size", "256", "--backend", "cpu"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(undrawn_inside_the_circle(&out), 0, "{err}");
    // The last of the whole rotations: "drew rotation K of K whole".
    let said = err.lines().find(|l| l.starts_with("rotations: drew rotation ")).unwrap_or_else(|| panic!("{err}"));
    let words: Vec<&str> = said.split_whitespace().collect();
    assert_eq!(words[3], words[5], "{said}");

    let first = temp_png(&dir, "4g-first.png");
    let (code, _, err) =
        radar_ppi(&["render", "--input", &g4, "--out", &first, "--size", "256", "--backend", "cpu", "--start", "0"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(undrawn_inside_the_circle(&first), 0, "{err}");

    let (code, _, err) =
        radar_ppi(&["render", "--input", &g4, "--out", &first, "--rotations", "30", "--backend", "cpu"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("complete rotation(s) in a row where 30 were asked"), "{err}");
    assert!(err.contains("of them incomplete (lost sweeps)"), "{err}");

    let (code, _, err) = radar_ppi(&["render", "--input", &g4, "--out", &first, "--start", "1000"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("no whole rotation beginning that late"), "{err}");
    let (code, _, err) = radar_ppi(&["render", "--scenario", &harbour(), "--out", &first, "--start", "1"]);
    assert_eq!(code, 2, "{err}");
}

/// By default (`--backend auto`) a software rasteriser (lavapipe here) is passed by for the
/// CPU reference, which `radar-ppi bench` measures faster on it, and `--verbose` says why;
/// on a real GPU the GPU draws.
#[test]
fn the_default_backend_is_the_faster_one_for_the_adapter() {
    let dir = common::scratch("cli");
    let Some(ctx) = common::gpu() else { return };
    let out = temp_png(&dir, "auto.png");
    let (code, stdout, err) =
        radar_ppi(&["render", "--scenario", &harbour(), "--out", &out, "--size", "64", "--verbose"]);
    assert_eq!(code, 0, "{err}");
    if ctx.is_software() {
        assert!(err.contains("software rasteriser: working on the CPU reference"), "{err}");
        assert!(stdout.contains("cpu reference"), "{stdout}");
    } else {
        assert!(stdout.contains("gpu: "), "{stdout}");
    }
    let (code, stdout, _) = radar_ppi(&["adapter"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("--backend auto (the default): "), "{stdout}");
}
