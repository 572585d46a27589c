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
