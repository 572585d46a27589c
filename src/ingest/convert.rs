//! `radar-ppi convert`: an event stream written as a radar-ppi recording, as a pcap capture
//! of ASTERIX CAT240 video and NMEA 0183 (what a radar network would carry), or as a file of
//! CAT240 blocks.
//!
//! CAT240 carries amplitude only: I/Q and radar-made Doppler marks are dropped (and
//! counted), the sweep's heading travels as `$HEHDT` beside the video, attitude as
//! `$PFEC,GPatt`, own-ship velocity as `$GPVTG`.

use super::asterix::{encode_summary, encode_video, video_from_sweep};
use super::event::Event;
use super::nmea::{event_sentence, sentence};
use super::pcap;
use super::recording;
use std::io::{BufWriter, Write};
use std::path::Path;

/// What to write, told by the output's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Recording,
    Pcap,
    Asterix,
}

impl Format {
    pub fn from_path(path: &Path) -> Result<Self, String> {
        match path.extension().and_then(|e| e.to_str()) {
            Some("rppi") => Ok(Format::Recording),
            Some("pcap") => Ok(Format::Pcap),
            Some("ast") => Ok(Format::Asterix),
            _ => Err(format!("{}: the output's extension says its format: .rppi, .pcap or .ast", path.display())),
        }
    }
}

/// Where a converted capture's datagrams go: CAT240 to port 8600 (registered for ASTERIX, so
/// Wireshark dissects it as such), NMEA to 10110, as chart plotters broadcast it.
pub const ASTERIX_GROUP: ([u8; 4], u16) = ([239, 255, 240, 1], 8600);
pub const NMEA_BROADCAST: ([u8; 4], u16) = ([255, 255, 255, 255], 10110);
const SOURCE: ([u8; 4], u16) = ([10, 0, 0, 1], 40_000);
/// A compass heading is sent at most this often, seconds (and whenever it changes).
const HEADING_INTERVAL_S: f64 = 0.1;

/// What a conversion wrote and dropped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ConvertReport {
    pub sweeps: u64,
    pub sentences: u64,
    pub records: u64,
    /// Sweeps whose I/Q the output cannot carry.
    pub iq_dropped: u64,
    /// Doppler marks the output cannot carry.
    pub marks_dropped: u64,
}

impl std::fmt::Display for ConvertReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.records > 0 {
            write!(f, "{} records", self.records)
        } else {
            write!(
                f,
                "{} sweeps, {} NMEA sentences; not carried by CAT240: I/Q of {} sweeps, {} Doppler marks",
                self.sweeps, self.sentences, self.iq_dropped, self.marks_dropped
            )
        }
    }
}

/// Writes `events` to `path` in `format`; `compress` zlib-compresses CAT240 video.
pub fn write(events: &[Event], format: Format, path: &Path, compress: bool) -> Result<ConvertReport, String> {
    let name = path.display().to_string();
    let io = |e: std::io::Error| format!("{name}: {e}");
    let file = BufWriter::new(std::fs::File::create(path).map_err(io)?);
    let mut report = ConvertReport::default();
    match format {
        Format::Recording => {
            let mut w = recording::Writer::new(file).map_err(io)?;
            for e in events {
                w.write(e).map_err(io)?;
            }
            report.records = w.records;
            w.finish().map_err(io)?;
        }
        Format::Pcap => {
            let mut w = pcap::Writer::new(file).map_err(io)?;
            cat240(events, compress, &mut report, |t, kind, payload| {
                let dst = if kind == Payload::Asterix { ASTERIX_GROUP } else { NMEA_BROADCAST };
                w.write(t, SOURCE, dst, payload)
            })
            .map_err(io)?;
            w.finish().map_err(io)?;
        }
        Format::Asterix => {
            let mut w = file;
            cat240(
                events,
                compress,
                &mut report,
                |_, kind, payload| {
                    if kind == Payload::Asterix { w.write_all(payload) } else { Ok(()) }
                },
            )
            .map_err(io)?;
            w.flush().map_err(io)?;
        }
    }
    Ok(report)
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Payload {
    Asterix,
    Nmea,
}

/// The events as CAT240 blocks and NMEA sentences, each handed to `emit` with its time.
fn cat240(
    events: &[Event],
    compress: bool,
    report: &mut ConvertReport,
    mut emit: impl FnMut(f64, Payload, &[u8]) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let invalid = |e: String| std::io::Error::new(std::io::ErrorKind::InvalidData, e);
    let first_t = events.first().map_or(0.0, Event::time_s);
    let summary =
        encode_summary(0, 1, concat!("radar-ppi ", env!("CARGO_PKG_VERSION")), Some(first_t)).map_err(invalid)?;
    emit(first_t, Payload::Asterix, &summary)?;
    let mut index = 0u32;
    let mut last_heading: Option<(f64, f32)> = None;
    let mut last_azimuth: Option<f32> = None;
    for e in events {
        match e {
            Event::Sweep(s) => {
                if let Some(h) = s.heading_deg {
                    let due = last_heading.is_none_or(|(t, lh)| lh != h || s.time_s - t >= HEADING_INTERVAL_S);
                    if due {
                        emit(s.time_s, Payload::Nmea, sentence(&format!("HEHDT,{h:.2},T")).as_bytes())?;
                        report.sentences += 1;
                        last_heading = Some((s.time_s, h));
                    }
                }
                // The message covers the azimuth from this sweep to where the next one is
                // expected: the step from the last one.
                let width = last_azimuth.map_or(0.0, |a| (s.azimuth_deg - a).rem_euclid(360.0) as f64);
                last_azimuth = Some(s.azimuth_deg);
                let video = video_from_sweep(s, if width > 0.0 && width < 10.0 { width } else { 0.0 }, index, compress);
                emit(s.time_s, Payload::Asterix, &encode_video(&video).map_err(invalid)?)?;
                index = index.wrapping_add(1);
                report.sweeps += 1;
                report.iq_dropped += s.iq.is_some() as u64;
                report.marks_dropped += s.doppler.len() as u64;
            }
            Event::Radar(_) => {}
            other => {
                if let Some(text) = event_sentence(other) {
                    emit(other.time_s(), Payload::Nmea, text.as_bytes())?;
                    report.sentences += 1;
                }
            }
        }
    }
    Ok(())
}
