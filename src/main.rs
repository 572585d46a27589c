//! The `radar-ppi` command: `render` a scenario to PNG, `bench` the pipeline.

use radar_ppi::bench;
use radar_ppi::cli::Options;
use radar_ppi::doppler;
use radar_ppi::gpu::GpuContext;
use radar_ppi::{Orientation, Ppi, PpiConfig, Scenario, Simulator};
use std::path::Path;
use std::process::ExitCode;

const USAGE: &str = "usage:
  radar-ppi render (--scenario FILE | --input CAPTURE.pcap[.gz]) --out FILE.png [--size 1024] [--range METRES]
                   [--orientation north-up|head-up] [--palette gray|day|night] [--rotations 1]
                   [--interp linear|hold|average] [--despeckle on|off] [--despeckle-threshold 32]
                   [--n1 1] [--n2 1] [--despeckle-azimuth on|off] [--max-gap DEG]
                   [--backend gpu|cpu] [--doppler] [--verbose]
  radar-ppi bench [--json] [--seconds 2]
  radar-ppi doppler --scenario FILE [--scans 5] [--lag 1] [--format csv|json]
                    [--lever-arm auto|X,Y,Z] [--backend gpu|cpu]
  radar-ppi bench-doppler [--json]
  radar-ppi bench-ingest [--input CAPTURE] [--json]
  radar-ppi adapter    (prints the GPU adapter the other commands would use)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("render") => render(&args[1..]),
        Some("bench") => bench_command(&args[1..]),
        Some("adapter") => adapter(),
        Some("doppler") => doppler(&args[1..]),
        Some("bench-doppler") => bench_doppler(&args[1..]),
        Some("bench-ingest") => bench_ingest(&args[1..]),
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
    Capture(radar_ppi::ingest::navico::Capture),
}

enum Failure {
    Usage(String),
    Run(String),
}

fn usage(m: String) -> Failure {
    Failure::Usage(m)
}

fn render(args: &[String]) -> Result<(), Failure> {
    let o = Options::parse(
        args,
        &[
            "scenario",
            "input",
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
        ],
        &["verbose", "doppler"],
    )
    .map_err(usage)?;
    // The source: a scenario to simulate, or a recording (its kind told by its content).
    let source = match (o.text("scenario"), o.text("input")) {
        (Some(s), None) => Source::Scenario(Box::new(Scenario::load(Path::new(s)).map_err(Failure::Run)?)),
        (None, Some(i)) => {
            let head = std::fs::read(i).map_err(|e| Failure::Run(format!("{i}: {e}")))?;
            if !radar_ppi::ingest::pcap::looks_like_pcap(&head) {
                return Err(Failure::Run(format!(
                    "{i}: not a recognised input (expected a pcap capture, plain or gzip)"
                )));
            }
            Source::Capture(radar_ppi::ingest::navico::read_capture(Path::new(i)).map_err(Failure::Run)?)
        }
        (Some(_), Some(_)) => return Err(usage("give --scenario or --input, not both".into())),
        (None, None) => return Err(usage("--scenario or --input is required".into())),
    };
    let (samples, radar_range) = match &source {
        Source::Scenario(s) => (s.radar.samples, s.radar.range_m as f32),
        Source::Capture(c) => {
            let first = c.spokes.first().ok_or_else(|| Failure::Run("the capture holds no Navico spokes".into()))?;
            (first.sweep.amplitude.len() as u32, first.sweep.range_m)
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
    config.validate().map_err(usage)?;
    let rotations: u32 = o.get("rotations", 1).map_err(usage)?;
    if rotations == 0 {
        return Err(usage("--rotations must be at least 1".into()));
    }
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
        Source::Capture(capture) => {
            // The first `rotations` rotations of the capture (all of it if it is shorter).
            let mut passes = 0;
            let mut end = capture.spokes.len();
            for k in 1..capture.spokes.len() {
                if capture.spokes[k].sweep.azimuth_deg + 180.0 < capture.spokes[k - 1].sweep.azimuth_deg {
                    passes += 1;
                    if passes > rotations {
                        end = k + 1;
                        break;
                    }
                }
            }
            let sweeps: Vec<_> = capture.spokes[..end].iter().map(|s| s.sweep.clone()).collect();
            ppi.push(&sweeps);
            eprintln!("{}", capture.summary());
        }
    }
    ppi.flush();
    let mut image = ppi.image().map_err(|e| Failure::Run(e.to_string()))?;
    if o.flag("doppler") {
        // The targets of the last completed scan, by compensated radial velocity.
        let Source::Scenario(scenario) = &source else {
            return Err(usage("--doppler needs a --scenario (captures carry no I/Q)".into()));
        };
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
    eprintln!("{}", ppi.counters().summary());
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

fn doppler(args: &[String]) -> Result<(), Failure> {
    let o =
        Options::parse(args, &["scenario", "scans", "lag", "format", "lever-arm", "backend"], &[]).map_err(usage)?;
    let scenario = Scenario::load(Path::new(o.required("scenario").map_err(usage)?)).map_err(Failure::Run)?;
    let scans: u32 = o.get("scans", 5).map_err(usage)?;
    let lag: u32 = o.get("lag", 1).map_err(usage)?;
    if scans == 0 || lag == 0 {
        return Err(usage("--scans and --lag must be at least 1".into()));
    }
    let auto = o.text("lever-arm") == Some("auto");
    let lever_arm = match o.text("lever-arm") {
        None | Some("auto") => None,
        Some(text) => {
            let v: Vec<f64> = text
                .split(',')
                .map(|p| p.trim().parse::<f64>())
                .collect::<Result<_, _>>()
                .map_err(|e| usage(format!("--lever-arm {text}: {e}")))?;
            if v.len() != 3 || v.iter().any(|x| !x.is_finite()) {
                return Err(usage(format!("--lever-arm {text}: expected X,Y,Z in metres")));
            }
            Some(glam::DVec3::new(v[0], v[1], v[2]))
        }
    };
    let format = o.text("format").unwrap_or("csv");
    if !matches!(format, "csv" | "json") {
        return Err(usage(format!("--format {format}: expected csv|json")));
    }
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
    let lever_arm = match lever_arm {
        Some(a) => a,
        None => doppler::simulate::scenario_lever_arm(&scenario).map_err(Failure::Run)?,
    };
    let config = doppler::simulate::config_for(&scenario, lag, Some(lever_arm));
    let nominal = config.lever_arm;
    let mut rows = doppler::simulate::run(&scenario, scans, config, ctx.as_ref()).map_err(Failure::Run)?;
    if auto {
        // Steady targets: seen, valid and compensated, in at least half the scans.
        let min_scans = (scans as usize / 2).max(2);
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
    print!("{}", if format == "csv" { doppler::output::csv(&rows) } else { doppler::output::json(&rows) });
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
