//! The benchmark's full-redraw baseline on the GPU: a polar store of every spoke's latest
//! samples, and one pass over every pixel per display frame (shaders/full_redraw.wgsl).
//! Uploads go through a staging belt, one copy per run of consecutive spokes, as the
//! pipeline's do, so the comparison is of drawing, not of upload paths.

use super::backend::{image_binding, image_texture, layout_entry, pipeline, storage, storage_buffer, uniform};
use super::context::{GpuContext, GpuError, wait};
use crate::layout::RedrawParams;
use bytemuck::{bytes_of, cast_slice};
use wgpu::util::DeviceExt;

pub struct FullRedraw {
    device: wgpu::Device,
    queue: wgpu::Queue,
    redraw: RedrawParams,
    polar: wgpu::Buffer,
    belt: wgpu::util::StagingBelt,
    pass: (wgpu::ComputePipeline, wgpu::BindGroup),
    _texture: wgpu::Texture,
}

impl FullRedraw {
    pub fn new(ctx: &GpuContext, redraw: RedrawParams, palette: &[u32]) -> Self {
        let device = &ctx.device;
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("redraw params"),
            contents: bytes_of(&redraw),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let polar = storage_buffer(device, "polar store", &vec![0u8; (redraw.spokes * redraw.samples * 4) as usize]);
        let palette = storage_buffer(device, "palette", cast_slice(palette));
        let texture = image_texture(device, redraw.size);
        let view = texture.create_view(&Default::default());
        let pass = pipeline(
            ctx,
            "full_redraw",
            &[
                layout_entry(0, uniform(false)),
                layout_entry(1, storage(true)),
                layout_entry(2, storage(true)),
                layout_entry(3, image_binding()),
            ],
            vec![
                params.as_entire_binding(),
                polar.as_entire_binding(),
                palette.as_entire_binding(),
                wgpu::BindingResource::TextureView(&view),
            ],
        );
        FullRedraw {
            device: ctx.device.clone(),
            queue: ctx.queue.clone(),
            redraw,
            polar,
            belt: wgpu::util::StagingBelt::new(ctx.device.clone(), 1 << 20),
            pass,
            _texture: texture,
        }
    }

    /// One display frame: stores the frame's spokes (index, one sample per word) in the polar
    /// store, then redraws every pixel (submitted, not waited for).
    pub fn frame(&mut self, spokes: &[(u32, Vec<u32>)]) {
        let _ = self.device.poll(wgpu::PollType::Poll);
        let mut encoder =
            self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("full redraw") });
        let row = self.redraw.samples as u64 * 4;
        let mut run: Vec<u32> = Vec::new();
        let mut start = 0;
        for (i, (spoke, samples)) in spokes.iter().enumerate() {
            if run.is_empty() {
                start = *spoke;
            }
            run.extend_from_slice(samples);
            if spokes.get(i + 1).is_none_or(|(next, _)| *next != spoke + 1) {
                let size = wgpu::BufferSize::new(run.len() as u64 * 4).expect("a run holds a spoke");
                self.belt
                    .write_buffer(&mut encoder, &self.polar, start as u64 * row, size)
                    .copy_from_slice(cast_slice(&run));
                run.clear();
            }
        }
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("full redraw"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pass.0);
            pass.set_bind_group(0, &self.pass.1, &[]);
            let groups = self.redraw.size.div_ceil(16);
            pass.dispatch_workgroups(groups, groups, 1);
        }
        self.belt.finish();
        self.queue.submit([encoder.finish()]);
        self.belt.recall();
    }

    /// Blocks until the submitted frames are done.
    pub fn finish(&self) -> Result<(), GpuError> {
        wait(&self.device)
    }
}
