//! The Doppler processor on recorded input: a recording of a simulated scene gives the same
//! rows as the scene itself, and attitude arriving as NMEA (an inclination sensor's log)
//! feeds the compensation as the recorded readings do.

mod common;

use radar_ppi::Scenario;
use radar_ppi::doppler::replay::from_input;
use radar_ppi::doppler::simulate::{config_for, run};
use radar_ppi::doppler::validity::Compensation;
use radar_ppi::ingest::event::Event;
use radar_ppi::ingest::input::{Input, InputKind};
use radar_ppi::ingest::nmea::{AttitudeSigns, sentence};
use radar_ppi::ingest::recording::Writer;
use radar_ppi::sim::Simulator;
use std::path::{Path, PathBuf};

const SCANS: u32 = 3;

/// A file of its own for each call in a test's scratch directory (a test records twice).
fn temp(dir: &Path, name: &str) -> PathBuf {
    static NEXT: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let k = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    dir.join(format!("{k}-{name}"))
}

/// The scene recorded as `record --scenario … --iq` does it (without its attitude readings
/// when `attitude` is false): the recording's path.
fn recorded(dir: &Path, s: &Scenario, attitude: bool) -> PathBuf {
    let sim = Simulator::new(s.clone()).with_iq(true);
    let sweeps = sim.sweeps_per_rotation() * SCANS as u64 + 1;
    let t_end = sweeps as f64 / s.radar.prf_hz + 10.0;
    let path = temp(dir, "scene.rppi");
    let mut w = Writer::new(std::io::BufWriter::new(std::fs::File::create(&path).unwrap())).unwrap();
    for e in sim.events(sweeps, t_end).filter(|e| attitude || !matches!(e, Event::Attitude(_))) {
        w.write(&e).unwrap();
    }
    w.finish().unwrap();
    path
}

fn open(path: &Path) -> Input {
    let input = Input::open(path, &AttitudeSigns::default()).unwrap();
    assert_ne!(input.kind, InputKind::Udp);
    input
}

#[test]
fn a_recorded_scene_gives_the_rows_of_the_scene() {
    let dir = common::scratch("replay");
    let s = Scenario::load(&common::repo("assets/scenarios/rolling.toml")).unwrap();
    let config = config_for(&s, 1, None);
    let live = run(&s, SCANS, config.clone(), None).unwrap();
    let path = recorded(&dir, &s, true);
    let input = open(&path);
    assert_eq!(input.kind, InputKind::Recording);
    let replayed = from_input(input, 1, Some(config.lever_arm), Some(config.threshold), None).unwrap();
    assert!(live.len() >= 6, "{} rows", live.len());
    assert_eq!(replayed.rows, live);
    assert_eq!(replayed.refused, 0);
}

#[test]
fn attitude_from_an_nmea_log_feeds_the_compensation() {
    let dir = common::scratch("replay");
    let s = Scenario::load(&common::repo("assets/scenarios/rolling.toml")).unwrap();
    let config = config_for(&s, 1, None);
    let (full, bare) = (recorded(&dir, &s, true), recorded(&dir, &s, false));
    let replay =
        |input: Input| from_input(input, 1, Some(config.lever_arm), Some(config.threshold), None).unwrap().rows;
    let reference = replay(open(&full));

    // The same recording without its attitude: nothing to compensate with.
    let without = replay(open(&bare));
    assert!(without.iter().all(|r| r.compensation != Compensation::Applied && r.v_comp_mps == r.v_raw_mps));

    // The attitude as a Furuno sensor's sentences, each line stamped with its receive time.
    let attitude: Vec<Event> = open(&full).filter(|e| matches!(e, Event::Attitude(_))).collect();
    let log: String = attitude
        .iter()
        .map(|e| {
            let Event::Attitude(a) = e else { unreachable!() };
            format!("{:.4} {}", a.t_s, sentence(&format!("PFEC,GPatt,,{:.3},{:.3}", a.pitch_deg, a.roll_deg)))
        })
        .collect();
    let path = temp(&dir, "attitude.nmea");
    std::fs::write(&path, log).unwrap();
    let mut nmea = open(&path);
    assert_eq!(nmea.kind, InputKind::NmeaLog);
    assert_eq!(nmea.by_ref().count(), attitude.len());
    assert_eq!(nmea.stats().nmea.read as usize, attitude.len());
    let with_nmea = replay(open(&bare).with_log(open(&path)).unwrap());
    assert_eq!(with_nmea.len(), reference.len());
    let applied = |rows: &[radar_ppi::doppler::processor::TargetRow]| {
        rows.iter().filter(|r| r.compensation == Compensation::Applied).count()
    };
    // The first scan is judged before the rocking period is known; the later ones compensated.
    assert!(applied(&with_nmea) >= 3, "{} of {} rows compensated", applied(&with_nmea), with_nmea.len());
    assert_eq!(applied(&with_nmea), applied(&reference));
    for (a, b) in with_nmea.iter().zip(&reference) {
        // Sentences round attitude to 0.001°: the antenna velocity moves by well under 1 mm/s.
        assert_eq!((a.id, a.compensation), (b.id, b.compensation));
        assert!((a.v_comp_mps - b.v_comp_mps).abs() < 0.002, "{} vs {}", a.v_comp_mps, b.v_comp_mps);
    }
    // A sensor mounted the other way round, undone by its sign factors.
    let flipped = AttitudeSigns { roll: -1.0, pitch: -1.0 };
    let r = radar_ppi::ingest::nmea::parse_line(&sentence("PFEC,GPatt,,-1.500,2.000"), &flipped).unwrap();
    assert_eq!(r, radar_ppi::ingest::nmea::Reading::Attitude { roll_deg: -2.0, pitch_deg: Some(1.5) });
}

#[test]
fn input_without_iq_or_radar_settings_is_refused_with_a_reason() {
    let capture = common::repo("../shared/data/navico/halo_and_0183.pcap");
    let input = Input::open(&capture, &AttitudeSigns::default()).unwrap();
    let err = from_input(input, 1, None, None, None).err().unwrap();
    assert!(err.contains("frequency") || err.contains("I/Q"), "{err}");
}
