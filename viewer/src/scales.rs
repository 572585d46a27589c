//! Range scales as a marine radar offers them, in nautical miles or the metric set, each with
//! its ring spacing, and the formatting of ranges, bearings and speeds for the operator (knots
//! only here, in the display).

/// Metres in a nautical mile.
pub const NM: f64 = 1852.0;
/// Metres per second in a knot.
pub const KNOT: f64 = 1852.0 / 3600.0;

/// The unit set of the range scales.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Units {
    Nautical,
    Metric,
}

/// One range scale: the range on the inscribed circle, and the spacing of its rings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scale {
    pub range_m: f64,
    pub ring_m: f64,
}

/// (range, ring spacing) in nautical miles: the mandatory scales of MSC.192(79), with two to
/// six rings on 0.25, 0.5 and 0.75 NM and six on each of the others.
const NAUTICAL: [(f64, f64); 8] =
    [(0.25, 0.05), (0.5, 0.1), (0.75, 0.25), (1.5, 0.25), (3.0, 0.5), (6.0, 1.0), (12.0, 2.0), (24.0, 4.0)];
/// (range, ring spacing) in kilometres.
const METRIC: [(f64, f64); 8] =
    [(0.25, 0.05), (0.5, 0.1), (1.0, 0.2), (2.0, 0.5), (4.0, 1.0), (8.0, 2.0), (16.0, 4.0), (32.0, 8.0)];

/// Scales in a unit set.
pub const SCALES: usize = 8;

pub fn scale(units: Units, index: usize) -> Scale {
    let (table, unit) = match units {
        Units::Nautical => (&NAUTICAL, NM),
        Units::Metric => (&METRIC, 1000.0),
    };
    let (range, ring) = table[index.min(SCALES - 1)];
    Scale { range_m: range * unit, ring_m: ring * unit }
}

/// The scale to start with for a radar reaching `radar_range_m`: the nearest to it (by
/// ratio), so the picture is neither mostly empty beyond the radar's range nor cut far short
/// of it (a 13.75 NM radar opens on 12 NM, not on 24 NM with 43 % of the radius empty).
pub fn initial_index(units: Units, radar_range_m: f64) -> usize {
    let off = |k: usize| (scale(units, k).range_m / radar_range_m).ln().abs();
    (0..SCALES).min_by(|&a, &b| off(a).total_cmp(&off(b))).unwrap_or(SCALES - 1)
}

/// A range typed in the scale's unit ("1.2" NM, "0.8" km), in metres.
pub fn parse_range(units: Units, text: &str) -> Option<f64> {
    let v: f64 = text.trim().trim_end_matches(|c: char| c.is_alphabetic() || c == ' ').trim().parse().ok()?;
    let unit = match units {
        Units::Nautical => NM,
        Units::Metric => 1000.0,
    };
    (v.is_finite() && v >= 0.0).then_some(v * unit)
}

/// A range for a label: "0.75 NM", "1.5 km", "250 m".
pub fn range_text(units: Units, metres: f64) -> String {
    match units {
        Units::Nautical => {
            let nm = metres / NM;
            if nm < 1.0 { format!("{nm:.2} NM") } else { format!("{nm:.1} NM") }
        }
        Units::Metric => {
            if metres < 1000.0 {
                format!("{metres:.0} m")
            } else {
                format!("{:.1} km", metres / 1000.0)
            }
        }
    }
}

/// A ring label, as short as it can be: "0.5", "1.5", "200".
pub fn ring_text(units: Units, metres: f64) -> String {
    let v = match units {
        Units::Nautical => metres / NM,
        Units::Metric if metres < 1000.0 => return format!("{metres:.0}"),
        Units::Metric => metres / 1000.0,
    };
    let s = format!("{v:.2}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// A velocity in knots, signed (receding positive), for the target table.
pub fn knots(mps: f64) -> String {
    format!("{:+.1}", mps / KNOT)
}

/// A target's name for the operator: T5 for one the processor found and tracks, M1 for one
/// the operator marked (acquired by clicking).
pub fn target_name(id: u32) -> String {
    match id.checked_sub(radar_ppi::doppler::processor::OPERATOR_IDS) {
        Some(k) => format!("M{}", k + 1),
        None => format!("T{id}"),
    }
}

/// Angles in [0, 360).
pub fn wrap360(deg: f64) -> f64 {
    deg.rem_euclid(360.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_scales_are_the_ones_operators_know() {
        let nm: Vec<f64> = (0..SCALES).map(|k| scale(Units::Nautical, k).range_m / NM).collect();
        assert_eq!(nm, [0.25, 0.5, 0.75, 1.5, 3.0, 6.0, 12.0, 24.0]);
        // MSC.192(79) (as MSC.64(67) 3.4.1): 2 to 6 rings up to 0.75 NM, six on the others.
        for (k, range_nm) in nm.iter().enumerate() {
            let s = scale(Units::Nautical, k);
            let rings = (s.range_m / s.ring_m).round() as u32;
            if k < 3 {
                assert!((2..=6).contains(&rings), "{range_nm} NM: {rings} rings");
            } else {
                assert_eq!(rings, 6, "{range_nm} NM");
            }
        }
        for units in [Units::Nautical, Units::Metric] {
            for k in 0..SCALES {
                let s = scale(units, k);
                let rings = s.range_m / s.ring_m;
                assert!((rings - rings.round()).abs() < 1e-9 && (3.0..=6.0).contains(&rings), "{units:?} {k}: {rings}");
            }
        }
        assert_eq!(initial_index(Units::Nautical, 3000.0), 3, "1.5 NM for a 3 km radar");
        assert_eq!(initial_index(Units::Nautical, 13.75 * NM), 6, "12 NM for a 13.75 NM radar");
        assert_eq!(parse_range(Units::Nautical, "1.5 NM"), Some(1.5 * NM));
        assert_eq!(parse_range(Units::Metric, "0.8"), Some(800.0));
        assert_eq!(ring_text(Units::Nautical, 0.25 * NM), "0.25");
        assert_eq!(ring_text(Units::Metric, 2000.0), "2");
        assert_eq!(range_text(Units::Metric, 250.0), "250 m");
        assert_eq!(knots(-KNOT * 3.0), "-3.0");
    }
}
