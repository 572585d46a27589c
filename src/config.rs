//! Display settings shared by the planner and both backends.

use std::fmt;
use std::str::FromStr;

/// Which way is up on the raster.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    /// Up is true north: a sweep is drawn at antenna azimuth + heading.
    NorthUp,
    /// Up is the bow: a sweep is drawn at the antenna azimuth alone.
    HeadUp,
}

/// Where own ship is drawn and what trails are relative to (MSC.192(79): relative and true
/// motion, true and relative trails). Both true modes need a north-stabilised picture: in
/// head-up they are drawn as `Relative`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// Own ship fixed at the centre, trails relative: an echo fixed to the ground leaves a
    /// trail while own ship moves.
    Relative,
    /// Own ship fixed at the centre, trails true (ground-stabilised): only echoes that move
    /// over the ground leave trails.
    TrueTrails,
    /// True motion: the picture is fixed to the ground and own ship moves across it (reset
    /// when it nears the edge); trails are true.
    True,
}

impl Motion {
    /// The code the shaders use (see `MOTION_*` in shaders/common.wgsl).
    pub(crate) fn code(self) -> u32 {
        match self {
            Motion::Relative => 0,
            Motion::TrueTrails => 1,
            Motion::True => 2,
        }
    }
}

/// How interpolated sweeps between two real sweeps get their data (seed, Tables 1 and 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// b + i·(a−b)/N: the invention's linear interpolation (default).
    Linear,
    /// b: the conventional method, every interpolated sweep repeats the previous real sweep.
    Hold,
    /// (a+b)/2 for every interpolated sweep.
    Average,
}

impl Interpolation {
    /// The code the shaders use (see `INTERP_*` in shaders/common.wgsl).
    pub fn code(self) -> u32 {
        match self {
            Interpolation::Linear => 0,
            Interpolation::Hold => 1,
            Interpolation::Average => 2,
        }
    }
}

/// Solitary-data removal settings (seed, FIG. 5–8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DespeckleConfig {
    /// Off: samples pass through unchanged.
    pub enabled: bool,
    /// A sample at or above this is a candidate for removal.
    pub threshold: u8,
    /// Neighbours checked towards the antenna.
    pub n1: u32,
    /// Neighbours checked away from the antenna.
    pub n2: u32,
    /// Also require the same range cell of the previous and next sweep to be below threshold.
    /// Costs one sweep of latency: a sweep is drawn when its successor arrives.
    pub along_azimuth: bool,
}

impl Default for DespeckleConfig {
    fn default() -> Self {
        DespeckleConfig { enabled: true, threshold: 32, n1: 1, n2: 1, along_azimuth: false }
    }
}

impl DespeckleConfig {
    /// Largest n1/n2 accepted: the shader reads the whole window per sample (unrolled, the
    /// window being a pipeline constant).
    pub const MAX_WINDOW: u32 = 16;

    /// The mode code the shaders use (see `DESPECKLE_*` in shaders/common.wgsl).
    pub fn mode(&self) -> u32 {
        match (self.enabled, self.along_azimuth) {
            (false, _) => 0,
            (true, false) => 1,
            (true, true) => 2,
        }
    }
}

/// Operator palettes. Colour is applied after interpolation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PaletteKind {
    /// R=G=B=amplitude, alpha 255 where written: for tests and measurement.
    Gray,
    /// Bright echoes on a dark blue screen.
    Day,
    /// Amber and green echoes on a dark slate screen, for twilight.
    Dusk,
    /// Dim red-amber echoes on black, to keep night vision.
    Night,
}

/// Most samples a sweep may hold (a display's ring grows to this; a sweep with more is skipped).
pub const MAX_SAMPLES: u32 = 65_536;
/// Longest range a sweep or a display may have, metres: 1,000 km, beyond any surface radar's
/// horizon (a sweep claiming more is damage, skipped).
pub const MAX_RANGE_M: f32 = 1.0e6;

/// Everything that fixes the display: the raster, the radar's sample count and the processing.
#[derive(Clone, Debug, PartialEq)]
pub struct PpiConfig {
    /// Raster width and height in pixels.
    pub size: u32,
    /// Range on the inscribed circle, metres.
    pub display_range_m: f32,
    /// Samples per sweep the ring holds: a sweep with fewer is drawn at its own scale (its
    /// sample n at n·L/N of its own N), one with more is skipped (the engine's display
    /// rebuilds wider first, up to `MAX_SAMPLES`).
    pub samples: u32,
    /// North-up (heading added to each azimuth) or head-up.
    pub orientation: Orientation,
    /// How pixels between two real sweeps are filled.
    pub interpolation: Interpolation,
    /// Solitary-data removal before scan conversion.
    pub despeckle: DespeckleConfig,
    /// Widest display-azimuth gap still interpolated; a wider one is drawn as no-data.
    pub max_gap_deg: f32,
    /// The colours levels are painted in.
    pub palette: PaletteKind,
    /// Most sweeps processed in one batch (sizes the GPU ring buffer).
    pub max_batch: u32,
    /// Trails (afterglow): the share of a pixel's level its trail keeps after each rotation,
    /// in [0, 1); 0 = no trails. A moving target leaves a fading wake in the trail colours.
    pub trail_persistence: f32,
    /// Gain: echoes below this level are shown as background (the raster keeps them).
    pub gain_threshold: u8,
    /// Relative or true motion and trails; own ship's movement comes from `Ppi::set_motion`.
    pub motion: Motion,
}

impl PpiConfig {
    /// A configuration with the defaults the CLI uses.
    pub fn new(size: u32, display_range_m: f32, samples: u32) -> Self {
        PpiConfig {
            size,
            display_range_m,
            samples,
            orientation: Orientation::NorthUp,
            interpolation: Interpolation::Linear,
            despeckle: DespeckleConfig::default(),
            max_gap_deg: 30.0,
            palette: PaletteKind::Gray,
            max_batch: 256,
            trail_persistence: 0.0,
            gain_threshold: 0,
            motion: Motion::Relative,
        }
    }

    /// `trail_persistence` as the shaders' share of 256.
    pub fn trails_code(&self) -> u32 {
        (self.trail_persistence.clamp(0.0, 1.0) * 256.0).round().min(255.0) as u32
    }

    /// Checks the values a backend relies on; the message names the setting.
    pub fn validate(&self) -> Result<(), String> {
        if !(16..=4096).contains(&self.size) {
            return Err(format!("size must be 16..=4096 pixels, got {}", self.size));
        }
        if !(self.display_range_m > 0.0 && self.display_range_m <= MAX_RANGE_M) {
            return Err(format!(
                "display range must be a positive number of metres up to {MAX_RANGE_M}, got {}",
                self.display_range_m
            ));
        }
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            return Err(format!("samples per sweep must be 1..={MAX_SAMPLES}, got {}", self.samples));
        }
        if self.despeckle.n1 > DespeckleConfig::MAX_WINDOW || self.despeckle.n2 > DespeckleConfig::MAX_WINDOW {
            return Err(format!("despeckle n1 and n2 must be at most {}", DespeckleConfig::MAX_WINDOW));
        }
        if !(self.max_gap_deg.is_finite() && self.max_gap_deg > 0.0 && self.max_gap_deg < 180.0) {
            return Err(format!("max gap must be in (0, 180) degrees, got {}", self.max_gap_deg));
        }
        if !(self.trail_persistence >= 0.0 && self.trail_persistence < 1.0) {
            return Err(format!("trail persistence must be in [0, 1), got {}", self.trail_persistence));
        }
        if !(1..=4096).contains(&self.max_batch) {
            return Err(format!("max batch must be 1..=4096 sweeps, got {}", self.max_batch));
        }
        Ok(())
    }
}

macro_rules! parse_enum {
    ($ty:ty, $what:literal, { $($name:literal => $val:expr),+ $(,)? }) => {
        impl FromStr for $ty {
            type Err = String;
            fn from_str(s: &str) -> Result<Self, String> {
                match s {
                    $($name => Ok($val),)+
                    _ => Err(format!(concat!("unknown ", $what, " '{}' (expected {})"), s, [$($name),+].join("|"))),
                }
            }
        }
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                $(if *self == $val { return f.write_str($name); })+
                unreachable!()
            }
        }
    };
}

parse_enum!(Orientation, "orientation", { "north-up" => Orientation::NorthUp, "head-up" => Orientation::HeadUp });
parse_enum!(Motion, "motion", { "relative" => Motion::Relative, "true-trails" => Motion::TrueTrails, "true" => Motion::True });
parse_enum!(Interpolation, "interpolation", { "linear" => Interpolation::Linear, "hold" => Interpolation::Hold, "average" => Interpolation::Average });
parse_enum!(PaletteKind, "palette", { "gray" => PaletteKind::Gray, "day" => PaletteKind::Day, "dusk" => PaletteKind::Dusk, "night" => PaletteKind::Night });
