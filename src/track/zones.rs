//! Guard zones: ring sectors around own ship (inner and outer range, a clockwise sector of
//! bearing measured from the bow or from north). An acquisition zone raises an alarm when a
//! target enters it and acquires what appears inside it; an exclusion zone keeps automatic
//! acquisition out of an area (a harbour, a known buoy field).

/// Where a zone's bearings are measured from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZoneReference {
    /// Relative to the bow: the zone turns with own ship.
    Bow,
    /// True bearings: the zone stays put on the chart's compass.
    North,
}

/// What a zone does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ZoneKind {
    /// Alarm on entry, automatic acquisition inside.
    Acquisition,
    /// No automatic acquisition inside.
    Exclusion,
}

/// One guard zone (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuardZone {
    /// Inner range, metres.
    pub inner_m: f64,
    /// Outer range, metres.
    pub outer_m: f64,
    /// Where the sector starts, degrees, clockwise to `to_deg`.
    pub from_deg: f64,
    /// Where it ends; equal to `from_deg`, the whole circle.
    pub to_deg: f64,
    /// Bow-relative or true bearings.
    pub reference: ZoneReference,
    /// Acquisition or exclusion.
    pub kind: ZoneKind,
}

/// Zones a tracker keeps at most, as the standard's two guard zones.
pub const MAX_ZONES: usize = 2;

impl GuardZone {
    /// `INNER_M,OUTER_M,FROM_DEG,TO_DEG[,bow|true][,exclude]`: bow-relative acquisition
    /// unless told otherwise.
    pub fn parse(text: &str) -> Result<GuardZone, String> {
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        if fields.len() < 4 {
            return Err(format!("{text:?}: want INNER_M,OUTER_M,FROM_DEG,TO_DEG[,bow|true][,exclude]"));
        }
        let num = |i: usize| fields[i].parse::<f64>().map_err(|_| format!("{:?} is not a number", fields[i]));
        let mut zone = GuardZone {
            inner_m: num(0)?,
            outer_m: num(1)?,
            from_deg: num(2)?,
            to_deg: num(3)?,
            reference: ZoneReference::Bow,
            kind: ZoneKind::Acquisition,
        };
        for word in &fields[4..] {
            match *word {
                "bow" | "relative" => zone.reference = ZoneReference::Bow,
                "true" | "north" => zone.reference = ZoneReference::North,
                "exclude" | "exclusion" => zone.kind = ZoneKind::Exclusion,
                other => return Err(format!("{other:?}: want bow, true or exclude")),
            }
        }
        zone.validate()?;
        Ok(zone)
    }

    /// Ranges finite, 0 ≤ inner < outer ≤ 1,000 km; bearings finite.
    pub fn validate(&self) -> Result<(), String> {
        let ok = self.inner_m.is_finite()
            && self.outer_m.is_finite()
            && self.inner_m >= 0.0
            && self.inner_m < self.outer_m
            && self.outer_m <= crate::config::MAX_RANGE_M as f64;
        if !ok {
            return Err(format!("ranges {} to {} m: want 0 ≤ inner < outer ≤ 1,000 km", self.inner_m, self.outer_m));
        }
        if !(self.from_deg.is_finite() && self.to_deg.is_finite()) {
            return Err("bearings must be numbers".into());
        }
        Ok(())
    }

    /// Whether a target at this range and true bearing is inside, own ship heading
    /// `heading_deg`.
    pub fn contains(&self, range_m: f64, true_bearing_deg: f64, heading_deg: f64) -> bool {
        if range_m < self.inner_m || range_m > self.outer_m {
            return false;
        }
        let bearing = match self.reference {
            ZoneReference::Bow => true_bearing_deg - heading_deg,
            ZoneReference::North => true_bearing_deg,
        };
        let width = (self.to_deg - self.from_deg).rem_euclid(360.0);
        width == 0.0 || (bearing - self.from_deg).rem_euclid(360.0) <= width
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sectors_wrap_through_north_and_turn_with_the_bow() {
        let z = GuardZone::parse("1000,3000,330,30").unwrap();
        assert!(z.contains(2000.0, 10.0, 0.0));
        assert!(z.contains(2000.0, 340.0, 0.0));
        assert!(!z.contains(2000.0, 90.0, 0.0));
        assert!(!z.contains(500.0, 0.0, 0.0));
        // Bow-relative: with the ship heading 090 the sector is now around east.
        assert!(z.contains(2000.0, 100.0, 90.0));
        let t = GuardZone::parse("1000,3000,330,30,true,exclude").unwrap();
        assert!(!t.contains(2000.0, 100.0, 90.0));
        assert_eq!(t.kind, ZoneKind::Exclusion);
        assert!(GuardZone::parse("3000,1000,0,90").is_err());
        assert!(GuardZone::parse("0,1000,0,0").unwrap().contains(10.0, 200.0, 0.0));
    }
}
