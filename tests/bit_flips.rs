//! Random bit flips in a real capture and its recording, in a test process of their own so
//! the memory bound is this reading's alone (the attack suite's other tests hold whole
//! captures in memory at once).

mod common;

use common::damaged::{converted, halo_bytes, sweeps, temp};

/// A corpus made here: 40 single bit flips at random places in the HALO capture and in its
/// recording (headers and payloads alike). Each keeps at least 95 % of the spokes (a flip
/// costs at most the record it hits: one frame of 32 spokes is 0.5 %), and reading them all
/// keeps this process under 200 MiB: memory is a record, not a file.
#[test]
fn random_bit_flips_cost_at_most_the_record_they_hit() {
    let dir = common::scratch("bit-flips");
    let capture = halo_bytes();
    let pcap = temp(&dir, "flip-source.pcap", &capture);
    let rppi = pcap.with_file_name("flip-source.rppi");
    converted(&pcap, &rppi);
    let mut rng = radar_ppi::sim::rng::Rng::new(10);
    for (name, good) in [("pcap", capture), ("rppi", std::fs::read(&rppi).unwrap())] {
        let (all, _) = sweeps(&temp(&dir, &format!("flip-good.{name}"), &good));
        for k in 0..40 {
            let mut bad = good.clone();
            let at = 24 + (rng.uniform() * (bad.len() - 24) as f64) as usize;
            bad[at] ^= 1 << (rng.next_u64() % 8);
            // One file, rewritten for each flip: 80 kept would be 440 MB of disk.
            let (kept, summary) = sweeps(&temp(&dir, &format!("flip.{name}"), &bad));
            assert!(kept * 100 >= all * 95, "{name}, flip {k} at byte {at}: {kept} of {all}; {summary}");
        }
    }
    let peak = radar_ppi::bench::peak_rss_mib();
    assert!(peak < 200.0, "peak memory {peak} MiB");
}
