//! `radar-ppi bench-ingest`: how many times faster than real time a HALO capture decodes
//! (pcap records, IPv4 reassembly, UDP, Navico spoke frames to sweeps, NMEA text), in
//! memory (a gzip capture is unpacked first, untimed), single-threaded.

use super::navico::{decode_frame, is_spoke_frame};
use super::pcap;
use std::path::Path;
use std::time::Instant;

pub struct IngestReport {
    pub file: String,
    pub capture_s: f64,
    pub spokes: usize,
    pub decode_s: f64,
    pub runs: usize,
}

impl IngestReport {
    pub fn times_real_time(&self) -> f64 {
        self.capture_s / self.decode_s
    }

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
pub fn run(path: &Path, runs: usize) -> Result<IngestReport, String> {
    let bytes = pcap::load(path)?;
    let mut times = Vec::new();
    let (mut spokes, mut span) = (0, 0.0);
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        let (datagrams, _) = pcap::parse(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut n = 0;
        let mut nmea = 0;
        for d in &datagrams {
            if is_spoke_frame(&d.payload) {
                n += decode_frame(&d.payload, d.time_s).0.len();
            } else if d.payload.first() == Some(&b'$') {
                nmea += d.payload.len();
            }
        }
        times.push(t.elapsed().as_secs_f64());
        std::hint::black_box(nmea);
        spokes = n;
        span = datagrams.last().map_or(0.0, |l| l.time_s) - datagrams.first().map_or(0.0, |f| f.time_s);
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
