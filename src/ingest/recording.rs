//! radar-ppi's own recording format (`.rppi`, docs/RECORDING.md): everything the pipeline
//! uses — sweeps with amplitude, optional I/Q and Doppler marks, attitude, heading, own-ship
//! velocity — as a stream of length-prefixed records, written and read one at a time.
//!
//! ```text
//! file    = magic "RPPIREC\n" · u16 version (1) · u16 reserved (0) · record*
//! record  = u8 kind · u32 length · payload[length]          (all little-endian)
//! kind 1  sweep:    f64 time · f32 azimuth · f32 heading (NaN = none) · f32 range · u32 n ·
//!                   u8 flags (1 = I/Q, 2 = Doppler marks) · u8 amplitude[n] ·
//!                   [f32 i, f32 q][n] if I/Q · u32 m · (u16 sample, u8 motion)[m] if marks
//! kind 2  attitude: f64 time · f64 roll · f64 pitch
//! kind 3  heading:  f64 time · f64 degrees true
//! kind 4  velocity: f64 time · f64 speed m/s · f64 course degrees true
//! kind 5  radar:    f64 time · f64 frequency Hz · f64 PRF Hz · f64 beamwidth degrees
//! kind 6  source:   u8 has address (0/1) · u8 ipv4[4] · u16 port — the stream the sweeps
//!                   after it came from (none before the first such record)
//! ```
//!
//! A reader skips (and counts) record kinds it does not know, so later minor additions stay
//! readable; a file of a newer major version is refused with a message. A record whose
//! payload does not match its kind, or whose values are not finite, is counted and skipped;
//! the length prefix lets reading go on at the next record.

use crate::event::{Event, RadarInfo};
use crate::motion::Attitude;
use crate::sweep::{DopplerMark, Motion, SourceId, Sweep};
use std::io::{self, Read, Write};

/// The first bytes of every recording.
pub const MAGIC: &[u8; 8] = b"RPPIREC\n";
/// The format version this reader and writer speak.
pub const VERSION: u16 = 1;

const SWEEP: u8 = 1;
const ATTITUDE: u8 = 2;
const HEADING: u8 = 3;
const VELOCITY: u8 = 4;
const RADAR: u8 = 5;
const SOURCE: u8 = 6;
const FLAG_IQ: u8 = 1;
const FLAG_MARKS: u8 = 2;
/// Largest record accepted: a sweep of 65 536 samples with I/Q and marks fits.
const MAX_RECORD: usize = 1 << 20;

/// True when `bytes` start like a recording.
pub fn looks_like_recording(bytes: &[u8]) -> bool {
    bytes.starts_with(MAGIC)
}

/// Writes events as records.
pub struct Writer<W: Write> {
    out: W,
    buf: Vec<u8>,
    /// Records written so far.
    pub records: u64,
    /// The source the last sweep written came from.
    source: SourceId,
}

impl<W: Write> Writer<W> {
    /// Starts a recording (its header) on `out`.
    pub fn new(mut out: W) -> io::Result<Self> {
        out.write_all(MAGIC)?;
        out.write_all(&VERSION.to_le_bytes())?;
        out.write_all(&0u16.to_le_bytes())?;
        Ok(Writer { out, buf: Vec::new(), records: 0, source: SourceId::default() })
    }

    /// Writes one event (and, before a sweep from another stream, a source record).
    pub fn write(&mut self, event: &Event) -> io::Result<()> {
        if let Event::Sweep(s) = event
            && s.source != self.source
        {
            self.write_source(s.source)?;
        }
        let b = &mut self.buf;
        b.clear();
        let kind = match event {
            Event::Sweep(s) => {
                b.extend_from_slice(&s.time_s.to_le_bytes());
                b.extend_from_slice(&s.azimuth_deg.to_le_bytes());
                b.extend_from_slice(&s.heading_deg.unwrap_or(f32::NAN).to_le_bytes());
                b.extend_from_slice(&s.range_m.to_le_bytes());
                b.extend_from_slice(&(s.amplitude.len() as u32).to_le_bytes());
                let flags =
                    if s.iq.is_some() { FLAG_IQ } else { 0 } | if s.doppler.is_empty() { 0 } else { FLAG_MARKS };
                b.push(flags);
                b.extend_from_slice(&s.amplitude);
                for [i, q] in s.iq.iter().flatten() {
                    b.extend_from_slice(&i.to_le_bytes());
                    b.extend_from_slice(&q.to_le_bytes());
                }
                if !s.doppler.is_empty() {
                    b.extend_from_slice(&(s.doppler.len() as u32).to_le_bytes());
                    for m in &s.doppler {
                        b.extend_from_slice(&m.sample.to_le_bytes());
                        b.push(match m.motion {
                            Motion::Approaching => 1,
                            Motion::Receding => 2,
                        });
                    }
                }
                SWEEP
            }
            Event::Attitude(a) => {
                for v in [a.t_s, a.roll_deg, a.pitch_deg] {
                    b.extend_from_slice(&v.to_le_bytes());
                }
                ATTITUDE
            }
            Event::Heading { t_s, degrees } => {
                for v in [*t_s, *degrees] {
                    b.extend_from_slice(&v.to_le_bytes());
                }
                HEADING
            }
            Event::Velocity { t_s, speed_mps, course_deg } => {
                for v in [*t_s, *speed_mps, *course_deg] {
                    b.extend_from_slice(&v.to_le_bytes());
                }
                VELOCITY
            }
            Event::Radar(r) => {
                for v in [r.t_s, r.frequency_hz, r.prf_hz, r.beamwidth_deg] {
                    b.extend_from_slice(&v.to_le_bytes());
                }
                RADAR
            }
        };
        self.record(kind)
    }

    /// A source record: the sweeps after it came from `source`.
    fn write_source(&mut self, source: SourceId) -> io::Result<()> {
        self.source = source;
        let b = &mut self.buf;
        b.clear();
        let (ip, port) = source.0.map_or(([0; 4], 0), |a| (a.ip().octets(), a.port()));
        b.push(source.0.is_some() as u8);
        b.extend_from_slice(&ip);
        b.extend_from_slice(&port.to_le_bytes());
        self.record(SOURCE)
    }

    fn record(&mut self, kind: u8) -> io::Result<()> {
        let b = &self.buf;
        if b.len() > MAX_RECORD {
            return Err(io::Error::new(io::ErrorKind::InvalidInput, "sweep too large for a recording record"));
        }
        self.out.write_all(&[kind])?;
        self.out.write_all(&(b.len() as u32).to_le_bytes())?;
        self.out.write_all(b)?;
        self.records += 1;
        Ok(())
    }

    /// Flushes the recording; its writer back.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// What a reader skipped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RecordingStats {
    /// Records read.
    pub records: u64,
    /// Records of a kind this version does not know.
    pub unknown: u64,
    /// Records whose payload does not fit their kind, or with values out of range.
    pub malformed: u64,
    /// A record cut short by the end of the stream.
    pub truncated: u64,
}

impl RecordingStats {
    /// What was read and skipped, on one line.
    pub fn summary(&self) -> String {
        format!(
            "{} records; skipped: {} unknown, {} malformed, {} truncated",
            self.records, self.unknown, self.malformed, self.truncated
        )
    }
}

/// Reads records one at a time from any byte stream.
pub struct Reader<R: Read> {
    input: R,
    payload: Vec<u8>,
    /// What has been read and skipped so far.
    pub stats: RecordingStats,
    done: bool,
    /// The stream the sweeps read now came from.
    source: SourceId,
}

impl<R: Read> Reader<R> {
    /// Checks the header; refuses other files and newer major versions.
    pub fn new(mut input: R) -> Result<Self, String> {
        let mut head = [0u8; 12];
        input.read_exact(&mut head).map_err(|_| "too short for a radar-ppi recording".to_string())?;
        if &head[..8] != MAGIC {
            return Err("not a radar-ppi recording (bad magic)".into());
        }
        let version = u16::from_le_bytes([head[8], head[9]]);
        if version != VERSION {
            return Err(format!("recording format version {version}; this radar-ppi reads version {VERSION}"));
        }
        Ok(Reader {
            input,
            payload: Vec::new(),
            stats: RecordingStats::default(),
            done: false,
            source: SourceId::default(),
        })
    }

    /// Reads `len` bytes into the payload buffer; false at the end of the stream, counted as
    /// truncated when it ends part-way through a record.
    fn fill(&mut self, len: usize, started: bool) -> Result<bool, String> {
        self.payload.resize(len, 0);
        let mut got = 0;
        while got < len {
            match self.input.read(&mut self.payload[got..]) {
                Ok(0) => {
                    if started || got > 0 {
                        self.stats.truncated += 1;
                    }
                    return Ok(false);
                }
                Ok(n) => got += n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                // A compressed stream cut short fails to read: the rest is lost, as with
                // a cut, and everything before it is kept.
                Err(_) => {
                    self.stats.truncated += 1;
                    return Ok(false);
                }
            }
        }
        Ok(true)
    }
}

impl<R: Read> Iterator for Reader<R> {
    type Item = Result<Event, String>;

    /// The next good event; bad records are counted in `stats` and passed over.
    fn next(&mut self) -> Option<Self::Item> {
        while !self.done {
            let head = match self.fill(5, false) {
                Ok(true) => [self.payload[0], self.payload[1], self.payload[2], self.payload[3], self.payload[4]],
                Ok(false) => break,
                Err(e) => return Some(Err(e)),
            };
            let (kind, len) = (head[0], u32::from_le_bytes([head[1], head[2], head[3], head[4]]) as usize);
            if len > MAX_RECORD {
                // A length this large is damage, not data: nothing after it can be framed.
                self.stats.malformed += 1;
                break;
            }
            match self.fill(len, true) {
                Ok(true) => {}
                Ok(false) => break,
                Err(e) => return Some(Err(e)),
            }
            self.stats.records += 1;
            match decode(kind, &self.payload) {
                Decoded::Event(Event::Sweep(s)) => return Some(Ok(Event::Sweep(Sweep { source: self.source, ..s }))),
                Decoded::Event(e) => return Some(Ok(e)),
                Decoded::Source(source) => self.source = source,
                Decoded::Unknown => self.stats.unknown += 1,
                Decoded::Malformed => self.stats.malformed += 1,
            }
        }
        self.done = true;
        None
    }
}

enum Decoded {
    Event(Event),
    Source(SourceId),
    Unknown,
    Malformed,
}

/// A cursor over a record's payload.
struct Fields<'a>(&'a [u8]);

impl Fields<'_> {
    fn take<const N: usize>(&mut self) -> Option<[u8; N]> {
        let (head, rest) = self.0.split_at_checked(N)?;
        self.0 = rest;
        head.try_into().ok()
    }
    fn f64(&mut self) -> Option<f64> {
        self.take().map(f64::from_le_bytes)
    }
    fn f32(&mut self) -> Option<f32> {
        self.take().map(f32::from_le_bytes)
    }
    fn u32(&mut self) -> Option<u32> {
        self.take().map(u32::from_le_bytes)
    }
    fn bytes(&mut self, n: usize) -> Option<&[u8]> {
        let (head, rest) = self.0.split_at_checked(n)?;
        self.0 = rest;
        Some(head)
    }
}

fn decode(kind: u8, payload: &[u8]) -> Decoded {
    let mut f = Fields(payload);
    if kind == SOURCE {
        return match (f.take::<1>(), f.take::<4>(), f.take::<2>()) {
            (Some([has]), Some(ip), Some(port)) if f.0.is_empty() && has <= 1 => Decoded::Source(SourceId(
                (has == 1).then(|| std::net::SocketAddrV4::new(ip.into(), u16::from_le_bytes(port))),
            )),
            _ => Decoded::Malformed,
        };
    }
    let event = match kind {
        SWEEP => sweep(&mut f).map(Event::Sweep),
        ATTITUDE => (|| Some(Event::Attitude(Attitude { t_s: f.f64()?, roll_deg: f.f64()?, pitch_deg: f.f64()? })))(),
        HEADING => (|| Some(Event::Heading { t_s: f.f64()?, degrees: f.f64()? }))(),
        VELOCITY => (|| Some(Event::Velocity { t_s: f.f64()?, speed_mps: f.f64()?, course_deg: f.f64()? }))(),
        RADAR => (|| {
            Some(Event::Radar(RadarInfo {
                t_s: f.f64()?,
                frequency_hz: f.f64()?,
                prf_hz: f.f64()?,
                beamwidth_deg: f.f64()?,
            }))
        })(),
        _ => return Decoded::Unknown,
    };
    let finite = |e: &Event| match e {
        Event::Sweep(_) => true,
        Event::Attitude(a) => [a.t_s, a.roll_deg, a.pitch_deg].iter().all(|v| v.is_finite()),
        Event::Heading { t_s, degrees } => t_s.is_finite() && degrees.is_finite(),
        Event::Velocity { t_s, speed_mps, course_deg } => [*t_s, *speed_mps, *course_deg].iter().all(|v| v.is_finite()),
        Event::Radar(r) => {
            r.t_s.is_finite() && [r.frequency_hz, r.prf_hz, r.beamwidth_deg].iter().all(|v| v.is_finite() && *v > 0.0)
        }
    };
    match event {
        Some(e) if f.0.is_empty() && finite(&e) => Decoded::Event(e),
        _ => Decoded::Malformed,
    }
}

fn sweep(f: &mut Fields) -> Option<Sweep> {
    let time_s = f.f64()?;
    let azimuth_deg = f.f32()?;
    let heading = f.f32()?;
    let range_m = f.f32()?;
    let n = f.u32()? as usize;
    let [flags] = f.take::<1>()?;
    if !(time_s.is_finite() && azimuth_deg.is_finite() && range_m.is_finite()) || flags & !(FLAG_IQ | FLAG_MARKS) != 0 {
        return None;
    }
    let amplitude = f.bytes(n)?.to_vec();
    let iq = if flags & FLAG_IQ != 0 {
        let raw = f.bytes(n.checked_mul(8)?)?;
        Some(
            raw.chunks_exact(8)
                .map(|c| {
                    let w = |k: usize| f32::from_le_bytes([c[k], c[k + 1], c[k + 2], c[k + 3]]);
                    [w(0), w(4)]
                })
                .collect(),
        )
    } else {
        None
    };
    let mut doppler = Vec::new();
    if flags & FLAG_MARKS != 0 {
        let m = f.u32()? as usize;
        for c in f.bytes(m.checked_mul(3)?)?.chunks_exact(3) {
            let sample = u16::from_le_bytes([c[0], c[1]]);
            let motion = match c[2] {
                1 => Motion::Approaching,
                2 => Motion::Receding,
                _ => return None,
            };
            if sample as usize >= n {
                return None;
            }
            doppler.push(DopplerMark { sample, motion });
        }
    }
    Some(Sweep {
        time_s,
        azimuth_deg,
        heading_deg: heading.is_finite().then_some(heading),
        range_m,
        amplitude,
        iq,
        doppler,
        source: Default::default(),
    })
}
