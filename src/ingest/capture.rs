//! Packet captures read as a stream: libpcap and pcapng files (plain or gzip), through the
//! `pcap-parser` crate, with Ethernet (VLAN-tagged too), Linux "cooked" SLL and SLL2 (what
//! `tcpdump -i any` writes) and raw IPv4 link types; IPv4 fragments reassembled; UDP
//! datagrams out, one at a time, so memory does not grow with the capture's length.
//!
//! Bad input — a record cut short, a record header damaged (the reader finds the records
//! again after it: `capture_records`), a non-IPv4 or non-UDP packet, a fragment that never
//! completes — is counted in `PcapStats` and skipped; the datagrams around it are kept.
//! (The small capture *writer* `convert` needs stays in `pcap`: no crate writes one as
//! plainly.)

use super::capture_records::Records;
use pcap_parser::Linktype;
use std::collections::HashMap;
use std::io::Read;

/// One UDP datagram from a capture.
#[derive(Clone, Debug, PartialEq)]
pub struct Datagram {
    /// Capture time, seconds since the Unix epoch.
    pub time_s: f64,
    /// Sender's IPv4 address.
    pub src: [u8; 4],
    /// Destination IPv4 address (a multicast group for radar video).
    pub dst: [u8; 4],
    /// Sender's UDP port.
    pub src_port: u16,
    /// Destination UDP port.
    pub dst_port: u16,
    /// The UDP payload.
    pub payload: Vec<u8>,
}

impl Datagram {
    /// Where it was sent: the group (or host) and port that tell one radar stream from another.
    pub fn destination(&self) -> std::net::SocketAddrV4 {
        std::net::SocketAddrV4::new(self.dst.into(), self.dst_port)
    }
}

/// What was read and skipped, and why.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PcapStats {
    /// Packet records read.
    pub records: u64,
    /// UDP datagrams made of them (after reassembly).
    pub datagrams: u64,
    /// Records cut short by the end of the file (or of a gzip stream).
    pub truncated: u64,
    /// Times a damaged record header lost the records' framing and the reader found it again.
    pub resynced: u64,
    /// Bytes skipped doing so, and at a cut-short end.
    pub skipped_bytes: u64,
    /// Not IPv4 UDP (ARP, IPv6, TCP, …), or a link type this reader does not know.
    pub not_udp: u64,
    /// Malformed IPv4 or UDP headers, or pcapng blocks.
    pub malformed: u64,
    /// Fragmented datagrams never completed (at the end, or pushed out by newer ones).
    pub incomplete: u64,
}

impl PcapStats {
    /// What was read and skipped, on one line.
    pub fn summary(&self) -> String {
        format!(
            "{} records, {} UDP datagrams; skipped: {} truncated, {} not UDP, {} malformed, {} incomplete fragments, {} bytes of damage ({} resynchronisations)",
            self.records,
            self.datagrams,
            self.truncated,
            self.not_udp,
            self.malformed,
            self.incomplete,
            self.skipped_bytes,
            self.resynced
        )
    }
}

/// True when `bytes` start like a pcap or pcapng file.
pub fn looks_like_capture(bytes: &[u8]) -> bool {
    bytes.len() >= 4
        && matches!(
            &bytes[..4],
            [0xd4, 0xc3, 0xb2, 0xa1]
                | [0xa1, 0xb2, 0xc3, 0xd4]
                | [0x4d, 0x3c, 0xb2, 0xa1]
                | [0xa1, 0xb2, 0x3c, 0x4d]
                | [0x0a, 0x0d, 0x0d, 0x0a]
        )
}

/// Fragmented datagrams reassembled at once at most; the oldest gives way to a new one.
const MAX_REASSEMBLING: usize = 64;
/// Records a datagram's fragments may take to arrive; older ones are dropped (so a lost
/// fragment's datagram cannot meet a new one that reuses its IPv4 id). Counted in records,
/// not capture seconds, so that one damaged timestamp cannot expire them all.
const REASSEMBLY_RECORDS: u64 = 4096;
/// Largest IPv4 datagram.
const MAX_DATAGRAM: usize = 65_535;

/// A capture's datagrams, read as they are needed.
pub struct CaptureReader {
    records: Records,
    fragments: HashMap<([u8; 4], [u8; 4], u16), Fragments>,
    /// What has been read and skipped so far.
    pub stats: PcapStats,
    done: bool,
}

impl CaptureReader {
    /// A reader of the capture `input` holds (pcap or pcapng, already gunzipped).
    pub fn new(input: impl Read + Send + 'static) -> Result<Self, String> {
        Ok(CaptureReader {
            records: Records::new(Box::new(input))?,
            fragments: HashMap::new(),
            stats: PcapStats::default(),
            done: false,
        })
    }

    /// The next record's datagram, if it held one; None at the end. `Some(None)` for a record
    /// that held none (a fragment, a skipped packet).
    fn next_record(&mut self) -> Option<Option<Datagram>> {
        let packet = self.records.next_packet();
        let framing = self.records.stats;
        self.stats.records = framing.records;
        self.stats.truncated = framing.truncated;
        self.stats.resynced = framing.resynced;
        self.stats.skipped_bytes = framing.skipped_bytes;
        self.stats.malformed += std::mem::take(&mut self.records.stats.bad_blocks);
        let p = packet?;
        Some(self.packet(p.time_s, p.link, p.data))
    }

    fn packet(&mut self, time_s: f64, link: Linktype, frame: Vec<u8>) -> Option<Datagram> {
        let ip = match ip_packet(link, &frame) {
            Ok(ip) => ip,
            Err(skip) => {
                self.count(skip);
                return None;
            }
        };
        match ipv4(ip, time_s, self.stats.records, &mut self.fragments) {
            Ok(Some(d)) => {
                self.stats.datagrams += 1;
                Some(d)
            }
            Ok(None) => {
                self.bound_fragments();
                None
            }
            Err(skip) => {
                self.count(skip);
                None
            }
        }
    }

    fn count(&mut self, skip: Skip) {
        match skip {
            Skip::NotUdp => self.stats.not_udp += 1,
            Skip::Malformed => self.stats.malformed += 1,
        }
    }

    /// Keeps the reassembly table bounded: a flood of fragments that never complete cannot
    /// grow it, and a datagram whose fragments stopped coming is given up.
    fn bound_fragments(&mut self) {
        let (before, now) = (self.fragments.len(), self.stats.records);
        self.fragments.retain(|_, f| now - f.first_record <= REASSEMBLY_RECORDS);
        self.stats.incomplete += (before - self.fragments.len()) as u64;
        while self.fragments.len() > MAX_REASSEMBLING {
            let oldest = self.fragments.iter().min_by_key(|(_, f)| f.first_record).map(|(k, _)| *k);
            if let Some(k) = oldest {
                self.fragments.remove(&k);
                self.stats.incomplete += 1;
            }
        }
    }
}

impl Iterator for CaptureReader {
    type Item = Datagram;

    fn next(&mut self) -> Option<Datagram> {
        while !self.done {
            match self.next_record() {
                Some(Some(d)) => return Some(d),
                Some(None) => {}
                None => {
                    self.done = true;
                    self.stats.incomplete += self.fragments.len() as u64;
                    self.fragments.clear();
                }
            }
        }
        None
    }
}

enum Skip {
    NotUdp,
    Malformed,
}

/// The IPv4 packet inside a link-layer frame.
fn ip_packet(link: Linktype, frame: &[u8]) -> Result<&[u8], Skip> {
    let be16 = |k: usize| frame.get(k..k + 2).map(|b| u16::from_be_bytes([b[0], b[1]])).ok_or(Skip::Malformed);
    let (ether, at) = match link {
        Linktype::ETHERNET => match be16(12)? {
            0x8100 => (be16(16)?, 18),
            t => (t, 14),
        },
        // SLL: packet type, ARPHRD, address length, 8 address bytes, protocol.
        Linktype::LINUX_SLL => (be16(14)?, 16),
        // SLL2: protocol, reserved, interface index, ARPHRD, packet type, address length, address.
        Linktype::LINUX_SLL2 => (be16(0)?, 20),
        Linktype::RAW | Linktype::IPV4 => (0x0800, 0),
        _ => return Err(Skip::NotUdp),
    };
    if ether != 0x0800 {
        return Err(Skip::NotUdp);
    }
    frame.get(at..).ok_or(Skip::Malformed)
}

#[derive(Default)]
struct Fragments {
    parts: Vec<(usize, Vec<u8>)>,
    /// Length of the whole payload, once the last fragment (MF clear) has been seen.
    total: Option<usize>,
    /// The record its first fragment came in.
    first_record: u64,
}

/// One IPv4 packet: a whole UDP datagram, None while its fragments are incomplete.
fn ipv4(
    packet: &[u8],
    time_s: f64,
    record: u64,
    fragments: &mut HashMap<([u8; 4], [u8; 4], u16), Fragments>,
) -> Result<Option<Datagram>, Skip> {
    let be16 = |k: usize| -> Result<u16, Skip> {
        packet.get(k..k + 2).map(|b| u16::from_be_bytes([b[0], b[1]])).ok_or(Skip::Malformed)
    };
    let version_ihl = *packet.first().ok_or(Skip::Malformed)?;
    let ihl = (version_ihl & 0x0F) as usize * 4;
    if version_ihl >> 4 != 4 {
        return Err(Skip::NotUdp);
    }
    if ihl < 20 {
        return Err(Skip::Malformed);
    }
    let total = be16(2)? as usize;
    let id = be16(4)?;
    let flags = be16(6)?;
    let proto = *packet.get(9).ok_or(Skip::Malformed)?;
    let address = |k: usize| -> Result<[u8; 4], Skip> {
        packet.get(k..k + 4).and_then(|b| b.try_into().ok()).ok_or(Skip::Malformed)
    };
    let (src, dst) = (address(12)?, address(16)?);
    if proto != 17 {
        return Err(Skip::NotUdp);
    }
    let body = packet.get(ihl..total).ok_or(Skip::Malformed)?;
    let more = flags & 0x2000 != 0;
    let offset = (flags & 0x1FFF) as usize * 8;
    let whole = if !more && offset == 0 {
        body.to_vec()
    } else {
        match reassemble(fragments, (src, dst, id), (offset, body, more), record)? {
            Some(whole) => whole,
            None => return Ok(None),
        }
    };
    udp(&whole, time_s, src, dst).map(Some)
}

/// Adds a fragment; the whole payload once the parts cover it from its start to its end. A
/// fragment at an offset already held (a duplicate) is dropped; one that would make the
/// datagram longer than IPv4 allows is damage, and the datagram with it.
fn reassemble(
    fragments: &mut HashMap<([u8; 4], [u8; 4], u16), Fragments>,
    key: ([u8; 4], [u8; 4], u16),
    (offset, body, more): (usize, &[u8], bool),
    record: u64,
) -> Result<Option<Vec<u8>>, Skip> {
    if offset + body.len() > MAX_DATAGRAM {
        fragments.remove(&key);
        return Err(Skip::Malformed);
    }
    let f = fragments.entry(key).or_default();
    f.first_record = if f.parts.is_empty() { record } else { f.first_record };
    if f.parts.iter().all(|(o, _)| *o != offset) {
        f.parts.push((offset, body.to_vec()));
    }
    if !more {
        f.total = Some(offset + body.len());
    }
    let Some(len) = f.total else { return Ok(None) };
    f.parts.sort_by_key(|(o, _)| *o);
    let covered = f.parts.iter().try_fold(0, |end, (o, p)| (*o <= end).then_some(end.max(o + p.len())));
    if covered.is_none_or(|end| end < len) {
        return Ok(None);
    }
    let Some(f) = fragments.remove(&key) else { return Ok(None) };
    let mut buf = vec![0u8; len];
    for (o, p) in &f.parts {
        let part = buf.get_mut(*o..o + p.len()).ok_or(Skip::Malformed)?;
        part.copy_from_slice(p);
    }
    Ok(Some(buf))
}

/// A UDP datagram from its header and payload.
fn udp(whole: &[u8], time_s: f64, src: [u8; 4], dst: [u8; 4]) -> Result<Datagram, Skip> {
    if whole.len() < 8 {
        return Err(Skip::Malformed);
    }
    let udp_len = u16::from_be_bytes([whole[4], whole[5]]) as usize;
    if udp_len < 8 || udp_len > whole.len() {
        return Err(Skip::Malformed);
    }
    Ok(Datagram {
        time_s,
        src,
        dst,
        src_port: u16::from_be_bytes([whole[0], whole[1]]),
        dst_port: u16::from_be_bytes([whole[2], whole[3]]),
        payload: whole[8..udp_len].to_vec(),
    })
}

/// Every datagram of capture bytes in memory, and what was skipped (for tests and the
/// ingest benchmark; commands stream).
pub fn parse(bytes: &[u8]) -> Result<(Vec<Datagram>, PcapStats), String> {
    let mut reader = CaptureReader::new(std::io::Cursor::new(bytes.to_vec()))?;
    let datagrams: Vec<Datagram> = reader.by_ref().collect();
    Ok((datagrams, reader.stats))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An IPv4 fragment of datagram `id` (UDP, 10.0.0.1 → 10.0.0.2) at `offset` bytes.
    fn fragment(id: u16, offset: usize, body: &[u8], more: bool) -> Vec<u8> {
        let mut ip = vec![0x45, 0, 0, 0, 0, 0, 0, 0, 64, 17, 0, 0, 10, 0, 0, 1, 10, 0, 0, 2];
        ip[2..4].copy_from_slice(&((20 + body.len()) as u16).to_be_bytes());
        ip[4..6].copy_from_slice(&id.to_be_bytes());
        let flags = (offset / 8) as u16 | if more { 0x2000 } else { 0 };
        ip[6..8].copy_from_slice(&flags.to_be_bytes());
        ip.extend_from_slice(body);
        ip
    }

    /// A UDP datagram of `n` payload bytes, its three 8-byte-aligned parts.
    fn parts(n: usize) -> (Vec<u8>, [Vec<u8>; 3]) {
        let mut udp = vec![0x9c, 0x40, 0x1b, 0x93];
        udp.extend_from_slice(&((8 + n) as u16).to_be_bytes());
        udp.extend_from_slice(&[0, 0]);
        udp.extend((0..n).map(|k| (k % 251) as u8));
        let third = udp.len() / 3 / 8 * 8;
        let p = [udp[..third].to_vec(), udp[third..2 * third].to_vec(), udp[2 * third..].to_vec()];
        (udp[8..].to_vec(), p)
    }

    fn feed(frames: &[Vec<u8>]) -> (Vec<Datagram>, u64) {
        let mut table = HashMap::new();
        let mut out = Vec::new();
        let mut malformed = 0;
        for (k, f) in frames.iter().enumerate() {
            match ipv4(f, k as f64, k as u64, &mut table) {
                Ok(Some(d)) => out.push(d),
                Ok(None) => {}
                Err(_) => malformed += 1,
            }
        }
        (out, malformed)
    }

    #[test]
    fn fragments_out_of_order_make_the_datagram_and_a_duplicate_does_not_stand_in_for_a_lost_one() {
        let (payload, [a, b, c]) = parts(3000);
        let (third, two) = (a.len(), a.len() + b.len());
        let (whole, _) = feed(&[fragment(7, two, &c, false), fragment(7, 0, &a, true), fragment(7, third, &b, true)]);
        assert_eq!(whole.len(), 1);
        assert_eq!(whole[0].payload, payload);
        // The first part twice and the middle lost: no datagram glued over a hole.
        let (none, _) = feed(&[fragment(8, 0, &a, true), fragment(8, 0, &a, true), fragment(8, two, &c, false)]);
        assert!(none.is_empty());
        // A fragment reaching past 64 KiB is damage.
        let (_, malformed) = feed(&[fragment(9, 65_528, &c, false)]);
        assert_eq!(malformed, 1);
    }
}
