//! The pulse-pair pass on the GPU: an I/Q ring of sweeps and one autocorrelation per dwell
//! (shaders/pulse_pair.wgsl).

use super::backend::{layout_entry, pipeline, storage, storage_buffer, uniform};
use super::context::{GpuContext, GpuError, check_binding, scoped};
use super::readback::read_buffer;
use crate::layout::{Autocorrelation, Dwell, PulsePairParams};
use bytemuck::{bytes_of, cast_slice};

pub struct PulsePairGpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    params: PulsePairParams,
    max_dwells: u32,
    params_buf: wgpu::Buffer,
    iq: wgpu::Buffer,
    dwells: wgpu::Buffer,
    out: wgpu::Buffer,
    pass: (wgpu::ComputePipeline, wgpu::BindGroup),
}

impl PulsePairGpu {
    /// A ring of `slots` sweeps of `samples` complex samples, for up to `max_dwells` a run;
    /// an error (never a panic) when it exceeds the device's limits or the device refuses it.
    pub fn new(ctx: &GpuContext, samples: u32, slots: u32, max_dwells: u32) -> Result<Self, GpuError> {
        check_binding(&ctx.device, "the I/Q ring", samples as u64 * slots as u64 * 8)?;
        scoped(&ctx.device, "creating the pulse-pair pass", || Self::create(ctx, samples, slots, max_dwells))
    }

    fn create(ctx: &GpuContext, samples: u32, slots: u32, max_dwells: u32) -> Self {
        let device = &ctx.device;
        let params = PulsePairParams { samples, slots, dwells: 0, _pad: 0 };
        let params_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("pulse pair params"),
            size: size_of::<PulsePairParams>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let iq = storage_buffer(device, "iq ring", &vec![0u8; (samples * slots * 8) as usize]);
        let dwells = storage_buffer(device, "dwells", &vec![0u8; max_dwells.max(1) as usize * size_of::<Dwell>()]);
        let out = storage_buffer(
            device,
            "autocorrelations",
            &vec![0u8; max_dwells.max(1) as usize * size_of::<Autocorrelation>()],
        );
        let pass = pipeline(
            ctx,
            "pulse_pair",
            &[
                layout_entry(0, uniform(false)),
                layout_entry(1, storage(true)),
                layout_entry(2, storage(true)),
                layout_entry(3, storage(false)),
            ],
            vec![
                params_buf.as_entire_binding(),
                dwells.as_entire_binding(),
                iq.as_entire_binding(),
                out.as_entire_binding(),
            ],
        );
        PulsePairGpu {
            device: ctx.device.clone(),
            queue: ctx.queue.clone(),
            params,
            max_dwells,
            params_buf,
            iq,
            dwells,
            out,
            pass,
        }
    }

    /// Sweeps the I/Q ring holds.
    pub fn slots(&self) -> u32 {
        self.params.slots
    }

    /// Stores consecutive sweeps' I/Q from ring slot `slot` on (`samples` values each).
    pub fn write_sweeps(&self, slot: u32, iq: &[[f32; 2]]) {
        self.queue.write_buffer(&self.iq, slot as u64 * self.params.samples as u64 * 8, cast_slice(iq));
    }

    /// Autocorrelates every dwell (at most `max_dwells`) and reads the results back.
    pub fn run(&mut self, dwells: &[Dwell]) -> Result<Vec<Autocorrelation>, GpuError> {
        if dwells.len() as u32 > self.max_dwells {
            return Err(GpuError::Limit(format!("{} dwells; the pass holds {}", dwells.len(), self.max_dwells)));
        }
        if dwells.is_empty() {
            return Ok(Vec::new());
        }
        let device = self.device.clone();
        scoped(&device, "the pulse-pair pass", || self.submit(dwells))?;
        let bytes =
            read_buffer(&self.device, &self.queue, &self.out, (dwells.len() * size_of::<Autocorrelation>()) as u64)?;
        Ok(cast_slice(&bytes).to_vec())
    }

    fn submit(&mut self, dwells: &[Dwell]) {
        self.params.dwells = dwells.len() as u32;
        self.queue.write_buffer(&self.params_buf, 0, bytes_of(&self.params));
        self.queue.write_buffer(&self.dwells, 0, cast_slice(dwells));
        let mut encoder =
            self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("pulse pair") });
        {
            let mut pass = encoder
                .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("pulse pair"), timestamp_writes: None });
            pass.set_pipeline(&self.pass.0);
            pass.set_bind_group(0, &self.pass.1, &[]);
            pass.dispatch_workgroups((dwells.len() as u32).div_ceil(64), 1, 1);
        }
        self.queue.submit([encoder.finish()]);
    }
}
