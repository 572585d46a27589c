//! The vendor targets' input: a run of datagrams, each a byte choosing the port it was sent
//! to (from the target's list) and a u16 length, through the one `Decoder`, its state carried
//! from datagram to datagram.
use radar_ppi::ingest::decoder::Decoder;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::sweep::SourceId;

pub fn run(data: &[u8], ports: &[u16]) {
    let mut decoder = Decoder::new(AttitudeSigns::default());
    let mut events = Vec::new();
    let mut rest = data;
    while let [port, a, b, tail @ ..] = rest {
        let len = (u16::from_le_bytes([*a, *b]) as usize).min(tail.len());
        let address = std::net::SocketAddrV4::new([239, 0, 0, 1].into(), ports[*port as usize % ports.len()]);
        decoder.datagram(0.0, SourceId::at(address), &tail[..len], &mut events);
        events.clear();
        rest = &tail[len..];
    }
}
