//! Datagrams to events, the same for a capture and for live UDP: each payload is told by
//! its content — a Navico spoke frame by its shape; Garmin, Raymarine and Furuno messages by
//! the port they were sent to and their own framing (type words, lengths that agree);
//! ASTERIX CAT240 blocks; NMEA text — and decoded; anything else is counted. A Navico 03 C4 report names the radar's model, which says
//! whether its spokes carry Doppler codes (`navico`). `IngestStats` gathers what every parser skipped into one line.

use super::asterix::{self, AsterixStats, Message};
use super::capture::PcapStats;
use super::furuno;
use super::garmin;
use super::navico;
use super::nmea::{self, AttitudeSigns, NmeaStats};
use super::raymarine;
use super::recording::RecordingStats;
use super::vendor::VendorStats;
use crate::event::Event;
use crate::sweep::{SourceId, Sweep};

/// What one input's parsers read and skipped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct IngestStats {
    /// The capture reader's counts, for a capture.
    pub pcap: Option<PcapStats>,
    /// The recording reader's counts, for a recording.
    pub recording: Option<RecordingStats>,
    /// Navico spokes decoded.
    pub navico_spokes: u64,
    /// Navico spokes with a bad header, or frames of the wrong length.
    pub navico_bad: u64,
    /// Navico spokes whose heading is magnetic: drawn with it as it is (no variation known).
    pub navico_magnetic: u64,
    /// The Navico model the last 03 C4 report named (Doppler marks are read from a HALO only).
    pub navico_model: Option<navico::Model>,
    /// Garmin xHD, Fantom and HD spokes and reports.
    pub garmin: VendorStats,
    /// Raymarine Quantum and RD spokes, status reports and beacons.
    pub raymarine: VendorStats,
    /// Furuno spoke frames and model reports.
    pub furuno: VendorStats,
    /// ASTERIX CAT240 blocks and messages read and skipped.
    pub asterix: AsterixStats,
    /// NMEA 0183 sentences read and skipped.
    pub nmea: NmeaStats,
    /// Datagrams of no kind this reader knows.
    pub unknown_datagrams: u64,
    /// Live: datagrams lost because the reader fell behind.
    pub udp_dropped: u64,
    /// Live: datagrams the kernel dropped, its receive buffer full (Linux).
    pub udp_kernel_dropped: u64,
}

impl IngestStats {
    /// Everything read and skipped, on one line.
    pub fn summary(&self) -> String {
        let mut parts = Vec::new();
        if let Some(p) = &self.pcap {
            parts.push(format!("pcap: {}", p.summary()));
        }
        if let Some(r) = &self.recording {
            parts.push(format!("recording: {}", r.summary()));
        }
        if self.navico_spokes + self.navico_bad > 0 {
            let magnetic = if self.navico_magnetic > 0 {
                format!(", {} with a magnetic heading (made true with the variation when known)", self.navico_magnetic)
            } else {
                String::new()
            };
            let model = match self.navico_model {
                Some(m) => format!(", from a {m:?}"),
                None => ", model not reported (levels 14 and 15 read as echoes, not Doppler)".into(),
            };
            parts.push(format!(
                "navico: {} spokes, {} bad skipped{magnetic}{model}",
                self.navico_spokes, self.navico_bad
            ));
        }
        parts.extend(self.garmin.summary("garmin"));
        parts.extend(self.raymarine.summary("raymarine"));
        parts.extend(self.furuno.summary("furuno"));
        if self.asterix.blocks + self.asterix.malformed > 0 {
            parts.push(format!("asterix: {}", self.asterix.summary()));
        }
        if self.nmea.read + self.nmea.bad_checksum + self.nmea.malformed + self.nmea.unused + self.nmea.untimed > 0 {
            parts.push(format!("nmea: {}", self.nmea.summary()));
        }
        if self.unknown_datagrams > 0 {
            parts.push(format!("{} datagrams of no known kind skipped", self.unknown_datagrams));
        }
        if self.udp_dropped > 0 {
            parts.push(format!("{} datagrams lost while the display fell behind", self.udp_dropped));
        }
        if self.udp_kernel_dropped > 0 {
            parts.push(format!("{} datagrams dropped by the kernel (receive buffer full)", self.udp_kernel_dropped));
        }
        if parts.is_empty() { "input: nothing read".into() } else { format!("input: {}", parts.join("; ")) }
    }

    /// The radar the input's reports or spokes named, brand and model ("Garmin GMR xHD",
    /// "Furuno DRS4D-NXT"); None when none did.
    pub fn radar(&self) -> Option<String> {
        let navico = self.navico_model.map(|m| format!("Navico {m:?}"));
        let vendors = [("Garmin", &self.garmin), ("Raymarine", &self.raymarine), ("Furuno", &self.furuno)];
        let vendor = vendors.into_iter().find_map(|(brand, v)| v.model.map(|m| format!("{brand} {m}")));
        navico.or(vendor)
    }

    /// Input items refused as bad (not counting unused NMEA kinds or unknown datagrams).
    pub fn bad(&self) -> u64 {
        let pcap = self.pcap.map_or(0, |p| p.truncated + p.resynced + p.malformed + p.incomplete);
        let rec = self.recording.map_or(0, |r| r.malformed + r.truncated + r.damaged);
        pcap + rec
            + self.navico_bad
            + self.garmin.bad
            + self.raymarine.bad
            + self.furuno.bad
            + self.asterix.malformed
            + self.nmea.bad_checksum
            + self.nmea.malformed
            + self.udp_dropped
            + self.udp_kernel_dropped
    }
}

/// Turns datagrams into events.
pub struct Decoder {
    /// What the datagrams so far held and what was skipped.
    pub stats: IngestStats,
    asterix: asterix::Decoder,
    garmin: garmin::Decoder,
    raymarine: raymarine::Decoder,
    furuno: furuno::Decoder,
    signs: AttitudeSigns,
    messages: Vec<Message>,
    sweeps: Vec<Sweep>,
    /// The last magnetic heading passed on: (time, degrees).
    last_magnetic: Option<(f64, f32)>,
}

/// Seconds between readings of an unchanged magnetic spoke heading (well inside the time a
/// heading stands for, `engine::HEADING_STALE_S`).
const MAGNETIC_EVERY_S: f64 = 0.5;

impl Decoder {
    /// A decoder reading attitude sentences with these sign factors.
    pub fn new(signs: AttitudeSigns) -> Self {
        Decoder {
            stats: IngestStats::default(),
            asterix: asterix::Decoder::new(),
            garmin: garmin::Decoder::default(),
            raymarine: raymarine::Decoder::default(),
            furuno: furuno::Decoder::default(),
            signs,
            messages: Vec::new(),
            sweeps: Vec::new(),
            last_magnetic: None,
        }
    }

    /// A spoke's heading flagged magnetic, as the compass reading it is (the engine turns it
    /// true when the variation is known, else draws it labelled magnetic), never as a true
    /// heading: one reading when it changes, and at least every `MAGNETIC_EVERY_S`.
    fn magnetic_reading(&mut self, spoke: &navico::Spoke) -> Option<Event> {
        let degrees = spoke.sweep.heading_deg.filter(|_| spoke.heading_true == Some(false))?;
        let t_s = spoke.sweep.time_s;
        if self.last_magnetic.is_some_and(|(at, h)| h == degrees && t_s >= at && t_s - at < MAGNETIC_EVERY_S) {
            return None;
        }
        self.last_magnetic = Some((t_s, degrees));
        Some(Event::MagneticHeading { t_s, degrees: degrees as f64 })
    }

    /// One datagram received at `time_s`, sent to `source` (its sweeps carry it).
    pub fn datagram(&mut self, time_s: f64, source: SourceId, payload: &[u8], out: &mut Vec<Event>) {
        let port = source.0.map_or(0, |a| a.port());
        self.sweeps.clear();
        if garmin::is_garmin(port, payload) {
            self.garmin.datagram(time_s, source, payload, &mut self.sweeps);
            self.stats.garmin = self.garmin.stats.clone();
        } else if raymarine::is_raymarine(port, payload) {
            self.raymarine.datagram(time_s, source, payload, &mut self.sweeps);
            self.stats.raymarine = self.raymarine.stats.clone();
        } else if furuno::is_furuno(port, payload) {
            self.furuno.datagram(time_s, source, payload, &mut self.sweeps);
            self.stats.furuno = self.furuno.stats.clone();
        } else {
            self.other(time_s, source, payload, out);
        }
        out.extend(self.sweeps.drain(..).map(Event::Sweep));
    }

    /// A datagram of no vendor port: Navico, CAT240, NMEA or unknown, told by its shape.
    fn other(&mut self, time_s: f64, source: SourceId, payload: &[u8], out: &mut Vec<Event>) {
        if navico::is_spoke_frame(payload) {
            let (spokes, bad) = navico::decode_frame(payload, time_s, self.stats.navico_model);
            self.stats.navico_spokes += spokes.len() as u64;
            self.stats.navico_magnetic += spokes.iter().filter(|s| s.heading_true == Some(false)).count() as u64;
            self.stats.navico_bad += bad as u64;
            for spoke in spokes {
                out.extend(self.magnetic_reading(&spoke));
                let heading_deg = spoke.sweep.heading_deg.filter(|_| spoke.heading_true != Some(false));
                out.push(Event::Sweep(Sweep { source, heading_deg, ..spoke.sweep }));
            }
        } else if asterix::looks_like_cat240(payload) {
            self.messages.clear();
            self.asterix.decode(payload, &mut self.messages);
            for m in &self.messages {
                if let Message::Video(v) = m {
                    match asterix::sweep_from_video(v, time_s) {
                        Some(s) => out.push(Event::Sweep(Sweep { source, ..s })),
                        None => self.asterix.stats.malformed += 1,
                    }
                }
            }
            self.stats.asterix = self.asterix.stats;
        } else if let Some(model) = navico::model_report(payload) {
            self.stats.navico_model = Some(model);
        } else if matches!(payload.first(), Some(b'$' | b'!')) {
            nmea::datagram_events(&String::from_utf8_lossy(payload), time_s, &self.signs, &mut self.stats.nmea, out);
        } else {
            self.stats.unknown_datagrams += 1;
        }
    }
}
