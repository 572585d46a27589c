//! Navico spoke frames.
#![no_main]
use libfuzzer_sys::fuzz_target;
use radar_ppi::ingest::navico::{Model, decode_frame};

fuzz_target!(|data: &[u8]| {
    let models = [None, Some(Model::Halo), Some(Model::FourG), Some(Model::ThreeG), Some(Model::Br24)];
    let model = models[data.first().map_or(0, |b| *b as usize % models.len())];
    let _ = decode_frame(data, 0.0, model);
});
