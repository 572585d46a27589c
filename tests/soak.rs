//! A short soak (three radar minutes at 48 rpm, as fast as it runs) through the engine with a
//! live display: the peak memory after the first minute does not grow by the end (within
//! `FLAT_TOLERANCE`, 5 %: allocator noise, not a sweep's worth per rotation — one rotation's
//! sweeps alone are 1.3 MB), every sweep is drawn, and every rotation is whole and 1.25 s.
//! The hour-long soak is `radar-ppi soak` (figures in docs/BENCHMARKS.md).

mod common;

use radar_ppi::Scenario;
use radar_ppi::engine::DisplayBackend;

#[test]
fn three_radar_minutes_keep_memory_flat_and_counters_steady() {
    let mut scenario = Scenario::load(&common::repo("assets/scenarios/harbour.toml")).unwrap();
    scenario.radar.rpm = 48.0;
    let sweep_s = 1.0 / scenario.radar.prf_hz;
    let report = radar_ppi::soak::run(scenario, 180.0, 256, DisplayBackend::Cpu, |_| {}).unwrap();
    eprintln!("{}", report.lines());
    assert!(report.memory_flat(), "{}", report.lines());
    assert!(report.counters_steady(sweep_s), "{}", report.lines());
    assert_eq!(report.counters.received, 180_000, "a sweep a millisecond");
    assert!((report.period_s.0 - 1.25).abs() < 2.0 * sweep_s, "{}", report.lines());
}
