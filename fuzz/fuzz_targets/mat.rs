//! MATLAB 5 MAT files (the IPIX record's reader).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = radar_ppi::ingest::mat::parse(data, "sig");
});
