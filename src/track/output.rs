//! The rows of `radar-ppi track`: one per track per rotation, fields named as `FIELDS` (an
//! interface: keep them), as CSV lines or JSON objects (one per line, so a reader can follow
//! a live run); and the alarm rows, fields `ALARM_FIELDS`. Speeds are in knots, CPA in
//! nautical miles and TCPA in minutes here, as a watch officer reads them; the library's
//! reports stay in metres and seconds.

use super::KNOT_MPS;
use super::alarms::Alarm;
use super::report::TrackReport;

/// Field names of a track row, in order.
pub const FIELDS: [&str; 12] = [
    "time_s",
    "id",
    "state",
    "range_m",
    "bearing_deg",
    "course_deg",
    "speed_kn",
    "rel_course_deg",
    "rel_speed_kn",
    "cpa_nm",
    "tcpa_min",
    "doppler",
];

/// Field names of an alarm row, in order.
pub const ALARM_FIELDS: [&str; 4] = ["time_s", "alarm", "id", "detail"];

fn values(r: &TrackReport) -> [String; 12] {
    [
        format!("{:.2}", r.time_s),
        r.id.to_string(),
        r.state.name().to_string(),
        format!("{:.1}", r.range_m),
        format!("{:.2}", r.bearing_deg),
        format!("{:.2}", r.course_deg),
        format!("{:.2}", r.speed_mps / KNOT_MPS),
        format!("{:.2}", r.rel_course_deg),
        format!("{:.2}", r.rel_speed_mps / KNOT_MPS),
        format!("{:.3}", r.cpa_m / 1852.0),
        format!("{:.2}", r.tcpa_s / 60.0),
        r.doppler.to_string(),
    ]
}

/// The CSV header line of track rows.
pub fn csv_header() -> String {
    FIELDS.join(",") + "\n"
}

/// A track row as a CSV line.
pub fn csv_row(r: &TrackReport) -> String {
    values(r).join(",") + "\n"
}

/// A track row as a JSON object on one line.
pub fn json_row(r: &TrackReport) -> String {
    let fields: Vec<String> = FIELDS
        .iter()
        .zip(values(r))
        .map(|(k, v)| if *k == "state" { format!("\"{k}\":\"{v}\"") } else { format!("\"{k}\":{v}") })
        .collect();
    format!("{{{}}}\n", fields.join(","))
}

/// The CSV header line of alarm rows.
pub fn alarm_csv_header() -> String {
    ALARM_FIELDS.join(",") + "\n"
}

/// An alarm row as a CSV line (the detail quoted).
pub fn alarm_csv_row(a: &Alarm) -> String {
    format!("{:.2},{},{},\"{}\"\n", a.time_s, a.kind.name(), a.track, a.detail.replace('"', "'"))
}

/// An alarm row as a JSON object on one line.
pub fn alarm_json_row(a: &Alarm) -> String {
    format!(
        "{{\"time_s\":{:.2},\"alarm\":\"{}\",\"id\":{},\"detail\":{:?}}}\n",
        a.time_s,
        a.kind.name(),
        a.track,
        a.detail
    )
}
