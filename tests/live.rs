//! Live input over UDP, on loopback only: a rotation of a real HALO capture sent to its
//! multicast group, with NMEA broadcast beside it, arrives and decodes as the capture does.

mod common;

use radar_ppi::cli::parse_endpoints;
use radar_ppi::ingest::decoder::Decoder;
use radar_ppi::ingest::event::Event;
use radar_ppi::ingest::input::Input;
use radar_ppi::ingest::nmea::{AttitudeSigns, sentence};
use radar_ppi::ingest::udp::{Listener, multicast_sender};
use radar_ppi::ingest::{capture, navico};
use radar_ppi::sweep::SourceId;
use std::net::Ipv4Addr;
use std::sync::Mutex;
use std::time::Duration;

/// One loopback test at a time: each sends a burst a receiver must take whole, and two at
/// once on a loaded two-core machine lost the tail of one.
static LOOPBACK: Mutex<()> = Mutex::new(());

fn loopback() -> std::sync::MutexGuard<'static, ()> {
    LOOPBACK.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// The first `n` spoke frames of the HALO capture.
fn halo_frames(n: usize) -> Vec<Vec<u8>> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/navico/halo_and_0183.pcap");
    assert!(path.exists(), "the Navico capture is needed at {}", path.display());
    let (datagrams, _) = capture::parse(&std::fs::read(&path).unwrap()).unwrap();
    datagrams.into_iter().filter(|d| navico::is_spoke_frame(&d.payload)).map(|d| d.payload).take(n).collect()
}

/// Sends frames to a group on loopback, a millisecond apart (so the queue never overflows).
fn send_paced(frames: &[Vec<u8>], group: &str) {
    let sender = multicast_sender(Ipv4Addr::LOCALHOST).unwrap();
    let to: std::net::SocketAddrV4 = group.parse().unwrap();
    for f in frames {
        sender.send_to(f, to).unwrap();
        std::thread::sleep(Duration::from_millis(1));
    }
}

#[test]
fn spokes_and_nmea_sent_to_groups_on_loopback_arrive_whole() {
    let _one_at_a_time = loopback();
    let frames = halo_frames(64);
    // Ports of our own, so a radar on the test machine's network cannot interfere.
    let port = 47_000 + (std::process::id() % 1000) as u16;
    let endpoints = parse_endpoints(&format!("239.254.51.7:{port},239.254.51.8:{}", port + 1)).unwrap().0;
    let listener = Listener::open(&endpoints, Ipv4Addr::LOCALHOST).unwrap();
    let sender = multicast_sender(Ipv4Addr::LOCALHOST).unwrap();
    let hdt = sentence("HEHDT,123.40,T");
    for (k, f) in frames.iter().enumerate() {
        sender.send_to(f, endpoints[0]).unwrap();
        if k % 8 == 0 {
            sender.send_to(hdt.as_bytes(), endpoints[1]).unwrap();
            // Paced like a radar, so the loopback queue never overflows.
            std::thread::sleep(Duration::from_millis(2));
        }
    }
    sender.send_to(b"not a kind anyone sends", endpoints[1]).unwrap();
    // Sent to the port but not to the group: a listener bound to the group does not hear it.
    sender.send_to(&frames[0], ("127.0.0.1", port)).unwrap();
    let mut decoder = Decoder::new(AttitudeSigns::default());
    let mut events = Vec::new();
    let mut received = 0;
    while let Ok(Some(d)) = listener.next(Duration::from_millis(500)) {
        decoder.datagram(d.time_s, SourceId::at(d.endpoint), &d.payload, &mut events);
        received += 1;
    }
    assert_eq!(received, frames.len() + frames.len().div_ceil(8) + 1, "every datagram arrived");
    let expected = spokes_in(&frames);
    assert_eq!(decoder.stats.navico_spokes as usize, expected);
    assert_eq!(decoder.stats.unknown_datagrams, 1);
    let headings = events
        .iter()
        .filter(|e| matches!(e, Event::Heading { degrees, .. } if (*degrees - 123.4).abs() < 1e-4))
        .count();
    assert_eq!(headings, frames.len().div_ceil(8));
    // Spokes carry their own heading (296°), and the group they came on as their source.
    let sweeps: Vec<_> = events.iter().filter_map(|e| if let Event::Sweep(s) = e { Some(s) } else { None }).collect();
    assert!(sweeps.iter().all(|s| (s.heading_deg.unwrap() - 296.0).abs() < 0.1));
    assert!(sweeps.iter().all(|s| s.source == SourceId::at(endpoints[0])));
    assert!(sweeps.windows(2).all(|w| w[1].time_s >= w[0].time_s), "receive times in order");
}

#[test]
fn record_udp_keeps_what_arrives_in_a_recording() {
    let _one_at_a_time = loopback();
    let frames = halo_frames(32);
    let port = 48_000 + (std::process::id() % 1000) as u16;
    let group = format!("239.254.51.9:{port}");
    let dir = common::scratch("live");
    let out = dir.join("live.rppi");
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_radar-ppi"))
        .args(["record", "--udp", &group, "--interface", "127.0.0.1", "--seconds", "3", "--out"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Time to start and join the group, then a radar's worth of frames.
    std::thread::sleep(Duration::from_millis(1000));
    send_paced(&frames, &group);
    let err = finished(child);
    let input = Input::open(&out, &AttitudeSigns::default()).unwrap();
    let recorded = input.filter(|e| matches!(e, Event::Sweep(_))).count();
    let expected = spokes_in(&frames);
    assert_eq!(recorded, expected, "{err}");
    assert!(err.contains(&format!("navico: {expected} spokes")), "{err}");
}

#[cfg(unix)]
#[test]
fn render_udp_draws_as_spokes_arrive_and_writes_the_picture_at_ctrl_c() {
    let _one_at_a_time = loopback();
    let frames = halo_frames(80);
    let port = 46_000 + (std::process::id() % 1000) as u16;
    let group = format!("239.254.51.11:{port}");
    let dir = common::scratch("live");
    let out = dir.join("live.png");
    // A minute to listen: it is Ctrl-C that ends it.
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_radar-ppi"))
        .args(["render", "--udp", &group, "--interface", "127.0.0.1", "--seconds", "60", "--backend", "cpu"])
        .args(["--size", "256", "--orientation", "head-up", "--out"])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1000));
    send_paced(&frames, &group);
    std::thread::sleep(Duration::from_millis(500));
    let started = std::time::Instant::now();
    // SAFETY: a signal to our own child.
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let err = finished(child);
    assert!(started.elapsed() < Duration::from_secs(5), "Ctrl-C ends the listening at once");
    let expected = spokes_in(&frames);
    assert!(err.contains(&format!("{expected} sweeps: {expected} drawn")), "every spoke sent is drawn: {err}");
    let image = image::open(&out).unwrap().to_rgba8();
    assert!(image.pixels().filter(|p| p.0[3] == 255).count() > 256 * 256 / 2, "the picture is written");
}

/// Spokes in these spoke frames, as the decoder reads them.
fn spokes_in(frames: &[Vec<u8>]) -> usize {
    frames.iter().map(|f| navico::decode_frame(f, 0.0, None).0.len()).sum()
}

/// Waits for a command that was to succeed; its stderr.
fn finished(mut child: std::process::Child) -> String {
    let status = child.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(&mut child.stderr.take().unwrap(), &mut err).unwrap();
    assert!(status.success(), "{err}");
    err
}

/// The first `n` datagrams of a shared capture sent to `port`, in order (read only as far as
/// they go).
fn vendor_datagrams(path: &str, port: u16, n: usize) -> Vec<Vec<u8>> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../shared/data/{path}"));
    assert!(path.exists(), "the capture is needed at {}", path.display());
    let gz = flate2::read::GzDecoder::new(std::fs::File::open(&path).unwrap());
    let reader = capture::CaptureReader::new(gz).unwrap();
    reader.filter(|d| d.dst_port == port).map(|d| d.payload).take(n).collect()
}

/// Garmin, Raymarine and Furuno live: each radar's datagrams sent to 127.0.0.1 on its own
/// port (a broadcast or multicast radar's capture replayed to loopback, never to its own
/// group) arrive and decode spoke for spoke as the capture does. The ports are the radars'
/// own: the decoder tells a brand by its port and framing.
#[test]
fn garmin_raymarine_and_furuno_spokes_sent_on_loopback_decode_as_their_captures() {
    let _one_at_a_time = loopback();
    for (path, port) in [
        ("garmin/xhd-txon-txoff.pcap.gz", 50102),
        ("raymarine/quantum2-solent-doppler.pcap.gz", 2574),
        ("furuno/drs4w-wifi-short.pcap.gz", 10024),
    ] {
        let datagrams = vendor_datagrams(path, port, 400);
        let endpoint = std::net::SocketAddrV4::new(Ipv4Addr::LOCALHOST, port);
        let listener = Listener::open(&[endpoint], Ipv4Addr::LOCALHOST).unwrap();
        let sender = std::net::UdpSocket::bind((Ipv4Addr::LOCALHOST, 0)).unwrap();
        for (k, d) in datagrams.iter().enumerate() {
            sender.send_to(d, endpoint).unwrap();
            if k % 16 == 0 {
                std::thread::sleep(Duration::from_millis(2));
            }
        }
        let (mut live, mut captured) = (Decoder::new(AttitudeSigns::default()), Decoder::new(AttitudeSigns::default()));
        let (mut got, mut expected) = (Vec::new(), Vec::new());
        while let Ok(Some(d)) = listener.next(Duration::from_millis(500)) {
            live.datagram(0.0, SourceId::at(d.endpoint), &d.payload, &mut got);
        }
        for d in &datagrams {
            captured.datagram(0.0, SourceId::at(endpoint), d, &mut expected);
        }
        let amplitudes = |e: &[Event]| -> Vec<Vec<u8>> {
            e.iter().filter_map(|e| if let Event::Sweep(s) = e { Some(s.amplitude.clone()) } else { None }).collect()
        };
        let (got, expected) = (amplitudes(&got), amplitudes(&expected));
        assert!(expected.len() > 100, "{path}: {} spokes in the first 400 datagrams", expected.len());
        assert_eq!(got, expected, "{path}: every spoke arrives and decodes as from the capture");
        assert_eq!(live.stats.bad(), 0, "{path}: {}", live.stats.summary());
    }
}
