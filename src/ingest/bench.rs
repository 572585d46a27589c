//! `radar-ppi bench-ingest`: how many times faster than real time a capture decodes to
//! events (pcap records, IPv4 reassembly, UDP, then Navico spoke frames or ASTERIX CAT240 to
//! sweeps, NMEA to readings — the `Decoder` live UDP uses too), in memory (a gzip capture is
//! unpacked first, untimed), single-threaded.

use super::capture::CaptureReader;
use super::decoder::Decoder;
use super::nmea::AttitudeSigns;
use crate::event::Event;
use crate::sweep::SourceId;
use std::io::Read;
use std::path::Path;
use std::time::Instant;

/// How fast a capture decodes.
pub struct IngestReport {
    /// The capture.
    pub file: String,
    /// Seconds from its first datagram to its last.
    pub capture_s: f64,
    /// Spokes it holds.
    pub spokes: usize,
    /// Median decoding time, seconds.
    pub decode_s: f64,
    /// Runs the median is of.
    pub runs: usize,
}

impl IngestReport {
    /// Capture seconds decoded per second.
    pub fn times_real_time(&self) -> f64 {
        self.capture_s / self.decode_s
    }

    /// The figures as a Markdown table.
    pub fn to_table(&self) -> String {
        format!(
            "radar-ppi bench-ingest: {}\n| capture s | spokes | decode s (median of {}) | spokes/s | × real time |\n|---|---|---|---|---|\n| {:.2} | {} | {:.4} | {:.0} | {:.0} |",
            self.file,
            self.runs,
            self.capture_s,
            self.spokes,
            self.decode_s,
            self.spokes as f64 / self.decode_s,
            self.times_real_time()
        )
    }

    /// The figures as JSON.
    pub fn to_json(&self) -> String {
        format!(
            "{{\"file\":{:?},\"capture_s\":{:.3},\"spokes\":{},\"decode_s\":{:.5},\"times_real_time\":{:.1}}}",
            self.file,
            self.capture_s,
            self.spokes,
            self.decode_s,
            self.times_real_time()
        )
    }
}

/// Decodes the capture at `path` (already read into memory) `runs` times; the median time.
/// `step(done, total)` is called after each run (for a progress bar).
pub fn run(path: &Path, runs: usize, step: &mut dyn FnMut(u64, u64)) -> Result<IngestReport, String> {
    let bytes = load(path)?;
    let mut times = Vec::new();
    let (mut spokes, mut span) = (0, 0.0);
    for _ in 0..runs.max(1) {
        let copy = std::io::Cursor::new(bytes.clone());
        let t = Instant::now();
        let mut reader = CaptureReader::new(copy).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut decoder = Decoder::new(AttitudeSigns::default());
        let mut events = Vec::new();
        let (mut first, mut last) = (None, 0.0);
        spokes = 0;
        for d in reader.by_ref() {
            first.get_or_insert(d.time_s);
            last = d.time_s;
            decoder.datagram(d.time_s, SourceId::at(d.destination()), &d.payload, &mut events);
            spokes += events.iter().filter(|e| matches!(e, Event::Sweep(_))).count();
            events.clear();
        }
        times.push(t.elapsed().as_secs_f64());
        step(times.len() as u64, runs.max(1) as u64);
        span = last - first.unwrap_or(last);
    }
    times.sort_by(f64::total_cmp);
    Ok(IngestReport {
        file: path.display().to_string(),
        capture_s: span,
        spokes,
        decode_s: times[times.len() / 2],
        runs: times.len(),
    })
}

/// A capture's bytes, gunzipped if it is compressed.
fn load(path: &Path) -> Result<Vec<u8>, String> {
    let raw = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if !raw.starts_with(&[0x1f, 0x8b]) {
        return Ok(raw);
    }
    let mut out = Vec::new();
    flate2::read::MultiGzDecoder::new(&raw[..])
        .read_to_end(&mut out)
        .map_err(|e| format!("{}: gzip: {e}", path.display()))?;
    Ok(out)
}
