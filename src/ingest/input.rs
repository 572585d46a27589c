//! `--input FILE`: any file radar-ppi reads, its kind told by its content — a libpcap
//! capture (plain or gzip) of Navico spokes, ASTERIX CAT240 and NMEA; a radar-ppi
//! recording; a file of concatenated CAT240 blocks; an NMEA log — turned into one
//! time-ordered event stream with the counts of what was skipped.

use super::decoder::{Decoder, IngestStats};
use super::event::{Event, merge};
use super::nmea::{self, AttitudeSigns};
use super::{asterix, pcap, recording};
use std::path::Path;

/// What kind of file an input was.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    Capture,
    Recording,
    Asterix,
    NmeaLog,
    /// Received live.
    Udp,
}

impl InputKind {
    pub fn name(self) -> &'static str {
        match self {
            InputKind::Capture => "pcap capture",
            InputKind::Recording => "radar-ppi recording",
            InputKind::Asterix => "ASTERIX CAT240 file",
            InputKind::NmeaLog => "NMEA 0183 log",
            InputKind::Udp => "UDP stream",
        }
    }
}

/// A whole input, decoded.
pub struct Input {
    pub kind: InputKind,
    pub events: Vec<Event>,
    pub stats: IngestStats,
}

impl Input {
    pub fn sweeps(&self) -> impl Iterator<Item = &crate::Sweep> {
        self.events.iter().filter_map(|e| match e {
            Event::Sweep(s) => Some(s),
            _ => None,
        })
    }

    /// Adds the events of an NMEA log (beside a capture or a recording), in time order, and
    /// its sentence counts.
    pub fn merge(&mut self, other: Input) {
        self.events = merge(std::mem::take(&mut self.events), other.events).collect();
        self.stats.nmea.add(&other.stats.nmea);
    }
}

/// The kind of a file from its first bytes.
pub fn detect(head: &[u8]) -> Option<InputKind> {
    if pcap::looks_like_pcap(head) {
        Some(InputKind::Capture)
    } else if recording::looks_like_recording(head) {
        Some(InputKind::Recording)
    } else if asterix::looks_like_cat240(head) {
        Some(InputKind::Asterix)
    } else {
        let text = head
            .iter()
            .position(|&b| b == b'$')
            .filter(|&p| head[..p].iter().all(|b| b.is_ascii_graphic() || b.is_ascii_whitespace()));
        text.map(|_| InputKind::NmeaLog)
    }
}

/// Reads and decodes a file of any kind radar-ppi knows.
pub fn open(path: &Path, signs: &AttitudeSigns) -> Result<Input, String> {
    let name = path.display();
    let bytes = pcap::load(path)?;
    let kind = detect(&bytes).ok_or_else(|| {
        format!("{name}: not a recognised input (a pcap capture, a radar-ppi recording, ASTERIX CAT240 or an NMEA log)")
    })?;
    let mut decoder = Decoder::new(*signs);
    let mut events = Vec::new();
    match kind {
        InputKind::Capture => {
            let (datagrams, stats) = pcap::parse(&bytes).map_err(|e| format!("{name}: {e}"))?;
            for d in &datagrams {
                decoder.datagram(d.time_s, &d.payload, &mut events);
            }
            decoder.stats.pcap = Some(stats);
        }
        InputKind::Asterix => {
            // A file of blocks carries only the time of day: sweeps take it (a day's seconds).
            let mut messages = Vec::new();
            let mut d = asterix::Decoder::new();
            d.decode(&bytes, &mut messages);
            for m in &messages {
                if let asterix::Message::Video(v) = m {
                    match asterix::sweep_from_video(v, v.time_of_day_s.unwrap_or(0.0)) {
                        Some(s) => events.push(Event::Sweep(s)),
                        None => d.stats.malformed += 1,
                    }
                }
            }
            decoder.stats.asterix = d.stats;
        }
        InputKind::Recording => {
            let mut reader = recording::Reader::new(&bytes[..]).map_err(|e| format!("{name}: {e}"))?;
            for e in reader.by_ref() {
                events.push(e.map_err(|e| format!("{name}: {e}"))?);
            }
            decoder.stats.recording = Some(reader.stats);
        }
        InputKind::Udp => return Err(format!("{name}: a file cannot be a live stream")),
        InputKind::NmeaLog => {
            let (e, stats) = nmea::log_events(&String::from_utf8_lossy(&bytes), signs);
            events = e;
            decoder.stats.nmea = stats;
        }
    }
    Ok(Input { kind, events, stats: decoder.stats })
}

/// Listens on UDP endpoints for `duration` and decodes what arrives (Navico spokes, ASTERIX,
/// NMEA), as a capture of it would be.
pub fn listen(
    endpoints: &[std::net::SocketAddrV4],
    interface: std::net::Ipv4Addr,
    duration: std::time::Duration,
    signs: &AttitudeSigns,
) -> Result<Input, String> {
    let listener = super::udp::Listener::open(endpoints, interface)?;
    let mut decoder = Decoder::new(*signs);
    let mut events = Vec::new();
    let end = std::time::Instant::now() + duration;
    loop {
        let left = end.saturating_duration_since(std::time::Instant::now());
        if left.is_zero() {
            break;
        }
        if let Some(d) = listener.next(left) {
            decoder.datagram(d.time_s, &d.payload, &mut events);
        }
    }
    Ok(Input { kind: InputKind::Udp, events, stats: decoder.stats })
}
