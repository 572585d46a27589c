//! Rows as CSV or JSON, with the field names of `processor::FIELDS` (then `reason`).

use super::processor::{FIELDS, TargetRow};

fn values(r: &TargetRow) -> [String; 13] {
    [
        r.scan.to_string(),
        r.id.to_string(),
        format!("{:.4}", r.time_s),
        format!("{:.1}", r.range_m),
        format!("{:.2}", r.bearing_deg),
        format!("{:.2}", r.azimuth_deg),
        format!("{:.3}", r.v_raw_mps),
        format!("{:.3}", r.v_antenna_mps),
        format!("{:.3}", r.v_comp_mps),
        format!("{:.3}", r.v_ground_mps),
        format!("{:.3}", r.sqi),
        r.valid.to_string(),
        r.compensation.name().to_string(),
    ]
}

/// The rows as CSV: a header of `FIELDS` (and `reason`), one line a row.
pub fn csv(rows: &[TargetRow]) -> String {
    let mut s = FIELDS.join(",") + ",reason\n";
    for r in rows {
        s += &values(r).join(",");
        s += &format!(",\"{}\"\n", r.reason.as_deref().unwrap_or("").replace('"', "'"));
    }
    s
}

/// The rows as a JSON array of objects named as `FIELDS` (and `reason`).
pub fn json(rows: &[TargetRow]) -> String {
    let items: Vec<String> = rows
        .iter()
        .map(|r| {
            let v = values(r);
            let fields: Vec<String> = FIELDS
                .iter()
                .zip(&v)
                .map(|(k, v)| match *k {
                    "compensation" => format!("\"{k}\":\"{v}\""),
                    _ => format!("\"{k}\":{v}"),
                })
                .collect();
            format!("{{{},\"reason\":{:?}}}", fields.join(","), r.reason.as_deref().unwrap_or(""))
        })
        .collect();
    format!("[{}]\n", items.join(",\n"))
}
