//! ASTERIX CAT240 blocks, and their video messages as sweeps.
#![no_main]
use libfuzzer_sys::fuzz_target;
use radar_ppi::ingest::asterix::{Decoder, Message, sweep_from_video};

fuzz_target!(|data: &[u8]| {
    let mut decoder = Decoder::new();
    let mut out = Vec::new();
    decoder.decode(data, &mut out);
    for m in &out {
        if let Message::Video(v) = m {
            let _ = sweep_from_video(v, 0.0);
        }
    }
});
