//! The vendor targets' input: a run of datagrams, each a byte choosing where it was sent (low
//! nibble: the port, from the target's list; bits 4–6: one of eight groups, so the decoders'
//! per-source tables fill; bit 7: range B) and a u16 length, through the one `Decoder`, its
//! state carried from datagram to datagram.
use radar_ppi::ingest::decoder::Decoder;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::sweep::SourceId;

pub fn run(data: &[u8], ports: &[u16]) {
    let mut decoder = Decoder::new(AttitudeSigns::default());
    let mut events = Vec::new();
    let mut rest = data;
    while let [to, a, b, tail @ ..] = rest {
        let len = (u16::from_le_bytes([*a, *b]) as usize).min(tail.len());
        let port = ports[(to & 0x0F) as usize % ports.len()];
        let address = std::net::SocketAddrV4::new([239, 0, 0, (to >> 4) & 0x07].into(), port);
        let source = if to & 0x80 != 0 { SourceId::at(address).range_b() } else { SourceId::at(address) };
        decoder.datagram(0.0, source, &tail[..len], &mut events);
        events.clear();
        rest = &tail[len..];
    }
}
