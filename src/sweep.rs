//! The sweep (spoke) model: one antenna azimuth, N amplitude samples and optional coherent I/Q.
//!
//! Everything upstream (simulator, and later the ingest decoders) produces `Sweep`s; everything
//! downstream (the planner and both backends) consumes them.

/// One radar sweep as it arrives from the radar.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// Time of the sweep in seconds (any epoch; must not go backwards within a stream).
    pub time_s: f64,
    /// Antenna azimuth in degrees, clockwise from the bow.
    pub azimuth_deg: f32,
    /// Own-ship heading in degrees true at this sweep, when a compass is connected.
    pub heading_deg: Option<f32>,
    /// Range of the end of the last sample in metres: sample n of N covers [n·L/N, (n+1)·L/N).
    pub range_m: f32,
    /// Amplitude samples, 0–255 (4-bit radars are scaled ×17 before they get here).
    pub amplitude: Vec<u8>,
    /// Optional coherent samples (I, Q), one per amplitude sample.
    pub iq: Option<Vec<[f32; 2]>>,
    /// Samples the radar itself marked as moving (HALO VelocityTrack), in sample order; a
    /// layer of its own, drawn over the video by `overlay::draw_doppler_marks`.
    pub doppler: Vec<DopplerMark>,
    /// The stream it came in on; an engine draws one source per display.
    pub source: SourceId,
}

/// Which stream a sweep belongs to: the address (multicast group or host, and port) it was
/// sent to. A dual-range radar (Navico 4G, HALO) sends range A and range B to two groups,
/// two radars send to two more. `None` for an input that holds one stream only (the
/// simulator, a recording written from one source, a CAT240 file).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SourceId(pub Option<std::net::SocketAddrV4>);

impl std::fmt::Display for SourceId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0 {
            Some(a) => write!(f, "{a}"),
            None => f.write_str("the input's one stream"),
        }
    }
}

/// Which way the radar found a sample moving.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Coming closer.
    Approaching,
    /// Going away.
    Receding,
}

/// One sample the radar marked as moving.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DopplerMark {
    /// The sample's index in the sweep.
    pub sample: u16,
    /// Which way it moves.
    pub motion: Motion,
}
