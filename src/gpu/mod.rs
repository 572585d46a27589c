//! GPU backend: the WGSL stages of shaders/ driven through wgpu.
//!
//! `context` picks the adapter, `shaders` assembles and validates the WGSL, `backend` owns the
//! long-lived resources (pipelines, ring buffer, raster, display texture) and runs each
//! `BatchPlan`, `readback` brings buffers and the texture back to the CPU.

pub mod backend;
pub mod context;
pub mod full_redraw;
pub mod pulse_pair;
pub mod readback;
pub mod shaders;

pub use backend::GpuBackend;
pub use context::{GpuContext, GpuError};
