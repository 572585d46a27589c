//! The long-lived GPU resources and the encoding of one batch.
//!
//! Created once per display: the pipelines, the raw and despeckled sweep rings, the tiled
//! pixel table (a texture), the raster words and the display texture. Per batch only the new
//! sweeps, their despeckle jobs, the sector list and the tile list are uploaded (a few KiB),
//! then one compute pass runs despeckle and, for each dispatch group, scan_convert over the
//! group's tiles (which also paints the texture). wgpu orders dispatches within a pass, which
//! is what lets a later group overwrite an earlier one. colorize runs only after a palette
//! change.

use std::borrow::Cow;
use std::num::NonZeroU64;

use super::context::{ErrorScope, GpuContext, GpuError, check_binding, scoped};
use super::readback;
use super::shaders::create_module;
use crate::layout::{
    ANGLE_TEXELS_ACROSS, DESPECKLE_JOBS, DESPECKLED_WINDOW_WORDS, DISPATCH_TILES, DespeckleJob, GROUP_SECTORS, Group,
    LUT_BINS, PALETTE_VEC4S, Params, RAW_WINDOW_WORDS, Sector, TileWork, WORKGROUP, despeckled_slot,
};
use crate::plan::{BatchPlan, JobGroup, Planner};
use crate::raster::PixelTable;
use bytemuck::{Zeroable, bytes_of, cast_slice};
use image::RgbaImage;
use wgpu::util::DeviceExt;

/// Display texture format: gamma-encoded RGBA8, what egui's `register_native_texture` takes.
pub const IMAGE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The buffers a batch writes through the staging belt.
enum Target {
    Raw,
    Jobs,
    Sectors,
    Tiles,
    Groups,
    Luts,
    Palette,
}

pub struct GpuBackend {
    device: wgpu::Device,
    queue: wgpu::Queue,
    adapter: String,
    params: Params,
    params_buf: wgpu::Buffer,
    size: u32,
    /// The planner's slots (the despeckled ring holds a copy of slot 0 and a window more).
    ring_capacity: u32,
    max_jobs: u32,
    /// Whether despeckle reads the raw ring through its uniform window (`layout::raw_window_slots`).
    raw_window: bool,
    max_sectors: u32,
    max_tiles: u32,
    max_luts: u32,
    /// Tiles across and down the raster: colorize's grid of workgroups.
    grid: (u32, u32),
    group_stride: u64,
    raw: wgpu::Buffer,
    jobs: wgpu::Buffer,
    sectors: wgpu::Buffer,
    tiles: wgpu::Buffer,
    groups: wgpu::Buffer,
    luts: wgpu::Buffer,
    despeckled: wgpu::Buffer,
    raster: wgpu::Buffer,
    palette: wgpu::Buffer,
    texture: wgpu::Texture,
    belt: wgpu::util::StagingBelt,
    /// Despeckle's pipelines by their `DESPECKLE_RING_SAMPLES`: `RING_SAMPLES_UNROLLED` in
    /// turn, then the loop (`despeckle_for` picks one a batch).
    despeckle: Vec<(u32, wgpu::ComputePipeline, wgpu::BindGroup)>,
    /// Without trails and with them (`params.trails` picks).
    scan_convert: [(wgpu::ComputePipeline, wgpu::BindGroup); 2],
    colorize: (wgpu::ComputePipeline, wgpu::BindGroup),
    motion: (wgpu::ComputePipeline, wgpu::BindGroup),
    /// The first error the device reported while drawing, until taken.
    error: Option<GpuError>,
    /// Batches were recorded into a caller's encoder: their upload buffers come back at the
    /// next call.
    recall_pending: bool,
}

/// A uniform window of `bytes` of `buffer`, bound at each dispatch's dynamic offset.
fn window(buffer: &wgpu::Buffer, bytes: usize) -> wgpu::BindingResource<'_> {
    wgpu::BindingResource::Buffer(wgpu::BufferBinding { buffer, offset: 0, size: NonZeroU64::new(bytes as u64) })
}

/// The counts to which despeckle's loop over a ring's samples is unrolled, a pipeline each,
/// built with the display (a range changed later compiles nothing): one sample a ring (a sweep
/// at the raster's own scale), two (magnified), four, eight; past eight, a scale of more than
/// about seven samples a ring, a pipeline with the loop. A pipeline unrolled to more samples
/// than a ring takes reads the spare ones masked off, so a count for every scale would cost
/// more pipelines for little.
const RING_SAMPLES_UNROLLED: [u32; 4] = [1, 2, 4, 8];

/// Despeckle's pipelines, one for each of `RING_SAMPLES_UNROLLED` and the loop (0), with the
/// window and mode as pipeline constants too (despeckle.wgsl says why).
fn despeckle_pipelines(
    ctx: &GpuContext,
    params: &Params,
    raw_window: bool,
    buffers: [&wgpu::Buffer; 4],
) -> Vec<(u32, wgpu::ComputePipeline, wgpu::BindGroup)> {
    let [params_buf, jobs, raw, despeckled] = buffers;
    let counts = RING_SAMPLES_UNROLLED.into_iter().chain([0]);
    let pipeline = |k: u32| {
        let (pipeline, bind_group) = specialised(
            ctx,
            "despeckle",
            &[
                ("DESPECKLE_N1", params.n1 as f64),
                ("DESPECKLE_N2", params.n2 as f64),
                ("DESPECKLE_MODE", params.despeckle_mode as f64),
                ("DESPECKLE_RAW_WINDOW", raw_window as u32 as f64),
                ("DESPECKLE_RING_SAMPLES", k as f64),
            ],
            &[
                layout_entry(0, uniform(false)),
                layout_entry(1, uniform(true)),
                layout_entry(2, storage(true)),
                layout_entry(3, storage(false)),
                layout_entry(4, uniform(true)),
            ],
            vec![
                params_buf.as_entire_binding(),
                window(jobs, DESPECKLE_JOBS as usize * size_of::<DespeckleJob>()),
                raw.as_entire_binding(),
                despeckled.as_entire_binding(),
                // Sweeps too long for the window read the storage buffer: a smaller window then.
                window(raw, (RAW_WINDOW_WORDS as usize * 4).min(raw.size() as usize)),
            ],
        );
        (k, pipeline, bind_group)
    };
    counts.map(pipeline).collect()
}

/// Each despeckle dispatch's jobs start at a multiple of this many (256 bytes, the largest
/// uniform offset alignment WebGPU allows).
const JOB_STEP: u32 = 256 / size_of::<DespeckleJob>() as u32;

/// Refuses a display whose buffers or texture exceed the device's limits, naming the limit.
fn check_limits(device: &wgpu::Device, params: &Params, ring: u32, table: &PixelTable) -> Result<(), GpuError> {
    let max_2d = device.limits().max_texture_dimension_2d;
    if params.size > max_2d || angle_rows(table) > max_2d {
        return Err(GpuError::Limit(format!(
            "a {} px display (its pixel table {} texels high); this device's textures are at most {max_2d} px \
             (max_texture_dimension_2d)",
            params.size,
            angle_rows(table)
        )));
    }
    let words = |n: u64| n * 4;
    // The raster, and the ground memory of the same size.
    check_binding(device, "the raster", words(params.size as u64 * params.size as u64))?;
    check_binding(device, "the despeckled sweep ring", words(crate::layout::despeckled_words(params) as u64))?;
    check_binding(device, "the raw sweep ring", words(crate::layout::raw_ring_words(params, ring) as u64))
}

pub(crate) fn layout_entry(binding: u32, ty: wgpu::BindingType) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry { binding, visibility: wgpu::ShaderStages::COMPUTE, ty, count: None }
}

pub(crate) fn storage(read_only: bool) -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only },
        has_dynamic_offset: false,
        min_binding_size: None,
    }
}

pub(crate) fn uniform(dynamic: bool) -> wgpu::BindingType {
    wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Uniform,
        has_dynamic_offset: dynamic,
        min_binding_size: None,
    }
}

fn angle_binding() -> wgpu::BindingType {
    wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Uint,
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    }
}

pub(crate) fn image_binding() -> wgpu::BindingType {
    wgpu::BindingType::StorageTexture {
        access: wgpu::StorageTextureAccess::WriteOnly,
        format: IMAGE_FORMAT,
        view_dimension: wgpu::TextureViewDimension::D2,
    }
}

/// The compute pipeline of `stage` (built once per device) and a bind group of `entries`
/// bound to `resources`.
pub(crate) fn pipeline(
    ctx: &GpuContext,
    stage: &'static str,
    entries: &[wgpu::BindGroupLayoutEntry],
    resources: Vec<wgpu::BindingResource<'_>>,
) -> (wgpu::ComputePipeline, wgpu::BindGroup) {
    specialised(ctx, stage, &[], entries, resources)
}

/// `pipeline` with the shader's pipeline-overridable `constants` set (built once per device for
/// each set of values).
pub(crate) fn specialised(
    ctx: &GpuContext,
    stage: &'static str,
    constants: &[(&str, f64)],
    entries: &[wgpu::BindGroupLayoutEntry],
    resources: Vec<wgpu::BindingResource<'_>>,
) -> (wgpu::ComputePipeline, wgpu::BindGroup) {
    let device = &ctx.device;
    let key = format!("{stage} {constants:?}");
    let (bgl, pipeline) = ctx.pipeline(key, stage, entries, |bgl| {
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(stage),
            bind_group_layouts: &[Some(bgl)],
            immediate_size: 0,
        });
        let module = create_module(device, stage);
        device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(stage),
            layout: Some(&layout),
            module: &module,
            entry_point: Some("main"),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            cache: None,
        })
    });
    let bind_entries: Vec<wgpu::BindGroupEntry> = entries
        .iter()
        .zip(resources)
        .map(|(e, resource)| wgpu::BindGroupEntry { binding: e.binding, resource })
        .collect();
    let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(stage),
        layout: &bgl,
        entries: &bind_entries,
    });
    (pipeline, bind_group)
}

pub(crate) fn storage_buffer(device: &wgpu::Device, label: &str, contents: &[u8]) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
    })
}

/// The palette as the shaders' uniform array of vec4s holds it (the last one padded).
fn padded_palette(palette: &[u32]) -> Vec<u32> {
    let mut words = palette.to_vec();
    words.resize(PALETTE_VEC4S as usize * 4, 0);
    words
}

/// A uniform buffer the staging belt fills.
fn uniform_buffer(device: &wgpu::Device, label: &str, size: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    })
}

pub(crate) fn image_texture(device: &wgpu::Device, size: u32) -> wgpu::Texture {
    device.create_texture(&wgpu::TextureDescriptor {
        label: Some("ppi image"),
        size: wgpu::Extent3d { width: size, height: size, depth_or_array_layers: 1 },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: IMAGE_FORMAT,
        usage: wgpu::TextureUsages::STORAGE_BINDING
            | wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        // A caller may view it as Rgba8UnormSrgb, so sampling decodes the gamma for it.
        view_formats: &[wgpu::TextureFormat::Rgba8UnormSrgb],
    })
}

/// Rows of the pixel table's texture (`ANGLE_TEXELS_ACROSS` texels each, four angles a texel).
fn angle_rows(table: &PixelTable) -> u32 {
    (table.angles.len() as u32 / 4).div_ceil(ANGLE_TEXELS_ACROSS)
}

/// The pixel table as scan_convert reads it (`ANGLE_TEXELS_ACROSS`), its last row padded.
fn angle_texture(ctx: &GpuContext, table: &PixelTable) -> wgpu::Texture {
    let rows = angle_rows(table);
    let whole = (4 * ANGLE_TEXELS_ACROSS * rows) as usize;
    // The table itself where it fills its last row (a multiple of 16 tiles, as at 2048²); a
    // copy of the table's size at display creation otherwise.
    let texels: Cow<[u32]> = if table.angles.len() == whole {
        Cow::Borrowed(&table.angles)
    } else {
        let mut padded = table.angles.clone();
        padded.resize(whole, 0);
        Cow::Owned(padded)
    };
    ctx.device.create_texture_with_data(
        &ctx.queue,
        &wgpu::TextureDescriptor {
            label: Some("pixel table"),
            size: wgpu::Extent3d { width: ANGLE_TEXELS_ACROSS, height: rows, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba32Uint,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        },
        wgpu::util::TextureDataOrder::LayerMajor,
        cast_slice(&texels),
    )
}

impl GpuBackend {
    /// The buffers, texture and pipelines of a display; an error (never a panic) when they
    /// exceed the device's limits or the device refuses them.
    pub fn new(
        ctx: &GpuContext,
        params: Params,
        ring_capacity: u32,
        max_batch: u32,
        table: &PixelTable,
        palette: &[u32],
    ) -> Result<Self, GpuError> {
        check_limits(&ctx.device, &params, ring_capacity, table)?;
        let scope = ErrorScope::push(&ctx.device);
        let device = &ctx.device;
        let size = params.size;
        // A job a sweep, the pending one, and slot 0's copy (`Planner::push_job`).
        let max_jobs = max_batch + 2;
        let max_sectors = Planner::sector_capacity(max_batch);
        let max_tiles = Planner::tile_capacity(table);
        let max_luts = Planner::lut_capacity(max_batch);
        let max_dispatches = Planner::dispatch_capacity(max_batch, table);
        let alignment = device.limits().min_uniform_buffer_offset_alignment.max(16) as u64;
        let group_stride = (size_of::<Group>() as u64).next_multiple_of(alignment);

        let params_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("params"),
            contents: bytes_of(&params),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let zeros = |n: usize| vec![0u8; n.max(4)];
        // Read by despeckle as a storage buffer or through a uniform window (despeckle.wgsl).
        let raw_bytes = crate::layout::raw_ring_words(&params, ring_capacity) * 4;
        let raw_window = crate::layout::raw_window_slots(&params).is_some();
        let raw = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("raw ring"),
            contents: &zeros(raw_bytes),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        // Written by despeckle, read by scan_convert as a uniform window.
        let despeckled = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("despeckled ring"),
            contents: &zeros(crate::layout::despeckled_words(&params) * 4),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_SRC,
        });
        // Each group's jobs at an aligned offset (at worst a group a job), and a whole window
        // past the last, so its binding stays inside the buffer.
        let job_slots = JOB_STEP * max_jobs + DESPECKLE_JOBS;
        let jobs = uniform_buffer(device, "jobs", (job_slots as usize * size_of::<DespeckleJob>()) as u64);
        let sectors = uniform_buffer(device, "sectors", max_sectors as u64 * size_of::<Sector>() as u64);
        let groups = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("groups"),
            size: group_stride * max_dispatches as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // Whole windows, so the last table's binding stays inside the buffer.
        let lut_words = max_luts + LUT_BINS;
        let luts = uniform_buffer(device, "sector lookup tables", lut_words as u64 * 4);
        let tiles = uniform_buffer(device, "tiles", max_tiles as u64 * size_of::<TileWork>() as u64);
        let angles = angle_texture(ctx, table).create_view(&Default::default());
        let raster = storage_buffer(device, "raster", &zeros((size * size * 4) as usize));
        let ground = storage_buffer(device, "ground memory", &zeros(crate::layout::ground_words(&params) * 4));
        let palette_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("palette"),
            contents: cast_slice(&padded_palette(palette)),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let texture = image_texture(device, size);
        let view = texture.create_view(&Default::default());

        let despeckle = despeckle_pipelines(ctx, &params, raw_window, [&params_buf, &jobs, &raw, &despeckled]);
        // Interpolation, motion and trails on or off as pipeline constants (scan_convert.wgsl
        // says why): a pipeline with trails and one without, `record` binding the one the
        // params' trails ask for.
        let scan_convert = [false, true].map(|trails| {
            specialised(
                ctx,
                "scan_convert",
                &[
                    ("SCAN_INTERP", params.interp as f64),
                    ("SCAN_MOTION", params.motion as f64),
                    ("SCAN_TRAILS", trails as u32 as f64),
                ],
                &[
                    layout_entry(0, uniform(false)),
                    layout_entry(1, uniform(true)),
                    layout_entry(2, uniform(true)),
                    layout_entry(3, uniform(true)),
                    layout_entry(4, angle_binding()),
                    layout_entry(5, uniform(true)),
                    layout_entry(6, storage(false)),
                    layout_entry(7, storage(false)),
                    layout_entry(8, uniform(false)),
                    layout_entry(9, image_binding()),
                    layout_entry(10, uniform(true)),
                    layout_entry(11, uniform(true)),
                ],
                vec![
                    params_buf.as_entire_binding(),
                    window(&groups, size_of::<Group>()),
                    window(&sectors, GROUP_SECTORS as usize * size_of::<Sector>()),
                    window(&tiles, DISPATCH_TILES as usize * size_of::<TileWork>()),
                    wgpu::BindingResource::TextureView(&angles),
                    window(&despeckled, DESPECKLED_WINDOW_WORDS as usize * 4),
                    raster.as_entire_binding(),
                    ground.as_entire_binding(),
                    palette_buf.as_entire_binding(),
                    wgpu::BindingResource::TextureView(&view),
                    window(&luts, LUT_BINS as usize * 4),
                    window(&despeckled, DESPECKLED_WINDOW_WORDS as usize * 4),
                ],
            )
        });
        let colorize = pipeline(
            ctx,
            "colorize",
            // No pixel table: a repaint reads no angle.
            &[
                layout_entry(0, uniform(false)),
                layout_entry(6, storage(true)),
                layout_entry(8, uniform(false)),
                layout_entry(9, image_binding()),
            ],
            vec![
                params_buf.as_entire_binding(),
                raster.as_entire_binding(),
                palette_buf.as_entire_binding(),
                wgpu::BindingResource::TextureView(&view),
            ],
        );
        let motion = pipeline(
            ctx,
            "motion",
            &[
                layout_entry(0, uniform(false)),
                layout_entry(6, storage(false)),
                layout_entry(7, storage(false)),
                layout_entry(8, uniform(false)),
                layout_entry(9, image_binding()),
            ],
            vec![
                params_buf.as_entire_binding(),
                raster.as_entire_binding(),
                ground.as_entire_binding(),
                palette_buf.as_entire_binding(),
                wgpu::BindingResource::TextureView(&view),
            ],
        );
        let backend = GpuBackend {
            device: ctx.device.clone(),
            queue: ctx.queue.clone(),
            adapter: ctx.adapter_info.name.clone(),
            params,
            params_buf,
            size,
            ring_capacity,
            max_jobs,
            raw_window,
            max_sectors,
            max_tiles,
            max_luts,
            grid: table.grid(),
            group_stride,
            raw,
            jobs,
            sectors,
            tiles,
            groups,
            luts,
            despeckled,
            raster,
            palette: palette_buf,
            texture,
            belt: wgpu::util::StagingBelt::new(ctx.device.clone(), 1 << 20),
            despeckle,
            scan_convert,
            colorize,
            motion,
            error: None,
            recall_pending: false,
        };
        scope.pop("creating the display")?;
        Ok(backend)
    }

    /// Uploads the batch's new data and encodes its passes; does not wait for the GPU. An
    /// error the device reports is kept for `take_error`.
    pub fn execute(&mut self, plan: &BatchPlan) {
        let device = self.device.clone();
        if let Err(e) = scoped(&device, "drawing a batch", || self.encode_batch(plan)) {
            self.error.get_or_insert(e);
        }
    }

    /// The first error the device reported since the last call.
    pub fn take_error(&mut self) -> Option<GpuError> {
        self.error.take()
    }

    fn encode_batch(&mut self, plan: &BatchPlan) {
        let mut encoder = self.begin("batch");
        self.record(&mut encoder, plan);
        self.submit(encoder);
    }

    /// Records batches into the caller's `encoder`: `begin_encoding`, then `encode` for each
    /// batch, then `end_encoding`; the caller submits the encoder before its next call on this
    /// backend (which takes the upload buffers back then).
    pub fn begin_encoding(&mut self) {
        self.recall();
    }

    /// One batch's uploads and passes, into the caller's encoder (see `begin_encoding`).
    pub fn encode(&mut self, encoder: &mut wgpu::CommandEncoder, plan: &BatchPlan) {
        let device = self.device.clone();
        if let Err(e) = scoped(&device, "recording a batch", || self.record(encoder, plan)) {
            self.error.get_or_insert(e);
        }
    }

    /// The batches recorded are ready for the caller's submission.
    pub fn end_encoding(&mut self) {
        self.belt.finish();
        self.recall_pending = true;
    }

    /// Takes back the upload buffers of batches recorded into a caller's encoder (submitted
    /// by now).
    fn recall(&mut self) {
        if std::mem::take(&mut self.recall_pending) {
            self.belt.recall();
        }
    }

    fn record(&mut self, encoder: &mut wgpu::CommandEncoder, plan: &BatchPlan) {
        assert!(
            plan.jobs.len() as u32 <= self.max_jobs
                && plan.job_groups.len() as u32 <= self.max_jobs
                && plan.sectors.len() as u32 <= self.max_sectors
                && plan.tiles.len() as u32 <= self.max_tiles
                && plan.luts.len() as u32 <= self.max_luts,
            "planner bounds"
        );
        let bytes = self.params.sweep_words as u64 * 4;
        for run in &plan.uploads {
            self.stage(encoder, Target::Raw, run.slot as u64 * bytes, cast_slice(&run.words));
        }
        let despeckles = self.stage_jobs(encoder, plan);
        self.stage_sectors(encoder, plan);
        {
            let mut pass = encoder
                .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("batch"), timestamp_writes: None });
            let (_, despeckle, despeckle_bind) = self.despeckle_for(plan.ring_samples);
            for d in despeckles {
                // The sweeps' window of the raw ring (from slot 0 where despeckle reads the
                // storage buffer instead, so the binding stays inside the buffer).
                let raw_base = if self.raw_window { d.raw_base } else { 0 };
                let offset = [d.first_job * size_of::<DespeckleJob>() as u32, raw_base * bytes as u32];
                pass.set_pipeline(despeckle);
                pass.set_bind_group(0, despeckle_bind, &offset);
                pass.dispatch_workgroups(self.params.slot_words.div_ceil(WORKGROUP), d.job_count, 1);
            }
            for (i, g) in plan.groups.iter().enumerate() {
                let offset = [
                    (i as u64 * self.group_stride) as u32,
                    g.first_sector * size_of::<Sector>() as u32,
                    g.first_tile * size_of::<TileWork>() as u32,
                    // The group's windows of the despeckled ring: from its first slot, and (binding
                    // 11, after the lookup table) from the next.
                    despeckled_slot(&self.params, g.first_slot) * 4,
                    g.first_lut * 4,
                    despeckled_slot(&self.params, g.first_slot + 1) * 4,
                ];
                if g.tile_count == 0 {
                    continue;
                }
                let (pipeline, bind_group) = &self.scan_convert[(self.params.trails != 0) as usize];
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, bind_group, &offset);
                pass.dispatch_workgroups(g.tile_count, 1, 1);
            }
        }
    }

    /// Despeckle's pipeline for a batch whose rings take at most `ring_samples` samples each:
    /// the one unrolled to the fewest that are enough, or the loop past them all.
    fn despeckle_for(&self, ring_samples: u32) -> &(u32, wgpu::ComputePipeline, wgpu::BindGroup) {
        let unrolled = self.despeckle.iter().find(|d| d.0 >= ring_samples.max(1));
        unrolled.unwrap_or(&self.despeckle[RING_SAMPLES_UNROLLED.len()])
    }

    /// New shader constants (trails switched); the next batch runs with them.
    pub fn set_params(&mut self, params: Params) {
        let constants = |p: &Params| (p.n1, p.n2, p.despeckle_mode, p.interp, p.motion);
        assert_eq!(constants(&params), constants(&self.params), "the pipelines' constants");
        self.params = params;
        self.queue.write_buffer(&self.params_buf, 0, bytes_of(&params));
    }

    /// Own ship moved (the params' offsets changed): the motion pass, before the next batch.
    pub fn moved(&mut self, params: Params) {
        self.set_params(params);
        let device = self.device.clone();
        let result = scoped(&device, "moving own ship", || {
            let mut encoder = self.begin("motion");
            {
                let mut pass = encoder
                    .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("motion"), timestamp_writes: None });
                pass.set_pipeline(&self.motion.0);
                pass.set_bind_group(0, &self.motion.1, &[]);
                let n = self.size.div_ceil(16);
                pass.dispatch_workgroups(n, n, 1);
            }
            self.submit(encoder);
        });
        if let Err(e) = result {
            self.error.get_or_insert(e);
        }
    }

    /// Uploads a palette and repaints every pixel with it (colorize only).
    pub fn recolor(&mut self, palette: &[u32]) {
        let device = self.device.clone();
        if let Err(e) = scoped(&device, "recolouring", || self.encode_recolor(palette)) {
            self.error.get_or_insert(e);
        }
    }

    fn encode_recolor(&mut self, palette: &[u32]) {
        let mut encoder = self.begin("recolor");
        self.stage(&mut encoder, Target::Palette, 0, cast_slice(&padded_palette(palette)));
        {
            let mut pass = encoder
                .begin_compute_pass(&wgpu::ComputePassDescriptor { label: Some("recolor"), timestamp_writes: None });
            pass.set_pipeline(&self.colorize.0);
            pass.set_bind_group(0, &self.colorize.1, &[]);
            pass.dispatch_workgroups(self.grid.0, self.grid.1, 1);
        }
        self.submit(encoder);
    }

    fn begin(&mut self, label: &str) -> wgpu::CommandEncoder {
        self.recall();
        // Lets the staging belt take back the chunks of batches the GPU has finished.
        let _ = self.device.poll(wgpu::PollType::Poll);
        self.device.create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some(label) })
    }

    fn submit(&mut self, encoder: wgpu::CommandEncoder) {
        self.belt.finish();
        self.queue.submit([encoder.finish()]);
        self.belt.recall();
    }

    /// Copies `data` into a buffer through the staging belt, in the encoder's order. (Through
    /// `queue.write_buffer` every write had a fresh staging buffer, whose page faults cost
    /// lavapipe more CPU per batch than the shaders did.)
    fn stage(&mut self, encoder: &mut wgpu::CommandEncoder, target: Target, offset: u64, data: &[u8]) {
        let Some(size) = wgpu::BufferSize::new(data.len() as u64) else {
            return;
        };
        let buffer = match target {
            Target::Raw => &self.raw,
            Target::Jobs => &self.jobs,
            Target::Sectors => &self.sectors,
            Target::Luts => &self.luts,
            Target::Tiles => &self.tiles,
            Target::Groups => &self.groups,
            Target::Palette => &self.palette,
        };
        self.belt.write_buffer(encoder, buffer, offset, size).copy_from_slice(data);
    }

    /// The jobs of a plan, each group's (at most `DESPECKLE_JOBS` a dispatch) from an aligned
    /// offset; returns the despeckle dispatches, their first job counted in the staged list.
    fn stage_jobs(&mut self, encoder: &mut wgpu::CommandEncoder, plan: &BatchPlan) -> Vec<JobGroup> {
        let mut staged = Vec::with_capacity(plan.jobs.len() + JOB_STEP as usize * plan.job_groups.len());
        let mut dispatches = Vec::with_capacity(plan.job_groups.len());
        for g in &plan.job_groups {
            let jobs = &plan.jobs[g.first_job as usize..(g.first_job + g.job_count) as usize];
            for chunk in jobs.chunks(DESPECKLE_JOBS as usize) {
                staged.resize(staged.len().next_multiple_of(JOB_STEP as usize), DespeckleJob::zeroed());
                let first_job = staged.len() as u32;
                dispatches.push(JobGroup { first_job, job_count: chunk.len() as u32, raw_base: g.raw_base });
                staged.extend_from_slice(chunk);
            }
        }
        self.stage(encoder, Target::Jobs, 0, cast_slice(&staged));
        dispatches
    }

    /// The sector, tile and group lists of a plan (each group at its dynamic-offset stride).
    fn stage_sectors(&mut self, encoder: &mut wgpu::CommandEncoder, plan: &BatchPlan) {
        self.stage(encoder, Target::Sectors, 0, cast_slice(&plan.sectors));
        self.stage(encoder, Target::Tiles, 0, cast_slice(&plan.tiles));
        let mut staged = vec![0u8; self.group_stride as usize * plan.groups.len()];
        for (i, g) in plan.groups.iter().enumerate() {
            let at = i * self.group_stride as usize;
            staged[at..at + size_of::<Group>()].copy_from_slice(bytes_of(g));
        }
        self.stage(encoder, Target::Groups, 0, &staged);
        self.stage(encoder, Target::Luts, 0, cast_slice(&plan.luts));
    }

    pub fn adapter_name(&self) -> &str {
        &self.adapter
    }

    /// The display texture (Rgba8Unorm, sRGB-encoded values), for a caller to sample.
    pub fn texture(&self) -> &wgpu::Texture {
        &self.texture
    }

    pub fn read_image(&self) -> Result<RgbaImage, GpuError> {
        readback::read_texture(&self.device, &self.queue, &self.texture, self.size)
    }

    /// Raster words, row-major (bit 8 = data, bits 0–7 amplitude).
    pub fn read_raster(&self) -> Result<Vec<u32>, GpuError> {
        let bytes = readback::read_buffer(&self.device, &self.queue, &self.raster, (self.size * self.size * 4) as u64)?;
        Ok(cast_slice(&bytes).to_vec())
    }

    /// The despeckled ring, slot-major, a ring a byte.
    pub fn read_despeckled(&self) -> Result<Vec<u8>, GpuError> {
        let bytes = readback::read_buffer(&self.device, &self.queue, &self.despeckled, self.despeckled.size())?;
        Ok(crate::layout::despeckled_rings(&self.params, self.ring_capacity, cast_slice(&bytes)))
    }

    /// Blocks until the submitted batches are done.
    pub fn wait(&self) -> Result<(), GpuError> {
        super::context::wait(&self.device)
    }
}
