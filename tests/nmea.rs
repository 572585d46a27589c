//! NMEA 0183 sentences: each kind read, checksums enforced, attitude signs per source.

use radar_ppi::ingest::nmea::{AttitudeSigns, Reading, Refused, parse_line, readings};

/// `$body*HH` with its checksum.
fn sentence(body: &str) -> String {
    format!("${body}*{:02X}", body.bytes().fold(0u8, |a, b| a ^ b))
}

fn read(body: &str) -> Reading {
    parse_line(&sentence(body), &AttitudeSigns::default()).unwrap_or_else(|e| panic!("{body}: {e:?}"))
}

#[test]
fn headings_from_hdt_ths_and_hdg() {
    assert_eq!(read("BMHDT,296.0,T"), Reading::Heading { degrees: 296.0, true_north: true });
    assert_eq!(read("HETHS,123.4,A"), Reading::Heading { degrees: 123.4, true_north: true });
    // Magnetic 100° with deviation 2° W and variation 5° E is 103° true.
    assert_eq!(read("HCHDG,100.0,2.0,W,5.0,E"), Reading::Heading { degrees: 103.0, true_north: true });
    // Without a variation it stays magnetic.
    assert_eq!(read("HCHDG,100.0,2.0,E,,"), Reading::Heading { degrees: 102.0, true_north: false });
    assert!(matches!(parse_line(&sentence("HETHS,123.4,V"), &AttitudeSigns::default()), Err(Refused::Malformed(_))));
}

#[test]
fn velocity_and_rate_of_turn() {
    // The nmea crate reads these as f32.
    let vtg = read("GPVTG,054.7,T,034.4,M,005.5,N,010.2,K");
    assert!(
        matches!(vtg, Reading::Velocity { speed_kn, course_deg } if (speed_kn - 5.5).abs() < 1e-4 && (course_deg - 54.7).abs() < 1e-4)
    );
    // RMC carries the position too, when its fix is valid (A); without one (V), the velocity.
    let rmc = read("GPRMC,123519,A,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W");
    assert!(
        matches!(rmc, Reading::Fix { speed_kn, course_deg, lat_deg, .. } if (speed_kn - 22.4).abs() < 1e-4 && (course_deg - 84.4).abs() < 1e-4 && (lat_deg - 48.1173).abs() < 1e-4),
        "{rmc:?}"
    );
    let events: Vec<_> = radar_ppi::ingest::nmea::events(rmc, 5.0).collect();
    assert!(
        matches!(
            events[..],
            [
                radar_ppi::event::Event::Velocity { .. },
                radar_ppi::event::Event::Position { t_s: 5.0, .. },
                // 003.1,W: the magnetic variation, west negative.
                radar_ppi::event::Event::Variation { t_s: 5.0, degrees }
            ] if (degrees + 3.1).abs() < 1e-4
        ),
        "{events:?}"
    );
    let no_fix = read("GPRMC,123519,V,4807.038,N,01131.000,E,022.4,084.4,230394,003.1,W");
    assert!(matches!(no_fix, Reading::Velocity { .. }), "{no_fix:?}");
    assert_eq!(read("HEROT,-12.5,A"), Reading::RateOfTurn { deg_per_min: -12.5 });
}

#[test]
fn position_from_gga_and_gll_and_not_without_a_fix() {
    let gga = read("GPGGA,123519,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
    assert!(
        matches!(gga, Reading::Position { lat_deg, lon_deg } if (lat_deg - 48.1173).abs() < 1e-4 && (lon_deg - 11.516_667).abs() < 1e-4),
        "{gga:?}"
    );
    let gll = read("GPGLL,4916.45,N,12311.12,W,225444,A,A");
    assert!(
        matches!(gll, Reading::Position { lat_deg, lon_deg } if (lat_deg - 49.274_167).abs() < 1e-5 && (lon_deg + 123.185_333).abs() < 1e-5),
        "{gll:?}"
    );
    // As the HALO capture's receiver sends it: no time, the longitude's degrees unpadded.
    let real = read("CHGLL,5310.7400,N,516.0606,E,,A,D");
    assert!(
        matches!(real, Reading::Position { lat_deg, lon_deg } if (lat_deg - 53.179).abs() < 1e-6 && (lon_deg - 5.267_677).abs() < 1e-6),
        "{real:?}"
    );
    // Fix quality 0 (GGA) and status V (GLL): no position.
    for no_fix in ["GPGGA,123519,4807.038,N,01131.000,E,0,00,,,M,,M,,", "GPGLL,4916.45,N,12311.12,W,225444,V,N"] {
        assert!(
            matches!(parse_line(&sentence(no_fix), &AttitudeSigns::default()), Err(Refused::Malformed(_))),
            "{no_fix}"
        );
    }
}

#[test]
fn attitude_from_each_source_in_this_projects_signs() {
    assert_eq!(read("PFEC,GPatt,296.0,+1.5,-3.2"), Reading::Attitude { roll_deg: -3.2, pitch_deg: Some(1.5) });
    assert_eq!(read("PSXN,23,4.1,-0.7,296.0,0.12"), Reading::Attitude { roll_deg: 4.1, pitch_deg: Some(-0.7) });
    assert_eq!(read("IIHRM,-2.5,6.1,4.0,3.8,A"), Reading::Attitude { roll_deg: -2.5, pitch_deg: None });
    // A sensor mounted facing aft, say: both signs turned by configuration.
    let flipped = AttitudeSigns { roll: -1.0, pitch: -1.0 };
    assert_eq!(
        parse_line(&sentence("PSXN,23,4.1,-0.7,296.0,0.12"), &flipped).unwrap(),
        Reading::Attitude { roll_deg: -4.1, pitch_deg: Some(0.7) }
    );
}

#[test]
fn bad_checksums_and_garbage_are_refused_and_counted_never_misread() {
    let good = sentence("BMHDT,296.0,T");
    let mut bad = good.clone();
    bad.replace_range(7..8, "7"); // one digit changed, checksum kept
    assert_eq!(parse_line(&bad, &AttitudeSigns::default()), Err(Refused::Checksum));
    assert_eq!(parse_line("$BMHDT,296.0,T", &AttitudeSigns::default()), Err(Refused::Checksum));
    assert!(matches!(
        parse_line(&sentence("PSXN,23,abc,1,2,3"), &AttitudeSigns::default()),
        Err(Refused::Malformed(_))
    ));
    assert_eq!(parse_line(&sentence("GPGSA,A,3"), &AttitudeSigns::default()), Err(Refused::Unused));
    let text = format!("{good}\n{bad}\n{}\nnot nmea\n$\n${}\n", sentence("HEROT,1.0,A"), "x".repeat(300));
    let (r, stats) = readings(&text, &AttitudeSigns::default());
    assert_eq!(r.len(), 2);
    assert_eq!(stats.read, 2);
    assert_eq!(stats.bad_checksum, 3, "{stats:?}");
    // Random bytes as lines: no panic.
    let mut x = 12345u64;
    for _ in 0..2000 {
        let line: String = (0..40)
            .map(|_| {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                (b' ' + ((x >> 33) % 95) as u8) as char
            })
            .collect();
        let _ = parse_line(&format!("${line}"), &AttitudeSigns::default());
    }
}
