//! radar-ppi's own recording format (`.rppi`, docs/RECORDING.md): everything the pipeline
//! uses — sweeps with amplitude, optional I/Q and Doppler marks, attitude, heading, own-ship
//! velocity — as a stream of records, each framed by a sync word and checked by a CRC-32,
//! written and read one at a time.
//!
//! ```text
//! file    = magic "RPPIREC\n" · u16 version (3) · u16 reserved (0) · record*
//! record  = sync A5 52 50 52 · u8 kind · u32 length · payload[length] ·
//!           u32 CRC-32 (IEEE) of kind, length and payload      (all little-endian)
//! v1      = the same records without sync word and CRC (still read)
//! kind 1  sweep:    f64 time · f32 azimuth · f32 heading (NaN = none) · f32 range · u32 n ·
//!                   u8 flags (1 = I/Q, 2 = Doppler marks, 4 = selected range) · u8
//!                   amplitude[n] · [f32 i, f32 q][n] if I/Q · u32 m · (u16 sample, u8
//!                   motion)[m] if marks · f32 selected range if flagged
//! kind 2  attitude: f64 time · f64 roll · f64 pitch
//! kind 3  heading:  f64 time · f64 degrees true
//! kind 4  velocity: f64 time · f64 speed m/s · f64 course degrees true
//! kind 5  radar:    f64 time · f64 frequency Hz · f64 PRF Hz · f64 beamwidth degrees
//! kind 6  source:   u8 address and range (0 none, 1 an address; 2 an address, range B; 3
//!                   none, range B) · u8 ipv4[4] · u16 port — the stream the sweeps after it
//!                   came from (none before the first such record)
//! kind 7  position: f64 time · f64 latitude · f64 longitude (degrees)
//! kind 8  magnetic heading: f64 time · f64 degrees magnetic
//! kind 9  variation: f64 time · f64 degrees east
//! ```
//!
//! A reader skips (and counts) record kinds it does not know, so later minor additions stay
//! readable; a file of a newer version is refused with a message. A record whose payload does
//! not match its kind, or whose values are not finite, is counted and skipped. A damaged
//! record — its CRC wrong, its length impossible — is counted and skipped too, and reading
//! resumes at the next sync word, so one bad byte loses one record, not the rest of the file.
//! (Version 1 has no sync word: there, an impossible length still ends the reading.)

use crate::event::{Event, RadarInfo};
use crate::motion::Attitude;
use crate::sweep::{DopplerMark, Motion, Range, SourceId, Sweep};
use std::io::{self, Read, Write};

/// The first bytes of every recording.
pub const MAGIC: &[u8; 8] = b"RPPIREC\n";
/// The format version this writer writes (the reader also reads versions 1 and 2). Version 3
/// added a sweep's selected range (flag 4) and range B to the source record.
pub const VERSION: u16 = 3;
/// The start of every version 2 and 3 record.
const SYNC: [u8; 4] = [0xA5, b'R', b'P', b'R'];
/// Bytes read from the input at a time.
const CHUNK: usize = 65_536;

const SWEEP: u8 = 1;
const ATTITUDE: u8 = 2;
const HEADING: u8 = 3;
const VELOCITY: u8 = 4;
const RADAR: u8 = 5;
const SOURCE: u8 = 6;
const POSITION: u8 = 7;
const MAGNETIC_HEADING: u8 = 8;
const VARIATION: u8 = 9;
const FLAG_IQ: u8 = 1;
const FLAG_MARKS: u8 = 2;
const FLAG_SELECTED: u8 = 4;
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
                let flags = if s.iq.is_some() { FLAG_IQ } else { 0 }
                    | if s.doppler.is_empty() { 0 } else { FLAG_MARKS }
                    | if s.selected_range_m.is_some() { FLAG_SELECTED } else { 0 };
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
                if let Some(r) = s.selected_range_m {
                    b.extend_from_slice(&r.to_le_bytes());
                }
                SWEEP
            }
            Event::Attitude(a) => {
                put_f64s(b, &[a.t_s, a.roll_deg, a.pitch_deg]);
                ATTITUDE
            }
            Event::Heading { t_s, degrees } => {
                put_f64s(b, &[*t_s, *degrees]);
                HEADING
            }
            Event::MagneticHeading { t_s, degrees } => {
                put_f64s(b, &[*t_s, *degrees]);
                MAGNETIC_HEADING
            }
            Event::Variation { t_s, degrees } => {
                put_f64s(b, &[*t_s, *degrees]);
                VARIATION
            }
            Event::Velocity { t_s, speed_mps, course_deg } => {
                put_f64s(b, &[*t_s, *speed_mps, *course_deg]);
                VELOCITY
            }
            Event::Radar(r) => {
                put_f64s(b, &[r.t_s, r.frequency_hz, r.prf_hz, r.beamwidth_deg]);
                RADAR
            }
            Event::Position { t_s, lat_deg, lon_deg } => {
                put_f64s(b, &[*t_s, *lat_deg, *lon_deg]);
                POSITION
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
        b.push(match source {
            SourceId(None, Range::A) => 0,
            SourceId(Some(_), Range::A) => 1,
            SourceId(Some(_), Range::B) => 2,
            SourceId(None, Range::B) => 3,
        });
        b.extend_from_slice(&ip);
        b.extend_from_slice(&port.to_le_bytes());
        self.record(SOURCE)
    }

    fn record(&mut self, kind: u8) -> io::Result<()> {
        let b = &self.buf;
        if b.len() > MAX_RECORD {
            return Err(io::Error::new(io::ErrorKind::InvalidInput, "sweep too large for a recording record"));
        }
        let head = record_head(kind, b.len());
        self.out.write_all(&SYNC)?;
        self.out.write_all(&head)?;
        self.out.write_all(b)?;
        self.out.write_all(&crc(&head, b).to_le_bytes())?;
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
    /// Damaged records (a wrong CRC, an impossible length) skipped to the next sync word.
    pub damaged: u64,
    /// Bytes skipped doing so.
    pub skipped_bytes: u64,
}

impl RecordingStats {
    /// What was read and skipped, on one line.
    pub fn summary(&self) -> String {
        format!(
            "{} records; skipped: {} unknown, {} malformed, {} truncated, {} damaged ({} bytes)",
            self.records, self.unknown, self.malformed, self.truncated, self.damaged, self.skipped_bytes
        )
    }
}

/// Reads records one at a time from any byte stream.
pub struct Reader<R: Read> {
    input: R,
    /// Bytes read and not yet consumed: a record at most, and a read ahead.
    buf: Vec<u8>,
    ended: bool,
    version: u16,
    /// Skipping a damaged record: the bytes up to the next sync word are part of it.
    resyncing: bool,
    /// What has been read and skipped so far.
    pub stats: RecordingStats,
    /// The stream the sweeps read now came from.
    source: SourceId,
}

impl<R: Read> Reader<R> {
    /// Checks the header; refuses other files and newer versions.
    pub fn new(input: R) -> Result<Self, String> {
        let mut reader = Reader {
            input,
            buf: Vec::new(),
            ended: false,
            version: VERSION,
            resyncing: false,
            stats: RecordingStats::default(),
            source: SourceId::default(),
        };
        if !reader.have(12) {
            return Err("too short for a radar-ppi recording".into());
        }
        if &reader.buf[..8] != MAGIC {
            return Err("not a radar-ppi recording (bad magic)".into());
        }
        reader.version = u16::from_le_bytes([reader.buf[8], reader.buf[9]]);
        if !(1..=VERSION).contains(&reader.version) {
            return Err(format!(
                "recording format version {}; this radar-ppi reads versions 1 to {VERSION}",
                reader.version
            ));
        }
        reader.consume(12);
        Ok(reader)
    }

    /// True when `n` bytes are buffered (reading more as needed). A read error — a
    /// compressed stream cut short — ends the input as a cut does: what came before is kept.
    fn have(&mut self, n: usize) -> bool {
        let mut chunk = [0u8; CHUNK];
        while self.buf.len() < n && !self.ended {
            match self.input.read(&mut chunk) {
                Ok(0) => self.ended = true,
                Ok(k) => self.buf.extend_from_slice(&chunk[..k]),
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(_) => self.ended = true,
            }
        }
        self.buf.len() >= n
    }

    fn consume(&mut self, n: usize) {
        self.buf.drain(..n.min(self.buf.len()));
    }

    /// The input ended with bytes left: a record cut short.
    fn end(&mut self) -> Option<(u8, Vec<u8>)> {
        if !self.buf.is_empty() {
            self.stats.truncated += 1;
            self.stats.skipped_bytes += self.buf.len() as u64;
            self.buf.clear();
        }
        None
    }

    /// The next record's kind and payload, framing and CRC checked; None at the end.
    fn next_record(&mut self) -> Option<(u8, Vec<u8>)> {
        if self.version == 1 {
            return self.next_v1();
        }
        loop {
            if !self.seek_sync() || !self.have(9) {
                return self.end();
            }
            let len = u32::from_le_bytes(self.buf[5..9].try_into().expect("four bytes")) as usize;
            if len > MAX_RECORD || !self.have(13 + len) {
                if len <= MAX_RECORD && !self.sync_after(4) {
                    return self.end();
                }
                self.damaged();
                continue;
            }
            let (head, payload) = (&self.buf[4..9], &self.buf[9..9 + len]);
            let stored = u32::from_le_bytes(self.buf[9 + len..13 + len].try_into().expect("four bytes"));
            if crc(head, payload) != stored {
                self.damaged();
                continue;
            }
            let record = (self.buf[4], payload.to_vec());
            self.consume(13 + len);
            self.resyncing = false;
            return Some(record);
        }
    }

    /// A damaged record at the front: skipped from the byte after its sync word.
    fn damaged(&mut self) {
        if !self.resyncing {
            self.stats.damaged += 1;
            self.resyncing = true;
        }
        self.stats.skipped_bytes += 1;
        self.consume(1);
    }

    /// Brings the next sync word to the front, skipping (and counting) bytes before it — a
    /// damaged record, if it is not known to be one already; false when the input ends first.
    fn seek_sync(&mut self) -> bool {
        loop {
            if !self.have(4) {
                return false;
            }
            let found = self.buf.windows(4).position(|w| w == SYNC);
            if found != Some(0) && !self.resyncing {
                self.stats.damaged += 1;
                self.resyncing = true;
            }
            if let Some(at) = found {
                self.stats.skipped_bytes += at as u64;
                self.consume(at);
                return true;
            }
            // Keep the last three bytes: a sync word may straddle the next read.
            let drop = self.buf.len() - 3;
            self.stats.skipped_bytes += drop as u64;
            self.consume(drop);
            if self.ended {
                return false;
            }
            self.have(CHUNK);
        }
    }

    /// True when a sync word follows somewhere after the first `from` buffered bytes.
    fn sync_after(&self, from: usize) -> bool {
        self.buf.get(from..).is_some_and(|b| b.windows(4).any(|w| w == SYNC))
    }

    /// Version 1: length-prefixed records, no sync word to resume at.
    fn next_v1(&mut self) -> Option<(u8, Vec<u8>)> {
        if !self.have(5) {
            return self.end();
        }
        let len = u32::from_le_bytes(self.buf[1..5].try_into().expect("four bytes")) as usize;
        if len > MAX_RECORD {
            // A length this large is damage, not data: nothing after it can be framed.
            self.stats.damaged += 1;
            self.stats.skipped_bytes += self.buf.len() as u64;
            self.buf.clear();
            self.ended = true;
            return None;
        }
        if !self.have(5 + len) {
            return self.end();
        }
        let record = (self.buf[0], self.buf[5..5 + len].to_vec());
        self.consume(5 + len);
        Some(record)
    }
}

/// Appends values as little-endian f64s: every record but a sweep and a source is these alone.
fn put_f64s(b: &mut Vec<u8>, values: &[f64]) {
    for v in values {
        b.extend_from_slice(&v.to_le_bytes());
    }
}

/// A version 2 or 3 record's kind and length, as they are written and checked.
fn record_head(kind: u8, len: usize) -> [u8; 5] {
    let l = (len as u32).to_le_bytes();
    [kind, l[0], l[1], l[2], l[3]]
}

/// The CRC-32 a version 2 or 3 record carries: of its kind, length and payload.
fn crc(head: &[u8], payload: &[u8]) -> u32 {
    let mut h = crc32fast::Hasher::new();
    h.update(head);
    h.update(payload);
    h.finalize()
}

impl<R: Read> Iterator for Reader<R> {
    type Item = Result<Event, String>;

    /// The next good event; bad records are counted in `stats` and passed over.
    fn next(&mut self) -> Option<Self::Item> {
        loop {
            let (kind, payload) = self.next_record()?;
            self.stats.records += 1;
            match decode(kind, &payload) {
                Decoded::Event(Event::Sweep(s)) => return Some(Ok(Event::Sweep(Sweep { source: self.source, ..s }))),
                Decoded::Event(e) => return Some(Ok(e)),
                Decoded::Source(source) => self.source = source,
                Decoded::Unknown => self.stats.unknown += 1,
                Decoded::Malformed => self.stats.malformed += 1,
            }
        }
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
            (Some([has]), Some(ip), Some(port)) if f.0.is_empty() && has <= 3 => {
                let address =
                    matches!(has, 1 | 2).then(|| std::net::SocketAddrV4::new(ip.into(), u16::from_le_bytes(port)));
                Decoded::Source(SourceId(address, if has >= 2 { Range::B } else { Range::A }))
            }
            _ => Decoded::Malformed,
        };
    }
    let event = match kind {
        SWEEP => sweep(&mut f).map(Event::Sweep),
        ATTITUDE => (|| Some(Event::Attitude(Attitude { t_s: f.f64()?, roll_deg: f.f64()?, pitch_deg: f.f64()? })))(),
        HEADING => (|| Some(Event::Heading { t_s: f.f64()?, degrees: f.f64()? }))(),
        MAGNETIC_HEADING => (|| Some(Event::MagneticHeading { t_s: f.f64()?, degrees: f.f64()? }))(),
        VARIATION => (|| Some(Event::Variation { t_s: f.f64()?, degrees: f.f64()? }))(),
        VELOCITY => (|| Some(Event::Velocity { t_s: f.f64()?, speed_mps: f.f64()?, course_deg: f.f64()? }))(),
        POSITION => (|| Some(Event::Position { t_s: f.f64()?, lat_deg: f.f64()?, lon_deg: f.f64()? }))(),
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
        Event::Heading { t_s, degrees } | Event::MagneticHeading { t_s, degrees } => {
            t_s.is_finite() && degrees.is_finite()
        }
        Event::Variation { t_s, degrees } => t_s.is_finite() && degrees.abs() <= 180.0,
        Event::Velocity { t_s, speed_mps, course_deg } => [*t_s, *speed_mps, *course_deg].iter().all(|v| v.is_finite()),
        Event::Position { t_s, lat_deg, lon_deg } => t_s.is_finite() && lat_deg.abs() <= 90.0 && lon_deg.abs() <= 180.0,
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
    if !(time_s.is_finite() && azimuth_deg.is_finite() && range_m.is_finite())
        || flags & !(FLAG_IQ | FLAG_MARKS | FLAG_SELECTED) != 0
    {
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
    // A selected range that is not finite makes the record malformed, as any such value does.
    let selected_range_m = match flags & FLAG_SELECTED {
        0 => None,
        _ => Some(f.f32().filter(|r| r.is_finite())?),
    };
    Some(Sweep {
        time_s,
        azimuth_deg,
        heading_deg: heading.is_finite().then_some(heading),
        range_m,
        selected_range_m,
        amplitude,
        iq,
        doppler,
        source: Default::default(),
    })
}
