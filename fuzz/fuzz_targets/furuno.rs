//! Furuno spoke frames (the four encodings, a previous spoke carried across frames) and model reports, as datagrams to their ports (`vendor.rs`).
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "vendor.rs"]
mod vendor;

fuzz_target!(|data: &[u8]| vendor::run(data, &[10024, 10010]));
