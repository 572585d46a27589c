//! Navico spoke frames.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = radar_ppi::ingest::navico::decode_frame(data, 0.0, data.first().is_some_and(|b| b & 1 == 1));
});
