//! `radar-ppi convert`: an event stream written as a radar-ppi recording, as a pcap capture
//! of ASTERIX CAT240 video and NMEA 0183 (what a radar network would carry), or as a file of
//! CAT240 blocks.
//!
//! CAT240 carries amplitude only: I/Q and radar-made Doppler marks are dropped (and
//! counted), the sweep's heading travels as `$HEHDT` beside the video, attitude as
//! `$PFEC,GPatt`, own-ship velocity as `$GPVTG`.

use super::asterix::{encode_summary, encode_video, video_from_sweep};
use super::nmea::{event_sentence, sentence};
use super::pcap;
use super::recording;
use crate::event::Event;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// What to write, told by the output's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// A radar-ppi recording (`.rppi`).
    Recording,
    /// A pcap capture of CAT240 video and NMEA sentences (`.pcap`).
    Pcap,
    /// CAT240 blocks, one after another (`.ast`).
    Asterix,
}

impl Format {
    /// The format `path`'s extension names.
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
/// Where a converted capture's NMEA sentences go (broadcast, port 10110).
pub const NMEA_BROADCAST: ([u8; 4], u16) = ([255, 255, 255, 255], 10110);
const SOURCE: ([u8; 4], u16) = ([10, 0, 0, 1], 40_000);
/// A compass heading is sent at most this often, seconds (and whenever it changes).
const HEADING_INTERVAL_S: f64 = 0.1;

/// What a conversion wrote and dropped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ConvertReport {
    /// Sweeps written.
    pub sweeps: u64,
    /// NMEA sentences written.
    pub sentences: u64,
    /// Records written to a recording.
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

/// An output file being written: events go in one at a time. It is written beside its
/// final name and renamed into place by `finish`, so an old file of that name survives a
/// failure part-way (a full disk, bad input, Ctrl-C).
pub struct Converter {
    /// None once finished.
    sink: Option<Sink>,
    compress: bool,
    report: ConvertReport,
    path: PathBuf,
    partial: PathBuf,
    /// The CAT240 video message index, the last heading sent (time, degrees) and azimuth.
    index: u32,
    last_heading: Option<(f64, f32)>,
    last_azimuth: Option<f32>,
    summary_sent: bool,
}

enum Sink {
    Recording(recording::Writer<BufWriter<File>>),
    Pcap(pcap::Writer<BufWriter<File>>),
    Asterix(BufWriter<File>),
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Payload {
    Asterix,
    Nmea,
}

impl Converter {
    /// Starts writing `path` in `format`; `compress` zlib-compresses CAT240 video.
    pub fn create(path: &Path, format: Format, compress: bool) -> Result<Self, String> {
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let partial = path.with_file_name(format!(".{name}.partial"));
        let io = |e: std::io::Error| format!("{}: {e}", path.display());
        let file = BufWriter::new(File::create(&partial).map_err(io)?);
        let sink = match format {
            Format::Recording => recording::Writer::new(file).map(Sink::Recording),
            Format::Pcap => pcap::Writer::new(file).map(Sink::Pcap),
            Format::Asterix => Ok(Sink::Asterix(file)),
        };
        let sink = sink.map_err(|e| {
            let _ = std::fs::remove_file(&partial);
            io(e)
        })?;
        Ok(Converter {
            sink: Some(sink),
            compress,
            report: ConvertReport::default(),
            path: path.to_path_buf(),
            partial,
            index: 0,
            last_heading: None,
            last_azimuth: None,
            summary_sent: false,
        })
    }

    /// Writes one event.
    pub fn write(&mut self, event: &Event) -> Result<(), String> {
        let result = match &mut self.sink {
            Some(Sink::Recording(w)) => w.write(event),
            _ => self.cat240(event),
        };
        result.map_err(|e| format!("{}: {e}", self.path.display()))
    }

    /// Finishes the file and puts it in place; what was written.
    pub fn finish(mut self) -> Result<ConvertReport, String> {
        let io = |e: std::io::Error| format!("{}: {e}", self.path.display());
        let file = match self.sink.take() {
            Some(Sink::Recording(w)) => {
                self.report.records = w.records;
                w.finish().map_err(io)?
            }
            Some(Sink::Pcap(w)) => w.finish().map_err(io)?,
            Some(Sink::Asterix(mut w)) => {
                w.flush().map_err(io)?;
                w
            }
            None => return Ok(self.report),
        };
        file.into_inner().map_err(|e| io(e.into_error()))?.sync_all().map_err(io)?;
        std::fs::rename(&self.partial, &self.path).map_err(io)?;
        Ok(self.report)
    }

    /// An event as CAT240 blocks and NMEA sentences.
    fn cat240(&mut self, event: &Event) -> std::io::Result<()> {
        let invalid = |e: String| std::io::Error::new(std::io::ErrorKind::InvalidData, e);
        if !self.summary_sent {
            self.summary_sent = true;
            let t = event.time_s();
            let text = concat!("radar-ppi ", env!("CARGO_PKG_VERSION"));
            self.emit(t, Payload::Asterix, &encode_summary(0, 1, text, Some(t)).map_err(invalid)?)?;
        }
        match event {
            Event::Sweep(s) => {
                if let Some(h) = s.heading_deg {
                    let due = self.last_heading.is_none_or(|(t, lh)| lh != h || s.time_s - t >= HEADING_INTERVAL_S);
                    if due {
                        self.emit(s.time_s, Payload::Nmea, sentence(&format!("HEHDT,{h:.2},T")).as_bytes())?;
                        self.report.sentences += 1;
                        self.last_heading = Some((s.time_s, h));
                    }
                }
                // The message covers the azimuth from this sweep to where the next one is
                // expected: the step from the last one.
                let width = self.last_azimuth.map_or(0.0, |a| (s.azimuth_deg - a).rem_euclid(360.0) as f64);
                self.last_azimuth = Some(s.azimuth_deg);
                let width = if width > 0.0 && width < 10.0 { width } else { 0.0 };
                let video = video_from_sweep(s, width, self.index, self.compress);
                self.emit(s.time_s, Payload::Asterix, &encode_video(&video).map_err(invalid)?)?;
                self.index = self.index.wrapping_add(1);
                self.report.sweeps += 1;
                self.report.iq_dropped += s.iq.is_some() as u64;
                self.report.marks_dropped += s.doppler.len() as u64;
            }
            Event::Radar(_) => {}
            other => {
                if let Some(text) = event_sentence(other) {
                    self.emit(other.time_s(), Payload::Nmea, text.as_bytes())?;
                    self.report.sentences += 1;
                }
            }
        }
        Ok(())
    }

    fn emit(&mut self, t: f64, kind: Payload, payload: &[u8]) -> std::io::Result<()> {
        match &mut self.sink {
            Some(Sink::Pcap(w)) => {
                let dst = if kind == Payload::Asterix { ASTERIX_GROUP } else { NMEA_BROADCAST };
                w.write(t, SOURCE, dst, payload)
            }
            Some(Sink::Asterix(w)) if kind == Payload::Asterix => w.write_all(payload),
            _ => Ok(()),
        }
    }
}

impl Drop for Converter {
    /// A file never finished is not left half-written beside the output.
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.partial);
    }
}
