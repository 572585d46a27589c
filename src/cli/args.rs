//! The command line of `radar-ppi` as clap types, and the checks of its arguments that need
//! no input (run before any work, so a bad argument is exit 2 at once). The binary
//! (`src/main.rs`) runs the commands; these types live in the library so that the fuzz
//! target `cli` can drive the same parser and checks.

use super::InputArgs;
use crate::engine::TrackSetup;
use crate::track::zones::{GuardZone, MAX_ZONES};
use crate::{Interpolation, Motion, Orientation, PaletteKind, PpiConfig};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::time::Duration;

/// Most scans `doppler` simulates: the rows of every scan are held (≈ 200 bytes a target a
/// scan), so this bounds the table's memory; 10,000 scans are hours of radar time.
pub const MAX_SCANS: u32 = 10_000;

/// The command line of `radar-ppi`.
#[derive(Parser)]
#[command(
    name = "radar-ppi",
    version,
    about = "Ship-radar PPI display engine: render, record, convert, Doppler, benchmarks"
)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Subcommand)]
pub enum Command {
    /// Draw an input (scenario, file or live UDP) to a PNG.
    Render(RenderArgs),
    /// Write an input as a radar-ppi recording (.rppi).
    Record(RecordArgs),
    /// Write an input as a recording (.rppi), a CAT240 capture (.pcap) or CAT240 blocks (.ast).
    Convert(ConvertArgs),
    /// Per-target radial velocities of a scenario or a recording with I/Q, as CSV or JSON.
    Doppler(DopplerArgs),
    /// Track targets (ARPA): a row per track per rotation, alarms, TTM/TLL over UDP.
    Track(TrackArgs),
    /// Benchmark the display pipeline against the naive baseline.
    Bench(BenchArgs),
    /// Benchmark the Doppler estimator against simulated truth.
    BenchDoppler(JsonArg),
    /// Benchmark the tracker against simulated truth in the standard's four scenarios.
    BenchTrack(BenchTrackArgs),
    /// Benchmark decoding a capture, as a multiple of real time.
    BenchIngest(BenchIngestArgs),
    /// Run hours of simulated radar time through the engine and display: memory and counters.
    Soak(SoakArgs),
    /// Print the GPU adapter the other commands would use.
    Adapter,
    /// The operator's window (runs radar-ppi-view; `radar-ppi view --help`).
    #[command(disable_help_flag = true)]
    View {
        /// The viewer's own arguments.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true)]
        args: Vec<String>,
    },
}

/// Where a command's GPU work runs.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum BackendArg {
    /// The GPU, unless the only one is a software rasteriser (lavapipe/llvmpipe, WARP,
    /// SwiftShader): on those the CPU reference is the faster (docs/BENCHMARKS.md).
    Auto,
    /// The GPU, even a software one (the CPU reference when there is none).
    Gpu,
    /// The CPU reference.
    Cpu,
}

/// A switch.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum OnOff {
    /// On.
    On,
    /// Off.
    Off,
}

/// `render`'s arguments.
#[derive(Args)]
pub struct RenderArgs {
    /// What to read.
    #[command(flatten)]
    pub input: InputArgs,
    /// The PNG to write.
    #[arg(long, value_name = "FILE.png")]
    pub out: PathBuf,
    /// Raster width and height in pixels.
    #[arg(long, default_value_t = 1024)]
    pub size: u32,
    /// Display range in metres (default: the radar's own).
    #[arg(long, value_name = "METRES")]
    pub range: Option<f32>,
    /// North-up (from the heading), head-up, or auto: north-up while a heading is at most
    /// 5 s old, head-up otherwise (each switch said on stderr). North-up with no heading at
    /// all is an error.
    #[arg(long, default_value = "auto", value_parser = ["auto", "north-up", "head-up"])]
    pub orientation: String,
    /// The colours levels are painted in.
    #[arg(long, default_value = "gray", value_parser = ["gray", "day", "dusk", "night"])]
    pub palette: String,
    /// Whole rotations to draw (default 1; live: until --seconds or Ctrl-C). From a file,
    /// the last N complete ones (no sweeps lost), or the first N from --start.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub rotations: Option<u32>,
    /// Draw the first complete rotations beginning at least this many seconds into the file.
    #[arg(long, value_name = "SECONDS", requires = "input", value_parser = non_negative_seconds)]
    pub start: Option<f64>,
    /// Live: how long to listen, seconds.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// How pixels between two real sweeps are filled.
    #[arg(long, default_value = "linear", value_parser = ["linear", "hold", "average"])]
    pub interp: String,
    /// Solitary-data removal along range.
    #[arg(long, value_enum, default_value_t = OnOff::On)]
    pub despeckle: OnOff,
    /// The level at and above which a sample counts as data, for despeckle.
    #[arg(long, default_value_t = 32)]
    pub despeckle_threshold: u8,
    /// Despeckle window before a sample, samples.
    #[arg(long, default_value_t = 1)]
    pub n1: u32,
    /// Despeckle window after a sample, samples.
    #[arg(long, default_value_t = 1)]
    pub n2: u32,
    /// Solitary-data removal along azimuth too.
    #[arg(long, value_enum, default_value_t = OnOff::Off)]
    pub despeckle_azimuth: OnOff,
    /// Widest azimuth gap still interpolated, degrees.
    #[arg(long, value_name = "DEG")]
    pub max_gap: Option<f32>,
    /// Trail persistence, 0..1 (0 = no trails).
    #[arg(long, default_value_t = 0.0)]
    pub trails: f32,
    /// Relative motion with relative or true trails, or true motion (own ship moves across the
    /// picture, reset near its edge). True ones need north-up and own ship's velocity (VTG,
    /// RMC, or the scenario's own ship).
    #[arg(long, default_value = "relative", value_parser = ["relative", "true-trails", "true"])]
    pub motion: String,
    /// Where the work runs.
    #[arg(long, value_enum, default_value_t = BackendArg::Auto)]
    pub backend: BackendArg,
    /// Draw Doppler: targets by compensated radial velocity (scenario), or the radar's own
    /// VelocityTrack marks (capture).
    #[arg(long)]
    pub doppler: bool,
    /// Say which adapter draws.
    #[arg(long)]
    pub verbose: bool,
}

/// `record`'s arguments.
#[derive(Args)]
pub struct RecordArgs {
    /// What to read.
    #[command(flatten)]
    pub input: InputArgs,
    /// The file to write.
    #[arg(long, value_name = "FILE.rppi")]
    pub out: PathBuf,
    /// Scenario: whole rotations to record.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    pub rotations: u32,
    /// Scenario: record coherent I/Q samples too.
    #[arg(long)]
    pub iq: bool,
    /// Live: how long to listen, seconds.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Say the peak memory used.
    #[arg(long)]
    pub verbose: bool,
}

/// `convert`'s arguments.
#[derive(Args)]
pub struct ConvertArgs {
    /// What to read.
    #[command(flatten)]
    pub input: InputArgs,
    /// The output; its extension says the format: .rppi, .pcap or .ast.
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// zlib-compress CAT240 video.
    #[arg(long)]
    pub compress: bool,
    /// Live: how long to listen, seconds.
    #[arg(long, default_value_t = 10.0)]
    pub seconds: f64,
    /// Say the peak memory used.
    #[arg(long)]
    pub verbose: bool,
}

/// How `doppler` writes its table.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TableFormat {
    /// Comma-separated values, a header line first.
    Csv,
    /// A JSON array of rows.
    Json,
}

/// `doppler`'s arguments.
#[derive(Args)]
pub struct DopplerArgs {
    /// What to read.
    #[command(flatten)]
    pub input: InputArgs,
    /// Scenario: scans to simulate (at most 10,000: every scan's rows are kept, for the
    /// lever-arm fit and the table).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=MAX_SCANS as i64))]
    pub scans: u32,
    /// Pulse-pair lag Δm, sweeps.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    pub lag: u32,
    /// The table format.
    #[arg(long, value_enum, default_value_t = TableFormat::Csv)]
    pub format: TableFormat,
    /// Antenna offset from the centre of gravity (body axes, metres), or auto to calibrate.
    #[arg(long, value_name = "auto|X,Y,Z", allow_hyphen_values = true)]
    pub lever_arm: Option<String>,
    /// Where the work runs.
    #[arg(long, value_enum, default_value_t = BackendArg::Auto)]
    pub backend: BackendArg,
    /// Video level at which a sample belongs to a target.
    #[arg(long, value_name = "LEVEL")]
    pub threshold: Option<u8>,
}

/// `track`'s arguments.
#[derive(Args)]
pub struct TrackArgs {
    /// What to read.
    #[command(flatten)]
    pub input: InputArgs,
    /// A file to read (the same as --input FILE).
    #[arg(value_name = "INPUT", conflicts_with_all = ["input", "scenario", "udp"])]
    pub file: Option<PathBuf>,
    /// Radar minutes to track: a scenario 6 unless given, a file all of it, live until Ctrl-C.
    #[arg(long, value_parser = track_minutes)]
    pub minutes: Option<f64>,
    /// Output format: CSV (alarms on stderr) or JSON objects, one per line.
    #[arg(long, value_enum, default_value_t = TableFormat::Csv)]
    pub format: TableFormat,
    /// Doppler aiding from the input's I/Q.
    #[arg(long, value_enum, default_value_t = OnOff::On)]
    pub doppler: OnOff,
    /// What to acquire: auto (every echo), none (guard zones only), or places R_M,BRG_DEG;…
    #[arg(long, value_name = "auto|none|R_M,BRG_DEG;…", default_value = "auto", value_parser = parse_acquire)]
    pub acquire: Acquire,
    /// A guard zone, up to two: ranges in metres, a sector clockwise from FROM to TO, from the
    /// bow unless `true`; `exclude` makes it an exclusion zone.
    #[arg(long, value_name = "INNER_M,OUTER_M,FROM_DEG,TO_DEG[,true][,exclude]", value_parser = GuardZone::parse)]
    pub guard: Vec<GuardZone>,
    /// CPA alarm limit, nautical miles.
    #[arg(long, value_name = "NM", default_value_t = 0.5)]
    pub cpa_limit: f64,
    /// TCPA alarm limit, minutes.
    #[arg(long, value_name = "MIN", default_value_t = 12.0)]
    pub tcpa_limit: f64,
    /// Send $RATTM (and $RATLL when own position is known) to this UDP address.
    #[arg(long, value_name = "HOST:PORT")]
    pub nmea_out: Option<String>,
    /// Video level of a plot (a file without Doppler: 40 unless given).
    #[arg(long, value_name = "LEVEL")]
    pub threshold: Option<u8>,
    /// Largest echo that is a target, metres (in range, and across the beam beyond its
    /// spread): land and extended echoes are bigger.
    #[arg(long, value_name = "METRES", default_value_t = 500.0, value_parser = max_size)]
    pub max_size: f64,
}

/// `--max-size`: 10 m to 10 km.
fn max_size(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(m) if (10.0..=10_000.0).contains(&m) => Ok(m),
        _ => Err(format!("expected metres from 10 to 10000, got {text}")),
    }
}

/// What `track` acquires.
#[derive(Clone, Debug, PartialEq)]
pub enum Acquire {
    /// Every echo no track holds.
    Auto,
    /// These places (range m, true bearing °); none for guard zones only.
    Places(Vec<(f64, f64)>),
}

fn parse_acquire(text: &str) -> Result<Acquire, String> {
    match text {
        "auto" => return Ok(Acquire::Auto),
        "none" => return Ok(Acquire::Places(Vec::new())),
        _ => {}
    }
    let place = |p: &str| -> Result<(f64, f64), String> {
        let (r, b) = p.split_once(',').ok_or(format!("{p:?}: want R_M,BRG_DEG"))?;
        let r: f64 = r.trim().parse().map_err(|_| format!("{r:?} is not a range"))?;
        let b: f64 = b.trim().parse().map_err(|_| format!("{b:?} is not a bearing"))?;
        if !(r > 0.0 && r <= crate::config::MAX_RANGE_M as f64 && b.is_finite()) {
            return Err(format!("{p:?}: want a range in (0, 1,000 km] and a bearing"));
        }
        Ok((r, b))
    };
    text.split(';').filter(|p| !p.trim().is_empty()).map(place).collect::<Result<_, _>>().map(Acquire::Places)
}

/// Minutes for `track`: positive, at most a day.
fn track_minutes(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(m) if m > 0.0 && m <= 1440.0 => Ok(m),
        _ => Err(format!("expected minutes above 0 and at most 1440, got {text}")),
    }
}

impl TrackArgs {
    /// The input named, the positional file as --input.
    pub fn input_args(&self) -> InputArgs {
        let mut input = self.input.clone();
        if let Some(f) = &self.file {
            input.input = Some(f.clone());
        }
        input
    }

    /// The tracking settings the arguments give, checked: at most two zones, limits positive.
    pub fn apply(&self, setup: &mut TrackSetup) -> Result<(), String> {
        if self.guard.len() > MAX_ZONES {
            return Err(format!("--guard: at most {MAX_ZONES} zones"));
        }
        if !(self.cpa_limit >= 0.0 && self.cpa_limit <= 100.0 && self.tcpa_limit >= 0.0 && self.tcpa_limit <= 1440.0) {
            return Err("--cpa-limit 0–100 NM and --tcpa-limit 0–1440 min".into());
        }
        let t = &mut setup.tracker;
        t.doppler = self.doppler == OnOff::On;
        t.auto_acquire = self.acquire == Acquire::Auto;
        t.zones = self.guard.clone();
        t.cpa_limit_m = self.cpa_limit * 1852.0;
        t.tcpa_limit_s = self.tcpa_limit * 60.0;
        if let Some(level) = self.threshold {
            setup.plots.threshold = level;
        }
        setup.plots.max_size_m = self.max_size;
        Ok(())
    }
}

/// `bench`'s arguments.
#[derive(Args)]
pub struct BenchArgs {
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
    /// Seconds each measurement runs.
    #[arg(long, default_value_t = 2.0)]
    pub seconds: f64,
}

/// `soak`'s arguments.
#[derive(Args)]
pub struct SoakArgs {
    /// The scene (its antenna turned at --rpm).
    #[arg(long, value_name = "FILE", default_value = "assets/scenarios/harbour.toml")]
    pub scenario: PathBuf,
    /// Radar minutes to run.
    #[arg(long, default_value_t = 60.0, value_parser = minutes)]
    pub minutes: f64,
    /// Antenna rotations per minute.
    #[arg(long, default_value_t = 48.0)]
    pub rpm: f64,
    /// Raster width and height in pixels.
    #[arg(long, default_value_t = 512)]
    pub size: u32,
    /// Where the work runs.
    #[arg(long, value_enum, default_value = "cpu")]
    pub backend: BackendArg,
}

/// Radar minutes for `soak`: more than one (the first minute is its reference), at most a day.
fn minutes(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(m) if (1.0..=1440.0).contains(&m) => Ok(m),
        _ => Err(format!("expected minutes from 1 to 1440, got {text}")),
    }
}

/// Arguments of a command whose only choice is JSON output.
#[derive(Args)]
pub struct JsonArg {
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `bench-track`'s arguments.
#[derive(Args)]
pub struct BenchTrackArgs {
    /// Print JSON instead of the tables.
    #[arg(long)]
    pub json: bool,
    /// Also draw each scenario's errors against time into this directory (PNG).
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Plot-level Monte Carlo runs per scenario and mode.
    #[arg(long, default_value_t = 500, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub runs: u32,
    /// End-to-end runs through the simulated video per scenario and mode (0: none).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(0..=1000))]
    pub video_runs: u32,
}

/// `bench-ingest`'s arguments.
#[derive(Args)]
pub struct BenchIngestArgs {
    /// The capture to decode.
    #[arg(long, value_name = "CAPTURE", default_value = "../shared/data/navico/halo_and_0183.pcap")]
    pub input: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `--seconds` as a duration, refusing what is not a positive, representable time.
pub fn listen_for(seconds: f64) -> Result<Duration, String> {
    Duration::try_from_secs_f64(seconds)
        .ok()
        .filter(|d| !d.is_zero())
        .ok_or_else(|| format!("--seconds {seconds:?}: expected a positive number of seconds"))
}

/// The display settings `render`'s arguments give, checked (the sample count comes later,
/// from the first sweep).
pub fn render_config(a: &RenderArgs) -> Result<PpiConfig, String> {
    let mut config = PpiConfig::new(a.size, a.range.unwrap_or(1.0), 1);
    config.orientation = match a.orientation.as_str() {
        "auto" => Orientation::NorthUp,
        other => other.parse::<Orientation>()?,
    };
    config.palette = a.palette.parse::<PaletteKind>()?;
    config.interpolation = a.interp.parse::<Interpolation>()?;
    config.despeckle.enabled = a.despeckle == OnOff::On;
    config.despeckle.threshold = a.despeckle_threshold;
    config.despeckle.n1 = a.n1;
    config.despeckle.n2 = a.n2;
    config.despeckle.along_azimuth = a.despeckle_azimuth == OnOff::On;
    config.max_gap_deg = a.max_gap.unwrap_or(config.max_gap_deg);
    config.trail_persistence = a.trails;
    config.motion = a.motion.parse::<Motion>()?;
    // The sample count comes from the first sweep; everything else is checked now.
    config.validate()?;
    Ok(config)
}

/// A time into a file, seconds: finite and not negative.
fn non_negative_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("'{text}' is not a number of seconds ≥ 0")),
    }
}
