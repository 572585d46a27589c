//! An input: anything radar-ppi reads, as one time-ordered stream of events read as it is
//! needed — a capture (pcap or pcapng, plain or gzip) of Navico spokes, ASTERIX CAT240 and
//! NMEA; a radar-ppi recording; a file of CAT240 blocks; an NMEA log; a radar live on UDP;
//! a simulated scenario. A file's kind is told by its content. Memory stays bounded by a
//! record (or a datagram's events), whatever the input's length.
//!
//! `poll` gives the next event, says a live input has nothing yet, or says the input has
//! ended; a file input is also an `Iterator` of events. `stats` counts what was skipped.

use super::asterix;
use super::capture::{self, CaptureReader};
use super::decoder::{Decoder, IngestStats};
use super::nmea::{AttitudeSigns, LogParser};
use super::recording;
use super::udp::Listener;
use crate::event::Event;
#[cfg(feature = "sim")]
use crate::sim::ScenarioEvents;
use crate::sweep::SourceId;
use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read};
use std::net::{Ipv4Addr, SocketAddrV4};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// What kind of input it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputKind {
    /// A pcap or pcapng capture.
    Capture,
    /// A radar-ppi recording (`.rppi`).
    Recording,
    /// A file of ASTERIX CAT240 blocks.
    Asterix,
    /// An NMEA 0183 log.
    NmeaLog,
    /// Received live.
    Udp,
    /// Simulated.
    Scenario,
}

impl InputKind {
    /// What it is called in messages.
    pub fn name(self) -> &'static str {
        match self {
            InputKind::Capture => "pcap capture",
            InputKind::Recording => "radar-ppi recording",
            InputKind::Asterix => "ASTERIX CAT240 file",
            InputKind::NmeaLog => "NMEA 0183 log",
            InputKind::Udp => "UDP stream",
            InputKind::Scenario => "scenario",
        }
    }
}

/// Why an input could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The file could not be opened or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        #[source]
        source: std::io::Error,
    },
    /// Not a kind of input radar-ppi reads.
    #[error(
        "{}: not a recognised input (a pcap or pcapng capture, a radar-ppi recording, ASTERIX CAT240 or an NMEA log)",
        .0.display()
    )]
    Unrecognised(PathBuf),
    /// It starts as one, but its header cannot be read (cut short, a newer recording version).
    #[error("{}: {reason}", path.display())]
    Header {
        /// The file.
        path: PathBuf,
        /// What is wrong with its header.
        reason: String,
    },
    /// A live listener could not be opened (an address, a group, the interface).
    #[error("{0}")]
    Listen(String),
    /// A log merged into an input that cannot take it.
    #[error("{0}")]
    Merge(String),
}

/// What `poll` found.
#[derive(Debug, PartialEq)]
pub enum Poll {
    /// The next event.
    Event(Event),
    /// A live input has nothing yet.
    Idle,
    /// The input has ended.
    End,
}

type Bytes = BufReader<Box<dyn Read + Send>>;

enum Stream {
    Capture {
        reader: Box<CaptureReader>,
        decoder: Box<Decoder>,
    },
    Recording(Box<recording::Reader<Bytes>>),
    Asterix {
        bytes: Bytes,
        decoder: asterix::Decoder,
        done: bool,
    },
    NmeaLog {
        lines: Bytes,
        parser: LogParser,
        done: bool,
    },
    Udp {
        listener: Listener,
        decoder: Box<Decoder>,
    },
    #[cfg(feature = "sim")]
    Scenario(Box<ScenarioEvents>),
}

/// An input, read as it goes (see the module docs).
pub struct Input {
    /// What kind of input it is.
    pub kind: InputKind,
    stream: Stream,
    /// A file's bytes read so far (shared with its reader) and its length.
    read: Option<(Arc<AtomicU64>, u64)>,
    /// Events decoded and not yet handed out (a datagram or a line may hold several).
    queue: VecDeque<Event>,
    /// An NMEA log merged in by time (`--nmea`), with its next event.
    log: Option<(Box<Input>, Option<Event>)>,
    /// The next event of the main stream, while the log's next is earlier.
    held: Option<Event>,
}

/// A file that counts the bytes read from it, for a progress bar.
struct Counted {
    inner: std::fs::File,
    read: Arc<AtomicU64>,
}

impl Read for Counted {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.read.fetch_add(n as u64, Ordering::Relaxed);
        Ok(n)
    }
}

/// Longest NMEA line kept; a longer one is damage, counted and skipped.
const MAX_LINE: usize = 4096;

impl Input {
    fn new(kind: InputKind, stream: Stream) -> Self {
        Input { kind, stream, read: None, queue: VecDeque::new(), log: None, held: None }
    }

    /// Opens a file of any kind radar-ppi reads (gzip-compressed or not), told by its content.
    pub fn open(path: &Path, signs: &AttitudeSigns) -> Result<Input, InputError> {
        let io = |source| InputError::Io { path: path.to_path_buf(), source };
        let header = |reason| InputError::Header { path: path.to_path_buf(), reason };
        let file = std::fs::File::open(path).map_err(io)?;
        let length = file.metadata().map_or(0, |m| m.len());
        let read = Arc::new(AtomicU64::new(0));
        let counted = Counted { inner: file, read: read.clone() };
        let mut bytes: Bytes = BufReader::with_capacity(1 << 16, Box::new(counted));
        let head = bytes.fill_buf().map_err(io)?;
        if head.starts_with(&[0x1f, 0x8b]) {
            let gz = flate2::read::MultiGzDecoder::new(bytes);
            bytes = BufReader::with_capacity(1 << 16, Box::new(gz));
        }
        let head = bytes.fill_buf().map_err(io)?;
        let kind = detect(head).ok_or_else(|| InputError::Unrecognised(path.to_path_buf()))?;
        let stream = match kind {
            InputKind::Capture => Stream::Capture {
                reader: Box::new(CaptureReader::new(bytes).map_err(header)?),
                decoder: Box::new(Decoder::new(*signs)),
            },
            InputKind::Recording => Stream::Recording(Box::new(recording::Reader::new(bytes).map_err(header)?)),
            InputKind::Asterix => Stream::Asterix { bytes, decoder: asterix::Decoder::new(), done: false },
            InputKind::NmeaLog => Stream::NmeaLog { lines: bytes, parser: LogParser::new(*signs), done: false },
            InputKind::Udp | InputKind::Scenario => unreachable!("detect tells files only"),
        };
        Ok(Input { read: Some((read, length)), ..Input::new(kind, stream) })
    }

    /// How far through its file the input is: (bytes read, the file's length); None for a
    /// live or simulated input.
    pub fn progress(&self) -> Option<(u64, u64)> {
        self.read.as_ref().map(|(read, length)| (read.load(Ordering::Relaxed), *length))
    }

    /// Listens on UDP endpoints (multicast groups joined on `interface`) until dropped;
    /// what arrives is decoded as a capture of it would be.
    pub fn listen(endpoints: &[SocketAddrV4], interface: Ipv4Addr, signs: &AttitudeSigns) -> Result<Input, InputError> {
        let listener = Listener::open(endpoints, interface).map_err(InputError::Listen)?;
        Ok(Input::new(InputKind::Udp, Stream::Udp { listener, decoder: Box::new(Decoder::new(*signs)) }))
    }

    /// A simulated scenario's events (see `ScenarioEvents`).
    #[cfg(feature = "sim")]
    pub fn scenario(events: ScenarioEvents) -> Input {
        Input::new(InputKind::Scenario, Stream::Scenario(Box::new(events)))
    }

    /// This input with an NMEA log's heading, velocity and attitude merged in by time.
    pub fn with_log(mut self, log: Input) -> Result<Input, InputError> {
        if log.kind != InputKind::NmeaLog {
            return Err(InputError::Merge(format!("a {}, not an NMEA log", log.kind.name())));
        }
        if self.kind == InputKind::Udp {
            return Err(InputError::Merge("a log cannot be merged into a live stream".into()));
        }
        self.log = Some((Box::new(log), None));
        Ok(self)
    }

    /// True for a live input (its `poll` may be `Idle`).
    pub fn is_live(&self) -> bool {
        self.kind == InputKind::Udp
    }

    /// The next event; a live input waits up to `wait` for one.
    pub fn poll(&mut self, wait: Duration) -> Poll {
        let Some((mut log, mut log_next)) = self.log.take() else { return self.poll_own(wait) };
        let polled = self.merged(&mut log, &mut log_next, wait);
        self.log = Some((log, log_next));
        polled
    }

    /// The earlier of this input's next event and its log's (this input's first at equal
    /// times).
    fn merged(&mut self, log: &mut Input, log_next: &mut Option<Event>, wait: Duration) -> Poll {
        if log_next.is_none() {
            *log_next = log.next();
        }
        let own = match self.held.take() {
            Some(e) => Some(e),
            None => match self.poll_own(wait) {
                Poll::Event(e) => Some(e),
                Poll::Idle => return Poll::Idle,
                Poll::End => None,
            },
        };
        match (own, log_next.take()) {
            (Some(a), Some(b)) if b.time_s() < a.time_s() => {
                self.held = Some(a);
                Poll::Event(b)
            }
            (Some(a), b) => {
                *log_next = b;
                Poll::Event(a)
            }
            (None, Some(b)) => Poll::Event(b),
            (None, None) => Poll::End,
        }
    }

    fn poll_own(&mut self, wait: Duration) -> Poll {
        loop {
            if let Some(e) = self.queue.pop_front() {
                return Poll::Event(e);
            }
            match self.fill(wait) {
                Fill::More => {}
                Fill::Idle => return Poll::Idle,
                Fill::End => return Poll::End,
            }
        }
    }

    /// Decodes the next unit of input (a datagram, a record, a block, a line) into the queue.
    fn fill(&mut self, wait: Duration) -> Fill {
        let queue = &mut self.queue;
        match &mut self.stream {
            Stream::Capture { reader, decoder } => match reader.next() {
                Some(d) => {
                    let mut out = Vec::new();
                    decoder.datagram(d.time_s, SourceId::at(d.destination()), &d.payload, &mut out);
                    queue.extend(out);
                    Fill::More
                }
                None => Fill::End,
            },
            Stream::Recording(r) => match r.next() {
                Some(Ok(e)) => {
                    queue.push_back(e);
                    Fill::More
                }
                Some(Err(_)) | None => Fill::End,
            },
            Stream::Asterix { bytes, decoder, done } => asterix_block(bytes, decoder, done, queue),
            Stream::NmeaLog { lines, parser, done } => log_line(lines, parser, done, queue),
            Stream::Udp { listener, decoder } => match listener.next(wait) {
                Ok(Some(d)) => {
                    let mut out = Vec::new();
                    decoder.datagram(d.time_s, SourceId::at(d.endpoint), &d.payload, &mut out);
                    queue.extend(out);
                    Fill::More
                }
                Ok(None) => Fill::Idle,
                Err(super::udp::Closed) => Fill::End,
            },
            #[cfg(feature = "sim")]
            Stream::Scenario(s) => match s.next() {
                Some(e) => {
                    queue.push_back(e);
                    Fill::More
                }
                None => Fill::End,
            },
        }
    }

    /// The one-line summary of what was read and skipped, for stderr: a scenario with no log
    /// merged in reads nothing, which is no fault to report.
    pub fn summary(&self) -> String {
        if matches!(self.kind, InputKind::Scenario) && self.log.is_none() {
            return "input: simulated, nothing read".into();
        }
        self.stats().summary()
    }

    /// What every parser read and skipped so far.
    pub fn stats(&self) -> IngestStats {
        let mut stats = match &self.stream {
            Stream::Capture { reader, decoder } => IngestStats { pcap: Some(reader.stats), ..decoder.stats.clone() },
            Stream::Recording(r) => IngestStats { recording: Some(r.stats), ..Default::default() },
            Stream::Asterix { decoder, .. } => IngestStats { asterix: decoder.stats, ..Default::default() },
            Stream::NmeaLog { parser, .. } => IngestStats { nmea: parser.stats, ..Default::default() },
            Stream::Udp { decoder, listener } => IngestStats {
                udp_dropped: listener.dropped(),
                udp_kernel_dropped: listener.kernel_dropped(),
                ..decoder.stats.clone()
            },
            #[cfg(feature = "sim")]
            Stream::Scenario(_) => IngestStats::default(),
        };
        if let Some((log, _)) = &self.log {
            stats.nmea.add(&log.stats().nmea);
        }
        stats
    }
}

enum Fill {
    More,
    Idle,
    End,
}

impl Iterator for Input {
    type Item = Event;

    /// The next event (a live input waits until one arrives).
    fn next(&mut self) -> Option<Event> {
        loop {
            match self.poll(Duration::from_millis(100)) {
                Poll::Event(e) => return Some(e),
                Poll::Idle => {}
                Poll::End => return None,
            }
        }
    }
}

/// The kind of a file from its first bytes.
pub fn detect(head: &[u8]) -> Option<InputKind> {
    if capture::looks_like_capture(head) {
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

/// One CAT240 block of a file: CAT, a 2-byte LEN, and the rest of the block. A file of
/// blocks carries only the time of day: sweeps take it (a day's seconds).
fn asterix_block(
    bytes: &mut Bytes,
    decoder: &mut asterix::Decoder,
    done: &mut bool,
    queue: &mut VecDeque<Event>,
) -> Fill {
    if *done {
        return Fill::End;
    }
    let mut block = vec![0u8; 3];
    let got = read_up_to(bytes, &mut block);
    if got < 3 {
        if got > 0 {
            decoder.stats.malformed += 1;
        }
        *done = true;
        return Fill::End;
    }
    let len = u16::from_be_bytes([block[1], block[2]]) as usize;
    if len < 3 {
        // Nothing after a wrong LEN can be framed.
        decoder.stats.malformed += 1;
        *done = true;
        return Fill::End;
    }
    block.resize(len, 0);
    let got = read_up_to(bytes, &mut block[3..]);
    block.truncate(3 + got);
    let mut messages = Vec::new();
    decoder.decode(&block, &mut messages);
    for m in &messages {
        if let asterix::Message::Video(v) = m {
            match asterix::sweep_from_video(v, v.time_of_day_s.unwrap_or(0.0)) {
                Some(s) => queue.push_back(Event::Sweep(s)),
                None => decoder.stats.malformed += 1,
            }
        }
    }
    if got < len - 3 {
        *done = true;
    }
    Fill::More
}

/// Reads until `buf` is full or the input ends (a read error, as from a gzip stream cut
/// short, ends it too); the bytes read.
fn read_up_to(bytes: &mut Bytes, buf: &mut [u8]) -> usize {
    let mut got = 0;
    while got < buf.len() {
        match bytes.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(_) => break,
        }
    }
    got
}

/// One line of an NMEA log, at most `MAX_LINE` bytes kept.
fn log_line(lines: &mut Bytes, parser: &mut LogParser, done: &mut bool, queue: &mut VecDeque<Event>) -> Fill {
    if *done {
        return Fill::End;
    }
    let mut line = Vec::new();
    let mut too_long = false;
    loop {
        let (used, end) = match lines.fill_buf() {
            Ok([]) | Err(_) => {
                *done = true;
                (0, true)
            }
            Ok(buf) => match buf.iter().position(|&b| b == b'\n') {
                Some(p) => {
                    keep(&mut line, &buf[..p], &mut too_long);
                    (p + 1, true)
                }
                None => {
                    keep(&mut line, buf, &mut too_long);
                    (buf.len(), false)
                }
            },
        };
        lines.consume(used);
        if end {
            break;
        }
    }
    if too_long {
        parser.stats.malformed += 1;
    } else {
        let mut out = Vec::new();
        parser.line(&String::from_utf8_lossy(&line), &mut out);
        queue.extend(out);
    }
    Fill::More
}

/// Appends to a line while it is within `MAX_LINE`.
fn keep(line: &mut Vec<u8>, part: &[u8], too_long: &mut bool) {
    if line.len() + part.len() > MAX_LINE {
        *too_long = true;
        line.clear();
    } else if !*too_long {
        line.extend_from_slice(part);
    }
}
