//! What every input turns into: a time-ordered stream of events — sweeps, attitude,
//! heading, own-ship velocity and position, the radar's settings — whatever it came from (a capture, UDP,
//! a recording, the simulator). The engine (`crate::engine`) consumes this stream.

use crate::motion::Attitude;
use crate::sweep::Sweep;

/// One thing an input says, at its time.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A sweep (spoke) of radar video.
    Sweep(Sweep),
    /// Roll and pitch in this project's signs (roll + = starboard down, pitch + = bow up).
    Attitude(Attitude),
    /// Heading in degrees true.
    Heading {
        /// Time, seconds.
        t_s: f64,
        /// Degrees true.
        degrees: f64,
    },
    /// Heading in degrees from magnetic north (a compass whose variation is not applied: a
    /// Navico spoke's heading flagged magnetic, HDG without variation).
    MagneticHeading {
        /// Time, seconds.
        t_s: f64,
        /// Degrees magnetic.
        degrees: f64,
    },
    /// The magnetic variation at own ship (RMC): true = magnetic + variation.
    Variation {
        /// Time, seconds.
        t_s: f64,
        /// Degrees, east positive.
        degrees: f64,
    },
    /// Own ship's velocity over ground: speed in m/s, course in degrees true.
    Velocity {
        /// Time, seconds.
        t_s: f64,
        /// Speed over ground, m/s.
        speed_mps: f64,
        /// Course over ground, degrees true.
        course_deg: f64,
    },
    /// The radar's settings from this time on, which the Doppler estimator needs.
    Radar(RadarInfo),
    /// Own ship's position fix (GNSS): latitude and longitude, degrees.
    Position {
        /// Time, seconds.
        t_s: f64,
        /// Latitude, degrees north.
        lat_deg: f64,
        /// Longitude, degrees east.
        lon_deg: f64,
    },
}

/// What a recording says about its radar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RadarInfo {
    /// From when they hold, seconds.
    pub t_s: f64,
    /// Carrier frequency f0, Hz.
    pub frequency_hz: f64,
    /// Sweeps per second (1/T).
    pub prf_hz: f64,
    /// Two-way −3 dB beamwidth, degrees.
    pub beamwidth_deg: f64,
}

impl Event {
    /// When it happened, seconds (the clock of its input).
    pub fn time_s(&self) -> f64 {
        match self {
            Event::Sweep(s) => s.time_s,
            Event::Attitude(a) => a.t_s,
            Event::Heading { t_s, .. }
            | Event::MagneticHeading { t_s, .. }
            | Event::Variation { t_s, .. }
            | Event::Velocity { t_s, .. }
            | Event::Position { t_s, .. } => *t_s,
            Event::Radar(r) => r.t_s,
        }
    }
}
