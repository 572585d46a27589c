//! radar-ppi recordings, read record by record.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(reader) = radar_ppi::ingest::recording::Reader::new(data) {
        for e in reader {
            let _ = e;
        }
    }
});
