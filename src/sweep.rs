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
    /// The range the operator selected on the radar, metres, where the radar says it and its
    /// samples reach past it (a Garmin xHD's 1852 m with samples to 2093 m, a Quantum's 2 NM
    /// with samples to 8.3 km): the display's range follows this one. None: `range_m` is it.
    pub selected_range_m: Option<f32>,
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
/// sent to, and which of a dual-range radar's two ranges it is. A Navico 4G or HALO sends
/// range A and range B to two groups; a Garmin xHD or a Furuno sends both to one group and
/// marks each spoke's range in its header; two radars send to two more. No address for an
/// input that holds one stream only (the simulator, a recording written from one source, a
/// CAT240 file).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SourceId(pub Option<std::net::SocketAddrV4>, pub Range);

/// Which of a dual-range radar's ranges a sweep is, where both come on one address.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Range {
    /// Range A, and every single-range radar's one range.
    #[default]
    A,
    /// Range B of a radar that sends both ranges to the same address.
    B,
}

impl SourceId {
    /// The stream sent to `address` (its range A).
    pub fn at(address: std::net::SocketAddrV4) -> Self {
        SourceId(Some(address), Range::A)
    }

    /// The same address's range B.
    pub fn range_b(self) -> Self {
        SourceId(self.0, Range::B)
    }
}

impl std::fmt::Display for SourceId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match (self.0, self.1) {
            (Some(a), Range::A) => write!(f, "{a}"),
            (Some(a), Range::B) => write!(f, "{a}/B"),
            (None, _) => f.write_str("the input's one stream"),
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
