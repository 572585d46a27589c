//! Helpers shared by the integration tests: the GPU (or a loud failure), sweep builders,
//! snapshot comparison, and scratch directories that remove themselves.
#![allow(dead_code)] // each test binary uses its own subset

pub mod damaged;

use image::RgbaImage;
use radar_ppi::gpu::GpuContext;
use radar_ppi::{PpiConfig, Sweep};
use std::path::{Path, PathBuf};

/// The GPU for a test. Without an adapter the test is skipped, unless RADAR_PPI_REQUIRE_GPU=1
/// (CI), where it fails: "skipped" must never pass for "ran".
pub fn gpu() -> Option<GpuContext> {
    match GpuContext::new() {
        Ok(ctx) => {
            eprintln!("GPU adapter: {}", ctx.describe());
            Some(ctx)
        }
        Err(e) => {
            if std::env::var("RADAR_PPI_REQUIRE_GPU").as_deref() == Ok("1") {
                panic!("RADAR_PPI_REQUIRE_GPU=1 but {e}");
            }
            eprintln!("SKIPPED, no GPU: {e}");
            None
        }
    }
}

/// A directory of the calling test's own, removed with everything in it when the value is
/// dropped, pass or fail: a suite that left its files behind filled a CI machine's disk.
pub struct Scratch(tempfile::TempDir);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

/// A new [`Scratch`] directory, named for the tests that use it.
pub fn scratch(what: &str) -> Scratch {
    let prefix = format!("radar-ppi-{what}-");
    Scratch(tempfile::Builder::new().prefix(&prefix).tempdir().expect("a temporary directory"))
}

pub fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

/// A sweep with every sample set to `value`.
pub fn flat(time_s: f64, azimuth_deg: f32, heading_deg: f32, samples: usize, value: u8) -> Sweep {
    Sweep {
        time_s,
        azimuth_deg,
        heading_deg: Some(heading_deg),
        range_m: 1000.0,
        selected_range_m: None,
        amplitude: vec![value; samples],
        iq: None,
        doppler: Vec::new(),
        source: Default::default(),
    }
}

/// A small head-up test display: despeckle off, 1000 m radar and display range.
pub fn small_config(size: u32, samples: u32) -> PpiConfig {
    let mut c = PpiConfig::new(size, 1000.0, samples);
    c.despeckle.enabled = false;
    c.orientation = radar_ppi::Orientation::HeadUp;
    c
}

/// Compares the CPU reference's `actual` with the committed snapshot tests/snapshots/NAME.png
/// exactly. With UPDATE_SNAPSHOTS=1 it (re)writes the snapshot instead: goldens come from the
/// CPU reference only, so they can be re-blessed without a GPU.
pub fn check_snapshot(name: &str, actual: &RgbaImage) {
    compare_snapshot(name, actual, std::env::var("UPDATE_SNAPSHOTS").as_deref() == Ok("1"));
}

/// Compares a GPU image with the snapshot exactly; never writes it.
pub fn check_gpu_against_snapshot(name: &str, actual: &RgbaImage) {
    compare_snapshot(name, actual, false);
}

/// On a mismatch writes the actual image and a diff (red where they differ) to
/// target/snapshot-failures/ and panics.
fn compare_snapshot(name: &str, actual: &RgbaImage, bless: bool) {
    let path = repo(&format!("tests/snapshots/{name}.png"));
    if bless {
        actual.save(&path).unwrap();
        eprintln!("blessed {}", path.display());
        return;
    }
    let expected = image::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (run with UPDATE_SNAPSHOTS=1 to create it)", path.display()))
        .to_rgba8();
    assert_eq!(expected.dimensions(), actual.dimensions(), "{name}: size differs from the snapshot");
    let mut diff = RgbaImage::new(actual.width(), actual.height());
    let mut differing = 0;
    for (x, y, p) in actual.enumerate_pixels() {
        let same = expected.get_pixel(x, y) == p;
        differing += (!same) as u32;
        diff.put_pixel(
            x,
            y,
            if same { image::Rgba([p[0] / 4, p[1] / 4, p[2] / 4, 255]) } else { image::Rgba([255, 0, 0, 255]) },
        );
    }
    if differing > 0 {
        let dir = repo("target/snapshot-failures");
        std::fs::create_dir_all(&dir).unwrap();
        actual.save(dir.join(format!("{name}.actual.png"))).unwrap();
        diff.save(dir.join(format!("{name}.diff.png"))).unwrap();
        panic!("{name}: {differing} pixels differ from {}; actual and diff in {}", path.display(), dir.display());
    }
}
