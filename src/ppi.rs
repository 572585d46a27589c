//! `Ppi`: one display. Sweeps in, a raster out, on the GPU or the CPU reference.
//!
//! Long-lived state (config, pixel table, planner, backend buffers) is built once; each call to
//! `push` plans and runs batches of at most `max_batch` sweeps.

use crate::config::{Motion, PaletteKind, PpiConfig};
use crate::cpu::CpuBackend;
use crate::gpu::{GpuBackend, GpuContext, GpuError};
use crate::layout::Params;
use crate::palette::palette_with_gain;
pub use crate::plan::SweepCounters;
use crate::plan::{BatchPlan, Planner};
use crate::raster::{PixelTable, RasterGeometry};
use crate::sweep::Sweep;
use image::RgbaImage;

/// The largest ground displacement `set_motion` takes, pixels: a pixel index plus it, and
/// the difference of two, stay inside i32.
const GROUND_LIMIT_PX: i32 = 1 << 29;

/// Why a display could not be built or changed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PpiError {
    /// A setting out of range; the message names it.
    #[error("{0}")]
    Config(String),
    /// The GPU refused (beyond its limits, out of memory, a validation error).
    #[error(transparent)]
    Gpu(#[from] GpuError),
}

/// Which backend a display runs on.
pub(crate) enum Backend {
    Cpu(Box<CpuBackend>),
    Gpu(Box<GpuBackend>),
}

/// One display: sweeps in, a raster and its picture out, on the GPU or the CPU reference.
pub struct Ppi {
    config: PpiConfig,
    table: PixelTable,
    planner: Planner,
    backend: Backend,
    /// The shader constants now (own ship's offsets included).
    params: Params,
}

/// The shader constants for a configuration.
pub(crate) fn params(config: &PpiConfig) -> Params {
    let slot_words = crate::layout::slot_words(config.size / 2);
    Params {
        samples: config.samples,
        sweep_words: crate::layout::raw_slot_words(config.samples),
        size: config.size,
        interp: config.interpolation.code(),
        despeckle_mode: config.despeckle.mode(),
        threshold: config.despeckle.threshold as u32,
        n1: config.despeckle.n1,
        n2: config.despeckle.n2,
        rings: config.size / 2,
        slot_words,
        odd_slots: crate::layout::despeckled_half_words(slot_words, Planner::ring_capacity(config)),
        trails: config.trails_code(),
        motion: config.motion.code(),
        // Own ship at the centre until `Ppi::set_motion` moves it.
        ..bytemuck::Zeroable::zeroed()
    }
}

impl Ppi {
    /// A display on the CPU reference backend.
    pub fn new_cpu(config: PpiConfig) -> Result<Self, PpiError> {
        config.validate().map_err(PpiError::Config)?;
        let table = PixelTable::new(&geometry(&config));
        let backend = Backend::Cpu(Box::new(CpuBackend::new(
            params(&config),
            Planner::ring_capacity(&config),
            palette_with_gain(config.palette, config.gain_threshold),
            &table,
        )));
        Ok(Self::with_backend(config, table, backend))
    }

    /// A display on the GPU.
    pub fn new_gpu(config: PpiConfig, ctx: &GpuContext) -> Result<Self, PpiError> {
        config.validate().map_err(PpiError::Config)?;
        let table = PixelTable::new(&geometry(&config));
        let backend = GpuBackend::new(
            ctx,
            params(&config),
            Planner::ring_capacity(&config),
            config.max_batch,
            &table,
            &palette_with_gain(config.palette, config.gain_threshold),
        )?;
        Ok(Self::with_backend(config, table, Backend::Gpu(Box::new(backend))))
    }

    fn with_backend(config: PpiConfig, table: PixelTable, backend: Backend) -> Self {
        let params = params(&config);
        // The GPU reads a group's despeckled sweeps through a uniform window; the CPU twin's
        // window is the rest of the ring, so its groups are not cut into more dispatches.
        let window_slots = match backend {
            Backend::Cpu(_) => u32::MAX,
            Backend::Gpu(_) => crate::layout::window_slots(&params),
        };
        Ppi { planner: Planner::new(&config, window_slots), params, config, table, backend }
    }

    /// The CPU backend, for the CPU's own tests.
    #[cfg(test)]
    pub(crate) fn cpu_mut(&mut self) -> Option<&mut CpuBackend> {
        match &mut self.backend {
            Backend::Cpu(cpu) => Some(cpu),
            Backend::Gpu(_) => None,
        }
    }

    /// Own ship's place for true motion and true trails (`PpiConfig::motion`): `origin_px`,
    /// where the radar's origin is drawn, in pixels from the raster's centre (x right, y down;
    /// true motion), and `ground_px`, own ship's displacement over the ground in pixels (x
    /// east, y south in the picture's frame; true trails). A move of a pixel or more runs the
    /// motion pass (true motion blanks what the radar no longer covers; true trails forget the
    /// ground that came into view) before the next sweep is drawn. Relative motion ignores
    /// both. Origins farther off than the raster's size are held at that, displacements
    /// beyond ±2²⁹ px (so the shaders' pixel and difference arithmetic cannot overflow).
    pub fn set_motion(&mut self, origin_px: [i32; 2], ground_px: [i32; 2]) {
        let limit = self.config.size as i32;
        let origin = match self.config.motion {
            Motion::True => origin_px.map(|v| v.clamp(-limit, limit)),
            _ => [0, 0],
        };
        let ground = match self.config.motion {
            Motion::TrueTrails => ground_px.map(|v| v.clamp(-GROUND_LIMIT_PX, GROUND_LIMIT_PX)),
            _ => [0, 0],
        };
        let p = &self.params;
        if [p.origin_x, p.origin_y] == origin && [p.ground_x, p.ground_y] == ground {
            return;
        }
        let moved = Params {
            prev_origin_x: p.origin_x,
            prev_origin_y: p.origin_y,
            prev_ground_x: p.ground_x,
            prev_ground_y: p.ground_y,
            origin_x: origin[0],
            origin_y: origin[1],
            ground_x: ground[0],
            ground_y: ground[1],
            ..*p
        };
        self.params = moved;
        match &mut self.backend {
            Backend::Cpu(b) => b.moved(moved),
            Backend::Gpu(b) => b.moved(moved),
        }
    }

    /// Where the radar's origin (own ship) is drawn, pixels from the raster's centre (x right,
    /// y down): off the centre only in true motion.
    pub fn origin_px(&self) -> [i32; 2] {
        [self.params.origin_x, self.params.origin_y]
    }

    /// The settings it draws with.
    pub fn config(&self) -> &PpiConfig {
        &self.config
    }

    /// Its size and scale (where a range and bearing fall on the picture).
    pub fn geometry(&self) -> RasterGeometry {
        geometry(&self.config)
    }

    /// Feeds sweeps in arrival order. Bad ones are counted (see `counters`) and skipped.
    pub fn push(&mut self, sweeps: &[Sweep]) {
        if sweeps.is_empty() {
            return;
        }
        let (mut plan, consumed) = self.planner.plan(&self.table, sweeps);
        let mut rest = &sweeps[consumed..];
        while !rest.is_empty() {
            let (next, consumed) = self.run_planning(&plan, rest);
            (plan, rest) = (next, &rest[consumed..]);
        }
        self.run(&plan);
    }

    /// Runs a batch's plan and plans the next batch from `rest`. On the CPU reference both at
    /// once: the planner is serial, so while it plans on one core the batch's tiles take the
    /// others (rayon), where in turn a core would idle through each plan. The plans are the
    /// same, and each batch still draws after the one before, so the picture is too.
    fn run_planning(&mut self, plan: &BatchPlan, rest: &[Sweep]) -> (BatchPlan, usize) {
        let (planner, table) = (&mut self.planner, &self.table);
        match &mut self.backend {
            Backend::Cpu(b) if !plan.is_empty() => rayon::join(|| b.execute(plan), || planner.plan(table, rest)).1,
            _ => {
                self.run(plan);
                self.planner.plan(&self.table, rest)
            }
        }
    }

    /// `push`, recorded into the caller's command encoder instead of submitted: the caller
    /// orders the drawing with its own passes (a plotter's frame) and submits the encoder
    /// before its next call on this display. GPU displays only.
    pub fn push_encoded(&mut self, encoder: &mut wgpu::CommandEncoder, sweeps: &[Sweep]) -> Result<(), PpiError> {
        let Backend::Gpu(gpu) = &mut self.backend else {
            return Err(PpiError::Config("the CPU reference records into no encoder: use push".into()));
        };
        gpu.begin_encoding();
        let mut rest = sweeps;
        while !rest.is_empty() {
            let (plan, consumed) = self.planner.plan(&self.table, rest);
            if !plan.is_empty() {
                gpu.encode(encoder, &plan);
            }
            rest = &rest[consumed..];
        }
        gpu.end_encoding();
        Ok(())
    }

    /// Draws any sweep still held back (along-azimuth despeckle waits for the next sweep).
    pub fn flush(&mut self) {
        let plan = self.planner.flush(&self.table);
        self.run(&plan);
    }

    fn run(&mut self, plan: &BatchPlan) {
        if plan.is_empty() {
            return;
        }
        match &mut self.backend {
            Backend::Cpu(b) => b.execute(plan),
            Backend::Gpu(b) => b.execute(plan),
        }
    }

    /// Switches palette and recolours every pixel from the raster (no sweep is needed again).
    pub fn set_palette(&mut self, kind: PaletteKind) {
        self.config.palette = kind;
        self.recolor();
    }

    /// Sets the gain threshold (echoes below it shown as background) and recolours.
    pub fn set_gain(&mut self, threshold: u8) {
        self.config.gain_threshold = threshold;
        self.recolor();
    }

    fn recolor(&mut self) {
        let colours = palette_with_gain(self.config.palette, self.config.gain_threshold);
        match &mut self.backend {
            Backend::Cpu(b) => {
                b.set_palette(colours);
                b.recolor(&self.table);
            }
            Backend::Gpu(b) => b.recolor(&colours),
        }
    }

    /// Turns trails on (persistence in (0, 1): the share of a level kept each rotation) or
    /// off (0). Takes effect from the next sweep drawn; trails already drawn stay until their
    /// pixels are rewritten.
    pub fn set_trails(&mut self, persistence: f32) -> Result<(), PpiError> {
        let mut config = self.config.clone();
        config.trail_persistence = persistence;
        config.validate().map_err(PpiError::Config)?;
        self.config = config;
        // Own ship's offsets stay as they are.
        let p = Params { trails: self.config.trails_code(), ..self.params };
        self.params = p;
        match &mut self.backend {
            Backend::Cpu(b) => b.set_params(p),
            Backend::Gpu(b) => b.set_params(p),
        }
        Ok(())
    }

    /// What happened to the sweeps pushed so far (drawn, and skipped with why).
    pub fn counters(&self) -> SweepCounters {
        self.planner.counters()
    }

    /// Continues the counts of the display this one replaces (the engine's rebuilds).
    pub(crate) fn carry_counters(&mut self, counters: SweepCounters) {
        self.planner.set_counters(counters)
    }

    /// The first error the GPU reported while drawing since the last call (a device lost, out
    /// of memory); the picture may be incomplete from then on.
    pub fn take_error(&mut self) -> Option<GpuError> {
        match &mut self.backend {
            Backend::Cpu(_) => None,
            Backend::Gpu(b) => b.take_error(),
        }
    }

    /// The displayed image (waits for the GPU).
    pub fn image(&self) -> Result<RgbaImage, GpuError> {
        match &self.backend {
            Backend::Cpu(b) => Ok(b.image()),
            Backend::Gpu(b) => b.read_image(),
        }
    }

    /// Raster words, row-major: bit 8 = data, bits 0–7 amplitude (waits for the GPU).
    pub fn raster(&self) -> Result<Vec<u32>, GpuError> {
        match &self.backend {
            Backend::Cpu(b) => Ok(b.raster()),
            Backend::Gpu(b) => b.read_raster(),
        }
    }

    /// The despeckled sweep ring, slot-major (a byte a raster ring, `rings` a slot; 0 past a
    /// sweep's samples): for comparing stages.
    pub fn despeckled(&self) -> Result<Vec<u8>, GpuError> {
        match &self.backend {
            Backend::Cpu(b) => Ok(b.despeckled()),
            Backend::Gpu(b) => b.read_despeckled(),
        }
    }

    /// Blocks until the backend has finished all work pushed so far.
    pub fn finish(&self) -> Result<(), GpuError> {
        match &self.backend {
            Backend::Cpu(_) => Ok(()),
            Backend::Gpu(b) => b.wait(),
        }
    }

    /// "cpu" or the GPU adapter's name.
    pub fn backend_name(&self) -> String {
        match &self.backend {
            Backend::Cpu(_) => "cpu reference".into(),
            Backend::Gpu(b) => format!("gpu: {}", b.adapter_name()),
        }
    }

    /// The GPU texture the display is drawn into, when on the GPU: Rgba8Unorm holding
    /// gamma-encoded values; a view of format Rgba8UnormSrgb (with usage TEXTURE_BINDING)
    /// samples it decoded to linear.
    pub fn texture(&self) -> Option<&wgpu::Texture> {
        match &self.backend {
            Backend::Cpu(_) => None,
            Backend::Gpu(b) => Some(b.texture()),
        }
    }
}

fn geometry(config: &PpiConfig) -> RasterGeometry {
    RasterGeometry { size: config.size, display_range_m: config.display_range_m }
}
