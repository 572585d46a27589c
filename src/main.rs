//! The `radar-ppi` command: `render` a scenario to PNG, `bench` the pipeline.

use radar_ppi::bench;
use radar_ppi::cli::Options;
use radar_ppi::doppler;
use radar_ppi::gpu::GpuContext;
use radar_ppi::ingest::event::{Event, sweeps_with_heading};
use radar_ppi::ingest::input::{self, Input, InputKind};
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::ingest::{convert, recording, udp};
use radar_ppi::{Orientation, Ppi, PpiConfig, Scenario, Simulator};
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage:
  radar-ppi render (--scenario FILE | --input FILE | --udp GROUP:PORT[,…]) --out FILE.png [--size 1024] [--range METRES]
                   [--orientation north-up|head-up] [--palette gray|day|night] [--rotations 1]
                   [--interp linear|hold|average] [--despeckle on|off] [--despeckle-threshold 32]
                   [--n1 1] [--n2 1] [--despeckle-azimuth on|off] [--max-gap DEG] [--trails 0..1]
                   [--backend gpu|cpu] [--doppler] [--verbose]
  radar-ppi record --out FILE.rppi (--scenario FILE [--rotations 1] [--iq] | --input FILE | --udp GROUP:PORT[,…])
  radar-ppi convert --input FILE --out FILE.(rppi|pcap|ast) [--compress]
  radar-ppi bench [--json] [--seconds 2]
  radar-ppi doppler (--scenario FILE | --input RECORDING) [--scans 5] [--lag 1] [--format csv|json]
                    [--lever-arm auto|X,Y,Z] [--backend gpu|cpu] [--threshold LEVEL]
  inputs: --input takes a pcap capture (plain or gzip) of Navico spokes, ASTERIX CAT240 and NMEA,
          a radar-ppi recording, a CAT240 file or an NMEA log (told by content); --nmea LOG adds an
          NMEA log's heading, velocity and attitude; --udp listens live (--interface 127.0.0.1,
          --seconds 10); --attitude-signs R,P flips a sensor's roll/pitch signs
  radar-ppi bench-doppler [--json]
  radar-ppi bench-ingest [--input CAPTURE] [--json]
  radar-ppi adapter    (prints the GPU adapter the other commands would use)
  radar-ppi view [--scenario FILE | --input FILE] …   (the operator's window: radar-ppi view --help)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("render") => render(&args[1..]),
        Some("bench") => bench_command(&args[1..]),
        Some("adapter") => adapter(),
        Some("doppler") => doppler(&args[1..]),
        Some("bench-doppler") => bench_doppler(&args[1..]),
        Some("bench-ingest") => bench_ingest(&args[1..]),
        Some("record") => record(&args[1..]),
        Some("convert") => convert(&args[1..]),
        Some("view") => return view(&args[1..]),
        Some("--help" | "-h" | "help") => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Some(other) => Err(Failure::Usage(format!("unknown command '{other}'"))),
        None => Err(Failure::Usage("no command given".into())),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(m)) => {
            eprintln!("radar-ppi: {m}\n{USAGE}");
            ExitCode::from(2)
        }
        Err(Failure::Run(m)) => {
            eprintln!("radar-ppi: {m}");
            ExitCode::from(1)
        }
    }
}

enum Source {
    Scenario(Box<Scenario>),
    Input(Box<Input>),
}

/// Options every command that reads real input takes.
const INPUT_OPTIONS: [&str; 6] = ["input", "udp", "interface", "seconds", "nmea", "attitude-signs"];

/// The input named by `--input` or `--udp` (None when neither is given), with `--nmea`'s log
/// merged in.
fn open_input(o: &Options) -> Result<Option<Input>, Failure> {
    let signs = match o.numbers("attitude-signs").map_err(usage)?.as_deref() {
        None => AttitudeSigns::default(),
        Some(&[roll, pitch]) if [roll, pitch].iter().all(|x| x.abs() == 1.0) => AttitudeSigns { roll, pitch },
        Some(_) => return Err(usage("--attitude-signs: expected R,P each 1 or -1".into())),
    };
    let mut input = match (o.text("input"), o.text("udp")) {
        (Some(i), None) => input::open(Path::new(i), &signs).map_err(Failure::Run)?,
        (None, Some(u)) => {
            let endpoints = udp::parse_endpoints(u).map_err(usage)?;
            let interface: std::net::Ipv4Addr = o.get("interface", std::net::Ipv4Addr::LOCALHOST).map_err(usage)?;
            let seconds: f64 = o.get("seconds", 10.0).map_err(usage)?;
            if !(seconds.is_finite() && seconds > 0.0) {
                return Err(usage("--seconds must be positive".into()));
            }
            eprintln!("listening on {u} (interface {interface}) for {seconds} s");
            input::listen(&endpoints, interface, std::time::Duration::from_secs_f64(seconds), &signs)
                .map_err(Failure::Run)?
        }
        (Some(_), Some(_)) => return Err(usage("give --input or --udp, not both".into())),
        (None, None) => return Ok(None),
    };
    if let Some(log) = o.text("nmea") {
        let extra = input::open(Path::new(log), &signs).map_err(Failure::Run)?;
        if extra.kind != InputKind::NmeaLog {
            return Err(usage(format!("--nmea {log}: a {}, not an NMEA log", extra.kind.name())));
        }
        input.merge(extra);
    }
    Ok(Some(input))
}

/// The first `rotations` rotations of `sweeps` (all of them if there are fewer): up to the
/// sweep that closes the last rotation back where the first began.
fn first_rotations(sweeps: &[radar_ppi::Sweep], rotations: u32) -> &[radar_ppi::Sweep] {
    match radar_ppi::sweep::bow_passes(sweeps).get(rotations as usize) {
        Some(&k) => &sweeps[..=k],
        None => sweeps,
    }
}

enum Failure {
    Usage(String),
    Run(String),
}

fn usage(m: String) -> Failure {
    Failure::Usage(m)
}

fn render(args: &[String]) -> Result<(), Failure> {
    let valued: Vec<&str> = [
        "scenario",
        "out",
        "size",
        "range",
        "orientation",
        "palette",
        "rotations",
        "interp",
        "despeckle",
        "despeckle-threshold",
        "n1",
        "n2",
        "despeckle-azimuth",
        "max-gap",
        "backend",
        "trails",
    ]
    .into_iter()
    .chain(INPUT_OPTIONS)
    .collect();
    let o = Options::parse(args, &valued, &["verbose", "doppler"]).map_err(usage)?;
    let source = source(&o)?;
    let rotations: u32 = o.get("rotations", 1).map_err(usage)?;
    if rotations == 0 {
        return Err(usage("--rotations must be at least 1".into()));
    }
    // A real input's sweeps, each with a heading (its own, or the compass's before it).
    let input_sweeps = match &source {
        Source::Input(input) => {
            let mut sweeps = sweeps_with_heading(&input.events);
            let keep = first_rotations(&sweeps, rotations).len();
            sweeps.truncate(keep);
            sweeps
        }
        Source::Scenario(_) => Vec::new(),
    };
    let (samples, radar_range) = match &source {
        Source::Scenario(s) => (s.radar.samples, s.radar.range_m as f32),
        Source::Input(input) => {
            let first = input_sweeps
                .first()
                .ok_or_else(|| Failure::Run(format!("the {} holds no sweeps", input.kind.name())))?;
            (first.amplitude.len() as u32, first.range_m)
        }
    };
    let out = o.required("out").map_err(usage)?.to_string();
    let mut config =
        PpiConfig::new(o.get("size", 1024).map_err(usage)?, o.get("range", radar_range).map_err(usage)?, samples);
    config.orientation = o.get("orientation", Orientation::NorthUp).map_err(usage)?;
    config.palette = o.get("palette", config.palette).map_err(usage)?;
    config.interpolation = o.get("interp", config.interpolation).map_err(usage)?;
    config.despeckle.enabled = o.switch("despeckle", true).map_err(usage)?;
    config.despeckle.threshold = o.get("despeckle-threshold", config.despeckle.threshold).map_err(usage)?;
    config.despeckle.n1 = o.get("n1", config.despeckle.n1).map_err(usage)?;
    config.despeckle.n2 = o.get("n2", config.despeckle.n2).map_err(usage)?;
    config.despeckle.along_azimuth = o.switch("despeckle-azimuth", false).map_err(usage)?;
    config.max_gap_deg = o.get("max-gap", config.max_gap_deg).map_err(usage)?;
    config.trail_persistence = o.get("trails", 0.0).map_err(usage)?;
    config.validate().map_err(usage)?;
    let backend = o.text("backend").unwrap_or("gpu");
    let verbose = o.flag("verbose");

    let mut ppi = match backend {
        "cpu" => Ppi::new_cpu(config).map_err(Failure::Run)?,
        "gpu" => match GpuContext::new() {
            Ok(ctx) => {
                if verbose {
                    eprintln!("adapter: {}", ctx.describe());
                }
                Ppi::new_gpu(config, &ctx).map_err(Failure::Run)?
            }
            Err(e) => {
                eprintln!("radar-ppi: {e}; rendering with the CPU backend instead");
                Ppi::new_cpu(config).map_err(Failure::Run)?
            }
        },
        other => return Err(usage(format!("--backend {other}: expected gpu|cpu"))),
    };
    match &source {
        Source::Scenario(scenario) => {
            let mut sim = Simulator::new((**scenario).clone());
            // One sweep past the last rotation closes the circle back to where the first began.
            let mut left = rotations as u64 * sim.sweeps_per_rotation() + 1;
            while left > 0 {
                let n = left.min(256);
                ppi.push(&sim.take(n));
                left -= n;
            }
        }
        Source::Input(input) => {
            ppi.push(&input_sweeps);
            eprintln!("{}", input.stats.summary());
        }
    }
    ppi.flush();
    let mut image = ppi.image().map_err(|e| Failure::Run(e.to_string()))?;
    if o.flag("doppler") {
        if let Source::Input(input) = &source {
            // The radar's own Doppler layer of the last rotation drawn, or our estimate from I/Q.
            let last = last_turn(&input_sweeps);
            let drawn =
                radar_ppi::overlay::draw_doppler_marks(&mut image, &ppi.geometry(), ppi.config().orientation, last);
            if drawn == 0 {
                return Err(Failure::Run(format!(
                    "--doppler: the {} has no Doppler-marked samples (HALO VelocityTrack) to draw",
                    input.kind.name()
                )));
            }
            eprintln!("doppler: {drawn} radar-marked samples drawn");
        }
    }
    if let (true, Source::Scenario(scenario)) = (o.flag("doppler"), &source) {
        // The targets of the last completed scan, by compensated radial velocity.
        let scenario = (**scenario).clone();
        let lever_arm = doppler::simulate::scenario_lever_arm(&scenario).map_err(Failure::Run)?;
        let config = doppler::simulate::config_for(&scenario, 1, Some(lever_arm));
        let rows = doppler::simulate::run(&scenario, rotations, config, None).map_err(Failure::Run)?;
        let last = rows.iter().map(|r| r.scan).max();
        let rows: Vec<_> = rows.into_iter().filter(|r| Some(r.scan) == last).collect();
        let v_max = doppler::unambiguous_velocity(scenario.radar.frequency_hz, 1.0 / scenario.radar.prf_hz, 1);
        radar_ppi::overlay::draw_doppler(&mut image, &ppi.geometry(), ppi.config().orientation, &rows, v_max);
        eprintln!("doppler: {} targets in scan {}", rows.len(), last.map_or(0, |s| s));
    }
    image.save(&out).map_err(|e| Failure::Run(format!("{out}: {e}")))?;
    let path = std::fs::canonicalize(&out).unwrap_or_else(|_| out.clone().into());
    let counters = ppi.counters();
    eprintln!("{}", counters.summary());
    if counters.no_heading > 0 && ppi.config().orientation == Orientation::NorthUp {
        eprintln!(
            "radar-ppi: {} sweeps had no heading for north-up: give a compass with --nmea LOG, or use --orientation head-up",
            counters.no_heading
        );
    }
    println!(
        "wrote {} ({}×{} px, {} rotation(s), {})",
        path.display(),
        image.width(),
        image.height(),
        rotations,
        ppi.backend_name()
    );
    Ok(())
}

/// The sweeps of the last full turn of the antenna in `sweeps` (all of them if less).
fn last_turn(sweeps: &[radar_ppi::Sweep]) -> &[radar_ppi::Sweep] {
    let mut turned = 0.0;
    for k in (1..sweeps.len()).rev() {
        turned += (sweeps[k].azimuth_deg - sweeps[k - 1].azimuth_deg).rem_euclid(360.0);
        if turned >= 360.0 {
            return &sweeps[k..];
        }
    }
    sweeps
}

/// `--scenario FILE`, or a real input.
fn source(o: &Options) -> Result<Source, Failure> {
    match (o.text("scenario"), open_input(o)?) {
        (Some(s), None) => Ok(Source::Scenario(Box::new(Scenario::load(Path::new(s)).map_err(Failure::Run)?))),
        (None, Some(input)) => Ok(Source::Input(Box::new(input))),
        (Some(_), Some(_)) => Err(usage("give --scenario or an input (--input, --udp), not both".into())),
        (None, None) => Err(usage("--scenario, --input or --udp is required".into())),
    }
}

fn record(args: &[String]) -> Result<(), Failure> {
    let valued: Vec<&str> = ["out", "scenario", "rotations"].into_iter().chain(INPUT_OPTIONS).collect();
    let o = Options::parse(args, &valued, &["iq"]).map_err(usage)?;
    let out = o.required("out").map_err(usage)?;
    let file = std::fs::File::create(out).map_err(|e| Failure::Run(format!("{out}: {e}")))?;
    let mut writer =
        recording::Writer::new(std::io::BufWriter::new(file)).map_err(|e| Failure::Run(format!("{out}: {e}")))?;
    let mut write = |e: &Event| writer.write(e).map_err(|e| Failure::Run(format!("{out}: {e}")));
    match source(&o)? {
        Source::Scenario(scenario) => {
            let rotations: u32 = o.get("rotations", 1).map_err(usage)?;
            let sim = Simulator::new(*scenario).with_iq(o.flag("iq"));
            let sweeps = rotations as u64 * sim.sweeps_per_rotation() + 1;
            // The sensors run a little past the last sweep, as on a ship, so every sweep can be
            // interpolated to.
            let t_end = sweeps as f64 / sim.scenario().radar.prf_hz + 10.0;
            for e in sim.events(sweeps, t_end) {
                write(&e)?;
            }
        }
        Source::Input(input) => {
            for e in &input.events {
                write(e)?;
            }
            eprintln!("{}", input.stats.summary());
        }
    }
    let records = writer.records;
    writer.finish().map_err(|e| Failure::Run(format!("{out}: {e}")))?;
    println!("wrote {out} ({records} records)");
    Ok(())
}

fn convert(args: &[String]) -> Result<(), Failure> {
    let valued: Vec<&str> = ["out"].into_iter().chain(INPUT_OPTIONS).collect();
    let o = Options::parse(args, &valued, &["compress"]).map_err(usage)?;
    let out = o.required("out").map_err(usage)?;
    let format = convert::Format::from_path(Path::new(out)).map_err(usage)?;
    let input = open_input(&o)?.ok_or_else(|| usage("--input (or --udp) is required".into()))?;
    eprintln!("{}", input.stats.summary());
    let report = convert::write(&input.events, format, Path::new(out), o.flag("compress")).map_err(Failure::Run)?;
    println!("wrote {out}: {report}");
    Ok(())
}

fn doppler(args: &[String]) -> Result<(), Failure> {
    let valued: Vec<&str> = ["scenario", "scans", "lag", "format", "lever-arm", "backend", "threshold"]
        .into_iter()
        .chain(INPUT_OPTIONS)
        .collect();
    let o = Options::parse(args, &valued, &[]).map_err(usage)?;
    let scans: u32 = o.get("scans", 5).map_err(usage)?;
    let lag: u32 = o.get("lag", 1).map_err(usage)?;
    if scans == 0 || lag == 0 {
        return Err(usage("--scans and --lag must be at least 1".into()));
    }
    let auto = o.text("lever-arm") == Some("auto");
    let lever_arm = match o.text("lever-arm") {
        None | Some("auto") => None,
        Some(_) => match o.numbers("lever-arm").map_err(usage)?.as_deref() {
            Some(&[x, y, z]) => Some(glam::DVec3::new(x, y, z)),
            _ => return Err(usage("--lever-arm: expected auto or X,Y,Z in metres".into())),
        },
    };
    let format = o.text("format").unwrap_or("csv");
    if !matches!(format, "csv" | "json") {
        return Err(usage(format!("--format {format}: expected csv|json")));
    }
    // The options are checked before the source is read, so a typo is said at once.
    let source = source(&o)?;
    let ctx = match o.text("backend").unwrap_or("gpu") {
        "cpu" => None,
        "gpu" => match GpuContext::new() {
            Ok(ctx) => Some(ctx),
            Err(e) => {
                eprintln!("radar-ppi: {e}; estimating on the CPU instead");
                None
            }
        },
        other => return Err(usage(format!("--backend {other}: expected gpu|cpu"))),
    };
    let (mut rows, nominal) = match source {
        Source::Scenario(scenario) => {
            let lever_arm = match lever_arm {
                Some(a) => a,
                None => doppler::simulate::scenario_lever_arm(&scenario).map_err(Failure::Run)?,
            };
            let mut config = doppler::simulate::config_for(&scenario, lag, Some(lever_arm));
            config.threshold = o.get("threshold", config.threshold).map_err(usage)?;
            (doppler::simulate::run(&scenario, scans, config, ctx.as_ref()).map_err(Failure::Run)?, lever_arm)
        }
        Source::Input(input) => {
            let replay = doppler::replay::from_input(
                &input,
                lag,
                lever_arm,
                o.text("threshold").map(str::parse).transpose().map_err(|e| usage(format!("--threshold: {e}")))?,
                ctx.as_ref(),
            )
            .map_err(Failure::Run)?;
            eprintln!(
                "{}; {} sweeps without I/Q refused, {} attitude readings refused",
                input.stats.summary(),
                replay.refused,
                replay.attitude_refused
            );
            (replay.rows, replay.lever_arm)
        }
    };
    if auto {
        // Steady targets: seen, valid and compensated, in at least half the scans.
        let scans_seen = rows.iter().map(|r| r.scan as usize + 1).max().unwrap_or(0);
        let min_scans = (scans_seen / 2).max(2);
        match doppler::lever_arm::calibrate(&rows, nominal, min_scans, &Default::default()) {
            Some(c) => {
                let a = c.lever_arm;
                eprintln!(
                    "lever arm: chosen ({:.2}, {:.2}, {:.2}) m, nominal ({:.2}, {:.2}, {:.2}); spread over {} targets {:.3} -> {:.3} m/s",
                    a.x, a.y, a.z, nominal.x, nominal.y, nominal.z, c.targets, c.spread_nominal, c.spread_chosen
                );
                rows = rows.iter().map(|r| r.with_lever_arm(a)).collect();
            }
            None => eprintln!("lever arm: no target steady over {min_scans} scans; kept the nominal one"),
        }
    }
    let table = if format == "csv" { doppler::output::csv(&rows) } else { doppler::output::json(&rows) };
    // A reader that stops early (`| head`) is not an error worth a message.
    let _ = std::io::Write::write_all(&mut std::io::stdout().lock(), table.as_bytes());
    Ok(())
}

fn bench_doppler(args: &[String]) -> Result<(), Failure> {
    let o = Options::parse(args, &[], &["json"]).map_err(usage)?;
    let report = doppler::bench::run_suite().map_err(Failure::Run)?;
    println!("{}", if o.flag("json") { report.to_json() } else { report.to_table() });
    Ok(())
}

fn bench_ingest(args: &[String]) -> Result<(), Failure> {
    let o = Options::parse(args, &["input"], &["json"]).map_err(usage)?;
    let input = o.text("input").unwrap_or("../shared/data/navico/halo_and_0183.pcap");
    let report = radar_ppi::ingest::bench::run(Path::new(input), 7).map_err(Failure::Run)?;
    println!("{}", if o.flag("json") { report.to_json() } else { report.to_table() });
    Ok(())
}

/// `radar-ppi view`: the viewer is its own binary (so this one, and the library, carry no
/// GUI), found beside this one or on the PATH; its exit status is ours.
fn view(args: &[String]) -> ExitCode {
    let name = "radar-ppi-view";
    let beside = std::env::current_exe().ok().and_then(|e| e.parent().map(|d| d.join(name))).filter(|p| p.exists());
    let program = beside.unwrap_or_else(|| name.into());
    match std::process::Command::new(&program).args(args).status() {
        Ok(status) => ExitCode::from(status.code().unwrap_or(1).clamp(0, 255) as u8),
        Err(e) => {
            eprintln!(
                "radar-ppi: cannot run the viewer ({}: {e}); build it with `cargo build --release -p radar-ppi-viewer`",
                program.display()
            );
            ExitCode::from(1)
        }
    }
}

fn adapter() -> Result<(), Failure> {
    let ctx = GpuContext::new().map_err(|e| Failure::Run(e.to_string()))?;
    println!("{}", ctx.describe());
    Ok(())
}

fn bench_command(args: &[String]) -> Result<(), Failure> {
    let o = Options::parse(args, &["seconds"], &["json"]).map_err(usage)?;
    let seconds: f64 = o.get("seconds", 2.0).map_err(usage)?;
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err(usage("--seconds must be positive".into()));
    }
    let report = bench::run(seconds).map_err(Failure::Run)?;
    if o.flag("json") {
        println!("{}", report.to_json());
    } else {
        println!("{}", report.to_table());
    }
    Ok(())
}
