//! Scenario text: parsed and checked, and — when it passes — a few sweeps simulated, so a
//! value the checks let through cannot panic or wrap the simulator.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(mut scenario) = radar_ppi::Scenario::parse(text) {
        // Small enough for many runs a second; the limits are what is under test.
        scenario.radar.samples = scenario.radar.samples.min(256);
        let mut sim = radar_ppi::Simulator::new(scenario);
        let _ = sim.sweeps_per_rotation();
        let _ = sim.take(3);
    }
});
