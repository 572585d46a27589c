//! Garmin xHD/Fantom/HD spokes and reports, as datagrams to their ports (`vendor.rs`).
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "vendor.rs"]
mod vendor;

fuzz_target!(|data: &[u8]| vendor::run(data, &[50102, 50100]));
