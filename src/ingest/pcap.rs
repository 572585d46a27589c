//! libpcap captures (plain or gzip), Ethernet framing, IPv4 fragments reassembled, UDP out.
//!
//! Bad input — a truncated record, a non-IPv4 or non-UDP packet, a fragment that never
//! completes — is counted in `PcapStats` and skipped; the datagrams around it are kept.

use flate2::read::GzDecoder;
use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

/// One UDP datagram from a capture.
#[derive(Clone, Debug, PartialEq)]
pub struct Datagram {
    /// Capture time, seconds since the Unix epoch.
    pub time_s: f64,
    pub src: [u8; 4],
    pub dst: [u8; 4],
    pub src_port: u16,
    pub dst_port: u16,
    pub payload: Vec<u8>,
}

/// What was skipped, and why.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PcapStats {
    pub records: u64,
    pub datagrams: u64,
    /// Records cut short by the end of the file.
    pub truncated: u64,
    /// Not Ethernet-framed IPv4 UDP (ARP, IPv6, TCP, …).
    pub not_udp: u64,
    /// Malformed IPv4 or UDP headers.
    pub malformed: u64,
    /// Fragmented datagrams still incomplete at the end.
    pub incomplete: u64,
}

impl PcapStats {
    pub fn summary(&self) -> String {
        format!(
            "{} records, {} UDP datagrams; skipped: {} truncated, {} not UDP, {} malformed, {} incomplete fragments",
            self.records, self.datagrams, self.truncated, self.not_udp, self.malformed, self.incomplete
        )
    }
}

/// True when `bytes` start like a pcap file or a gzip stream (which may hold one).
pub fn looks_like_pcap(bytes: &[u8]) -> bool {
    bytes.len() >= 4
        && (matches!(
            &bytes[..4],
            [0xd4, 0xc3, 0xb2, 0xa1] | [0xa1, 0xb2, 0xc3, 0xd4] | [0x4d, 0x3c, 0xb2, 0xa1] | [0xa1, 0xb2, 0x3c, 0x4d]
        ) || bytes[..2] == [0x1f, 0x8b])
}

/// A capture's bytes, gunzipped if it is compressed.
pub fn load(path: &Path) -> Result<Vec<u8>, String> {
    let raw = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if !raw.starts_with(&[0x1f, 0x8b]) {
        return Ok(raw);
    }
    let mut out = Vec::new();
    GzDecoder::new(&raw[..]).read_to_end(&mut out).map_err(|e| format!("{}: gzip: {e}", path.display()))?;
    Ok(out)
}

/// Reads a whole capture (gunzipping it if needed) into its UDP datagrams.
pub fn read(path: &Path) -> Result<(Vec<Datagram>, PcapStats), String> {
    parse(&load(path)?).map_err(|e| format!("{}: {e}", path.display()))
}

/// Parses capture bytes into UDP datagrams.
pub fn parse(bytes: &[u8]) -> Result<(Vec<Datagram>, PcapStats), String> {
    if bytes.len() < 24 {
        return Err("too short for a pcap header".into());
    }
    let (big, nanos) = match &bytes[..4] {
        [0xd4, 0xc3, 0xb2, 0xa1] => (false, false),
        [0xa1, 0xb2, 0xc3, 0xd4] => (true, false),
        [0x4d, 0x3c, 0xb2, 0xa1] => (false, true),
        [0xa1, 0xb2, 0x3c, 0x4d] => (true, true),
        _ => return Err("not a pcap file (bad magic)".into()),
    };
    let u32_at = |b: &[u8], k: usize| {
        let w: [u8; 4] = b[k..k + 4].try_into().expect("4 bytes");
        if big { u32::from_be_bytes(w) } else { u32::from_le_bytes(w) }
    };
    let link = u32_at(bytes, 20);
    if link != 1 {
        return Err(format!("link type {link} is not Ethernet"));
    }
    let mut stats = PcapStats::default();
    let mut out = Vec::new();
    let mut fragments: HashMap<([u8; 4], [u8; 4], u16), Fragments> = HashMap::new();
    let mut at = 24;
    while at < bytes.len() {
        if at + 16 > bytes.len() {
            stats.truncated += 1;
            break;
        }
        let (sec, frac, incl) = (u32_at(bytes, at), u32_at(bytes, at + 4), u32_at(bytes, at + 8) as usize);
        at += 16;
        if at + incl > bytes.len() {
            stats.truncated += 1;
            break;
        }
        let frame = &bytes[at..at + incl];
        at += incl;
        stats.records += 1;
        let time_s = sec as f64 + frac as f64 * if nanos { 1e-9 } else { 1e-6 };
        match ipv4(frame, time_s, &mut fragments) {
            Ok(Some(d)) => {
                stats.datagrams += 1;
                out.push(d);
            }
            Ok(None) => {}
            Err(Skip::NotUdp) => stats.not_udp += 1,
            Err(Skip::Malformed) => stats.malformed += 1,
        }
    }
    stats.incomplete = fragments.len() as u64;
    Ok((out, stats))
}

enum Skip {
    NotUdp,
    Malformed,
}

#[derive(Default)]
struct Fragments {
    parts: Vec<(usize, Vec<u8>)>,
    /// Length of the whole payload, once the last fragment (MF clear) has been seen.
    total: Option<usize>,
    time_s: f64,
}

/// One Ethernet frame: a whole UDP datagram, None while its fragments are incomplete.
fn ipv4(
    frame: &[u8],
    time_s: f64,
    fragments: &mut HashMap<([u8; 4], [u8; 4], u16), Fragments>,
) -> Result<Option<Datagram>, Skip> {
    let be16 = |k: usize| -> Result<u16, Skip> {
        frame.get(k..k + 2).map(|b| u16::from_be_bytes([b[0], b[1]])).ok_or(Skip::Malformed)
    };
    let mut ip = 14;
    let mut ether = be16(12)?;
    if ether == 0x8100 {
        ether = be16(16)?;
        ip = 18;
    }
    if ether != 0x0800 {
        return Err(Skip::NotUdp);
    }
    let version_ihl = *frame.get(ip).ok_or(Skip::Malformed)?;
    let ihl = (version_ihl & 0x0F) as usize * 4;
    if version_ihl >> 4 != 4 || ihl < 20 {
        return Err(Skip::Malformed);
    }
    let total = be16(ip + 2)? as usize;
    let id = be16(ip + 4)?;
    let flags = be16(ip + 6)?;
    let proto = *frame.get(ip + 9).ok_or(Skip::Malformed)?;
    let src: [u8; 4] = frame.get(ip + 12..ip + 16).ok_or(Skip::Malformed)?.try_into().expect("4 bytes");
    let dst: [u8; 4] = frame.get(ip + 16..ip + 20).ok_or(Skip::Malformed)?.try_into().expect("4 bytes");
    if proto != 17 {
        return Err(Skip::NotUdp);
    }
    let body = frame.get(ip + ihl..ip + total).ok_or(Skip::Malformed)?;
    let more = flags & 0x2000 != 0;
    let offset = (flags & 0x1FFF) as usize * 8;
    let whole = if !more && offset == 0 {
        body.to_vec()
    } else {
        let f = fragments.entry((src, dst, id)).or_default();
        f.time_s = if f.parts.is_empty() { time_s } else { f.time_s };
        f.parts.push((offset, body.to_vec()));
        if !more {
            f.total = Some(offset + body.len());
        }
        let Some(len) = f.total else { return Ok(None) };
        let have: usize = f.parts.iter().map(|(_, p)| p.len()).sum();
        if have < len {
            return Ok(None);
        }
        let f = fragments.remove(&(src, dst, id)).expect("present");
        let mut buf = vec![0u8; len];
        for (o, p) in &f.parts {
            if o + p.len() > len {
                return Err(Skip::Malformed);
            }
            buf[*o..o + p.len()].copy_from_slice(p);
        }
        buf
    };
    if whole.len() < 8 {
        return Err(Skip::Malformed);
    }
    let udp_len = u16::from_be_bytes([whole[4], whole[5]]) as usize;
    if udp_len < 8 || udp_len > whole.len() {
        return Err(Skip::Malformed);
    }
    Ok(Some(Datagram {
        time_s,
        src,
        dst,
        src_port: u16::from_be_bytes([whole[0], whole[1]]),
        dst_port: u16::from_be_bytes([whole[2], whole[3]]),
        payload: whole[8..udp_len].to_vec(),
    }))
}

/// Writes UDP datagrams as a libpcap capture (microsecond times, Ethernet framing), for
/// `radar-ppi convert`: each datagram one IPv4 packet, unfragmented.
pub struct Writer<W: std::io::Write> {
    out: W,
    id: u16,
}

impl<W: std::io::Write> Writer<W> {
    pub fn new(mut out: W) -> std::io::Result<Self> {
        let mut head = Vec::with_capacity(24);
        head.extend_from_slice(&0xa1b2_c3d4u32.to_le_bytes());
        head.extend_from_slice(&2u16.to_le_bytes());
        head.extend_from_slice(&4u16.to_le_bytes());
        head.extend_from_slice(&[0; 8]);
        head.extend_from_slice(&65_535u32.to_le_bytes());
        head.extend_from_slice(&1u32.to_le_bytes());
        out.write_all(&head)?;
        Ok(Writer { out, id: 0 })
    }

    /// One datagram from `src` to `dst` (address, port) at `time_s` (Unix seconds).
    pub fn write(
        &mut self,
        time_s: f64,
        src: ([u8; 4], u16),
        dst: ([u8; 4], u16),
        payload: &[u8],
    ) -> std::io::Result<()> {
        let total = 20 + 8 + payload.len();
        if total > 65_535 {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "datagram too large for one IPv4 packet",
            ));
        }
        // Multicast destinations get the matching multicast MAC (01:00:5e + low 23 bits).
        let mac = if dst.0[0] & 0xF0 == 0xE0 {
            [0x01, 0x00, 0x5e, dst.0[1] & 0x7F, dst.0[2], dst.0[3]]
        } else {
            [2, 0, 0, 0, 0, 2]
        };
        let mut frame = Vec::with_capacity(14 + total);
        frame.extend_from_slice(&mac);
        frame.extend_from_slice(&[2, 0, 0, 0, 0, 1]);
        frame.extend_from_slice(&0x0800u16.to_be_bytes());
        let mut ip = [0u8; 20];
        ip[0] = 0x45;
        ip[2..4].copy_from_slice(&(total as u16).to_be_bytes());
        ip[4..6].copy_from_slice(&self.id.to_be_bytes());
        ip[8] = 1;
        ip[9] = 17;
        ip[12..16].copy_from_slice(&src.0);
        ip[16..20].copy_from_slice(&dst.0);
        let sum = ip.chunks(2).fold(0u32, |a, w| a + u16::from_be_bytes([w[0], w[1]]) as u32);
        let sum = !(((sum & 0xFFFF) + (sum >> 16)) as u16);
        ip[10..12].copy_from_slice(&sum.to_be_bytes());
        self.id = self.id.wrapping_add(1);
        frame.extend_from_slice(&ip);
        frame.extend_from_slice(&src.1.to_be_bytes());
        frame.extend_from_slice(&dst.1.to_be_bytes());
        frame.extend_from_slice(&((8 + payload.len()) as u16).to_be_bytes());
        frame.extend_from_slice(&[0, 0]);
        frame.extend_from_slice(payload);
        let (sec, usec) = (time_s.floor(), ((time_s - time_s.floor()) * 1e6).round().min(999_999.0));
        let mut rec = Vec::with_capacity(16);
        rec.extend_from_slice(&(sec as u32).to_le_bytes());
        rec.extend_from_slice(&(usec as u32).to_le_bytes());
        rec.extend_from_slice(&(frame.len() as u32).to_le_bytes());
        rec.extend_from_slice(&(frame.len() as u32).to_le_bytes());
        self.out.write_all(&rec)?;
        self.out.write_all(&frame)
    }

    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}
