//! NMEA 0183 text, as a datagram and as a log file.
#![no_main]
use libfuzzer_sys::fuzz_target;
use radar_ppi::ingest::nmea::{AttitudeSigns, NmeaStats, datagram_events, log_events};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let mut stats = NmeaStats::default();
    let mut out = Vec::new();
    datagram_events(&text, 0.0, &AttitudeSigns::default(), &mut stats, &mut out);
    let _ = log_events(&text, &AttitudeSigns::default());
});
