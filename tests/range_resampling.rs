//! Range resampling, as the operator sees it: zoomed in, an echo has a smooth edge (linear
//! interpolation along range where one sample spans several pixels); zoomed out, a target one
//! sample long is still drawn (the peak where several samples fall in one pixel). Both on the
//! CPU reference and, word for word, on the GPU.

mod common;

use common::{flat, gpu, small_config};
use radar_ppi::{Ppi, PpiConfig, Sweep};

const SAMPLES: usize = 128;
const RADAR_RANGE_M: f32 = 1024.0; // 8 m per sample

/// A rotation of 1024 sweeps (head-up, every azimuth alike) whose only echo is sample
/// `echo` at 255.
fn rotation(echo: usize) -> Vec<Sweep> {
    (0..=1024u32)
        .map(|k| {
            let mut s = flat(k as f64 * 0.002, (k % 1024) as f32 * 360.0 / 1024.0, 0.0, SAMPLES, 0);
            s.range_m = RADAR_RANGE_M;
            s.amplitude[echo] = 255;
            s
        })
        .collect()
}

fn config(display_range_m: f32) -> PpiConfig {
    let mut c = small_config(256, SAMPLES as u32);
    c.display_range_m = display_range_m;
    c
}

/// The raster's levels along the 090° radius (row 128, from the centre outwards).
fn profile(ppi: &Ppi) -> Vec<u32> {
    let raster = ppi.raster().unwrap();
    (128..256).map(|x| raster[128 * 256 + x] & 0xFF).collect()
}

fn drawn(config: PpiConfig, echo: usize) -> Vec<u32> {
    let mut ppi = Ppi::new_cpu(config.clone()).unwrap();
    ppi.push(&rotation(echo));
    ppi.flush();
    let cpu = profile(&ppi);
    if let Some(ctx) = gpu() {
        let mut g = Ppi::new_gpu(config, &ctx).unwrap();
        g.push(&rotation(echo));
        g.flush();
        assert_eq!(g.raster().unwrap(), ppi.raster().unwrap(), "GPU raster differs from the CPU reference");
    }
    cpu
}

/// Magnified 8× (128 m on 128 px: 1 m per pixel, 8 px per sample), the echo of sample 8
/// (64–72 m, centre 68 m) rises and falls over 16 px as a bilinear display shows it, with
/// every pixel a step of at most ~1/8 of full scale, where the peak-hold resampling drew one
/// 8-px block (one step 0 → 255). Its peak stays at its centre.
#[test]
fn an_echo_magnified_eight_times_has_a_smooth_edge_not_a_step() {
    let p = drawn(config(128.0), 8);
    let peak = (0..p.len()).max_by_key(|&i| p[i]).unwrap();
    assert!((67..=68).contains(&peak), "peak at {peak} px, echo centre 68 m: {p:?}");
    // The nearest pixel centre is at most ½ px from the sample's centre: 255·(1 − ½/8) = 239.
    assert!(p[peak] >= 239, "peak level {} of 255", p[peak]);
    let rise = &p[58..=peak];
    let fall = &p[peak..80];
    assert!(rise.windows(2).all(|w| w[0] <= w[1]), "rising edge not monotone: {rise:?}");
    assert!(fall.windows(2).all(|w| w[0] >= w[1]), "falling edge not monotone: {fall:?}");
    // 255 over 8 px is 32 a pixel; a stepped edge would jump by 255 at once.
    let worst = p.windows(2).map(|w| w[0].abs_diff(w[1])).max().unwrap();
    assert!(worst <= 40, "largest step between neighbouring pixels {worst}: {p:?}");
    let levels = rise.iter().collect::<std::collections::BTreeSet<_>>().len();
    assert!(levels >= 7, "only {levels} distinct levels on the rising edge: {rise:?}");
}

/// Shrunk 8× (8192 m on 128 px: 64 m per pixel, 8 samples per pixel), a target one sample long
/// (sample 100: 800 m, pixel radius 12) is still drawn at full strength: the peak of the
/// samples under a pixel, not their mean.
#[test]
fn a_one_sample_target_is_still_drawn_when_shrunk_eight_times() {
    let p = drawn(config(8192.0), 100);
    assert_eq!(p[12], 255, "pixel 12 (768–832 m) should hold the echo at 800 m: {:?}", &p[..20]);
    assert!(p.iter().enumerate().all(|(i, &v)| i == 12 || v == 0), "the echo spread: {:?}", &p[..20]);
}
