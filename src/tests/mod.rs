//! Tests of the stages' internals (the planner, the CPU twins, the shader layouts, the
//! pulse-pair pass), kept inside the crate because those are `pub(crate)`. They read as the
//! integration tests in tests/ do (`radar_ppi::…` paths, the same helpers), so a test moves
//! between the two without change.

#[path = "../../tests/common/mod.rs"]
pub(crate) mod common;
mod cpu_stages;
mod doppler;
mod shaders;
