//! The heading as the watch officer is told of it: whether north-up is drawn (or fell back to
//! head-up because the heading failed), which north bearings are from, and the alarms each
//! change raised (MSC.192(79): a heading failure is an alarm, acknowledged by the operator).
//! The engine decides the fall-back (`Engine::heading_failed`); this keeps what it said.

use radar_ppi::engine::{HeadingChange, North};

/// Heading alarms kept for the list (the oldest go first).
const KEPT: usize = 32;

/// One change of the heading, as listed.
#[derive(Clone, Copy, Debug)]
pub struct HeadingAlarm {
    pub change: HeadingChange,
    pub acknowledged: bool,
}

/// What the display knows of the heading.
#[derive(Clone, Debug, Default)]
pub struct HeadingState {
    /// North-up was asked and the heading failed: the picture is head-up, bearings relative.
    pub failed: bool,
    /// The north of the heading drawn with (None: no heading).
    pub north: Option<North>,
    pub alarms: Vec<HeadingAlarm>,
}

impl HeadingState {
    /// The engine's word after a batch: its changes, whether it has fallen back, the north.
    pub fn update(&mut self, changes: Vec<HeadingChange>, failed: bool, north: Option<North>) {
        for change in changes {
            if self.alarms.len() == KEPT {
                self.alarms.remove(0);
            }
            // A heading back is news, not a danger: it needs no acknowledgement.
            self.alarms.push(HeadingAlarm { change, acknowledged: !change.lost });
        }
        self.failed = failed;
        self.north = north;
    }

    pub fn unacknowledged(&self) -> usize {
        self.alarms.iter().filter(|a| !a.acknowledged).count()
    }

    pub fn acknowledge_all(&mut self) {
        self.alarms.iter_mut().for_each(|a| a.acknowledged = true);
    }

    /// The unit a bearing on the picture is in: relative to the bow without a heading,
    /// magnetic when the heading is, true otherwise.
    pub fn bearing_unit(&self, has_heading: bool) -> &'static str {
        match (self.failed || !has_heading, self.north) {
            (true, _) => "°R",
            (false, Some(North::Magnetic)) => "°M",
            _ => "°T",
        }
    }

    /// The orientation drawn, as the top bar names it.
    pub fn orientation_text(&self, asked: &str) -> String {
        match (self.failed, self.north) {
            (true, _) => "head-up (HDG FAIL)".into(),
            (false, Some(North::Magnetic)) if asked != "head-up" => format!("{asked} (magnetic)"),
            _ => asked.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use radar_ppi::Orientation;

    #[test]
    fn a_lost_heading_is_an_alarm_to_acknowledge_and_bearings_turn_relative() {
        let mut h = HeadingState::default();
        h.update(Vec::new(), false, Some(North::Magnetic));
        assert_eq!((h.bearing_unit(true), h.orientation_text("north-up").as_str()), ("°M", "north-up (magnetic)"));
        let lost = HeadingChange { t_s: 3.0, lost: true, drawn: Orientation::HeadUp };
        h.update(vec![lost], true, None);
        assert_eq!((h.unacknowledged(), h.bearing_unit(true)), (1, "°R"));
        assert_eq!(h.orientation_text("north-up"), "head-up (HDG FAIL)");
        let back = HeadingChange { t_s: 9.0, lost: false, drawn: Orientation::NorthUp };
        h.update(vec![back], false, Some(North::True));
        assert_eq!((h.unacknowledged(), h.bearing_unit(true)), (1, "°T"));
        h.acknowledge_all();
        assert_eq!(h.unacknowledged(), 0);
    }
}
