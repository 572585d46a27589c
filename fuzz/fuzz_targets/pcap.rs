//! pcap and pcapng captures (through pcap-parser), IPv4 reassembly, and every datagram
//! through the decoder.
#![no_main]
use libfuzzer_sys::fuzz_target;
use radar_ppi::ingest::decoder::Decoder;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::sweep::SourceId;

fuzz_target!(|data: &[u8]| {
    if let Ok((datagrams, _)) = radar_ppi::ingest::capture::parse(data) {
        let mut decoder = Decoder::new(AttitudeSigns::default());
        let mut events = Vec::new();
        for d in &datagrams {
            decoder.datagram(d.time_s, SourceId::at(d.destination()), &d.payload, &mut events);
        }
    }
});
