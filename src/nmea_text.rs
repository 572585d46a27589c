//! The few pieces of NMEA 0183 text every sentence we write is made of: the frame with its
//! checksum, a time of day, an angle in degrees and minutes. Shared by the sentences of the
//! inputs' writers (`ingest::nmea`) and of the tracks (`track::nmea`).

/// `$…*hh\r\n` around a sentence body (the text between `$` and `*`).
pub(crate) fn sentence(body: &str) -> String {
    let sum = body.bytes().fold(0u8, |a, b| a ^ b);
    format!("${body}*{sum:02X}\r\n")
}

/// hhmmss.ss of a time in seconds (its time of day, UTC for Unix seconds).
pub(crate) fn time_of_day(t_s: f64) -> String {
    let day = t_s.rem_euclid(86_400.0);
    let (h, m) = ((day / 3600.0) as u32, ((day % 3600.0) / 60.0) as u32);
    format!("{h:02}{m:02}{:05.2}", (day % 60.0).min(59.99))
}

/// An angle's magnitude as NMEA's d…dmm.mmmm (`digits` of whole degrees: 2 for latitude, 3
/// for longitude), and its hemisphere: `positive` or `negative`.
pub(crate) fn degrees_minutes(deg: f64, digits: usize, positive: char, negative: char) -> (String, char) {
    let a = deg.abs();
    let whole = a.floor();
    let minutes = ((a - whole) * 60.0).min(59.9999);
    (format!("{:0digits$}{minutes:07.4}", whole as u32), if deg < 0.0 { negative } else { positive })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checksums_times_and_angles() {
        // The classic example: $GPGLL,4916.45,N,12311.12,W,225444,A*31
        assert_eq!(sentence("GPGLL,4916.45,N,12311.12,W,225444,A"), "$GPGLL,4916.45,N,12311.12,W,225444,A*31\r\n");
        assert_eq!(degrees_minutes(-123.5, 3, 'E', 'W'), ("12330.0000".to_string(), 'W'));
        assert_eq!(time_of_day(3723.5), "010203.50");
    }
}
