//! The `radar-ppi` command: a thin shell over the library's engine. `render` draws an input
//! to PNG, `record`/`convert` write it as a recording, a capture or CAT240, `doppler`
//! prints per-target velocities; the `bench*` commands measure; `view` runs the viewer.
//!
//! Exit status: 0 done, 1 bad input or I/O, 2 bad arguments (clap's own usage errors
//! included), with a one-line reason on stderr.

use clap::Parser;
use radar_ppi::cli::args::*;
use radar_ppi::cli::{InputArgs, ScenarioRun, parse_lever_arm, rotations};
use radar_ppi::doppler;
use radar_ppi::engine::{DisplayBackend, DisplaySetup, DopplerSetup, Engine, EngineConfig};
use radar_ppi::gpu::GpuContext;
use radar_ppi::ingest::convert::{Converter, Format};
use radar_ppi::ingest::event::Event;
use radar_ppi::ingest::input::{Input, Poll};
use radar_ppi::{Orientation, PpiConfig, Scenario, bench};
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Why a command failed: bad arguments (exit 2) or bad input, I/O or the device (exit 1).
enum Failure {
    Usage(String),
    Run(String),
}

fn usage(m: impl Into<String>) -> Failure {
    Failure::Usage(m.into())
}

fn run_err(m: impl ToString) -> Failure {
    Failure::Run(m.to_string())
}

/// One line of the command's answer on stdout. A reader that has stopped reading (`| head`)
/// is not a failure; any other write error is (exit 1), where `println!` would panic.
fn say(line: std::fmt::Arguments) -> Result<(), Failure> {
    use std::io::Write;
    match writeln!(std::io::stdout().lock(), "{line}") {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(run_err(format!("stdout: {e}"))),
        _ => Ok(()),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return radar_ppi::cli::clap_exit(e, "radar-ppi"),
    };
    let result = match cli.command {
        Command::Render(a) => render(a),
        Command::Record(a) => record(a),
        Command::Convert(a) => convert(a),
        Command::Doppler(a) => doppler(a),
        Command::Track(a) => track(a),
        Command::Bench(a) => bench_command(a),
        Command::BenchDoppler(a) => bench_doppler(a),
        Command::BenchIngest(a) => bench_ingest(a),
        Command::BenchTrack(a) => bench_track(a),
        Command::Soak(a) => soak(a),
        Command::Adapter => adapter(),
        Command::View { args } => return view(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Usage(m)) => {
            eprintln!("radar-ppi: {m} (see radar-ppi --help)");
            ExitCode::from(2)
        }
        Err(Failure::Run(m)) => {
            eprintln!("radar-ppi: {m}");
            ExitCode::from(1)
        }
    }
}

/// A progress bar for reading `input` (its file's bytes; a live one's seconds), drawn only
/// when stderr is a terminal.
fn progress_for(input: &Input, live_s: Option<f64>) -> indicatif::ProgressBar {
    let style = |template: &str| indicatif::ProgressStyle::with_template(template).ok();
    let bar = match (input.progress(), live_s) {
        (Some((_, length)), _) => indicatif::ProgressBar::new(length).with_style(
            style("{msg} {wide_bar} {bytes}/{total_bytes} {binary_bytes_per_sec} {eta} left")
                .unwrap_or_else(indicatif::ProgressStyle::default_bar),
        ),
        (None, Some(seconds)) => indicatif::ProgressBar::new(seconds.ceil() as u64)
            .with_style(style("{msg} {wide_bar} {pos}/{len} s").unwrap_or_else(indicatif::ProgressStyle::default_bar)),
        (None, None) => indicatif::ProgressBar::hidden(),
    };
    bar.set_message(input.kind.name());
    bar
}

/// Moves the bar to where the input is (every few hundred events: cheap enough per event).
fn tick(bar: &indicatif::ProgressBar, input: &Input, events: u64, started: Instant) {
    if events.is_multiple_of(256) {
        match input.progress() {
            Some((read, _)) => bar.set_position(read),
            None => bar.set_position(started.elapsed().as_secs()),
        }
    }
}

/// A bar of a benchmark's measurements done (hidden when stderr is no terminal), and the
/// callback that moves it.
fn steps(what: &str) -> indicatif::ProgressBar {
    let bar = indicatif::ProgressBar::new(0);
    if let Ok(style) = indicatif::ProgressStyle::with_template("{msg} {wide_bar} {pos}/{len} {elapsed} ({eta} left)") {
        bar.set_style(style);
    }
    bar.set_message(what.to_string());
    bar
}

fn advance(bar: &indicatif::ProgressBar) -> impl FnMut(u64, u64) + '_ {
    move |done, total| {
        bar.set_length(total);
        bar.set_position(done);
    }
}

/// Set by Ctrl-C while listening live: the command stops listening and writes what it has.
/// Reading a file, Ctrl-C ends the process as usual (an output not finished is not put in
/// place, so an old one survives).
fn interrupted(live: bool) -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = flag.clone();
    if live {
        let _ = ctrlc::set_handler(move || f.store(true, Ordering::Relaxed));
    }
    flag
}

/// The PNG path, checked before any work: its extension, and that its folder exists.
fn png_out(out: &Path) -> Result<(), Failure> {
    if out.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() != Some("png") {
        return Err(usage(format!("--out {}: the picture is written as PNG (FILE.png)", out.display())));
    }
    let dir = out.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if !dir.is_dir() {
        return Err(run_err(format!("{}: no such folder", dir.display())));
    }
    Ok(())
}

/// Writes a PNG beside `out` and renames it into place, so an old picture survives a failure.
fn save_png(image: &image::RgbaImage, out: &Path) -> Result<(), Failure> {
    let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let partial = out.with_file_name(format!(".{name}.partial"));
    let written = image
        .save_with_format(&partial, image::ImageFormat::Png)
        .map_err(|e| e.to_string())
        .and_then(|()| std::fs::rename(&partial, out).map_err(|e| e.to_string()));
    written.map_err(|e| {
        let _ = std::fs::remove_file(&partial);
        run_err(format!("{}: {e}", out.display()))
    })
}

/// The GPU asked for, or the CPU reference when there is none (said on stderr, with what
/// runs on the CPU instead).
fn gpu_or_cpu(backend: BackendArg, verbose: bool, instead: &str) -> Option<GpuContext> {
    if backend == BackendArg::Cpu {
        return None;
    }
    match GpuContext::new() {
        Ok(ctx) if backend == BackendArg::Auto && ctx.is_software() => {
            if verbose {
                eprintln!("adapter: {}", ctx.describe());
                eprintln!("radar-ppi: {SOFTWARE_CHOICE}");
            }
            None
        }
        Ok(ctx) => {
            if verbose {
                eprintln!("adapter: {}", ctx.describe());
            }
            Some(ctx)
        }
        Err(e) => {
            eprintln!("radar-ppi: {e}; {instead} instead");
            None
        }
    }
}

/// The Doppler setup `render --doppler` uses for a scenario, with its unambiguous velocity.
fn scenario_doppler(scenario: &Scenario) -> Result<(DopplerSetup, f64), Failure> {
    let lever_arm = doppler::simulate::scenario_lever_arm(scenario).map_err(run_err)?;
    let config = doppler::simulate::config_for(scenario, 1, Some(lever_arm));
    let r = &scenario.radar;
    Ok((DopplerSetup::Given(config), doppler::unambiguous_velocity(r.frequency_hz, 1.0 / r.prf_hz, 1)))
}

fn render(a: RenderArgs) -> Result<(), Failure> {
    if !a.input.given() {
        return Err(usage("--scenario, --input or --udp is required"));
    }
    png_out(&a.out)?;
    let config = render_config(&a).map_err(usage)?;
    let live = a.input.udp.is_some();
    let deadline = if live { Some(Instant::now() + listen_for(a.seconds).map_err(usage)?) } else { None };
    let rotations = a.rotations.or((!live).then_some(1));
    let scenario = a.input.load_scenario().map_err(run_err)?;
    let (doppler_setup, v_max) = match (&scenario, a.doppler) {
        (Some(s), true) => scenario_doppler(s)?,
        _ => (DopplerSetup::Off, 0.0),
    };
    let run = ScenarioRun { rotations, iq: matches!(doppler_setup, DopplerSetup::Given(_)) };
    if a.start.is_some() && a.input.input.is_none() {
        return Err(usage("--start needs --input FILE"));
    }
    let chosen = match (&a.input.input, rotations) {
        (Some(_), Some(n)) => Some(choose_rotations(&a, run, n)?),
        _ => None,
    };
    if let Some(why) = chosen.as_ref().and_then(|c| c.nothing_after_start()) {
        return Err(run_err(why));
    }
    let mut input = a.input.open(run).map_err(run_err)?;
    let gpu = gpu_or_cpu(a.backend, a.verbose, "rendering with the CPU backend");
    let backend = gpu.map_or(DisplayBackend::Cpu, |g| DisplayBackend::Gpu(Box::new(g)));
    let auto_orientation = a.orientation == "auto";
    let setup = DisplaySetup { config, range_from_input: a.range.is_none(), backend, auto_orientation };
    let engine_config = EngineConfig { source: a.input.radar, doppler: doppler_setup, ..Default::default() };
    let mut engine = Engine::new(engine_config).with_display(setup);
    if live {
        eprintln!(
            "listening on {} (interface {}) for {} s or until Ctrl-C",
            endpoints(&a.input),
            a.input.interface,
            a.seconds
        );
    }
    let (from_s, until_s) = chosen.as_ref().map_or((None, None), |c| (c.start_s, c.end_s));
    let rows = draw(&mut input, &mut engine, Span { rotations, from_s, until_s, deadline })?;
    eprintln!("{}", input.summary());
    if let Some(c) = &chosen {
        eprintln!("{}", c.describe());
    }
    let kind = input.kind.name();
    let Some(mut image) = engine.image().map_err(run_err)? else {
        let summary = engine.summary();
        return Err(run_err(format!(
            "the {kind} holds no sweeps to draw{}",
            if summary.is_empty() { String::new() } else { format!(" ({summary})") }
        )));
    };
    let Some(ppi) = engine.display() else { return Err(run_err("no display")) };
    let (geometry, orientation) = (ppi.geometry(), ppi.config().orientation);
    let counters = ppi.counters();
    if orientation == Orientation::NorthUp && counters.accepted == 0 && counters.no_heading > 0 {
        return Err(run_err(format!(
            "north-up needs a heading, and none of the {kind}'s {} sweeps has one: use --orientation auto or head-up, or give a compass with --nmea LOG",
            counters.no_heading
        )));
    }
    if orientation == Orientation::NorthUp && engine.ownship().north == Some(radar_ppi::engine::North::Magnetic) {
        eprintln!(
            "radar-ppi: drawn north-up from a magnetic heading (no variation known): up is magnetic north, bearings °M"
        );
    }
    if a.doppler {
        if scenario.is_some() {
            // The targets of the last completed scan, by compensated radial velocity.
            let last = rows.iter().map(|r| r.scan).max();
            let rows: Vec<_> = rows.into_iter().filter(|r| Some(r.scan) == last).collect();
            radar_ppi::overlay::draw_doppler(&mut image, &geometry, orientation, &rows, v_max);
            eprintln!("doppler: {} targets in scan {}", rows.len(), last.map_or(0, |s| s));
        } else {
            let drawn =
                radar_ppi::overlay::draw_doppler_marks(&mut image, &geometry, orientation, engine.radar_marks());
            if drawn == 0 {
                return Err(run_err(format!(
                    "--doppler: the {kind} has no Doppler-marked samples (a HALO's VelocityTrack, a Quantum's or a Fantom's Doppler codes) inside the display's range to draw"
                )));
            }
            eprintln!("doppler: {drawn} radar-marked samples drawn");
        }
    }
    save_png(&image, &a.out)?;
    let drawn = chosen.as_ref().filter(|c| c.start_s.is_some()).map(|c| c.count());
    report_render(&engine, &a.out, &image, drawn)?;
    say_memory(a.verbose);
    Ok(())
}

/// A file's rotations to draw (`radar_ppi::cli::rotations`): a first pass through the file.
fn choose_rotations(a: &RenderArgs, run: ScenarioRun, n: u32) -> Result<rotations::Choice, Failure> {
    let mut input = a.input.open(run).map_err(run_err)?;
    let config = EngineConfig { source: a.input.radar, ..Default::default() };
    rotations::choose(&mut input, config, n, a.start).map_err(run_err)
}

/// What `draw` draws: the sweeps from `from_s` on, until `rotations` whole rotations are
/// drawn or the pass of the bow at `until_s` (a file's chosen rotations: its first sweeps
/// may share the time of the pass that began them, so that pass is not counted), or until
/// `deadline` (live).
struct Span {
    rotations: Option<u32>,
    from_s: Option<f64>,
    until_s: Option<f64>,
    deadline: Option<Instant>,
}

impl Span {
    fn ended_by(&self, bow: &radar_ppi::engine::BowPass) -> bool {
        match (self.until_s, self.rotations) {
            (Some(until), _) => bow.time_s >= until,
            (None, Some(n)) => bow.rotations >= n as u64,
            (None, None) => false,
        }
    }
}

/// Pushes the input into the engine as `span` says, then, while Doppler runs, the sensors'
/// readings of the next 10 s (so the last scan's attitude is covered); the Doppler rows.
fn draw(input: &mut Input, engine: &mut Engine, span: Span) -> Result<Vec<doppler::processor::TargetRow>, Failure> {
    let Span { from_s, deadline, .. } = span;
    if let Some(t) = from_s {
        engine.draw_from(t);
    }
    let stop = interrupted(input.is_live());
    let doppler = engine.doppler().unavailable().is_none();
    let mut rows = Vec::new();
    let mut drawn_until: Option<f64> = None;
    let mut first_s: Option<f64> = None;
    let started = Instant::now();
    let bar = progress_for(input, deadline.map(|d| d.saturating_duration_since(started).as_secs_f64()));
    let mut events = 0u64;
    loop {
        events += 1;
        tick(&bar, input, events, started);
        if stop.load(Ordering::Relaxed) || deadline.is_some_and(|d| Instant::now() >= d) {
            break;
        }
        let event = match input.poll(Duration::from_millis(50)) {
            Poll::Event(e) => e,
            Poll::Idle => continue,
            Poll::End => break,
        };
        if let Some(t) = drawn_until {
            if event.time_s() > t + 10.0 {
                break;
            }
            if matches!(event, Event::Sweep(_)) {
                continue;
            }
        }
        let t_s = event.time_s();
        let step = engine.push(event).map_err(run_err)?;
        rows.extend(step.rows);
        if let Some(change) = step.heading_change {
            let t0 = *first_s.get_or_insert(t_s);
            eprintln!("radar-ppi: {:.1} s: {change}", change.t_s - t0);
        }
        if step.admitted {
            first_s.get_or_insert(t_s);
        }
        if let Some(bow) = step.bow
            && span.ended_by(&bow)
            && drawn_until.is_none()
        {
            if !doppler {
                break;
            }
            drawn_until = Some(bow.time_s);
        }
    }
    bar.finish_and_clear();
    rows.extend(engine.finish().map_err(run_err)?.rows);
    Ok(rows)
}

/// `rotations`: how many the file's chosen span held (the engine counts its first turn only
/// when it began at the bow).
fn report_render(engine: &Engine, out: &Path, image: &image::RgbaImage, rotations: Option<u64>) -> Result<(), Failure> {
    let Some(ppi) = engine.display() else { return Ok(()) };
    let counters = ppi.counters();
    eprintln!("{}", engine.summary());
    if counters.no_heading > 0 && ppi.config().orientation == Orientation::NorthUp {
        eprintln!(
            "radar-ppi: {} sweeps had no heading for north-up: give a compass with --nmea LOG, or use --orientation head-up",
            counters.no_heading
        );
    }
    let path = std::fs::canonicalize(out).unwrap_or_else(|_| out.to_path_buf());
    say(format_args!(
        "wrote {} ({}×{} px, {} rotation(s), {})",
        path.display(),
        image.width(),
        image.height(),
        rotations.unwrap_or(engine.rotation().rotations()),
        ppi.backend_name()
    ))
}

fn endpoints(a: &InputArgs) -> String {
    a.udp.as_ref().map(|e| e.0.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",")).unwrap_or_default()
}

fn record(a: RecordArgs) -> Result<(), Failure> {
    if a.out.extension().and_then(|e| e.to_str()) != Some("rppi") {
        return Err(usage(format!("--out {}: a recording is written as FILE.rppi", a.out.display())));
    }
    let run = ScenarioRun { rotations: Some(a.rotations), iq: a.iq };
    write_out(&a.input, run, &a.out, Format::Recording, false, a.seconds)?;
    say_memory(a.verbose);
    Ok(())
}

/// `--verbose`: the peak memory the command used.
fn say_memory(verbose: bool) {
    let mib = bench::peak_rss_mib();
    if verbose && mib.is_finite() {
        eprintln!("peak memory {mib:.1} MiB");
    }
}

fn convert(a: ConvertArgs) -> Result<(), Failure> {
    let format = Format::from_path(&a.out).map_err(usage)?;
    if a.input.scenario.is_some() {
        return Err(usage("convert takes --input or --udp (record writes a scenario)"));
    }
    write_out(&a.input, ScenarioRun::default(), &a.out, format, a.compress, a.seconds)?;
    say_memory(a.verbose);
    Ok(())
}

/// Writes the events of the source chosen (`--radar`) and every reading to `out`: the
/// input is checked (opened) before the output is created, and the output is put in place
/// only when complete.
fn write_out(
    args: &InputArgs,
    run: ScenarioRun,
    out: &Path,
    format: Format,
    compress: bool,
    seconds: f64,
) -> Result<(), Failure> {
    let live = args.udp.is_some();
    let deadline = if live { Some(Instant::now() + listen_for(seconds).map_err(usage)?) } else { None };
    if !args.given() {
        return Err(usage("--scenario, --input or --udp is required"));
    }
    if let Some(i) = &args.input
        && std::fs::canonicalize(i).ok() == std::fs::canonicalize(out).ok()
    {
        return Err(usage(format!("--out {} is the input: write to another file", out.display())));
    }
    let mut input = args.open(run).map_err(run_err)?;
    let mut writer = Converter::create(out, format, compress).map_err(run_err)?;
    let mut engine = Engine::new(EngineConfig { source: args.radar, ..Default::default() });
    let stop = interrupted(live);
    let started = Instant::now();
    let bar = progress_for(&input, live.then_some(seconds));
    let mut events = 0u64;
    while !stop.load(Ordering::Relaxed) && deadline.is_none_or(|d| Instant::now() < d) {
        events += 1;
        tick(&bar, &input, events, started);
        let event = match input.poll(Duration::from_millis(50)) {
            Poll::Event(e) => e,
            Poll::Idle => continue,
            Poll::End => break,
        };
        let step = engine.push_ref(&event).map_err(run_err)?;
        if step.admitted || !matches!(event, Event::Sweep(_)) {
            writer.write(&event).map_err(run_err)?;
        }
    }
    bar.finish_and_clear();
    eprintln!("{}", input.summary());
    let sources = engine.sources().summary();
    if !sources.is_empty() {
        eprintln!("{sources}");
    }
    let report = writer.finish().map_err(run_err)?;
    say(format_args!("wrote {}: {report}", out.display()))?;
    Ok(())
}

fn doppler(a: DopplerArgs) -> Result<(), Failure> {
    let auto = a.lever_arm.as_deref() == Some("auto");
    let lever_arm = match a.lever_arm.as_deref() {
        None | Some("auto") => None,
        Some(t) => Some(parse_lever_arm(t).map_err(|e| usage(format!("--lever-arm {t}: {e}")))?),
    };
    if !a.input.given() {
        return Err(usage("--scenario, --input or --udp is required"));
    }
    let ctx = gpu_or_cpu(a.backend, false, "estimating on the CPU");
    let (mut rows, nominal) = match a.input.load_scenario().map_err(run_err)? {
        Some(scenario) => {
            let lever_arm = match lever_arm {
                Some(l) => l,
                None => doppler::simulate::scenario_lever_arm(&scenario).map_err(run_err)?,
            };
            let mut config = doppler::simulate::config_for(&scenario, a.lag, Some(lever_arm));
            config.threshold = a.threshold.unwrap_or(config.threshold);
            (doppler::simulate::run(&scenario, a.scans, config, ctx.as_ref()).map_err(run_err)?, lever_arm)
        }
        None => {
            let mut input = a.input.open(ScenarioRun::default()).map_err(run_err)?;
            let kind = input.kind.name();
            let (bar, started, mut events) = (progress_for(&input, None), Instant::now(), 0u64);
            let ticking = std::iter::from_fn(|| {
                let event = input.next()?;
                events += 1;
                tick(&bar, &input, events, started);
                Some(event)
            });
            let replay = doppler::replay::from_input(ticking, a.lag, lever_arm, a.threshold, ctx.as_ref());
            bar.finish_and_clear();
            let replay = replay.map_err(|e| run_err(format!("the {kind}: {e}")))?;
            eprintln!(
                "{}; {} sweeps without I/Q refused, {} attitude readings refused",
                input.summary(),
                replay.refused,
                replay.attitude_refused
            );
            (replay.rows, replay.lever_arm)
        }
    };
    if auto {
        rows = calibrated(rows, nominal);
    }
    let table = match a.format {
        TableFormat::Csv => doppler::output::csv(&rows),
        TableFormat::Json => doppler::output::json(&rows),
    };
    // A reader that stops early (`| head`) is not an error worth a message.
    let _ = std::io::Write::write_all(&mut std::io::stdout().lock(), table.as_bytes());
    Ok(())
}

/// Where `track` writes: rows to stdout (alarms to stderr as CSV, or inline as JSON), and
/// the NMEA sentences to a UDP address.
struct TrackOut {
    json: bool,
    nmea: Option<(std::net::UdpSocket, std::net::SocketAddr)>,
    alarm_header: bool,
    /// Sentences not sent: the track's number above 99, or the socket refused.
    unsent: u64,
    rows: u64,
}

impl TrackOut {
    fn new(a: &TrackArgs) -> Result<Self, Failure> {
        let nmea = match &a.nmea_out {
            Some(text) => {
                use std::net::ToSocketAddrs;
                let to = text.to_socket_addrs().ok().and_then(|mut s| s.next());
                let to = to.ok_or_else(|| usage(format!("--nmea-out {text}: not a HOST:PORT")))?;
                let bind = if to.is_ipv4() { "0.0.0.0:0" } else { "[::]:0" };
                Some((std::net::UdpSocket::bind(bind).map_err(run_err)?, to))
            }
            None => None,
        };
        let json = a.format == TableFormat::Json;
        if !json {
            say(format_args!("{}", radar_ppi::track::output::csv_header().trim_end()))?;
        }
        Ok(TrackOut { json, nmea, alarm_header: false, unsent: 0, rows: 0 })
    }

    fn step(&mut self, step: &radar_ppi::engine::Step, own: &radar_ppi::track::ownship::OwnShip) {
        use radar_ppi::track::{nmea, output};
        let mut text = String::new();
        for r in &step.tracks {
            text += &if self.json { output::json_row(r) } else { output::csv_row(r) };
            self.rows += 1;
            if let Some((socket, to)) = &self.nmea {
                let sentences = [nmea::ttm(r), nmea::tll(r, own)];
                if sentences[0].is_none() {
                    self.unsent += 1;
                }
                for s in sentences.into_iter().flatten() {
                    self.unsent += socket.send_to(s.as_bytes(), to).is_err() as u64;
                }
            }
        }
        for a in &step.alarms {
            if self.json {
                text += &output::alarm_json_row(a);
            } else {
                if !std::mem::replace(&mut self.alarm_header, true) {
                    eprint!("{}", output::alarm_csv_header());
                }
                eprint!("{}", output::alarm_csv_row(a));
            }
        }
        // A reader that stops early (`| head`) is not an error worth a message.
        let _ = std::io::Write::write_all(&mut std::io::stdout().lock(), text.as_bytes());
    }
}

fn track(a: TrackArgs) -> Result<(), Failure> {
    let input_args = a.input_args();
    if !input_args.given() {
        return Err(usage("--scenario, --input, --udp or an INPUT file is required"));
    }
    let scenario = input_args.load_scenario().map_err(run_err)?;
    let mut engine = track_engine(&a, &input_args, scenario.as_ref())?;
    let mut out = TrackOut::new(&a)?;
    let minutes = a.minutes.or(scenario.as_ref().map(|_| 6.0));
    let rotations = scenario.as_ref().map(|s| (minutes.unwrap_or(6.0) * s.radar.rpm).ceil() as u32);
    let doppler = a.doppler == OnOff::On;
    let mut input = input_args.open(ScenarioRun { rotations, iq: doppler }).map_err(run_err)?;
    // A scenario runs its whole rotations; a file `minutes` of its own time; live the clock's.
    let limit_s = minutes.filter(|_| scenario.is_none()).map(|m| m * 60.0);
    track_loop(&mut input, &mut engine, &mut out, limit_s)?;
    let step = engine.finish().map_err(run_err)?;
    let Some(stage) = engine.tracking() else { return Err(run_err("no tracking")) };
    out.step(&step, stage.tracker().own());
    eprintln!("{}", input.summary());
    eprintln!("{}", stage_summary(stage, &out));
    Ok(())
}

/// The engine `track` runs: tracking as the arguments say (a scenario's radar and noise, or
/// a file's own settings), the operator's acquisitions asked for.
fn track_engine(a: &TrackArgs, input: &InputArgs, scenario: Option<&Scenario>) -> Result<Engine, Failure> {
    let doppler = a.doppler == OnOff::On;
    let mut config = match scenario {
        Some(s) => radar_ppi::track::simulate::engine_config(s, doppler),
        None => EngineConfig {
            source: input.radar,
            doppler: if doppler {
                DopplerSetup::FromInput { lag: 1, lever_arm: None, threshold: a.threshold }
            } else {
                DopplerSetup::Off
            },
            tracking: Some(Default::default()),
            ..Default::default()
        },
    };
    let Some(setup) = config.tracking.as_mut() else { return Err(run_err("no tracking")) };
    a.apply(setup).map_err(usage)?;
    let mut engine = Engine::new(config);
    if let (Acquire::Places(places), Some(stage)) = (&a.acquire, engine.tracking_mut()) {
        for &(r, b) in places {
            stage.tracker_mut().acquire(r, b);
        }
    }
    Ok(engine)
}

/// Pushes the input into the engine and writes each step's rows: until the input ends, for
/// `limit_s` of the input's own time (a file) or the wall clock's (live), or Ctrl-C.
fn track_loop(input: &mut Input, engine: &mut Engine, out: &mut TrackOut, limit_s: Option<f64>) -> Result<(), Failure> {
    let live = input.is_live();
    let stop = interrupted(live);
    let deadline = limit_s.filter(|_| live).map(|s| Instant::now() + Duration::from_secs_f64(s));
    let mut until: Option<f64> = None;
    while !stop.load(Ordering::Relaxed) && deadline.is_none_or(|d| Instant::now() < d) {
        let event = match input.poll(Duration::from_millis(50)) {
            Poll::Event(e) => e,
            Poll::Idle => continue,
            Poll::End => break,
        };
        let t = event.time_s();
        let until = *until.get_or_insert(t + limit_s.filter(|_| !live).unwrap_or(f64::INFINITY));
        if t > until {
            break;
        }
        let step = engine.push(event).map_err(run_err)?;
        if let Some(stage) = engine.tracking() {
            out.step(&step, stage.tracker().own());
        }
    }
    Ok(())
}

/// One line: what the tracker did, what it dropped, what was not sent.
fn stage_summary(stage: &radar_ppi::engine::TrackStage, out: &TrackOut) -> String {
    let c = stage.tracker().counters();
    let p = stage.extractor().counters();
    let mut line = format!(
        "{} scans, {} plots, {} rows; radial velocities used {}, not used {}; {} echoes too big for a target (land) left out",
        c.scans, c.plots, out.rows, c.radial_used, c.radial_refused, p.too_big
    );
    if c.refused_full + c.manual_failed + p.over_limit + out.unsent > 0 {
        line += &format!(
            "; skipped: {} acquisitions (track table full), {} operator acquisitions (no echo there), {} plots over the limit, {} NMEA sentences",
            c.refused_full, c.manual_failed, p.over_limit, out.unsent
        );
    }
    line
}

/// `--lever-arm auto`: the rows recomputed for the lever arm that steadies the targets most.
fn calibrated(rows: Vec<doppler::processor::TargetRow>, nominal: glam::DVec3) -> Vec<doppler::processor::TargetRow> {
    // Steady targets: seen, valid and compensated, in at least half the scans.
    let scans_seen = rows.iter().map(|r| r.scan as usize + 1).max().unwrap_or(0);
    let min_scans = (scans_seen / 2).max(2);
    match doppler::lever_arm::calibrate(&rows, nominal, min_scans, &Default::default()) {
        Some(c) => {
            let l = c.lever_arm;
            eprintln!(
                "lever arm: chosen ({:.2}, {:.2}, {:.2}) m, nominal ({:.2}, {:.2}, {:.2}); spread over {} targets {:.3} -> {:.3} m/s",
                l.x, l.y, l.z, nominal.x, nominal.y, nominal.z, c.targets, c.spread_nominal, c.spread_chosen
            );
            rows.iter().map(|r| r.with_lever_arm(l)).collect()
        }
        None => {
            eprintln!("lever arm: no target steady over {min_scans} scans; kept the nominal one");
            rows
        }
    }
}

fn bench_doppler(a: JsonArg) -> Result<(), Failure> {
    let bar = steps("bench-doppler: scenes against their truth");
    let report = doppler::bench::run_suite(&mut advance(&bar)).map_err(run_err);
    bar.finish_and_clear();
    let report = report?;
    say(format_args!("{}", if a.json { report.to_json() } else { report.to_table() }))?;
    Ok(())
}

fn soak(a: SoakArgs) -> Result<(), Failure> {
    let mut scenario = Scenario::load(&a.scenario).map_err(run_err)?;
    scenario.radar.rpm = a.rpm;
    scenario.validate().map_err(|e| usage(format!("--rpm: {e}")))?;
    let config = PpiConfig::new(a.size, 1.0, 1);
    config.validate().map_err(|e| usage(format!("--size: {e}")))?;
    let gpu = gpu_or_cpu(a.backend, true, "soaking the CPU backend");
    let backend = gpu.map_or(DisplayBackend::Cpu, |g| DisplayBackend::Gpu(Box::new(g)));
    let sweep_s = 1.0 / scenario.radar.prf_hz;
    let report = radar_ppi::soak::run(scenario, a.minutes * 60.0, a.size, backend, |t| {
        eprintln!("{:.0} radar minutes, peak memory {:.1} MiB", t / 60.0, bench::peak_rss_mib())
    })
    .map_err(run_err)?;
    say(format_args!("{}", report.lines()))?;
    say(format_args!("counters steady: {}", if report.counters_steady(sweep_s) { "yes" } else { "NO" }))?;
    Ok(())
}

fn bench_track(a: BenchTrackArgs) -> Result<(), Failure> {
    use radar_ppi::track::bench::{BenchTrackConfig, run};
    let config = BenchTrackConfig { runs: a.runs, video_runs: a.video_runs, ..Default::default() };
    let bar = steps("scenario and mode");
    let result = run(config, advance(&bar)).map_err(run_err)?;
    bar.finish_and_clear();
    if let Some(dir) = &a.plot {
        for path in result.plot(dir).map_err(run_err)? {
            eprintln!("wrote {}", path.display());
        }
    }
    say(format_args!("{}", (if a.json { result.json() } else { result.text() }).trim_end()))?;
    Ok(())
}

fn bench_ingest(a: BenchIngestArgs) -> Result<(), Failure> {
    let bar = steps("bench-ingest: decoding runs");
    let report = radar_ppi::ingest::bench::run(&a.input, 7, &mut advance(&bar)).map_err(run_err);
    bar.finish_and_clear();
    let report = report?;
    say(format_args!("{}", if a.json { report.to_json() } else { report.to_table() }))?;
    Ok(())
}

fn bench_command(a: BenchArgs) -> Result<(), Failure> {
    if !(a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 3600.0) {
        return Err(usage("--seconds must be in (0, 3600]"));
    }
    let bar = steps("bench: measurements");
    let report = bench::run(a.seconds, &mut advance(&bar)).map_err(run_err);
    bar.finish_and_clear();
    let report = report?;
    say(format_args!("{}", if a.json { report.to_json() } else { report.to_table() }))?;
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

/// Why `--backend auto` passes a software adapter by.
const SOFTWARE_CHOICE: &str = "the GPU adapter is a software rasteriser: working on the CPU reference, the faster on it \
(radar-ppi bench on two cores: about 4× the spokes/s of lavapipe, at a fifth of its CPU time a radar-second); \
--backend gpu uses the adapter anyway";

fn adapter() -> Result<(), Failure> {
    let ctx = GpuContext::new().map_err(run_err)?;
    say(format_args!("{}", ctx.describe()))?;
    if ctx.is_software() {
        say(format_args!("--backend auto (the default): {SOFTWARE_CHOICE}"))?;
    } else {
        say(format_args!("--backend auto (the default): the GPU"))?;
    }
    Ok(())
}
