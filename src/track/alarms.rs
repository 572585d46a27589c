//! The tracker's alarms: a CPA/TCPA below its limits, a target entering a guard zone, a
//! target lost. Each is an event with its time and track, raised once when its condition
//! begins; the operator acknowledges each on its own (or all). An alarm stays in the list
//! until it is acknowledged and its condition has ended. The list is bounded (`MAX_ALARMS`):
//! when it is full the oldest acknowledged alarm goes first, else the oldest whose condition
//! has ended, and only then the oldest of all.

/// What an alarm is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AlarmKind {
    /// Closest point of approach inside the CPA limit within the TCPA limit.
    Cpa,
    /// A target entered guard zone 1 or 2.
    Guard(u8),
    /// A tracked target was not seen in 5 of the last 10 scans.
    Lost,
}

impl AlarmKind {
    /// The word the outputs use.
    pub fn name(self) -> &'static str {
        match self {
            AlarmKind::Cpa => "cpa",
            AlarmKind::Guard(_) => "guard",
            AlarmKind::Lost => "lost",
        }
    }
}

/// One alarm.
#[derive(Clone, Debug, PartialEq)]
pub struct Alarm {
    /// Its number, for acknowledging it.
    pub serial: u64,
    /// When it was raised, seconds.
    pub time_s: f64,
    /// What it is about.
    pub kind: AlarmKind,
    /// The track it is about.
    pub track: u32,
    /// In words: the CPA and TCPA, the zone, the scans missed.
    pub detail: String,
    /// The operator has acknowledged it.
    pub acknowledged: bool,
    /// Its condition still holds.
    pub active: bool,
}

/// Alarms kept at most.
pub const MAX_ALARMS: usize = 256;

/// The alarm list (module docs).
#[derive(Clone, Debug, Default)]
pub struct Alarms {
    list: Vec<Alarm>,
    next: u64,
}

impl Alarms {
    /// Raises an alarm; the one raised.
    pub fn raise(&mut self, time_s: f64, kind: AlarmKind, track: u32, detail: String) -> Alarm {
        self.next += 1;
        let alarm = Alarm { serial: self.next, time_s, kind, track, detail, acknowledged: false, active: true };
        if self.list.len() >= MAX_ALARMS {
            let oldest = (self.list.iter().position(|a| a.acknowledged))
                .or(self.list.iter().position(|a| !a.active))
                .unwrap_or(0);
            self.list.remove(oldest);
        }
        self.list.push(alarm.clone());
        alarm
    }

    /// The condition of `kind` for `track` ended.
    pub fn end(&mut self, kind: AlarmKind, track: u32) {
        for a in self.list.iter_mut().filter(|a| a.kind == kind && a.track == track) {
            a.active = false;
        }
        self.list.retain(|a| a.active || !a.acknowledged);
    }

    /// Every condition of `track` ended (the track cancelled or dropped).
    pub fn end_track(&mut self, track: u32) {
        for a in self.list.iter_mut().filter(|a| a.track == track) {
            a.active = false;
        }
        self.list.retain(|a| a.active || !a.acknowledged);
    }

    /// Acknowledges alarm `serial`; false when there is none.
    pub fn acknowledge(&mut self, serial: u64) -> bool {
        let found = self.list.iter_mut().find(|a| a.serial == serial).map(|a| a.acknowledged = true).is_some();
        self.list.retain(|a| a.active || !a.acknowledged);
        found
    }

    /// Acknowledges every alarm.
    pub fn acknowledge_all(&mut self) {
        self.list.iter_mut().for_each(|a| a.acknowledged = true);
        self.list.retain(|a| a.active);
    }

    /// The alarms kept, oldest first.
    pub fn list(&self) -> &[Alarm] {
        &self.list
    }

    /// Alarms not yet acknowledged.
    pub fn unacknowledged(&self) -> usize {
        self.list.iter().filter(|a| !a.acknowledged).count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_alarm_stays_until_acknowledged_and_ended() {
        let mut a = Alarms::default();
        let cpa = a.raise(1.0, AlarmKind::Cpa, 3, "CPA 0.2 NM in 4.0 min".into());
        let lost = a.raise(2.0, AlarmKind::Lost, 4, "not seen".into());
        a.end(AlarmKind::Cpa, 3);
        assert_eq!(a.list().len(), 2, "ended but not acknowledged: kept");
        assert!(a.acknowledge(cpa.serial));
        assert_eq!(a.list().len(), 1);
        assert!(a.acknowledge(lost.serial));
        assert_eq!(a.list().len(), 1, "acknowledged but still active: kept");
        assert_eq!(a.unacknowledged(), 0);
        assert!(!a.acknowledge(99));
    }
}
