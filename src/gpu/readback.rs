//! Copies GPU buffers and the display texture back to the CPU (tests, `render`, screenshots).

use super::context::{GPU_TIMEOUT, GpuError, wait};
use image::RgbaImage;

/// Reads `size` bytes of `src` (which needs COPY_SRC).
pub fn read_buffer(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    src: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("readback") });
    encoder.copy_buffer_to_buffer(src, 0, &staging, 0, size);
    queue.submit([encoder.finish()]);
    map_and_read(device, &staging)
}

/// Reads a square Rgba8Unorm texture of `size` pixels (which needs COPY_SRC).
pub fn read_texture(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    size: u32,
) -> Result<RgbaImage, GpuError> {
    let row = size * 4;
    let padded = row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("texture readback"),
        size: padded as u64 * size as u64,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder =
        device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("texture readback") });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &staging,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(padded), rows_per_image: Some(size) },
        },
        wgpu::Extent3d { width: size, height: size, depth_or_array_layers: 1 },
    );
    queue.submit([encoder.finish()]);
    let bytes = map_and_read(device, &staging)?;
    let mut pixels = Vec::with_capacity((row * size) as usize);
    for y in 0..size as usize {
        let start = y * padded as usize;
        pixels.extend_from_slice(&bytes[start..start + row as usize]);
    }
    Ok(RgbaImage::from_raw(size, size, pixels).expect("buffer holds size² pixels"))
}

fn map_and_read(device: &wgpu::Device, staging: &wgpu::Buffer) -> Result<Vec<u8>, GpuError> {
    let (tx, rx) = std::sync::mpsc::channel();
    staging.slice(..).map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    wait(device)?;
    rx.recv_timeout(GPU_TIMEOUT)
        .map_err(|_| GpuError::Timeout("buffer map never completed".into()))?
        .map_err(|e| GpuError::Device(format!("buffer map failed: {e}")))?;
    let data =
        staging.slice(..).get_mapped_range().map_err(|e| GpuError::Device(format!("mapped range: {e}")))?.to_vec();
    staging.unmap();
    Ok(data)
}
