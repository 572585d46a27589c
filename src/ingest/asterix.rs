//! ASTERIX category 240, radar video (EUROCONTROL-SPEC-0149-240 edition 1.3): decoding and
//! encoding of video summaries (type 001) and video messages (type 002).
//!
//! A data block is CAT (240) · LEN (u16, counting CAT and LEN) · records; a datagram may
//! hold several blocks, a block several records. A record is an FSPEC (7 presence bits per
//! octet, MSB first, bit 1 = another octet follows) and the items present, in UAP order:
//!
//! | FRN | item | octets |
//! |---|---|---|
//! | 1 | 010 data source (SAC, SIC) | 2 |
//! | 2 | 000 message type (1 summary, 2 video) | 1 |
//! | 3 | 020 video record header (message index, u32) | 4 |
//! | 4 | 030 video summary (REP, ASCII text) | 1 + REP |
//! | 5 | 040 video header nano (START_AZ u16, END_AZ u16, START_RG u32 cells, CELL_DUR u32 ns) | 12 |
//! | 6 | 041 video header femto (as 040, CELL_DUR in fs) | 12 |
//! | 7 | 048 resolution and compression (C bit 0x80; RES 1..6 = 1, 2, 4, 8, 16, 32 bits) | 2 |
//! | 8 | 049 counters (NB_VB u16 octets, NB_CELLS u24 cells) | 5 |
//! | 9–11 | 050 / 051 / 052 video blocks of 4 / 64 / 256 octets (REP, blocks) | 1 + n·REP |
//! | 12 | 140 time of day (u24, 1/128 s since UTC midnight) | 3 |
//! | 13, 14 | RE, SP (length octet counting itself, then opaque octets) | L |
//!
//! Azimuths are 360/2¹⁶ degrees. Cells run outward from the sensor, packed MSB first (the
//! first cell in the high bits of the first octet), 16- and 32-bit cells big-endian. The
//! standard leaves the compression algorithm to an interface agreement; the de facto choice,
//! used here, is one zlib stream over the packed cells of a radial, NB_VB then counting the
//! compressed octets.
//!
//! In this project a video message is a sweep: START_AZ is its antenna azimuth from the
//! bow (CAT240 carries no heading; a compass on NMEA supplies it), cells are scaled to 0–255
//! (a 4-bit cell ×17, a 16-bit cell's high byte), and the range of the last sample is
//! (START_RG + NB_CELLS)·CELL_DUR·c/2.

use crate::sweep::Sweep;
use flate2::Compression;
use flate2::read::ZlibDecoder;
use flate2::write::ZlibEncoder;
use std::io::{Read, Write};

/// The ASTERIX category of radar video.
pub const CATEGORY: u8 = 240;
/// Speed of light, m/s: a cell of duration τ spans c·τ/2 of range.
const C: f64 = 299_792_458.0;
/// Most cells a sweep may reach (START_RG + NB_CELLS), to bound what bad input can allocate.
const MAX_CELLS: usize = 65_536;

/// Cell duration as sent: item 040 (ns) or 041 (fs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CellDuration {
    /// Nanoseconds (item 040).
    Nano(u32),
    /// Femtoseconds (item 041).
    Femto(u32),
}

impl CellDuration {
    /// The duration in seconds.
    pub fn seconds(self) -> f64 {
        match self {
            CellDuration::Nano(n) => n as f64 * 1e-9,
            CellDuration::Femto(f) => f as f64 * 1e-15,
        }
    }

    /// The duration for cells of `metres`, in femtoseconds when that fits in 32 bits (cells
    /// up to 643 m), else in nanoseconds.
    pub fn for_cell_m(metres: f64) -> Self {
        let s = 2.0 * metres / C;
        let fs = (s * 1e15).round();
        if fs >= 1.0 && fs <= u32::MAX as f64 {
            CellDuration::Femto(fs as u32)
        } else {
            CellDuration::Nano((s * 1e9).round() as u32)
        }
    }
}

/// One type-002 record.
#[derive(Clone, Debug, PartialEq)]
pub struct Video {
    /// System area code of the sender.
    pub sac: u8,
    /// System identification code of the sender.
    pub sic: u8,
    /// Message index, counting up (a gap is messages lost).
    pub index: u32,
    /// Start and end azimuth of the cells, 360/2¹⁶ degrees.
    pub start_az: u16,
    /// End azimuth, 360/2¹⁶ degrees.
    pub end_az: u16,
    /// Index of the first cell, counted from the sensor.
    pub start_rg: u32,
    /// How long a cell lasts (so how far it reaches).
    pub cell_duration: CellDuration,
    /// Bits per cell: 1, 2, 4, 8, 16 or 32.
    pub bits: u8,
    /// The cells were zlib-compressed on the wire.
    pub compressed: bool,
    /// The cells' values, one per cell.
    pub cells: Vec<u32>,
    /// Seconds since UTC midnight, 1/128 s resolution.
    pub time_of_day_s: Option<f64>,
}

/// One record.
#[derive(Clone, Debug, PartialEq)]
pub enum Message {
    /// A video summary (message type 001).
    Summary {
        /// System area code of the sender.
        sac: u8,
        /// System identification code of the sender.
        sic: u8,
        /// The summary's text.
        text: String,
        /// Seconds since UTC midnight.
        time_of_day_s: Option<f64>,
    },
    /// A video record (message type 002).
    Video(Video),
}

/// What decoding found wrong, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AsterixStats {
    /// Data blocks read.
    pub blocks: u64,
    /// Video records read.
    pub video: u64,
    /// Video summary records read.
    pub summaries: u64,
    /// Blocks of another category (passed over whole).
    pub other_category: u64,
    /// Blocks or records that do not parse: bad LEN, items running past the block, counts
    /// beyond the data, undecompressable cells. The rest of the block is skipped.
    pub malformed: u64,
    /// Video messages missing by their message index (020).
    pub lost: u64,
}

impl AsterixStats {
    /// What was read and skipped, on one line.
    pub fn summary(&self) -> String {
        format!(
            "{} ASTERIX blocks ({} video, {} summaries); skipped: {} malformed, {} other categories; {} video messages lost by index",
            self.blocks, self.video, self.summaries, self.malformed, self.other_category, self.lost
        )
    }
}

/// RES code of item 048 for a cell width.
fn res_code(bits: u8) -> Option<u8> {
    [1, 2, 4, 8, 16, 32].iter().position(|&b| b == bits).map(|p| p as u8 + 1)
}

/// True when a datagram looks like CAT240: category 240 and a LEN within it.
pub fn looks_like_cat240(payload: &[u8]) -> bool {
    payload.len() >= 3 && payload[0] == CATEGORY && {
        let len = u16::from_be_bytes([payload[1], payload[2]]) as usize;
        len >= 4 && len <= payload.len()
    }
}

/// Decodes every block of a datagram (or a file of concatenated blocks).
pub struct Decoder {
    /// What the blocks so far held and what was skipped.
    pub stats: AsterixStats,
    last_index: Option<u32>,
}

impl Default for Decoder {
    fn default() -> Self {
        Self::new()
    }
}

impl Decoder {
    /// A decoder that has seen no block yet.
    pub fn new() -> Self {
        Decoder { stats: AsterixStats::default(), last_index: None }
    }

    /// Decodes every block in `bytes` (a datagram, or a file's blocks) into `out`.
    pub fn decode(&mut self, bytes: &[u8], out: &mut Vec<Message>) {
        let mut at = 0;
        while at < bytes.len() {
            let rest = &bytes[at..];
            if rest.len() < 3 {
                self.stats.malformed += 1;
                return;
            }
            let len = u16::from_be_bytes([rest[1], rest[2]]) as usize;
            if len < 3 || len > rest.len() {
                // Nothing after a wrong LEN can be framed.
                self.stats.malformed += 1;
                return;
            }
            self.stats.blocks += 1;
            if rest[0] != CATEGORY {
                self.stats.other_category += 1;
            } else {
                let mut body = &rest[3..len];
                while !body.is_empty() {
                    match record(body) {
                        Some((message, used)) => {
                            body = &body[used..];
                            match &message {
                                Message::Video(v) => {
                                    self.stats.video += 1;
                                    if let Some(last) = self.last_index {
                                        // Indices only count up; a jump back is a restart, not a loss.
                                        let gap = v.index.wrapping_sub(last).wrapping_sub(1);
                                        if gap < 1 << 16 {
                                            self.stats.lost += gap as u64;
                                        }
                                    }
                                    self.last_index = Some(v.index);
                                }
                                Message::Summary { .. } => self.stats.summaries += 1,
                            }
                            out.push(message);
                        }
                        None => {
                            self.stats.malformed += 1;
                            break;
                        }
                    }
                }
            }
            at += len;
        }
    }
}

/// A cursor over a record.
struct Octets<'a>(&'a [u8]);

impl<'a> Octets<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let (head, rest) = self.0.split_at_checked(n)?;
        self.0 = rest;
        Some(head)
    }
    fn be(&mut self, n: usize) -> Option<u32> {
        Some(self.take(n)?.iter().fold(0u32, |a, &b| (a << 8) | b as u32))
    }
}

/// One record from the front of `body`: the message and the octets it used. None when it
/// does not parse or does not carry what its type needs.
fn record(body: &[u8]) -> Option<(Message, usize)> {
    let mut o = Octets(body);
    let mut present = [false; 15];
    let mut frn = 1;
    loop {
        let octet = o.be(1)? as u8;
        for bit in 0..7 {
            if frn < present.len() {
                present[frn] = octet & (0x80 >> bit) != 0;
            } else if octet & (0x80 >> bit) != 0 {
                return None; // an item beyond the UAP
            }
            frn += 1;
        }
        if octet & 1 == 0 {
            break;
        }
    }
    let mut source = None;
    let mut kind = None;
    let mut index = None;
    let mut text = None;
    let mut header = None;
    let mut res = None;
    let mut counters = None;
    let mut blocks: Option<&[u8]> = None;
    let mut tod = None;
    for (f, _) in present.iter().enumerate().filter(|(_, p)| **p) {
        match f {
            1 => source = Some((o.be(1)? as u8, o.be(1)? as u8)),
            2 => kind = Some(o.be(1)?),
            3 => index = Some(o.be(4)?),
            4 => {
                let n = o.be(1)? as usize;
                text = Some(String::from_utf8_lossy(o.take(n)?).into_owned());
            }
            5 | 6 => {
                let (start_az, end_az, start_rg, dur) = (o.be(2)? as u16, o.be(2)? as u16, o.be(4)?, o.be(4)?);
                let duration = if f == 5 { CellDuration::Nano(dur) } else { CellDuration::Femto(dur) };
                if header.replace((start_az, end_az, start_rg, duration)).is_some() {
                    return None; // both 040 and 041
                }
            }
            7 => {
                let (flags, code) = (o.be(1)?, o.be(1)?);
                let bits = *[1u8, 2, 4, 8, 16, 32].get((code as usize).checked_sub(1)?)?;
                res = Some((flags & 0x80 != 0, bits));
            }
            8 => counters = Some((o.be(2)? as usize, o.be(3)? as usize)),
            9..=11 => {
                let size = [4, 64, 256][f - 9];
                let rep = o.be(1)? as usize;
                if blocks.replace(o.take(rep * size)?).is_some() {
                    return None; // more than one of 050/051/052
                }
            }
            12 => tod = Some(o.be(3)? as f64 / 128.0),
            13 | 14 => {
                let len = o.be(1)? as usize;
                o.take(len.checked_sub(1)?)?;
            }
            _ => unreachable!("present has 15 entries"),
        }
    }
    let used = body.len() - o.0.len();
    let (sac, sic) = source?;
    let message = match kind? {
        1 => Message::Summary { sac, sic, text: text?, time_of_day_s: tod },
        2 => {
            let (start_az, end_az, start_rg, cell_duration) = header?;
            let (compressed, bits) = res?;
            let (nb_vb, nb_cells) = counters?;
            let data = blocks?.get(..nb_vb)?;
            if start_rg as usize + nb_cells > MAX_CELLS {
                return None;
            }
            let packed_len = (nb_cells * bits as usize).div_ceil(8);
            let packed = if compressed {
                let mut raw = Vec::with_capacity(packed_len);
                ZlibDecoder::new(data).take(packed_len as u64 + 1).read_to_end(&mut raw).ok()?;
                if raw.len() != packed_len {
                    return None;
                }
                raw
            } else {
                data.get(..packed_len)?.to_vec()
            };
            Message::Video(Video {
                sac,
                sic,
                index: index?,
                start_az,
                end_az,
                start_rg,
                cell_duration,
                bits,
                compressed,
                cells: unpack(&packed, bits, nb_cells),
                time_of_day_s: tod,
            })
        }
        _ => return None,
    };
    Some((message, used))
}

fn unpack(packed: &[u8], bits: u8, n: usize) -> Vec<u32> {
    match bits {
        8 => packed[..n].iter().map(|&b| b as u32).collect(),
        16 | 32 => packed
            .chunks_exact(bits as usize / 8)
            .take(n)
            .map(|c| c.iter().fold(0, |a, &b| (a << 8) | b as u32))
            .collect(),
        _ => {
            let per = 8 / bits as usize;
            let mask = (1u32 << bits) - 1;
            (0..n).map(|k| (packed[k / per] as u32 >> (8 - bits as usize * (k % per + 1))) & mask).collect()
        }
    }
}

fn pack(cells: &[u32], bits: u8) -> Vec<u8> {
    match bits {
        8 => cells.iter().map(|&c| c as u8).collect(),
        16 => cells.iter().flat_map(|&c| (c as u16).to_be_bytes()).collect(),
        32 => cells.iter().flat_map(|&c| c.to_be_bytes()).collect(),
        _ => {
            let per = 8 / bits as usize;
            let mask = (1u32 << bits) - 1;
            let mut out = vec![0u8; cells.len().div_ceil(per)];
            for (k, &c) in cells.iter().enumerate() {
                out[k / per] |= ((c & mask) << (8 - bits as usize * (k % per + 1))) as u8;
            }
            out
        }
    }
}

/// FSPEC for the FRNs present, without trailing empty octets.
fn fspec(frns: &[usize]) -> Vec<u8> {
    let octets = frns.iter().max().map_or(1, |m| m.div_ceil(7));
    let mut out = vec![0u8; octets];
    for &f in frns {
        out[(f - 1) / 7] |= 0x80 >> ((f - 1) % 7);
    }
    for o in out.iter_mut().take(octets - 1) {
        *o |= 1;
    }
    out
}

/// One data block holding one record.
fn block(record: Vec<u8>) -> Result<Vec<u8>, String> {
    let len = record.len() + 3;
    if len > u16::MAX as usize {
        return Err(format!("a CAT240 record of {} octets does not fit a data block", record.len()));
    }
    let mut out = Vec::with_capacity(len);
    out.push(CATEGORY);
    out.extend_from_slice(&(len as u16).to_be_bytes());
    out.extend(record);
    Ok(out)
}

fn tod_octets(t: f64) -> [u8; 3] {
    let v = ((t.rem_euclid(86_400.0) * 128.0).round() as u32) % (86_400 * 128);
    [(v >> 16) as u8, (v >> 8) as u8, v as u8]
}

/// A type-001 video summary block.
pub fn encode_summary(sac: u8, sic: u8, text: &str, time_of_day_s: Option<f64>) -> Result<Vec<u8>, String> {
    let bytes = text.as_bytes();
    if bytes.len() > 255 || !text.is_ascii() {
        return Err("a CAT240 summary is at most 255 ASCII characters".into());
    }
    let mut frns = vec![1, 2, 4];
    let mut r = vec![sac, sic, 1, bytes.len() as u8];
    r.extend_from_slice(bytes);
    if let Some(t) = time_of_day_s {
        frns.push(12);
        r.extend(tod_octets(t));
    }
    let mut record = fspec(&frns);
    record.extend(r);
    block(record)
}

/// A type-002 video message block, in the smallest video block item that holds its cells.
pub fn encode_video(v: &Video) -> Result<Vec<u8>, String> {
    let code = res_code(v.bits).ok_or_else(|| format!("{} bits per cell is not a CAT240 resolution", v.bits))?;
    let raw = pack(&v.cells, v.bits);
    let data = if v.compressed {
        let mut z = ZlibEncoder::new(Vec::new(), Compression::default());
        z.write_all(&raw).and_then(|_| z.finish()).map_err(|e| e.to_string())?
    } else {
        raw
    };
    let (frn, size) = [(9, 4usize), (10, 64), (11, 256)]
        .into_iter()
        .find(|&(frn, size)| data.len().div_ceil(size) <= if frn == 11 { 254 } else { 255 })
        .ok_or_else(|| format!("{} video octets exceed CAT240's largest video block", data.len()))?;
    let header_frn = match v.cell_duration {
        CellDuration::Nano(_) => 5,
        CellDuration::Femto(_) => 6,
    };
    let dur = match v.cell_duration {
        CellDuration::Nano(d) | CellDuration::Femto(d) => d,
    };
    let mut frns = vec![1, 2, 3, header_frn, 7, 8, frn];
    let mut r = vec![v.sac, v.sic, 2];
    r.extend_from_slice(&v.index.to_be_bytes());
    r.extend_from_slice(&v.start_az.to_be_bytes());
    r.extend_from_slice(&v.end_az.to_be_bytes());
    r.extend_from_slice(&v.start_rg.to_be_bytes());
    r.extend_from_slice(&dur.to_be_bytes());
    r.extend_from_slice(&[if v.compressed { 0x80 } else { 0 }, code]);
    r.extend_from_slice(&(data.len() as u16).to_be_bytes());
    r.extend_from_slice(&(v.cells.len() as u32).to_be_bytes()[1..]);
    let rep = data.len().div_ceil(size);
    r.push(rep as u8);
    r.extend_from_slice(&data);
    r.resize(r.len() + rep * size - data.len(), 0);
    if let Some(t) = v.time_of_day_s {
        frns.push(12);
        r.extend(tod_octets(t));
    }
    let mut record = fspec(&frns);
    record.extend(r);
    block(record)
}

/// Azimuth in CAT240 units (360/2¹⁶ degrees).
pub fn azimuth_units(deg: f64) -> u16 {
    ((deg.rem_euclid(360.0) / 360.0 * 65_536.0).round() as u32 % 65_536) as u16
}

/// A sweep as a video message of 8-bit cells; `width_deg` is the azimuth it covers (the
/// spacing of the sweeps), `index` its message index.
pub fn video_from_sweep(s: &Sweep, width_deg: f64, index: u32, compressed: bool) -> Video {
    let cell_m = s.range_m as f64 / s.amplitude.len().max(1) as f64;
    Video {
        sac: 0,
        sic: 1,
        index,
        start_az: azimuth_units(s.azimuth_deg as f64),
        end_az: azimuth_units(s.azimuth_deg as f64 + width_deg),
        start_rg: 0,
        cell_duration: CellDuration::for_cell_m(cell_m),
        bits: 8,
        compressed,
        cells: s.amplitude.iter().map(|&a| a as u32).collect(),
        time_of_day_s: Some(s.time_s.rem_euclid(86_400.0)),
    }
}

/// A video message as a sweep at `time_s`: cells scaled to 0–255, START_RG cells of
/// nothing before them. None for a message with no cells or a zero cell duration.
pub fn sweep_from_video(v: &Video, time_s: f64) -> Option<Sweep> {
    let cell_m = v.cell_duration.seconds() * C / 2.0;
    let n = v.start_rg as usize + v.cells.len();
    if v.cells.is_empty() || cell_m.is_nan() || cell_m <= 0.0 {
        return None;
    }
    let scale = |c: u32| -> u8 {
        match v.bits {
            8 => c as u8,
            16 | 32 => (c >> (v.bits - 8)) as u8,
            b => (c * 255 / ((1 << b) - 1)) as u8,
        }
    };
    let mut amplitude = vec![0u8; v.start_rg as usize];
    amplitude.extend(v.cells.iter().map(|&c| scale(c)));
    Some(Sweep {
        time_s,
        azimuth_deg: v.start_az as f32 * 360.0 / 65_536.0,
        heading_deg: None,
        range_m: (n as f64 * cell_m) as f32,
        selected_range_m: None,
        amplitude,
        iq: None,
        doppler: Vec::new(),
        source: Default::default(),
    })
}
