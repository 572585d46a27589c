//! Raymarine Quantum and RD spokes, status reports and beacons: the input is a run of datagrams, each a byte choosing the port it was sent to and
//! a u16 length, through the one `Decoder` (its state carried from datagram to datagram).
#![no_main]
use libfuzzer_sys::fuzz_target;
use radar_ppi::ingest::decoder::Decoder;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::sweep::SourceId;

const PORTS: &[u16] = &[2574, 2566, 5800];

fuzz_target!(|data: &[u8]| {
    let mut decoder = Decoder::new(AttitudeSigns::default());
    let mut events = Vec::new();
    let mut rest = data;
    while let [port, a, b, tail @ ..] = rest {
        let len = (u16::from_le_bytes([*a, *b]) as usize).min(tail.len());
        let address = std::net::SocketAddrV4::new([239, 0, 0, 1].into(), PORTS[*port as usize % PORTS.len()]);
        decoder.datagram(0.0, SourceId::at(address), &tail[..len], &mut events);
        events.clear();
        rest = &tail[len..];
    }
});
