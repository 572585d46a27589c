//! Helpers of the damaged-input tests (`tests/damage.rs`, `tests/bit_flips.rs`): the shared
//! captures, files made from them, and what an input yields.

use radar_ppi::event::Event;
use radar_ppi::ingest::input::Input;
use radar_ppi::ingest::nmea::AttitudeSigns;
use std::path::{Path, PathBuf};

pub fn shared(path: &str) -> PathBuf {
    let p = super::repo(path);
    assert!(p.exists(), "the shared capture is needed at {}", p.display());
    p
}

pub fn halo_bytes() -> Vec<u8> {
    std::fs::read(shared("../shared/data/navico/halo_and_0183.pcap")).unwrap()
}

/// `bytes` written to the file `name` of a test's scratch directory.
pub fn temp(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    path
}

/// Sweeps an input file yields, and its summary line.
pub fn sweeps(path: &Path) -> (usize, String) {
    let mut input = Input::open(path, &AttitudeSigns::default()).unwrap();
    let n = input.by_ref().filter(|e| matches!(e, Event::Sweep(_))).count();
    (n, input.stats().summary())
}

/// `input` converted to `to` (its extension names the format) by the library's converter.
pub fn converted(input: &Path, to: &Path) {
    use radar_ppi::ingest::convert::{Converter, Format};
    let mut converter = Converter::create(to, Format::from_path(to).unwrap(), false).unwrap();
    for event in Input::open(input, &AttitudeSigns::default()).unwrap() {
        converter.write(&event).unwrap();
    }
    converter.finish().unwrap();
}
