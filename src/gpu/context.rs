//! Adapter and device choice.
//!
//! Vulkan by default (Mesa lavapipe where there is no GPU), `WGPU_BACKEND` and
//! `WGPU_ADAPTER_NAME` honoured. A hardware adapter is preferred over a CPU one when both are
//! present. The viewer builds a `GpuContext` from eframe's own device instead.

use std::collections::HashMap;
use std::fmt;
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// How long any wait on the GPU may take before it is reported as an error; lavapipe is slow,
/// but a wait without a bound could hang CI.
pub const GPU_TIMEOUT: Duration = Duration::from_secs(120);

/// A GPU device and queue to run the pipeline on (clones share the device, and the compute
/// pipelines built on it).
#[derive(Clone, Debug)]
pub struct GpuContext {
    /// The device the pipelines run on.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter is (name, backend, driver).
    pub adapter_info: wgpu::AdapterInfo,
    pipelines: PipelineCache,
}

/// The compute pipelines built on a device, by stage and pipeline constants: a display built
/// again (another range, size or orientation) binds its new buffers to them instead of
/// compiling the shaders anew.
#[derive(Clone, Default)]
struct PipelineCache(Arc<Mutex<HashMap<String, (wgpu::BindGroupLayout, wgpu::ComputePipeline)>>>);

impl std::fmt::Debug for PipelineCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let n = self.0.lock().map_or(0, |m| m.len());
        write!(f, "PipelineCache({n} pipelines)")
    }
}

/// Why the GPU could not do what was asked.
#[derive(Debug, Clone, PartialEq)]
pub enum GpuError {
    /// No adapter was found (the message says which backends were tried).
    NoAdapter(String),
    /// The device refused or failed (validation, out of memory, lost).
    Device(String),
    /// The device did not finish in time.
    Timeout(String),
    /// What was asked for exceeds a limit of the device (named in the message).
    Limit(String),
}

impl fmt::Display for GpuError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GpuError::NoAdapter(m) => write!(f, "no GPU adapter: {m}"),
            GpuError::Device(m) => write!(f, "GPU device: {m}"),
            GpuError::Timeout(m) => write!(f, "GPU timeout: {m}"),
            GpuError::Limit(m) => write!(f, "beyond the GPU's limits: {m}"),
        }
    }
}

impl std::error::Error for GpuError {}

impl GpuContext {
    /// Opens the adapter the environment asks for (see the module docs).
    pub fn new() -> Result<Self, GpuError> {
        pollster::block_on(Self::new_async())
    }

    async fn new_async() -> Result<Self, GpuError> {
        // Vulkan, Metal or DX12, whichever the platform has (lavapipe where there is no GPU).
        let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle().with_env();
        desc.backends = backends;
        let instance = wgpu::Instance::new(desc);
        let wanted = std::env::var("WGPU_ADAPTER_NAME").ok().map(|s| s.to_lowercase());
        let mut adapters: Vec<wgpu::Adapter> = instance
            .enumerate_adapters(backends)
            .await
            .into_iter()
            .filter(|a| wanted.as_ref().is_none_or(|w| a.get_info().name.to_lowercase().contains(w)))
            .collect();
        adapters.sort_by_key(|a| match a.get_info().device_type {
            wgpu::DeviceType::DiscreteGpu => 0,
            wgpu::DeviceType::IntegratedGpu => 1,
            wgpu::DeviceType::VirtualGpu => 2,
            wgpu::DeviceType::Cpu => 3,
            wgpu::DeviceType::Other => 4,
        });
        let Some(adapter) = adapters.into_iter().next() else {
            return Err(GpuError::NoAdapter(format!(
                "none found for backends {backends:?}{} (install mesa-vulkan-drivers for lavapipe)",
                wanted.map(|w| format!(" matching WGPU_ADAPTER_NAME '{w}'")).unwrap_or_default()
            )));
        };
        let adapter_info = adapter.get_info();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("radar-ppi"),
                required_features: wgpu::Features::empty(),
                // The adapter's own limits: a large raster needs more than WebGPU's defaults.
                required_limits: adapter.limits(),
                experimental_features: wgpu::ExperimentalFeatures::disabled(),
                memory_hints: wgpu::MemoryHints::Performance,
                trace: wgpu::Trace::Off,
            })
            .await
            .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(GpuContext { device, queue, adapter_info, pipelines: PipelineCache::default() })
    }

    /// Wraps a device someone else opened (eframe's, in the viewer).
    pub fn from_device(device: wgpu::Device, queue: wgpu::Queue, adapter_info: wgpu::AdapterInfo) -> Self {
        GpuContext { device, queue, adapter_info, pipelines: PipelineCache::default() }
    }

    /// Compute pipelines built on this device so far (each stage once for each set of its
    /// pipeline constants, however many displays).
    pub fn pipelines_built(&self) -> usize {
        self.pipelines.0.lock().map_or(0, |m| m.len())
    }

    /// The pipeline `key` names (its stage and constants) with its bind group layout, built at
    /// its first use.
    pub(crate) fn pipeline(
        &self,
        key: String,
        stage: &'static str,
        entries: &[wgpu::BindGroupLayoutEntry],
        build: impl FnOnce(&wgpu::BindGroupLayout) -> wgpu::ComputePipeline,
    ) -> (wgpu::BindGroupLayout, wgpu::ComputePipeline) {
        let mut cache = self.pipelines.0.lock().unwrap_or_else(|e| e.into_inner());
        cache
            .entry(key)
            .or_insert_with(|| {
                let bgl = self
                    .device
                    .create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: Some(stage), entries });
                let pipeline = build(&bgl);
                (bgl, pipeline)
            })
            .clone()
    }

    /// Whether the adapter is a software rasteriser on the CPU (lavapipe/llvmpipe, WARP,
    /// SwiftShader all say `DeviceType::Cpu`).
    pub fn is_software(&self) -> bool {
        self.adapter_info.device_type == wgpu::DeviceType::Cpu
    }

    /// One line naming the adapter, its backend and driver.
    pub fn describe(&self) -> String {
        let i = &self.adapter_info;
        format!("{} ({:?}, {:?}, driver {} {})", i.name, i.backend, i.device_type, i.driver, i.driver_info)
    }
}

/// Blocks until all work submitted to `device` is done, or fails after `GPU_TIMEOUT`.
pub fn wait(device: &wgpu::Device) -> Result<(), GpuError> {
    device
        .poll(wgpu::PollType::Wait { submission_index: None, timeout: Some(GPU_TIMEOUT) })
        .map(|_| ())
        .map_err(|e| GpuError::Timeout(e.to_string()))
}

/// Runs `f` with the device's validation and out-of-memory errors captured: they come back
/// as `Err` naming `what` instead of reaching wgpu's uncaptured-error handler, which panics.
pub fn scoped<T>(device: &wgpu::Device, what: &str, f: impl FnOnce() -> T) -> Result<T, GpuError> {
    let scope = ErrorScope::push(device);
    let value = f();
    scope.pop(what).map(|()| value)
}

/// The device's validation and out-of-memory errors, captured from `push` to `pop`.
pub(crate) struct ErrorScope {
    memory: wgpu::ErrorScopeGuard,
    validation: wgpu::ErrorScopeGuard,
}

impl ErrorScope {
    pub(crate) fn push(device: &wgpu::Device) -> Self {
        let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        ErrorScope { memory, validation: device.push_error_scope(wgpu::ErrorFilter::Validation) }
    }

    /// The first error captured, as `Err` naming `what`.
    pub(crate) fn pop(self, what: &str) -> Result<(), GpuError> {
        let invalid = pollster::block_on(self.validation.pop());
        let out_of_memory = pollster::block_on(self.memory.pop());
        match invalid.or(out_of_memory) {
            Some(e) => Err(GpuError::Device(format!("{what}: {e}"))),
            None => Ok(()),
        }
    }
}

/// Checks that a storage buffer of `bytes` can be bound on `device`; the error names the
/// limit and both sizes.
pub fn check_binding(device: &wgpu::Device, what: &str, bytes: u64) -> Result<(), GpuError> {
    let limits = device.limits();
    let max = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
    if bytes > max {
        return Err(GpuError::Limit(format!(
            "{what} needs {} MiB; this device binds at most {} MiB (max_storage_buffer_binding_size / max_buffer_size)",
            bytes.div_ceil(1 << 20),
            max >> 20
        )));
    }
    Ok(())
}
