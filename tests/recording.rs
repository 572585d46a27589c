//! The recording format: what goes in comes out, read in any chunking; damage is counted and
//! passed over, never a panic, and the records before it are kept.

use radar_ppi::Sweep;
use radar_ppi::ingest::event::{Event, RadarInfo};
use radar_ppi::ingest::recording::{Reader, Writer};
use radar_ppi::motion::Attitude;
use radar_ppi::sim::rng::Rng;
use radar_ppi::sweep::{DopplerMark, Motion, SourceId};
use std::io::Read;

fn events() -> Vec<Event> {
    let mut rng = Rng::new(3);
    let mut out = vec![Event::Radar(RadarInfo { t_s: 0.0, frequency_hz: 9.41e9, prf_hz: 1500.0, beamwidth_deg: 1.8 })];
    for k in 0..40 {
        let t = k as f64 * 0.01;
        let n = 64 + k;
        out.push(Event::Sweep(Sweep {
            time_s: t,
            azimuth_deg: k as f32 * 0.7,
            heading_deg: (k % 3 != 0).then_some(12.5),
            range_m: 1500.0,
            selected_range_m: (k % 4 == 1).then_some(1250.0),
            amplitude: (0..n).map(|_| (rng.next_u64() & 0xFF) as u8).collect(),
            iq: (k % 2 == 0).then(|| (0..n).map(|_| [rng.uniform() as f32, -rng.uniform() as f32]).collect()),
            doppler: if k % 5 == 0 {
                vec![
                    DopplerMark { sample: 3, motion: Motion::Receding },
                    DopplerMark { sample: 9, motion: Motion::Approaching },
                ]
            } else {
                Vec::new()
            },
            // Streams one after the other — none, an address, its range B, range B of none —:
            // the recording keeps which is which.
            source: match k / 10 {
                0 => SourceId::default(),
                1 => SourceId::at("236.6.7.13:6657".parse().unwrap()),
                2 => SourceId::at("236.6.7.13:6657".parse().unwrap()).range_b(),
                _ => SourceId::default().range_b(),
            },
        }));
        if k % 4 == 0 {
            out.push(Event::Attitude(Attitude { t_s: t, roll_deg: 3.5, pitch_deg: -1.25 }));
            out.push(Event::Heading { t_s: t, degrees: 271.0 });
            out.push(Event::Velocity { t_s: t, speed_mps: 5.0, course_deg: 80.0 });
            out.push(Event::Position { t_s: t, lat_deg: 59.91 + t, lon_deg: -10.75 });
        }
    }
    out
}

fn write(events: &[Event]) -> Vec<u8> {
    let mut w = Writer::new(Vec::new()).unwrap();
    for e in events {
        w.write(e).unwrap();
    }
    w.finish().unwrap()
}

/// A reader that hands out `n` bytes at a time, as a pipe or socket might.
struct Trickle<'a>(&'a [u8], usize);

impl Read for Trickle<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.1.min(buf.len()).min(self.0.len());
        buf[..n].copy_from_slice(&self.0[..n]);
        self.0 = &self.0[n..];
        Ok(n)
    }
}

#[test]
fn everything_written_is_read_back_in_any_chunking() {
    let events = events();
    let bytes = write(&events);
    for chunk in [1, 7, 4096] {
        let mut r = Reader::new(Trickle(&bytes, chunk)).unwrap();
        let back: Vec<Event> = r.by_ref().map(Result::unwrap).collect();
        assert_eq!(back, events, "read {chunk} bytes at a time");
        // Every event, and a source record at each of the three changes of stream.
        assert_eq!((r.stats.records, r.stats.malformed, r.stats.truncated), (events.len() as u64 + 3, 0, 0));
    }
}

#[test]
fn a_cut_recording_keeps_every_whole_record_before_the_cut() {
    let events = events();
    let bytes = write(&events);
    for cut in (12..bytes.len()).step_by(97) {
        let mut r = Reader::new(&bytes[..cut]).unwrap();
        let back: Vec<Event> = r.by_ref().map(Result::unwrap).collect();
        assert_eq!(back[..], events[..back.len()]);
        assert!(r.stats.truncated <= 1);
    }
}

/// CRC-32 (IEEE, reflected, polynomial 0xEDB88320), written out here as docs/RECORDING.md
/// states it, so the test checks the format and not the crate the writer uses.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 == 1 { (crc >> 1) ^ 0xEDB8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

/// A version 2 record as docs/RECORDING.md lays it out.
fn record_v2(kind: u8, payload: &[u8]) -> Vec<u8> {
    let mut head = vec![kind];
    head.extend((payload.len() as u32).to_le_bytes());
    head.extend(payload);
    let mut out = vec![0xA5, b'R', b'P', b'R'];
    out.extend(&head);
    out.extend(crc32(&head).to_le_bytes());
    out
}

/// Byte offsets of a version 2 recording's records (after its 12-byte header).
fn record_offsets(bytes: &[u8]) -> Vec<usize> {
    let mut at = 12;
    let mut out = Vec::new();
    while at + 9 <= bytes.len() {
        out.push(at);
        at += 13 + u32::from_le_bytes(bytes[at + 5..at + 9].try_into().unwrap()) as usize;
    }
    out
}

#[test]
fn unknown_kinds_are_skipped_and_newer_versions_refused() {
    let events = events();
    let mut bytes = write(&events[..3]);
    bytes.extend(record_v2(99, &[1, 2, 3, 4])); // a record of a kind from a later minor version
    bytes.extend(&write(&events[3..5])[12..]);
    let mut r = Reader::new(&bytes[..]).unwrap();
    let back: Vec<Event> = r.by_ref().map(Result::unwrap).collect();
    assert_eq!(back[..], events[..5]);
    assert_eq!(r.stats.unknown, 1);

    let mut newer = write(&events[..1]);
    newer[8] = 4;
    let err = Reader::new(&newer[..]).err().unwrap();
    assert!(err.contains("version 4"), "{err}");
    assert!(Reader::new(&b"RIFF0000WAVEfmt "[..]).is_err());
}

#[test]
fn bad_values_are_counted_and_random_bytes_never_panic() {
    // NaN attitude, a mark beyond the sweep, a sweep shorter than its count: each skipped.
    let nan = write(&[Event::Attitude(Attitude { t_s: 1.0, roll_deg: f64::NAN, pitch_deg: 0.0 })]);
    let mut r = Reader::new(&nan[..]).unwrap();
    assert_eq!(r.by_ref().count(), 0);
    assert_eq!(r.stats.malformed, 1);
    let mut rng = Rng::new(11);
    let good = write(&events());
    for k in 0..2000 {
        let mut b = good.clone();
        for _ in 0..1 + k % 5 {
            let i = 12 + (rng.uniform() * (b.len() - 12) as f64) as usize;
            b[i] ^= 1 << (rng.next_u64() % 8);
        }
        if let Ok(r) = Reader::new(&b[..]) {
            for e in r {
                assert!(e.is_ok());
            }
        }
        let len = (rng.uniform() * 300.0) as usize;
        let mut junk: Vec<u8> = good[..12].to_vec();
        junk.extend((0..len).map(|_| (rng.next_u64() & 0xFF) as u8));
        for e in Reader::new(&junk[..]).unwrap() {
            assert!(e.is_ok());
        }
    }
}

/// Version 1 files (no sync word, no CRC) are still read: a heading and an attitude record
/// laid out by hand as version 1 wrote them.
#[test]
fn version_1_recordings_are_still_read() {
    let mut v1 = b"RPPIREC\n".to_vec();
    v1.extend([1, 0, 0, 0]);
    let mut record = |kind: u8, values: &[f64]| {
        v1.push(kind);
        v1.extend(((values.len() * 8) as u32).to_le_bytes());
        values.iter().for_each(|v| v1.extend(v.to_le_bytes()));
    };
    record(3, &[1.5, 271.0]);
    record(2, &[2.0, 3.5, -1.25]);
    let back: Vec<Event> = Reader::new(&v1[..]).unwrap().map(Result::unwrap).collect();
    assert_eq!(
        back,
        [
            Event::Heading { t_s: 1.5, degrees: 271.0 },
            Event::Attitude(Attitude { t_s: 2.0, roll_deg: 3.5, pitch_deg: -1.25 })
        ]
    );
}

/// One flipped bit in a record's payload, or a wrong length in its header, costs that record
/// and no more: the CRC finds the damage and reading resumes at the next sync word. (In
/// version 1 a wrong length lost the rest of the file.)
#[test]
fn a_damaged_record_costs_that_record_only() {
    let events = events();
    let good = write(&events);
    let offsets = record_offsets(&good);
    // A sweep record (kind 1) in the middle.
    let at = *offsets[offsets.len() / 2..].iter().find(|&&o| good[o + 4] == 1).unwrap();
    type Damage = Box<dyn Fn(&mut Vec<u8>)>;
    let damages: [(&str, Damage); 4] = [
        ("a damaged sync word", Box::new(move |b: &mut Vec<u8>| b[at + 1] ^= 0x01)),
        ("a flipped payload bit", Box::new(move |b: &mut Vec<u8>| b[at + 20] ^= 0x10)),
        ("a length one too long", Box::new(move |b: &mut Vec<u8>| b[at + 5] = b[at + 5].wrapping_add(1))),
        ("a length of 4 GB", Box::new(move |b: &mut Vec<u8>| b[at + 8] = 0xFF)),
    ];
    for (what, damage) in damages {
        let mut bad = good.clone();
        damage(&mut bad);
        let mut r = Reader::new(&bad[..]).unwrap();
        let back: Vec<Event> = r.by_ref().map(Result::unwrap).collect();
        assert_eq!(back.len(), events.len() - 1, "{what}: {}", r.stats.summary());
        assert_eq!(r.stats.damaged, 1, "{what}: {}", r.stats.summary());
        assert!(back.iter().all(|e| events.contains(e)), "{what}: only good events");
    }
}
