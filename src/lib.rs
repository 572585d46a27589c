//! radar-ppi: a ship-radar PPI display engine. Sweeps stream in; solitary-data removal,
//! azimuth-interpolated scan conversion and colour run as WGSL compute shaders on wgpu, each
//! with a CPU reference written to read side by side with its shader.
//!
//! # How it works
//!
//! 1. **Sweeps** ([`sweep::Sweep`]) arrive from the simulator ([`sim`], driven by a
//!    [`scenario::Scenario`] file) or from real radars ([`ingest`]: Navico spokes and ASTERIX
//!    CAT240 from captures or live UDP, radar-ppi recordings), in one time-ordered stream of
//!    events ([`ingest::event::Event`], read as they are needed by [`ingest::input::Input`])
//!    with the ship's heading, velocity and attitude from NMEA 0183. The [`engine::Engine`]
//!    takes the events one at a time: it draws one source (range A or B, one radar), gives a
//!    sweep without its own heading the compass's for north-up, tracks the rotations, runs
//!    the Doppler processor, and feeds the display below in batches (docs/ARCHITECTURE.md).
//! 2. **Planning** (`plan::Planner`, on the CPU, shared by both backends). Each accepted sweep
//!    gets a slot in a ring buffer, a despeckle job, and the *sectors* it rewrites: the pixels
//!    whose own angle lies between the previous real sweep's display azimuth β and this one's α
//!    (north-up: antenna azimuth + heading; head-up: antenna azimuth). The raster is cut into
//!    16×16 tiles, each with the arc of angles its pixels span (`raster::PixelTable`), so a
//!    sector becomes the list of tiles it crosses, one workgroup each, and each tile the few
//!    sectors that meet it. Heading jumps wider than the maximum gap become no-data; backward
//!    swings draw only the sweep itself; bad sweeps are counted and skipped. Sectors are
//!    grouped so that no two in a group overlap.
//! 3. **despeckle** (`shaders/despeckle.wgsl` ↔ `cpu::despeckle`): a sample at or above the
//!    threshold whose neighbours within (n1, n2) along range (optionally also the same cell of
//!    the neighbouring sweeps) are all below it becomes the smaller adjacent sample.
//! 4. **scan_convert** (`shaders/scan_convert.wgsl` ↔ `cpu::scan_convert`): each pixel of a
//!    listed tile finds the sector holding its own angle (pixels no sector holds are left
//!    alone, so a tile on a sector's edge costs only its test), quantises its angle to the δ
//!    grid from β (δ = one pixel of arc at the display edge), i = round((θ−β)/δ) of
//!    N = ⌈(α−β)/δ⌉, and takes b + i·(a−b)/N of the two despeckled sweeps (or the
//!    conventional hold, or the average), in integer arithmetic; the word goes into the raster
//!    and, through the palette (`shaders/paint.wgsl`), into an Rgba8Unorm texture
//!    (gamma-encoded values) the caller samples or reads back.
//! 5. **colorize** (`shaders/colorize.wgsl` ↔ `cpu::colorize`): only after a palette change,
//!    every raster word through the new palette into the texture.
//!
//! Only the new sweeps, the sector list and the tile list travel to the GPU per batch; the raster is never
//! re-uploaded or redrawn whole. Because angles are fixed point (2³² per turn) and the
//! interpolation is integer, the GPU and the CPU reference agree bit for bit, so golden
//! images come from the CPU and hold for the GPU.
//!
//! # Doppler
//!
//! [`doppler::processor::DopplerProcessor`] takes sweeps with I/Q and attitude readings, and
//! per rotation extracts targets from the despeckled video, autocorrelates each target's dwell
//! (`shaders/pulse_pair.wgsl` ↔ `cpu::pulse_pair`), and turns that into raw, antenna,
//! compensated and ground radial velocities with a validity verdict ([`doppler::validity`]).
//! The antenna's velocity comes from the attitude interpolated to each sweep ([`motion`]) and
//! the lever arm (scenario, config, ship model in [`ship`], or [`doppler::lever_arm`]
//! calibration). docs/DOPPLER.md derives the signs. [`doppler::replay`] runs the processor
//! through the engine over any event stream, so a recording gives the rows its scene would.
//!
//! # Users
//!
//! An embedded display pushes events into an [`engine::Engine`] and renders into its
//! [`Ppi::texture`] (or reads back [`Ppi::image`]), on its own wgpu device through
//! [`gpu::GpuContext::from_device`] (`examples/chart_overlay.rs`), or from C through the
//! `radar-ppi-capi` crate (`capi/`); the golden-image tests use the CPU reference; the
//! operator's window is the `radar-ppi-viewer` crate (`viewer/`), which runs the engine on
//! eframe's own wgpu device — this crate has no GUI dependency.
//!
//! # Conventions
//!
//! Azimuth clockwise in degrees; antenna azimuth from the bow, true bearing from north. Range
//! in metres; sample n of N covers [n·L/N, (n+1)·L/N). Amplitudes are u8. Raster: own ship at
//! (size/2, size/2), the display range on the inscribed circle, an echo at range r and display
//! angle θ at x = xc + r·sin θ, y = yc − r·cos θ (pixels, y down). Radial velocity in m/s,
//! positive = receding. Body axes x forward, y starboard, z down.

#![warn(missing_docs)]
pub mod config;
pub(crate) mod cpu;
pub mod doppler;
pub mod engine;
pub mod event;
#[cfg(feature = "ship")]
pub(crate) mod files;
pub mod gpu;
pub(crate) mod layout;
pub mod motion;
pub(crate) mod nmea_text;
pub mod overlay;
pub mod palette;
pub(crate) mod plan;
pub mod ppi;
pub mod raster;
pub mod sweep;
pub mod track;

#[cfg(feature = "sim")]
pub mod bench;
#[cfg(feature = "cli")]
pub mod cli;
#[cfg(feature = "ingest")]
pub mod ingest;
#[cfg(feature = "sim")]
pub mod scenario;
#[cfg(feature = "ship")]
pub mod ship;
#[cfg(feature = "sim")]
pub mod sim;
#[cfg(feature = "sim")]
pub mod soak;

// The tests of internals inside the crate name it as the integration tests do.
#[cfg(test)]
extern crate self as radar_ppi;
#[cfg(all(test, feature = "cli"))]
mod tests;

pub use config::{DespeckleConfig, Interpolation, Motion, Orientation, PaletteKind, PpiConfig};
pub use ppi::{Ppi, PpiError};
#[cfg(feature = "sim")]
pub use scenario::Scenario;
#[cfg(feature = "sim")]
pub use sim::Simulator;
pub use sweep::Sweep;
/// The wgpu this crate is built on, so an embedder shares its device with matching types.
pub use wgpu;
