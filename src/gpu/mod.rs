//! GPU backend: the WGSL stages of shaders/ driven through wgpu.
//!
//! `context` picks the adapter, `shaders` assembles and validates the WGSL, `backend` owns the
//! long-lived resources (pipelines, ring buffer, raster, display texture) and runs each
//! `BatchPlan`, `readback` brings buffers and the texture back to the CPU.

pub(crate) mod backend;
pub mod context;
#[cfg(feature = "sim")]
pub(crate) mod full_redraw;
pub(crate) mod pulse_pair;
pub mod readback;
pub(crate) mod shaders;

pub(crate) use backend::GpuBackend;
pub use context::{GpuContext, GpuError};
