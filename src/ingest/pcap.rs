//! Writes libpcap captures, for `radar-ppi convert`: microsecond times, Ethernet framing,
//! one unfragmented IPv4 packet per datagram. (Reading is `capture`'s, on the pcap-parser
//! crate; this writer is a few lines, and no maintained crate writes a capture as plainly.)

/// Writes UDP datagrams as a libpcap capture (microsecond times, Ethernet framing), for
/// `radar-ppi convert`: each datagram one IPv4 packet, unfragmented.
pub struct Writer<W: std::io::Write> {
    out: W,
    id: u16,
}

impl<W: std::io::Write> Writer<W> {
    /// Starts a capture (its file header) on `out`.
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

    /// Flushes the capture; its writer back.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}
