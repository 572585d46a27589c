//! What every input turns into: a time-ordered stream of events — sweeps, attitude,
//! heading, own-ship velocity — whatever it came from (a capture, UDP, a recording, the
//! simulator). The pipeline's consumers (`render`, `doppler`, `record`) read this stream.

use crate::motion::Attitude;
use crate::sweep::Sweep;

/// One thing an input says, at its time.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    Sweep(Sweep),
    /// Roll and pitch in this project's signs (roll + = starboard down, pitch + = bow up).
    Attitude(Attitude),
    /// Heading in degrees true.
    Heading {
        t_s: f64,
        degrees: f64,
    },
    /// Own ship's velocity over ground: speed in m/s, course in degrees true.
    Velocity {
        t_s: f64,
        speed_mps: f64,
        course_deg: f64,
    },
    /// The radar's settings from this time on, which the Doppler estimator needs.
    Radar(RadarInfo),
}

/// What a recording says about its radar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadarInfo {
    pub t_s: f64,
    /// Carrier frequency f0, Hz.
    pub frequency_hz: f64,
    /// Sweeps per second (1/T).
    pub prf_hz: f64,
    /// Two-way −3 dB beamwidth, degrees.
    pub beamwidth_deg: f64,
}

impl Event {
    pub fn time_s(&self) -> f64 {
        match self {
            Event::Sweep(s) => s.time_s,
            Event::Attitude(a) => a.t_s,
            Event::Heading { t_s, .. } | Event::Velocity { t_s, .. } => *t_s,
            Event::Radar(r) => r.t_s,
        }
    }
}

/// How long a compass reading stands for the sweeps after it, seconds: a heading older than
/// this is not used to draw north-up (the sweep is then refused as heading-less).
pub const HEADING_STALE_S: f64 = 5.0;

/// The sweeps of a stream, each with a heading: its own if the radar sent one (Navico spokes
/// carry it), else the last compass heading (HDT, THS, HDG) before it, if fresh enough.
pub fn sweeps_with_heading(events: &[Event]) -> Vec<Sweep> {
    let mut compass: Option<(f64, f64)> = None;
    let mut out = Vec::new();
    for e in events {
        match e {
            Event::Heading { t_s, degrees } => compass = Some((*t_s, *degrees)),
            Event::Sweep(s) => {
                let mut s = s.clone();
                if s.heading_deg.is_none() {
                    s.heading_deg = compass
                        .filter(|(t, _)| s.time_s - t <= HEADING_STALE_S && s.time_s >= *t)
                        .map(|(_, h)| h as f32);
                }
                out.push(s);
            }
            _ => {}
        }
    }
    out
}

/// Two streams as one, in time order: each keeps its own order (a time that goes back
/// within a stream stays where it was, for the consumer to count), and at equal times the
/// first stream's event comes first.
pub fn merge<A, B>(a: A, b: B) -> Merge<A::IntoIter, B::IntoIter>
where
    A: IntoIterator<Item = Event>,
    B: IntoIterator<Item = Event>,
{
    Merge { a: a.into_iter().peekable(), b: b.into_iter().peekable() }
}

/// The iterator of `merge`.
pub struct Merge<A: Iterator<Item = Event>, B: Iterator<Item = Event>> {
    a: std::iter::Peekable<A>,
    b: std::iter::Peekable<B>,
}

impl<A: Iterator<Item = Event>, B: Iterator<Item = Event>> Iterator for Merge<A, B> {
    type Item = Event;

    fn next(&mut self) -> Option<Event> {
        match (self.a.peek(), self.b.peek()) {
            (Some(x), Some(y)) if y.time_s() < x.time_s() => self.b.next(),
            (Some(_), _) => self.a.next(),
            (None, _) => self.b.next(),
        }
    }
}
