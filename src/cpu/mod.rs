//! CPU reference backend: the same stages as shaders/, one file each, written to read side by
//! side with the WGSL (index loops, same binding order, same integer arithmetic).
//!
//! It is the source of the golden images and the `--backend cpu` renderer.

pub mod chunk;
pub mod colorize;
pub mod despeckle;
#[cfg(feature = "sim")]
pub(crate) mod full_redraw;
pub mod pulse_pair;
pub mod scan_convert;

use crate::layout::Params;
use crate::plan::BatchPlan;
use crate::raster::PixelTable;
use image::RgbaImage;

/// The CPU backend's buffers: the same ones the GPU backend allocates.
pub(crate) struct CpuBackend {
    params: Params,
    raw: Vec<u32>,
    despeckled: Vec<u32>,
    raster: Vec<u32>,
    palette: Vec<u32>,
    image: RgbaImage,
}

impl CpuBackend {
    pub fn new(params: Params, ring_capacity: u32, palette: Vec<u32>) -> Self {
        let size = params.size;
        CpuBackend {
            params,
            raw: vec![0; (ring_capacity * params.sweep_words) as usize],
            despeckled: vec![0; (ring_capacity * params.rings) as usize],
            raster: vec![0; (size * size) as usize],
            palette,
            image: RgbaImage::new(size, size),
        }
    }

    pub fn execute(&mut self, table: &PixelTable, plan: &BatchPlan) {
        let words = self.params.sweep_words as usize;
        for upload in &plan.uploads {
            let base = upload.slot as usize * words;
            self.raw[base..base + upload.words.len()].copy_from_slice(&upload.words);
        }
        despeckle::despeckle(&self.params, &plan.jobs, &self.raw, &mut self.despeckled);
        for group in &plan.groups {
            scan_convert::scan_convert(
                &self.params,
                group,
                &plan.sectors,
                &plan.chunks,
                table,
                &self.despeckled,
                &mut self.raster,
                &self.palette,
                &mut self.image,
            );
        }
    }

    /// Colour only, over the plan's sectors (after a palette change).
    pub fn recolor(&mut self, table: &PixelTable, plan: &BatchPlan) {
        for group in &plan.groups {
            colorize::colorize(
                &self.params,
                group,
                &plan.sectors,
                &plan.chunks,
                table,
                &self.raster,
                &self.palette,
                &mut self.image,
            );
        }
    }

    pub fn set_params(&mut self, params: Params) {
        self.params = params;
    }

    pub fn set_palette(&mut self, palette: Vec<u32>) {
        self.palette = palette;
    }

    pub fn image(&self) -> RgbaImage {
        self.image.clone()
    }

    /// The despeckled ring, slot-major.
    pub fn despeckled(&self) -> &[u32] {
        &self.despeckled
    }

    /// Raster words (bit 8 = data, bits 0–7 amplitude), row-major: for tests and measurement.
    pub fn raster(&self) -> &[u32] {
        &self.raster
    }
}
