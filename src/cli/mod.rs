//! The input arguments both binaries take (`radar-ppi` and `radar-ppi-view`), as one clap
//! argument group, and what they open: a scenario, a file, or a radar live on UDP, always as
//! an `Input` the engine reads.

pub mod args;
pub mod rotations;

use crate::engine::SourceChoice;
use crate::ingest::input::{Input, InputError};
use crate::ingest::nmea::AttitudeSigns;
use crate::scenario::Scenario;
use crate::sim::{ScenarioEvents, Simulator};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::path::PathBuf;

/// Where the events come from.
#[derive(clap::Args, Clone, Debug)]
pub struct InputArgs {
    /// A scenario file to simulate.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["input", "udp"])]
    pub scenario: Option<PathBuf>,
    /// A file to read: a pcap or pcapng capture (plain or gzip) of Navico spokes, ASTERIX
    /// CAT240 and NMEA, a radar-ppi recording, a CAT240 file or an NMEA log (told by content).
    #[arg(long, value_name = "FILE", conflicts_with = "udp")]
    pub input: Option<PathBuf>,
    /// Listen live on these UDP endpoints (multicast groups are joined).
    #[arg(long, value_name = "GROUP:PORT[,…]", value_parser = parse_endpoints)]
    pub udp: Option<Endpoints>,
    /// The interface (its IPv4 address) to join multicast groups on.
    #[arg(long, value_name = "IP", default_value = "127.0.0.1")]
    pub interface: Ipv4Addr,
    /// An NMEA log whose heading, velocity and attitude are merged in by time (into a file
    /// or a live input; a scenario has its own sensors).
    #[arg(long, value_name = "LOG", conflicts_with = "scenario")]
    pub nmea: Option<PathBuf>,
    /// Sign factors for an attitude sensor mounted the other way (each 1 or -1).
    #[arg(long, value_name = "R,P", value_parser = parse_signs, allow_hyphen_values = true)]
    pub attitude_signs: Option<AttitudeSigns>,
    /// Which source to draw: A or B (range A or B of a dual-range radar, or two radars, in
    /// the order they appear), or the GROUP:PORT its sweeps are sent to (GROUP:PORT/B: range
    /// B of a radar that sends both ranges there, a Garmin xHD or a Furuno).
    #[arg(long, value_name = "A|B|GROUP:PORT[/B]", default_value = "A")]
    pub radar: SourceChoice,
}

/// UDP endpoints, `GROUP:PORT[,GROUP:PORT…]`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Endpoints(pub Vec<SocketAddrV4>);

/// How much of a scenario to simulate.
#[derive(Clone, Copy, Debug, Default)]
pub struct ScenarioRun {
    /// Whole rotations (one sweep more closes the last), the sensors running on 10 s past
    /// the last sweep; unlimited when None.
    pub rotations: Option<u32>,
    /// Coherent I/Q samples too (for Doppler).
    pub iq: bool,
}

impl InputArgs {
    /// True when some source was named.
    pub fn given(&self) -> bool {
        self.scenario.is_some() || self.input.is_some() || self.udp.is_some()
    }

    /// The scenario named, loaded.
    pub fn load_scenario(&self) -> Result<Option<Scenario>, String> {
        self.scenario.as_deref().map(Scenario::load).transpose()
    }

    /// Opens the source named (a scenario as `run` says).
    pub fn open(&self, run: ScenarioRun) -> Result<Input, String> {
        let signs = self.attitude_signs.unwrap_or_default();
        if let Some(scenario) = self.load_scenario()? {
            return Ok(scenario_input(scenario, run));
        }
        let text = |e: InputError| e.to_string();
        let input = match (&self.input, &self.udp) {
            (Some(path), _) => Input::open(path, &signs).map_err(text)?,
            (None, Some(endpoints)) => Input::listen(&endpoints.0, self.interface, &signs).map_err(text)?,
            (None, None) => return Err("--scenario, --input or --udp is required".into()),
        };
        match &self.nmea {
            Some(log) => {
                let log_input = Input::open(log, &signs).map_err(text)?;
                input.with_log(log_input).map_err(|e| format!("--nmea {}: {e}", log.display()))
            }
            None => Ok(input),
        }
    }
}

/// A scenario as an input.
pub fn scenario_input(scenario: Scenario, run: ScenarioRun) -> Input {
    let sim = Simulator::new(scenario).with_iq(run.iq);
    let events = match run.rotations {
        Some(n) => {
            let sweeps = n as u64 * sim.sweeps_per_rotation() + 1;
            let until = sweeps as f64 / sim.scenario().radar.prf_hz + 10.0;
            ScenarioEvents::new(sim, Some(sweeps), Some(until))
        }
        None => ScenarioEvents::new(sim, None, None),
    };
    Input::scenario(events)
}

/// `GROUP:PORT[,GROUP:PORT…]`.
pub fn parse_endpoints(text: &str) -> Result<Endpoints, String> {
    text.split(',')
        .map(|p| p.trim().parse::<SocketAddrV4>().map_err(|e| format!("{p}: {e} (expected ADDRESS:PORT)")))
        .collect::<Result<_, _>>()
        .map(Endpoints)
}

/// `R,P`, each 1 or -1.
pub fn parse_signs(text: &str) -> Result<AttitudeSigns, String> {
    match numbers(text)?[..] {
        [roll, pitch] if [roll, pitch].iter().all(|x| x.abs() == 1.0) => Ok(AttitudeSigns { roll, pitch }),
        _ => Err("expected R,P each 1 or -1".into()),
    }
}

/// `X,Y,Z` in metres.
pub fn parse_lever_arm(text: &str) -> Result<glam::DVec3, String> {
    match numbers(text)?[..] {
        [x, y, z] => Ok(glam::DVec3::new(x, y, z)),
        _ => Err("expected X,Y,Z in metres".into()),
    }
}

/// Finite numbers separated by commas: "3,0,-9.8".
pub fn numbers(text: &str) -> Result<Vec<f64>, String> {
    text.split(',')
        .map(|p| {
            let v: f64 = p.trim().parse().map_err(|e| format!("'{}': {e}", p.trim()))?;
            if v.is_finite() { Ok(v) } else { Err(format!("'{}' is not finite", p.trim())) }
        })
        .collect()
}

/// How a binary answers a clap error: `--help` and `--version` print and exit 0; a usage
/// error is one line on stderr (with the choices a value has) and exit 2.
pub fn clap_exit(e: clap::Error, program: &str) -> std::process::ExitCode {
    use clap::error::ErrorKind;
    if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
        let _ = e.print();
        return std::process::ExitCode::SUCCESS;
    }
    let text = e.render().to_string();
    let lines: Vec<&str> = text.lines().take_while(|l| !l.trim().is_empty()).map(str::trim).collect();
    let reason = lines.join(" ");
    eprintln!("{program}: {} (see {program} --help)", reason.strip_prefix("error: ").unwrap_or(&reason));
    std::process::ExitCode::from(2)
}
