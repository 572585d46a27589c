//! The packet records of a capture file, found in its byte stream — and found again after
//! damage.
//!
//! `pcap-parser` parses the file header and pcapng's blocks, but, like every reader of the
//! format, gives up at the first record whose length is wrong: one flipped bit and the rest of
//! the capture is lost. So the framing is ours. A record is taken only when it is plausible
//! (its length within the largest snapshot a tool writes; for pcapng the length repeated at
//! the block's end agrees; for libpcap the header after it is plausible too). When one is not,
//! the reader scans forward byte by byte for the next place where two plausible records follow
//! each other at a time close to the last good one's, counts what it skipped, and goes on.
//! Reading stops only at the end of the input — or at a read error, such as a gzip stream cut
//! short, which keeps everything read before it.
//!
//! Memory is the read buffer: a record (at most `MAX_RECORD`) and one read ahead.

use pcap_parser::pcapng::Block;
use pcap_parser::{Linktype, PcapError};
use std::io::Read;

/// Largest packet a record may hold: the largest snapshot length tools write (256 KiB).
const MAX_RECORD: usize = 262_144;
/// Largest pcapng block: a packet of `MAX_RECORD` with its header and options.
const MAX_BLOCK: usize = MAX_RECORD + 65_536;
/// A record found while resynchronising must be this close in time to the last good one (s).
const RESYNC_WINDOW_S: u64 = 86_400;
/// Bytes read from the input at a time.
const CHUNK: usize = 65_536;

/// One packet record: its capture time, link type and bytes.
pub(crate) struct Packet {
    pub time_s: f64,
    pub link: Linktype,
    pub data: Vec<u8>,
}

/// What the framing skipped.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct FramingStats {
    /// Packet records read.
    pub records: u64,
    /// Records cut short by the end of the input (or a read error).
    pub truncated: u64,
    /// Times the reader lost the records' framing and found it again.
    pub resynced: u64,
    /// Bytes skipped doing so.
    pub skipped_bytes: u64,
    /// pcapng blocks whose framing was sound but whose content `pcap-parser` refused, or
    /// packets of an interface never described.
    pub bad_blocks: u64,
}

#[derive(Clone, Copy)]
struct Interface {
    link: Linktype,
    ticks_per_s: u64,
    offset_s: i64,
}

/// A libpcap file's settings: one link type, microsecond or nanosecond fractions.
#[derive(Clone, Copy)]
struct Legacy {
    big_endian: bool,
    link: Linktype,
    ticks_per_s: u32,
    snaplen: usize,
}

enum Format {
    Legacy(Legacy),
    /// pcapng: the section's byte order, its interfaces.
    Ng {
        big_endian: bool,
        interfaces: Vec<Interface>,
    },
}

/// The input's bytes, buffered from wherever the reader has got to.
struct Buffer {
    input: Box<dyn Read + Send>,
    bytes: Vec<u8>,
    ended: bool,
}

impl Buffer {
    /// True when `n` bytes from `at` are buffered (reading more as needed); false when the
    /// input ends (or fails) first.
    fn have(&mut self, at: usize, n: usize) -> bool {
        while self.bytes.len() < at + n && !self.ended {
            let old = self.bytes.len();
            self.bytes.resize(old + CHUNK, 0);
            let read = self.input.read(&mut self.bytes[old..]);
            self.bytes.truncate(old + *read.as_ref().unwrap_or(&0));
            if matches!(read, Ok(0) | Err(_)) {
                self.ended = true;
            }
        }
        self.bytes.len() >= at + n
    }

    fn u32_at(&self, at: usize, big_endian: bool) -> u32 {
        let b: [u8; 4] = self.bytes[at..at + 4].try_into().expect("four bytes");
        if big_endian { u32::from_be_bytes(b) } else { u32::from_le_bytes(b) }
    }

    fn consume(&mut self, n: usize) {
        self.bytes.drain(..n.min(self.bytes.len()));
    }
}

/// The packet records of one capture, in order.
pub(crate) struct Records {
    buffer: Buffer,
    format: Format,
    /// The time records are judged by while resynchronising.
    clock: RecordClock,
    last_time_s: f64,
    pub stats: FramingStats,
}

/// A libpcap record header.
#[derive(Clone, Copy)]
struct LegacyHeader {
    seconds: u32,
    fraction: u32,
    captured: usize,
    original: usize,
}

impl Records {
    /// Reads the file header (pcap or pcapng).
    pub fn new(input: Box<dyn Read + Send>) -> Result<Self, String> {
        let mut buffer = Buffer { input, bytes: Vec::new(), ended: false };
        if !buffer.have(0, 24) {
            return Err("too short for a capture header".into());
        }
        let format = if buffer.bytes[..4] == [0x0a, 0x0d, 0x0d, 0x0a] {
            Format::Ng { big_endian: section_big_endian(&buffer.bytes, 0), interfaces: Vec::new() }
        } else {
            let (_, header) = pcap_parser::parse_pcap_header(&buffer.bytes[..24]).map_err(|e| match e {
                pcap_parser::nom::Err::Error(PcapError::HeaderNotRecognized)
                | pcap_parser::nom::Err::Failure(PcapError::HeaderNotRecognized) => {
                    "not a pcap or pcapng file (bad magic)".to_string()
                }
                other => format!("not a capture: {other:?}"),
            })?;
            if header.is_modified_format() {
                return Err("a \"modified\" libpcap capture (magic 0xa1b2cd34), which this reader does not read".into());
            }
            let snaplen = match header.snaplen as usize {
                0 => MAX_RECORD,
                s => s.min(MAX_RECORD),
            };
            buffer.consume(24);
            Format::Legacy(Legacy {
                big_endian: header.is_bigendian(),
                link: header.network,
                ticks_per_s: if header.is_nanosecond_precision() { 1_000_000_000 } else { 1_000_000 },
                snaplen,
            })
        };
        Ok(Records { buffer, format, clock: RecordClock::default(), last_time_s: 0.0, stats: FramingStats::default() })
    }

    /// The next packet; None at the end of the input.
    pub fn next_packet(&mut self) -> Option<Packet> {
        loop {
            let found = match self.format {
                Format::Legacy(legacy) => self.next_legacy(legacy),
                Format::Ng { .. } => self.next_block(),
            };
            match found {
                Step::Packet(p) => {
                    self.stats.records += 1;
                    self.last_time_s = p.time_s;
                    return Some(p);
                }
                Step::Other => {}
                Step::End => return None,
            }
        }
    }

    /// The record at the front, or a resynchronisation past damage.
    fn next_legacy(&mut self, f: Legacy) -> Step {
        if !self.buffer.have(0, 16) {
            return self.end_of_input();
        }
        let h = self.legacy_header(0, f.big_endian);
        if !(f.plausible(h) && self.legacy_followed(0, h, f, false)) {
            return self.resync_legacy(f);
        }
        if !self.buffer.have(16, h.captured) {
            return self.end_of_input();
        }
        let data = self.buffer.bytes[16..16 + h.captured].to_vec();
        self.buffer.consume(16 + h.captured);
        self.clock.observe(h.seconds as i64);
        let time_s = h.seconds as f64 + h.fraction as f64 / f.ticks_per_s as f64;
        Step::Packet(Packet { time_s, link: f.link, data })
    }

    fn legacy_header(&self, at: usize, big_endian: bool) -> LegacyHeader {
        let word = |k: usize| self.buffer.u32_at(at + 4 * k, big_endian);
        LegacyHeader { seconds: word(0), fraction: word(1), captured: word(2) as usize, original: word(3) as usize }
    }

    /// True when the record at `at` is followed by a plausible header, or by the end of the
    /// input. `strict` (resynchronising): the next header must also agree in time and
    /// lengths, since a candidate may be any bytes of a packet.
    fn legacy_followed(&mut self, at: usize, h: LegacyHeader, f: Legacy, strict: bool) -> bool {
        let next = at + 16 + h.captured;
        if !self.buffer.have(next, 16) {
            return self.buffer.bytes.len() <= next || !strict;
        }
        let n = self.legacy_header(next, f.big_endian);
        f.plausible(n) && (!strict || (n.original >= n.captured && close(n.seconds as i64, Some(h.seconds as i64))))
    }

    /// Scans forward from the byte after the front for two plausible records in a row.
    fn resync_legacy(&mut self, f: Legacy) -> Step {
        let mut at = 1;
        loop {
            if !self.buffer.have(at, 16) {
                return self.end_of_input();
            }
            let h = self.legacy_header(at, f.big_endian);
            if f.plausible(h)
                && h.original >= h.captured
                && close(h.seconds as i64, self.clock.seconds)
                && self.legacy_followed(at, h, f, true)
            {
                self.skipped(at);
                return Step::Other;
            }
            at = self.slide(at);
        }
    }

    /// The pcapng block at the front, or a resynchronisation past damage.
    fn next_block(&mut self) -> Step {
        if !self.buffer.have(0, 12) {
            return self.end_of_input();
        }
        let Some(len) = self.block_len(0, false) else {
            return self.resync_block();
        };
        let big_endian = self.big_endian();
        let block = &self.buffer.bytes[..len];
        let parsed = if big_endian { pcap_parser::parse_block_be(block) } else { pcap_parser::parse_block_le(block) };
        let packet = match parsed {
            Ok((_, block)) => take_block(&mut self.format, &mut self.clock, &mut self.stats, self.last_time_s, block),
            Err(_) => {
                self.stats.bad_blocks += 1;
                None
            }
        };
        self.buffer.consume(len);
        packet.map_or(Step::Other, Step::Packet)
    }

    fn big_endian(&self) -> bool {
        matches!(self.format, Format::Ng { big_endian: true, .. })
    }

    /// The length of a sound block at `at` (its length plausible, whole in the input, and
    /// repeated at its end; while `scanning`, its type known too); None otherwise. A section header sets the byte
    /// order for what follows.
    fn block_len(&mut self, at: usize, scanning: bool) -> Option<usize> {
        if !self.buffer.have(at, 12) {
            return None;
        }
        let is_section = self.buffer.bytes[at..at + 4] == [0x0a, 0x0d, 0x0d, 0x0a];
        let big_endian = if is_section { section_big_endian(&self.buffer.bytes, at) } else { self.big_endian() };
        let kind = self.buffer.u32_at(at, big_endian);
        let len = self.buffer.u32_at(at + 4, big_endian) as usize;
        // A block of a kind not listed here is skipped by its length; but a candidate found
        // while scanning must be of a known kind, since any bytes may look like a header.
        let known = matches!(kind, 1..=10 | 0xBAD | 0x4000_0BAD | 0x0A0D_0D0A);
        if (scanning && !known) || len < 12 || !len.is_multiple_of(4) || len > MAX_BLOCK || !self.buffer.have(at, len) {
            return None;
        }
        if self.buffer.u32_at(at + len - 4, big_endian) as usize != len {
            return None;
        }
        if let (true, Format::Ng { big_endian: order, .. }) = (is_section, &mut self.format) {
            *order = big_endian;
        }
        Some(len)
    }

    /// Scans forward from the byte after the front for the next sound block.
    fn resync_block(&mut self) -> Step {
        let mut at = 1;
        loop {
            if !self.buffer.have(at, 12) {
                return self.end_of_input();
            }
            if self.block_len(at, true).is_some() {
                self.skipped(at);
                return Step::Other;
            }
            at = self.slide(at);
        }
    }

    /// The framing was found again `at` bytes on: those bytes are skipped.
    fn skipped(&mut self, at: usize) {
        self.stats.resynced += 1;
        self.stats.skipped_bytes += at as u64;
        self.buffer.consume(at);
    }

    /// The next scan position, dropping the bytes already scanned past once there are many
    /// (so a long stretch of damage does not grow the buffer).
    fn slide(&mut self, at: usize) -> usize {
        if at < CHUNK {
            return at + 1;
        }
        self.stats.skipped_bytes += at as u64;
        self.buffer.consume(at);
        1
    }

    /// The input ended: what is left is a record cut short (or damage up to the end).
    fn end_of_input(&mut self) -> Step {
        let left = self.buffer.bytes.len();
        if left > 0 {
            self.stats.truncated += 1;
            self.stats.skipped_bytes += left as u64;
            self.buffer.consume(left);
        }
        Step::End
    }
}

impl Legacy {
    /// A packet of at least one byte (no tool records an empty one: zeros are not records),
    /// within the snapshot length, its fraction below a second.
    fn plausible(&self, h: LegacyHeader) -> bool {
        (1..=self.snaplen).contains(&h.captured) && h.fraction < self.ticks_per_s
    }
}

enum Step {
    Packet(Packet),
    Other,
    End,
}

/// The packet a block holds; interfaces and sections recorded as they are described.
fn take_block(
    format: &mut Format,
    clock: &mut RecordClock,
    stats: &mut FramingStats,
    last_time_s: f64,
    block: Block,
) -> Option<Packet> {
    let Format::Ng { interfaces, .. } = format else { return None };
    match block {
        Block::SectionHeader(_) => {
            interfaces.clear();
            None
        }
        Block::InterfaceDescription(idb) => {
            let ticks_per_s = idb.ts_resolution().unwrap_or(1_000_000).max(1);
            interfaces.push(Interface { link: idb.linktype, ticks_per_s, offset_s: idb.ts_offset() });
            None
        }
        Block::EnhancedPacket(epb) => {
            // A packet of an interface never described cannot be read (its link type).
            let Some(&i) = interfaces.get(epb.if_id as usize) else {
                stats.bad_blocks += 1;
                return None;
            };
            let ticks = ((epb.ts_high as u64) << 32) | epb.ts_low as u64;
            let time_s = i.offset_s as f64 + ticks as f64 / i.ticks_per_s as f64;
            let len = (epb.caplen as usize).min(epb.data.len());
            clock.observe(time_s as i64);
            Some(Packet { time_s, link: i.link, data: epb.data[..len].to_vec() })
        }
        Block::SimplePacket(spb) => {
            // No time of its own: the last packet's.
            let i = *interfaces.first()?;
            let len = (spb.origlen as usize).min(spb.data.len());
            Some(Packet { time_s: last_time_s, link: i.link, data: spb.data[..len].to_vec() })
        }
        _ => None,
    }
}

/// The seconds of the last good record, moved only by records close to it — or by two in a
/// row that agree (a real jump) — so that a zero-filled stretch or one wild timestamp cannot
/// make every later record look too far off to resynchronise on.
#[derive(Default)]
struct RecordClock {
    seconds: Option<i64>,
    candidate: Option<i64>,
}

impl RecordClock {
    fn observe(&mut self, seconds: i64) {
        let agrees = |c: Option<i64>| c.is_some_and(|c| close(seconds, Some(c)));
        if self.seconds.is_none() || agrees(self.seconds) || agrees(self.candidate) {
            self.seconds = Some(seconds);
            self.candidate = None;
        } else {
            self.candidate = Some(seconds);
        }
    }
}

/// The byte order of the pcapng section header at `at` (its byte-order magic).
fn section_big_endian(bytes: &[u8], at: usize) -> bool {
    bytes.get(at + 8..at + 12) == Some(&[0x1a, 0x2b, 0x3c, 0x4d])
}

/// True when `seconds` is within a day of the last good record's (or nothing is known yet).
fn close(seconds: i64, last: Option<i64>) -> bool {
    last.is_none_or(|l| seconds.abs_diff(l) <= RESYNC_WINDOW_S)
}
