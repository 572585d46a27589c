//! The tracker as a watch officer relies on it: tracks of simulated vessels that match the
//! truth, land left out, two vessels passing close without a swap, a turn followed; alarms
//! that fire in scenes built to trigger them and stay quiet in scenes built not to; the
//! standard's accuracy figures; `radar-ppi track`'s rows and its TTM/TLL sentences read back
//! by an independent parser (the `nmea` crate).

mod common;

use radar_ppi::Scenario;
use radar_ppi::track::msc::{self, SCENARIOS};
use radar_ppi::track::ownship::Fix;
use radar_ppi::track::plots::{Plot, Radial};
use radar_ppi::track::simulate;
use radar_ppi::track::{AlarmKind, GuardZone, TrackReport, TrackState, Tracker, TrackerConfig};
use radar_ppi::track::{KNOT_MPS, nmea as sentences};

const SCAN_S: f64 = 2.5;

/// A plot of an echo at (east, north) metres from own ship (at rest at the origin).
fn plot(t: f64, e: f64, n: f64) -> Plot {
    Plot {
        time_s: t,
        range_m: e.hypot(n),
        bearing_deg: e.atan2(n).to_degrees().rem_euclid(360.0),
        range_extent_m: 30.0,
        azimuth_extent_deg: 2.0,
        peak: 200,
        samples: 30,
        cell_m: 10.0,
        radial: None,
    }
}

fn tracker(config: TrackerConfig) -> Tracker {
    let mut t = Tracker::new(config);
    t.own_mut().velocity(0.0, 0.0, 0.0);
    t.own_mut().heading_deg = Some(0.0);
    t
}

fn auto() -> TrackerConfig {
    TrackerConfig { auto_acquire: true, ..Default::default() }
}

/// Runs scans of targets moving from `start` at `velocity` (m/s east, north); the outcome's
/// reports and alarms of every scan.
fn run(
    t: &mut Tracker,
    scans: usize,
    targets: &[([f64; 2], [f64; 2])],
    seen: impl Fn(usize, usize) -> bool,
) -> (Vec<TrackReport>, Vec<radar_ppi::track::Alarm>) {
    let (mut reports, mut alarms) = (Vec::new(), Vec::new());
    for k in 0..scans {
        let time = k as f64 * SCAN_S;
        let plots: Vec<Plot> = targets
            .iter()
            .enumerate()
            .filter(|(i, _)| seen(*i, k))
            .map(|(_, (p, v))| plot(time, p[0] + v[0] * time, p[1] + v[1] * time))
            .collect();
        let o = t.scan(&plots, time + 0.1);
        reports.extend(o.reports);
        alarms.extend(o.alarms);
    }
    (reports, alarms)
}

/// Six minutes of `assets/scenarios/arpa.toml` through the engine with Doppler: every vessel
/// tracked where it is (the standard's measured range within 50 m or 1 %, bearing within
/// 2° — here 1°, the gyro being 0.5° off), on its course within 5° and speed within 1 kn;
/// the island is no track; the two vessels passing 150 m apart keep their numbers; the
/// vessel that turned 60° is followed; only the collision course raises a CPA alarm (CPA
/// 0.5 NM, TCPA 25 min: the others pass 0.57 NM off or more).
#[test]
fn the_arpa_scene_is_tracked_as_it_is() {
    let scenario = Scenario::load(&common::repo("assets/scenarios/arpa.toml")).unwrap();
    let mut config = simulate::engine_config(&scenario, true);
    let tracker = &mut config.tracking.as_mut().unwrap().tracker;
    tracker.auto_acquire = true;
    // The collision course closes 4 NM at 12 kn: TCPA 20 minutes at the start.
    tracker.tcpa_limit_s = 25.0 * 60.0;
    let (reports, alarms) = simulate::run(&scenario, 6.0, config, &[]).unwrap();
    let sim = radar_ppi::Simulator::new(scenario.clone());
    let end = reports.iter().map(|r| r.time_s).fold(0.0, f64::max);
    let last: Vec<&TrackReport> =
        reports.iter().filter(|r| r.time_s == end && r.state == TrackState::Tracking).collect();
    let own = sim.ownship(end).position;
    let mut ids = Vec::new();
    for i in 0..scenario.targets.len() {
        let truth = sim.truth(i, end);
        let near = last
            .iter()
            .min_by(|a, b| {
                let d = |r: &&&TrackReport| {
                    (r.range_m - truth.range_m).abs() + (r.bearing_deg - truth.bearing_deg).abs() * 50.0
                };
                d(a).total_cmp(&d(b))
            })
            .unwrap_or_else(|| panic!("no track near target {i}"));
        assert!(
            (near.range_m - truth.range_m).abs() <= 50f64.max(0.01 * truth.range_m),
            "target {i}: range {} vs {}",
            near.range_m,
            truth.range_m
        );
        let db = ((near.bearing_deg - truth.bearing_deg + 540.0) % 360.0 - 180.0).abs();
        assert!(db <= 1.0, "target {i}: bearing {} vs {}", near.bearing_deg, truth.bearing_deg);
        let v = sim.target_velocity(i, end);
        let speed_kn = v[0].hypot(v[1]) / KNOT_MPS;
        assert!(
            (near.speed_mps / KNOT_MPS - speed_kn).abs() <= 1.0,
            "target {i}: speed {} kn vs {speed_kn}",
            near.speed_mps / KNOT_MPS
        );
        if speed_kn > 2.0 {
            let course = v[0].atan2(v[1]).to_degrees().rem_euclid(360.0);
            let dc = ((near.course_deg - course + 540.0) % 360.0 - 180.0).abs();
            assert!(dc <= 5.0, "target {i}: course {} vs {course}", near.course_deg);
        }
        ids.push(near.id);
    }
    // The passing pair (targets 3 and 4) kept the numbers they were acquired with.
    for i in [3usize, 4] {
        let truth0 = sim.truth(i, 10.0);
        let first = reports
            .iter()
            .filter(|r| r.time_s > 9.0 && r.time_s < 11.0)
            .min_by(|a, b| (a.range_m - truth0.range_m).abs().total_cmp(&(b.range_m - truth0.range_m).abs()))
            .unwrap();
        assert_eq!(first.id, ids[i], "target {i} changed track number while passing");
    }
    // Nothing is tracked on the island (x −6.8…−4.8 km, y 1…4.2 km from the start).
    for r in &last {
        let (x, y) = (own[0] + r.offset_m[0], own[1] + r.offset_m[1]);
        assert!(!((-7000.0..-4600.0).contains(&x) && (800.0..4400.0).contains(&y)), "a track on the island: {r:?}");
    }
    let cpa: Vec<_> = alarms.iter().filter(|a| a.kind == AlarmKind::Cpa).collect();
    assert!(!cpa.is_empty(), "the collision course raised no CPA alarm");
    assert!(cpa.iter().all(|a| a.track == ids[0]), "CPA alarms for other tracks: {cpa:?}");
    assert!(reports.iter().any(|r| r.doppler), "no radial velocity used");
}

/// The standard's figures at the plot level (200 Monte Carlo runs per scenario and mode,
/// the annex's sensor errors): every 95th-percentile error after 3 minutes inside its limit;
/// true speed inside its limit plus the log's calibration error (2 % or 0.2 kn, which no
/// tracker can see: it moves the whole ground picture). With Doppler, TCPA — and relative
/// speed where the target closes along the line of sight — reach their 3-minute accuracy
/// within one minute.
#[test]
fn the_four_test_scenarios_meet_the_standards_limits() {
    for (i, s) in SCENARIOS.iter().enumerate() {
        let (_, three) = msc::limits(s);
        for doppler in [false, true] {
            let runs: Vec<_> = (0..200).map(|run| msc::plot_run(s, doppler, 5000 + run, 3.5)).collect();
            let curve = msc::p95(&runs);
            let at3 = curve[(180.0 / msc::scan_s()) as usize];
            for e in 0..6 {
                // The 95th percentile of 200 runs is the 92nd to 98th (±1.96·√(0.95·0.05/200)):
                // about 5 % either way in these errors, the resolution the limit is held to.
                let limit = 1.05 * if e == 5 { three[e] + msc::log_error_kn(s.own.1) } else { three[e] };
                assert!(
                    at3[e] <= limit,
                    "scenario {} doppler {doppler}: {} {} > {limit}",
                    i + 1,
                    msc::ERROR_NAMES[e],
                    at3[e]
                );
            }
            // Doppler measures the radial part: relative speed where the target closes along
            // the line of sight (1, 3, 4), TCPA in all four.
            if doppler {
                for e in if i == 1 { vec![3] } else { vec![1, 3] } {
                    let settles = msc::settles(&curve, e, three[e]).unwrap_or(f64::INFINITY);
                    assert!(settles <= 60.0, "scenario {}: {} settles after {settles} s", i + 1, msc::ERROR_NAMES[e]);
                }
            }
        }
    }
}

/// Two vessels passing 150 m apart across the line of sight, one echo while the beam cannot
/// part them — head on (about 10 s) and one overtaking the other (about a minute): no swap
/// and no track lost in 100 runs each, with or without Doppler.
#[test]
fn a_close_crossing_does_not_swap_tracks() {
    for passing in [msc::Passing::Crossing, msc::Passing::Overtaking] {
        for doppler in [false, true] {
            assert_eq!(msc::passing_swaps(100, doppler, passing), (0, 0), "{passing:?} doppler {doppler}");
        }
    }
}

/// A 60° turn is followed: within 5° of the new course in under two minutes (95 %).
#[test]
fn a_turn_is_followed() {
    for doppler in [false, true] {
        let t = msc::turn_follow_s(100, doppler).expect("the turn was never followed");
        assert!(t < 120.0, "doppler {doppler}: {t} s");
    }
}

/// A radial velocity beyond the fold (12 m/s closing, measured +3.94 with v_max 7.97) is
/// unfolded to the track's prediction and used; without a sure prediction it is not used.
#[test]
fn doppler_is_unfolded_to_the_prediction() {
    let mut t = tracker(auto());
    let v_max = 7.97;
    let mut used = Vec::new();
    for k in 0..40 {
        let time = k as f64 * SCAN_S;
        let mut p = plot(time, 0.0, 8000.0 - 12.0 * time);
        let folded = -12.0 + 2.0 * v_max;
        p.radial = Some(Radial { v_mps: folded, sqi: 0.95, sweeps: 20, v_max_mps: v_max });
        let o = t.scan(&[p], time + 0.1);
        used.push(o.reports[0].doppler);
    }
    assert!(!used[0] && !used[1], "the first scans cannot unfold");
    assert!(used[20..].iter().all(|&u| u), "{used:?}");
    let r = &t.reports()[0];
    assert!((r.speed_mps - 12.0).abs() < 0.1 && (r.course_deg - 180.0).abs() < 1.0, "{r:?}");
}

/// CPA alarm: a vessel heading straight for own ship (TCPA 12.5 min at the start) alarms
/// once, as its TCPA falls under the 12-minute limit; with a 5-minute limit it does not in
/// these 2.5 minutes; a vessel passing 2 NM off never does.
#[test]
fn cpa_alarms_only_for_a_close_approach() {
    let closing = ([0.0, 6000.0], [0.0, -8.0]);
    let passing = ([3704.0, 6000.0], [0.0, -8.0]);
    let mut t = tracker(auto());
    let (_, alarms) = run(&mut t, 60, &[closing, passing], |_, _| true);
    let cpa: Vec<_> = alarms.iter().filter(|a| a.kind == AlarmKind::Cpa).collect();
    assert_eq!(cpa.len(), 1, "{alarms:?}");
    assert_eq!(cpa[0].track, 1);
    let mut quiet = tracker(TrackerConfig { tcpa_limit_s: 300.0, ..auto() });
    let (_, alarms) = run(&mut quiet, 60, &[closing, passing], |_, _| true);
    assert!(alarms.iter().all(|a| a.kind != AlarmKind::Cpa), "{alarms:?}");
}

/// Guard zone: a vessel entering zone 1 (bow sector 1–3 km) is acquired there and alarms;
/// one outside it is neither acquired nor alarmed; an exclusion zone keeps automatic
/// acquisition out.
#[test]
fn a_guard_zone_acquires_and_alarms_what_enters_it() {
    let zone = GuardZone::parse("1000,3000,340,20").unwrap();
    let entering = ([0.0, 4000.0], [0.0, -10.0]);
    let outside = ([4000.0, 0.0], [0.0, 0.0]);
    let mut t = tracker(TrackerConfig { zones: vec![zone], ..Default::default() });
    let (reports, alarms) = run(&mut t, 80, &[entering, outside], |_, _| true);
    let guard: Vec<_> = alarms.iter().filter(|a| a.kind == AlarmKind::Guard(1)).collect();
    assert_eq!(guard.len(), 1, "{alarms:?}");
    assert!(reports.iter().all(|r| r.bearing_deg < 45.0 || r.bearing_deg > 315.0), "the outside vessel was acquired");
    let exclude = GuardZone::parse("0,5000,0,0,exclude").unwrap();
    let mut none = tracker(TrackerConfig { zones: vec![exclude], ..auto() });
    let (reports, _) = run(&mut none, 10, &[entering, outside], |_, _| true);
    assert!(reports.is_empty(), "acquired inside an exclusion zone");
}

/// Lost: a vessel that stops echoing is lost once seen in fewer than 5 of 10 scans (one
/// alarm), then dropped after 10 unseen; one missing 4 scans in every 10 stays tracked.
#[test]
fn a_target_is_lost_by_the_five_of_ten_rule() {
    let vessel = ([0.0, 3000.0], [5.0, 0.0]);
    let mut t = tracker(auto());
    let (reports, alarms) = run(&mut t, 40, &[vessel], |_, k| k < 20);
    let lost: Vec<_> = alarms.iter().filter(|a| a.kind == AlarmKind::Lost).collect();
    assert_eq!(lost.len(), 1, "{alarms:?}");
    // Seen in scans 0–19: scan 25 is the first whose last ten hold only 4 sightings.
    assert!((lost[0].time_s - (25.0 * SCAN_S + 0.1)).abs() < 1e-6, "lost at {}", lost[0].time_s);
    assert!(reports.iter().any(|r| r.state == TrackState::Dropped));
    assert!(t.tracks().is_empty());
    let mut flaky = tracker(auto());
    let (_, alarms) = run(&mut flaky, 60, &[vessel], |_, k| k % 10 >= 4);
    assert!(alarms.iter().all(|a| a.kind != AlarmKind::Lost), "{alarms:?}");
    assert_eq!(flaky.tracks()[0].state(), TrackState::Tracking);
}

/// Manual acquisition takes the echo where the operator points (not others); a place with
/// no echo is given up after three scans; cancel one, cancel all; 120 echoes under
/// automatic acquisition give the 100 tracks it holds, the rest counted.
#[test]
fn acquisition_by_hand_cancellation_and_a_hundred_tracks() {
    let vessels = [([0.0, 3000.0], [0.0, 0.0]), ([2000.0, 0.0], [0.0, 0.0])];
    let mut t = tracker(TrackerConfig::default());
    assert!(t.acquire(3010.0, 0.5));
    assert!(t.acquire(1500.0, 200.0));
    run(&mut t, 5, &vessels, |_, _| true);
    assert_eq!(t.tracks().len(), 1);
    assert_eq!(t.tracks()[0].acquisition(), radar_ppi::track::Acquisition::Manual);
    assert_eq!(t.counters().manual_failed, 1);
    assert!(t.cancel(t.tracks()[0].id()));
    assert!(t.tracks().is_empty());
    let many: Vec<_> =
        (0..120).map(|i| ([(i % 12) as f64 * 900.0 - 5000.0, (i / 12) as f64 * 900.0 + 1000.0], [1.0, 0.0])).collect();
    let mut big = tracker(auto());
    run(&mut big, 6, &many, |_, _| true);
    assert_eq!(big.tracks().len(), 100);
    assert_eq!(big.tracks().iter().filter(|t| t.state() == TrackState::Tracking).count(), 100);
    assert!(big.counters().refused_full >= 20);
    big.cancel_all();
    assert!(big.tracks().is_empty());
}

/// TTM and TLL of real reports, read back by the `nmea` crate: the number, range (NM),
/// bearing, speed (kn), course, CPA, TCPA and status as the report says; TLL's position
/// (parsed as the GLL sentence carrying the same fields) where the fix puts the target.
#[test]
fn ttm_and_tll_read_back_with_the_tracks_values() {
    let mut t = tracker(auto());
    t.own_mut().fix = Some(Fix { t_s: 0.0, lat_deg: 59.9, lon_deg: -10.6 });
    let (reports, _) = run(&mut t, 30, &[([1000.0, 3000.0], [-3.0, -4.0])], |_, _| true);
    let r = reports.last().unwrap();
    let ttm = sentences::ttm(r).unwrap();
    let nmea::ParseResult::TTM(d) = nmea::parse_str(ttm.trim()).unwrap() else { panic!("{ttm}") };
    assert_eq!(d.target_number, Some(r.id as u8));
    assert!((d.target_distance.unwrap() as f64 - r.range_m / 1852.0).abs() < 1e-3);
    assert!((d.target_speed.unwrap() as f64 - r.speed_mps / KNOT_MPS).abs() < 0.06);
    assert!((d.distance_of_cpa.unwrap() as f64 - r.cpa_m / 1852.0).abs() < 1e-3);
    assert!((d.time_to_cpa.unwrap() as f64 - r.tcpa_s / 60.0).abs() < 0.006);
    assert_eq!(d.target_status, Some(nmea::sentences::TtmStatus::Tracking));
    let bearing = format!("{:.1}", r.bearing_deg);
    assert!(ttm.contains(&format!(",{bearing},T,")), "{ttm}");
    let tll = sentences::tll(r, t.own()).unwrap();
    let fields: Vec<&str> = tll.trim().split('*').next().unwrap().split(',').collect();
    assert_eq!(fields[0], "$RATLL");
    assert_eq!(fields[8], "T");
    // GLL carries latitude, N/S, longitude, E/W, time, status as TLL's fields 2–5 and 7.
    let body = format!("GPGLL,{},{},{},{},{},A,A", fields[2], fields[3], fields[4], fields[5], fields[7]);
    let gll = format!("${body}*{:02X}", body.bytes().fold(0u8, |a, b| a ^ b));
    let nmea::ParseResult::GLL(g) = nmea::parse_str(&gll).unwrap() else { panic!("{gll}") };
    let (lat, lon) = t.own().lat_lon(r.time_s, r.offset_m).unwrap();
    assert!(
        (g.latitude.unwrap() - lat).abs() < 2e-6 && (g.longitude.unwrap() - lon).abs() < 2e-6,
        "{gll} vs {lat} {lon}"
    );
}

/// `radar-ppi track` as a user runs it: the header with exactly the field names, a
/// row per track per rotation, the alarms on stderr, and TTM/TLL over UDP that parse.
#[test]
fn the_track_command_prints_rows_and_sends_sentences() {
    let socket = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
    socket.set_read_timeout(Some(std::time::Duration::from_secs(60))).unwrap();
    let port = socket.local_addr().unwrap().port();
    let scenario = common::repo("assets/scenarios/arpa.toml");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_radar-ppi"))
        .args([
            "track",
            "--scenario",
            scenario.to_str().unwrap(),
            "--minutes",
            "1",
            "--nmea-out",
            &format!("127.0.0.1:{port}"),
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let mut lines = stdout.lines();
    assert_eq!(
        lines.next(),
        Some(
            "time_s,id,state,range_m,bearing_deg,course_deg,speed_kn,rel_course_deg,rel_speed_kn,cpa_nm,tcpa_min,doppler"
        )
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() > 24 * 5, "{} rows", rows.len());
    assert!(rows.iter().all(|r| r.len() == 12));
    let mut buf = [0u8; 512];
    let (mut ttm, mut tll) = (0, 0);
    while ttm < 5 || tll < 5 {
        let n = socket.recv(&mut buf).expect("sentences over UDP");
        let s = std::str::from_utf8(&buf[..n]).unwrap().trim();
        if s.starts_with("$RATTM") {
            assert!(matches!(nmea::parse_str(s), Ok(nmea::ParseResult::TTM(_))), "{s}");
            ttm += 1;
        } else {
            assert!(s.starts_with("$RATLL"), "{s}");
            tll += 1;
        }
    }
    let (code, _, err) = {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_radar-ppi"))
            .args(["track", "--scenario", scenario.to_str().unwrap(), "--guard", "3000,1000,0,90"])
            .output()
            .unwrap();
        (
            o.status.code(),
            String::from_utf8_lossy(&o.stdout).to_string(),
            String::from_utf8_lossy(&o.stderr).to_string(),
        )
    };
    assert_eq!(code, Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

/// Zones keep their numbers: zone 2 set alone is zone 2, clearing zone 1 leaves it, and a
/// zone changed under a target ends that target's alarm of it.
#[test]
fn guard_zones_keep_their_numbers_and_alarms_end_with_them() {
    let mut t = tracker(TrackerConfig::default());
    let zone = GuardZone::parse("1000,5000,340,20").unwrap();
    assert!(t.set_zone(1, Some(zone)));
    assert!(t.set_zone(0, None));
    assert_eq!(t.zones(), &[None, Some(zone)]);
    assert!(!t.set_zone(2, Some(zone)));
    let (_, alarms) = run(&mut t, 10, &[([0.0, 3000.0], [0.0, 0.0])], |_, _| true);
    assert!(alarms.iter().any(|a| a.kind == AlarmKind::Guard(2)), "{alarms:?}");
    t.set_zone(1, None);
    assert!(t.alarms().list().iter().all(|a| !a.active), "{:?}", t.alarms().list());
}

/// Cancelling a track ends its alarms (an acknowledged one then leaves the list), so a new
/// track given the same number does not inherit them.
#[test]
fn a_cancelled_track_takes_its_alarms_with_it() {
    let mut t = tracker(auto());
    let (_, alarms) = run(&mut t, 20, &[([0.0, 3000.0], [0.0, -8.0])], |_, _| true);
    let cpa = alarms.iter().find(|a| a.kind == AlarmKind::Cpa).expect("a CPA alarm");
    assert!(t.cancel(cpa.track));
    assert!(t.alarms().list().iter().all(|a| !a.active));
    t.alarms_mut().acknowledge_all();
    assert!(t.alarms().list().is_empty());
}

/// A lost target comes back only when seen in 6 of 10 scans: one seen every other scan
/// after it was lost (5 of 10) stays lost, with one alarm, not one every scan.
#[test]
fn a_lost_target_seen_half_the_time_rings_once() {
    let mut t = tracker(auto());
    let seen = |_: usize, k: usize| k < 20 || (k >= 26 && k.is_multiple_of(2));
    let (reports, alarms) = run(&mut t, 60, &[([0.0, 3000.0], [0.0, 0.0])], seen);
    assert_eq!(alarms.iter().filter(|a| a.kind == AlarmKind::Lost).count(), 1, "{alarms:?}");
    assert_eq!(reports.last().map(|r| r.state), Some(TrackState::Lost));
}

/// Plots that are not numbers are counted and left out; a clock that goes back starts the
/// tracks again rather than predicting them backwards.
#[test]
fn bad_plots_and_a_clock_going_back() {
    let mut t = tracker(auto());
    let mut bad = plot(0.0, 0.0, 3000.0);
    bad.range_m = f64::NAN;
    let o = t.scan(&[bad], 0.1);
    assert!(o.reports.is_empty());
    assert_eq!(t.counters().bad_plots, 1);
    run(&mut t, 5, &[([0.0, 3000.0], [0.0, 0.0])], |_, _| true);
    assert_eq!(t.tracks().len(), 1);
    t.scan(&[plot(-100.0, 0.0, 3000.0)], -99.9);
    assert_eq!(t.counters().restarts, 1);
    assert_eq!(t.tracks().len(), 1, "the old track gone, a new one acquired");
    assert_eq!(t.tracks()[0].acquired_s(), -100.0);
}
