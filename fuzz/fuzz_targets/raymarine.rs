//! Raymarine Quantum and RD spokes, status reports and beacons, as datagrams to their ports (`vendor.rs`).
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "vendor.rs"]
mod vendor;

fuzz_target!(|data: &[u8]| vendor::run(data, &[2574, 2566, 5800]));
