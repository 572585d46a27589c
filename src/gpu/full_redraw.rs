//! The benchmark's full-redraw baseline on the GPU: a polar store of every spoke's latest
//! samples, and one pass over every pixel per display frame (shaders/full_redraw.wgsl).

use super::backend::{
    image_binding, image_texture, layout_entry, pipeline, storage, storage_buffer, uniform,
};
use super::context::{GpuContext, GpuError, wait};
use crate::layout::{RedrawParams, WORKGROUP};
use crate::raster::PixelTable;
use bytemuck::{bytes_of, cast_slice};
use wgpu::util::DeviceExt;

pub struct FullRedraw {
    device: wgpu::Device,
    queue: wgpu::Queue,
    redraw: RedrawParams,
    pixels: u32,
    polar: wgpu::Buffer,
    pass: (wgpu::ComputePipeline, wgpu::BindGroup),
    _texture: wgpu::Texture,
}

impl FullRedraw {
    pub fn new(
        ctx: &GpuContext,
        redraw: RedrawParams,
        table: &PixelTable,
        palette: &[u32],
    ) -> Self {
        let device = &ctx.device;
        let params = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("redraw params"),
            contents: bytes_of(&redraw),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let polar = storage_buffer(
            device,
            "polar store",
            &vec![0u8; (redraw.spokes * redraw.samples * 4) as usize],
        );
        let pixel = storage_buffer(device, "table pixel", cast_slice(&table.pixel));
        let angle = storage_buffer(device, "table angle", cast_slice(&table.angle));
        let radius = storage_buffer(device, "table radius", cast_slice(&table.radius));
        let palette = storage_buffer(device, "palette", cast_slice(palette));
        let texture = image_texture(device, redraw.size);
        let view = texture.create_view(&Default::default());
        let pass = pipeline(
            device,
            "full_redraw",
            &[
                layout_entry(0, uniform(false)),
                layout_entry(1, storage(true)),
                layout_entry(2, storage(true)),
                layout_entry(3, storage(true)),
                layout_entry(4, storage(true)),
                layout_entry(5, storage(true)),
                layout_entry(6, image_binding()),
            ],
            vec![
                params.as_entire_binding(),
                pixel.as_entire_binding(),
                angle.as_entire_binding(),
                radius.as_entire_binding(),
                polar.as_entire_binding(),
                palette.as_entire_binding(),
                wgpu::BindingResource::TextureView(&view),
            ],
        );
        FullRedraw {
            device: ctx.device.clone(),
            queue: ctx.queue.clone(),
            redraw,
            pixels: table.len() as u32,
            polar,
            pass,
            _texture: texture,
        }
    }

    /// Stores one spoke's samples (one per word) in its row of the polar store.
    pub fn store_spoke(&self, spoke: u32, samples: &[u32]) {
        self.queue.write_buffer(
            &self.polar,
            (spoke * self.redraw.samples * 4) as u64,
            cast_slice(samples),
        );
    }

    /// Redraws every pixel: one display frame (submitted, not waited for).
    pub fn frame(&self) {
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("full redraw"),
            });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("full redraw"),
                timestamp_writes: None,
            });
            pass.set_pipeline(&self.pass.0);
            pass.set_bind_group(0, &self.pass.1, &[]);
            let groups = self.pixels.div_ceil(WORKGROUP);
            let x = groups.min(crate::layout::MAX_GROUPS_X);
            pass.dispatch_workgroups(x, groups.div_ceil(x), 1);
        }
        self.queue.submit([encoder.finish()]);
    }

    /// Blocks until the submitted frames are done.
    pub fn finish(&self) -> Result<(), GpuError> {
        wait(&self.device)
    }
}
