//! NMEA 0183 heading from text (a UDP payload or a log line), parsed with the `nmea` crate,
//! which verifies each sentence's checksum. So far the true heading (HDT); the rest of the
//! sentences a ship sends (VTG, RMC, attitude) are for the ingest issue.

/// True headings (degrees) in a block of NMEA text, one per valid `$..HDT` sentence.
/// Returns them and the number of sentences refused (bad checksum or syntax).
pub fn true_headings(text: &str) -> (Vec<f64>, u32) {
    let mut headings = Vec::new();
    let mut refused = 0;
    for line in text.lines().map(str::trim).filter(|l| l.starts_with('$') && l.get(3..6) == Some("HDT")) {
        match nmea::parse_str(line) {
            Ok(nmea::ParseResult::HDT(h)) => headings.extend(h.heading.map(f64::from)),
            _ => refused += 1,
        }
    }
    (headings, refused)
}
