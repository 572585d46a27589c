//! CPU reference backend: the same stages as shaders/, one file each, written to read side by
//! side with the WGSL (index loops, same binding order, same integer arithmetic). A dispatch's
//! workgroups run on all cores (rayon) over shared words (`words.rs`), as on a GPU: no two
//! write one word, so the picture is the same bit for bit in any order. The raster's and the
//! picture's rows lie a few words further apart than the GPU's (`pitch.rs` says why); what the
//! backend hands out has the GPU's layout.
//!
//! It is the source of the golden images and the `--backend cpu` renderer.

pub mod colorize;
pub mod despeckle;
#[cfg(feature = "sim")]
pub(crate) mod full_redraw;
pub mod motion;
pub(crate) mod pitch;
pub mod place;
pub(crate) mod prefetch;
pub mod pulse_pair;
pub mod scan_convert;
pub mod tile;
pub(crate) mod tile_order;
pub mod words;

use crate::layout::Params;
use crate::plan::BatchPlan;
use crate::raster::PixelTable;
use image::RgbaImage;
use words::Words;

/// The CPU backend's buffers: the same ones the GPU backend allocates, but for the raster's and
/// the picture's padded rows.
pub(crate) struct CpuBackend {
    params: Params,
    ring_capacity: u32,
    raw: Vec<u32>,
    despeckled: Words,
    /// Raster words, rows `pitch::row_pitch` apart (as the picture's).
    raster: Words,
    /// True trails' ground memory (size² cells, wrapping; not padded).
    ground: Words,
    palette: Box<colorize::Palette>,
    /// The tiles' pixels in the order scan conversion draws them.
    order: tile_order::TileOrder,
    /// Whether scan conversion may draw eight pixels at a time (`scan_convert::simd`): always,
    /// but for the test that compares it with the scalar loop.
    simd: bool,
    /// The picture, a pixel a word (RGBA8, low byte first), rows `pitch::row_pitch` apart.
    image: Words,
}

impl CpuBackend {
    pub(crate) fn new(params: Params, ring_capacity: u32, palette: Vec<u32>, table: &PixelTable) -> Self {
        let (size, pitch) = (params.size, pitch::row_pitch(params.size));
        CpuBackend {
            params,
            ring_capacity,
            raw: vec![0; crate::layout::raw_ring_words(&params, ring_capacity)],
            despeckled: Words::zeroed(crate::layout::despeckled_words(&params)),
            raster: Words::zeroed((size * pitch) as usize),
            ground: Words::zeroed(crate::layout::ground_words(&params)),
            palette: colorize::palette_table(&palette),
            order: tile_order::TileOrder::new(&params, table),
            simd: true,
            image: Words::zeroed((size * pitch) as usize),
        }
    }

    pub fn execute(&mut self, plan: &BatchPlan) {
        let words = self.params.sweep_words as usize;
        for upload in &plan.uploads {
            let base = upload.slot as usize * words;
            self.raw[base..base + upload.words.len()].copy_from_slice(&upload.words);
        }
        despeckle::despeckle(&self.params, &plan.jobs, &self.raw, &self.despeckled);
        for group in &plan.groups {
            scan_convert::scan_convert(&scan_convert::Bindings {
                params: &self.params,
                group,
                sectors: &plan.sectors[group.first_sector as usize..],
                tiles: &plan.tiles[group.first_tile as usize..],
                lut: &plan.luts[group.first_lut as usize..(group.first_lut + group.lut_bins) as usize],
                order: &self.order,
                simd: self.simd,
                despeckled: self.windows(group.first_slot),
                raster: &self.raster,
                ground: &self.ground,
                palette: &self.palette,
                image: &self.image,
            });
        }
    }

    /// The despeckled ring's windows of a group from `first_slot`, as the GPU binds them.
    fn windows(&self, first_slot: u32) -> scan_convert::Windows<'_> {
        let at = |slot| crate::layout::despeckled_slot(&self.params, slot);
        scan_convert::Windows { words: &self.despeckled, even: at(first_slot), odd: at(first_slot + 1) }
    }

    /// Own ship moved (the params' offsets changed): the motion pass.
    pub fn moved(&mut self, params: Params) {
        self.params = params;
        motion::motion(&self.params, &self.raster, &self.ground, &self.palette, &self.image);
    }

    /// Colour only, every pixel (after a palette change).
    pub fn recolor(&mut self, table: &PixelTable) {
        colorize::colorize(&self.params, table, &self.raster, &self.palette, &self.image);
    }

    pub fn set_params(&mut self, params: Params) {
        self.params = params;
    }

    pub fn set_palette(&mut self, palette: Vec<u32>) {
        self.palette = colorize::palette_table(&palette);
    }

    pub fn image(&self) -> RgbaImage {
        let size = self.params.size;
        let bytes = pitch::unpitched(&self.image, size).into_iter().flat_map(u32::to_le_bytes).collect();
        RgbaImage::from_raw(size, size, bytes).expect("a size² image holds size² pixels")
    }

    /// The despeckled ring, slot-major, a ring a byte.
    pub fn despeckled(&self) -> Vec<u8> {
        crate::layout::despeckled_rings(&self.params, self.ring_capacity, &self.despeckled.to_vec())
    }

    /// Raster words (bit 8 = data, bits 0–7 amplitude), row-major: for tests and measurement.
    pub fn raster(&self) -> Vec<u32> {
        pitch::unpitched(&self.raster, self.params.size)
    }
}

#[cfg(all(test, feature = "sim"))]
mod tests {
    use crate::config::Motion;
    use crate::{Interpolation, PaletteKind, Ppi, PpiConfig, Scenario, Simulator};

    /// The SIMD pixel loop draws what the scalar loop draws, bit for bit: the bench scene (land,
    /// sea clutter, a target, noise) over a rotation and a half, every fifth sweep cut to two
    /// thirds of its range (so a sector's two sweeps reach different rings), at each
    /// interpolation, at a display range equal to the radar's, shorter (rings magnified) and
    /// longer (outer rings with no data), at a size that is not a multiple of the tile, and in
    /// true motion with own ship off centre (tiles the SIMD loop draws next to tiles over the
    /// raster's edge, which the scalar loop draws).
    #[test]
    fn the_simd_loop_draws_what_the_scalar_loop_draws() {
        if !super::scan_convert::simd_available() {
            eprintln!("this CPU has no SIMD loop (x86-64 with AVX2): nothing to compare the scalar loop with");
            return;
        }
        let scenario = Scenario::parse(include_str!("../../assets/scenarios/bench.toml")).expect("the bench scene");
        let mut sim = Simulator::new(scenario);
        let per = sim.sweeps_per_rotation();
        let mut sweeps = sim.take(per + per / 2);
        let samples = sweeps[0].amplitude.len() as u32;
        for sweep in sweeps.iter_mut().step_by(5) {
            sweep.amplitude.truncate(2 * samples as usize / 3);
            sweep.range_m *= 2.0 / 3.0;
        }
        let centred = [(512, 3000.0), (777, 1200.0), (640, 4500.0)].map(|(size, range)| (size, range, [0, 0]));
        let off_centre = [[-7, 3], [37, -21], [-200, 150], [150, 0]].map(|origin| (300, 2000.0, origin));
        for interpolation in [Interpolation::Linear, Interpolation::Hold, Interpolation::Average] {
            for &(size, range_m, origin) in centred.iter().chain(&off_centre) {
                let mut config = PpiConfig::new(size, range_m, samples);
                config.palette = PaletteKind::Night;
                config.interpolation = interpolation;
                config.motion = if origin == [0, 0] { Motion::Relative } else { Motion::True };
                let draw = |simd: bool| {
                    let mut ppi = Ppi::new_cpu(config.clone()).expect("a valid display");
                    ppi.cpu_mut().expect("a CPU display").simd = simd;
                    ppi.set_motion(origin, [0, 0]);
                    ppi.push(&sweeps);
                    (ppi.raster().expect("the raster"), ppi.image().expect("the picture"))
                };
                let (raster, image) = draw(true);
                let drawn = raster.iter().filter(|&&w| w & crate::layout::RASTER_VALID != 0).count();
                let case = format!("{interpolation:?} {size} own ship at {origin:?}");
                assert!(drawn > (size * size / 16) as usize, "{case}: {drawn} pixels drawn");
                let (scalar_raster, scalar_image) = draw(false);
                assert!(raster == scalar_raster, "{case}: the rasters differ");
                assert!(image == scalar_image, "{case}: the pictures differ");
            }
        }
    }
}
