//! Target tracking for collision avoidance (ARPA): what MSC.192(79) 5.25 asks of a radar.
//!
//! * `plots` — each rotation's detections from the despeckled video (land and extended
//!   echoes left out), with the Doppler processor's radial velocity where there is I/Q;
//! * `filter` — the constant-velocity Kalman filter of one track;
//! * `measurement` — a plot over ground, with its errors along and across the line of sight;
//! * `association` — which plot each track takes, and an echo two tracks share;
//! * `aiding` — a radial velocity unfolded to the track's prediction and taken in;
//! * `tracker` — the scan: updates, manoeuvre detection, acquisition (manual, automatic,
//!   guard zones), the track states and the alarms;
//! * `ownship` — own ship's dead reckoning from the log, so tracks are over ground;
//! * `report` — range, bearing, true and relative course and speed, CPA and TCPA;
//! * `zones`, `alarms` — the two guard zones, and the alarm list with acknowledgement;
//! * `output`, `nmea` — the rows of `radar-ppi track`, and `$RATTM`/`$RATLL` sentences.
//!
//! The engine runs it as a stage beside the Doppler processor (`engine::tracking`); an
//! embedder reads `Engine::tracker()`. docs/TRACKING.md explains the filter and its figures.

pub(crate) mod aiding;
pub mod alarms;
pub(crate) mod association;
#[cfg(feature = "sim")]
pub mod bench;
#[cfg(feature = "sim")]
mod chart;
pub mod filter;
pub(crate) mod measurement;
#[cfg(feature = "sim")]
pub mod msc;
pub mod nmea;
pub mod output;
pub mod ownship;
pub mod plots;
pub mod report;
#[cfg(feature = "sim")]
pub mod simulate;
pub mod tracker;
pub mod zones;

pub use alarms::{Alarm, AlarmKind, Alarms};
pub use plots::{Plot, PlotConfig, PlotExtractor, Radial};
pub use report::TrackReport;
pub use tracker::{Acquisition, Track, TrackState, Tracker, TrackerConfig};
pub use zones::{GuardZone, ZoneKind, ZoneReference};

/// Metres a second in a knot.
pub const KNOT_MPS: f64 = 1852.0 / 3600.0;
