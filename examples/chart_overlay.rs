//! An embedder's program: a chart plotter that owns its wgpu device, lends it to radar-ppi's
//! engine, streams a real HALO capture through the engine, and composites the engine's PPI
//! texture over its own chart-like scene (sea, grid, a scale bar) in its own render pass,
//! then writes the frame to a PNG.
//!
//! ```sh
//! cargo run --release --example chart_overlay -- ../shared/data/navico/halo_and_0183.pcap overlay.png
//! ```
//!
//! `tests/examples.rs` runs it and compares its picture with `examples/chart_overlay.png`.

use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig};
use radar_ppi::gpu::GpuContext;
use radar_ppi::ingest::input::Input;
use radar_ppi::ingest::nmea::AttitudeSigns;
use radar_ppi::{PaletteKind, PpiConfig};
use std::path::PathBuf;

/// The plotter's frame, pixels.
const FRAME: u32 = 480;
/// The radar picture's raster, pixels (drawn into the middle of the frame).
const PPI: u32 = 384;

/// The plotter's own shader: a chart-like background, then the PPI texture over it.
const SHADER: &str = r#"
struct Out { @builtin(position) pos: vec4<f32>, @location(0) uv: vec2<f32> };

// Two triangles covering [lo, hi] of the frame (clip space), uv 0..1 across them.
fn quad(i: u32, lo: vec2<f32>, hi: vec2<f32>) -> Out {
    var corners = array<vec2<f32>, 6>(vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(0.0, 1.0),
                                      vec2(0.0, 1.0), vec2(1.0, 0.0), vec2(1.0, 1.0));
    let c = corners[i];
    var o: Out;
    o.pos = vec4(mix(lo.x, hi.x, c.x), mix(hi.y, lo.y, c.y), 0.0, 1.0);
    o.uv = c;
    return o;
}

@vertex fn chart_vs(@builtin(vertex_index) i: u32) -> Out { return quad(i, vec2(-1.0), vec2(1.0)); }

// Deep water, a graticule every 40 px, and a 1 NM scale bar in the lower left.
@fragment fn chart_fs(o: Out) -> @location(0) vec4<f32> {
    let p = o.pos.xy;
    var c = vec3(0.07, 0.16, 0.30);
    let g = abs(fract(p / 40.0 + 0.5) - 0.5) * 40.0;
    if (min(g.x, g.y) < 0.6) { c = vec3(0.20, 0.32, 0.48); }
    let bar = vec2(20.0, 460.0);
    if (p.x > bar.x && p.x < bar.x + SCALE_PX && p.y > bar.y - 4.0 && p.y < bar.y) { c = vec3(0.95); }
    return vec4(c, 1.0);
}

@group(0) @binding(0) var ppi: texture_2d<f32>;
@group(0) @binding(1) var ppi_sampler: sampler;

@vertex fn ppi_vs(@builtin(vertex_index) i: u32) -> Out {
    let half = PPI_CLIP;
    return quad(i, vec2(-half), vec2(half));
}

// The radar picture as the engine drew it (transparent outside the range circle).
@fragment fn ppi_fs(o: Out) -> @location(0) vec4<f32> {
    return textureSample(ppi, ppi_sampler, o.uv);
}
"#;

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let capture = PathBuf::from(args.next().unwrap_or("../shared/data/navico/halo_and_0183.pcap".into()));
    let out = PathBuf::from(args.next().unwrap_or("chart_overlay.png".into()));

    let (device, queue, info) = pollster::block_on(open_device())?;
    // The engine draws on the plotter's device: no copy of the picture through the CPU.
    let gpu = GpuContext::from_device(device.clone(), queue.clone(), info);
    let mut config = PpiConfig::new(PPI, 1.0, 1);
    config.palette = PaletteKind::Day;
    let setup = DisplaySetup::new(PPI, DisplayBackend::Gpu(Box::new(gpu)));
    let mut engine = Engine::new(EngineConfig::default()).with_display(DisplaySetup { config, ..setup });

    // One whole rotation of the capture, read as it streams. The engine draws full batches
    // as they fill; the rest is recorded into the plotter's own frame below.
    let input = Input::open(&capture, &AttitudeSigns::default()).map_err(|e| e.to_string())?;
    for event in input {
        let step = engine.push(event).map_err(|e| e.to_string())?;
        if step.bow.is_some_and(|b| b.rotations >= 1) {
            break;
        }
    }
    let range_m = engine.display().map(|p| p.config().display_range_m).ok_or("no sweeps in the capture")?;
    let texture = engine.display().and_then(|p| p.texture()).ok_or("the display is not on the GPU")?.clone();

    let mut encoder = device.create_command_encoder(&Default::default());
    // The sweeps still waiting are drawn in the plotter's encoder, ahead of its render pass.
    engine.encode_display(&mut encoder).map_err(|e| e.to_string())?;
    let frame = composite(&device, &queue, encoder, &texture, range_m)?;
    frame.save(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    println!("wrote {} ({FRAME}×{FRAME} px: chart, and the radar's {range_m:.0} m picture over it)", out.display());
    Ok(())
}

/// The plotter's device: the platform's first adapter (lavapipe on a machine without a GPU).
async fn open_device() -> Result<(wgpu::Device, wgpu::Queue, wgpu::AdapterInfo), String> {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle().with_env();
    desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
    let instance = wgpu::Instance::new(desc);
    let adapter = instance
        .request_adapter(&wgpu::RequestAdapterOptions::default())
        .await
        .map_err(|e| format!("no GPU adapter: {e}"))?;
    let descriptor = wgpu::DeviceDescriptor {
        label: Some("chart plotter"),
        required_limits: adapter.limits(),
        ..Default::default()
    };
    let (device, queue) = adapter.request_device(&descriptor).await.map_err(|e| e.to_string())?;
    Ok((device, queue, adapter.get_info()))
}

/// The chart, then the PPI over it, into a frame of the plotter's (recorded after what
/// `encoder` holds); read back.
fn composite(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    mut encoder: wgpu::CommandEncoder,
    ppi: &wgpu::Texture,
    range_m: f32,
) -> Result<image::RgbaImage, String> {
    // 1 NM at the PPI's scale: its radius (PPI/2 px) is the display range.
    let scale_px = 1852.0 / range_m * PPI as f32 / 2.0;
    let source = SHADER
        .replace("SCALE_PX", &format!("{scale_px:.3}"))
        .replace("PPI_CLIP", &format!("{:.6}", PPI as f32 / FRAME as f32));
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("chart"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let format = wgpu::TextureFormat::Rgba8Unorm;
    let target = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("frame"),
        size: wgpu::Extent3d { width: FRAME, height: FRAME, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let chart = pipeline(device, &module, format, "chart", None);
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("ppi"),
        entries: &[
            wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: true },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                count: None,
            },
        ],
    });
    let overlay = pipeline(device, &module, format, "ppi", Some(&layout));
    let view = ppi.create_view(&Default::default());
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("ppi"),
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&view) },
            wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
        ],
    });
    {
        let frame_view = target.create_view(&Default::default());
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("plotter frame"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &frame_view,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
            })],
            ..Default::default()
        });
        pass.set_pipeline(&chart);
        pass.draw(0..6, 0..1);
        pass.set_pipeline(&overlay);
        pass.set_bind_group(0, &bind, &[]);
        pass.draw(0..6, 0..1);
    }
    queue.submit([encoder.finish()]);
    radar_ppi::gpu::readback::read_texture(device, queue, &target, FRAME).map_err(|e| e.to_string())
}

/// A render pipeline of `name`'s entry points, alpha-blended over what is there.
fn pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    format: wgpu::TextureFormat,
    name: &str,
    layout: Option<&wgpu::BindGroupLayout>,
) -> wgpu::RenderPipeline {
    let layouts = [layout];
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(name),
        bind_group_layouts: if layout.is_some() { &layouts } else { &[] },
        immediate_size: 0,
    });
    let (vs, fs) = (format!("{name}_vs"), format!("{name}_fs"));
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(name),
        layout: Some(&pipeline_layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(&vs),
            buffers: &[],
            compilation_options: Default::default(),
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some(&fs),
            targets: &[Some(wgpu::ColorTargetState {
                format,
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                write_mask: wgpu::ColorWrites::ALL,
            })],
            compilation_options: Default::default(),
        }),
        primitive: Default::default(),
        depth_stencil: None,
        multisample: Default::default(),
        multiview_mask: None,
        cache: None,
    })
}
