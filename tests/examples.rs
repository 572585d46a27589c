//! Every example is a program an embedder could start from: it is built with the tests, run
//! here, and its picture compared with the golden image beside it (`examples/NAME.png`;
//! `UPDATE_SNAPSHOTS=1` re-blesses).

mod common;

use std::path::PathBuf;
use std::process::Command;

/// An example's binary: cargo builds the examples before it runs the tests, beside `deps/`.
fn example(name: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let dir = exe.parent().and_then(|d| d.parent()).unwrap().join("examples");
    let path = dir.join(format!("{name}{}", std::env::consts::EXE_SUFFIX));
    assert!(path.exists(), "the example {name} was not built at {}", path.display());
    path
}

#[test]
fn chart_overlay_composites_the_ppi_over_the_plotters_own_scene() {
    if common::gpu().is_none() {
        return;
    }
    let capture = common::repo("../shared/data/navico/halo_and_0183.pcap");
    assert!(capture.exists(), "the Navico capture is needed at {}", capture.display());
    let dir = common::scratch("overlay");
    let out = dir.join("overlay.png");
    let run = Command::new(example("chart_overlay")).arg(&capture).arg(&out).output().unwrap();
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{err}");
    let actual = image::open(&out).unwrap().to_rgba8();
    let golden = common::repo("examples/chart_overlay.png");
    if std::env::var("UPDATE_SNAPSHOTS").as_deref() == Ok("1") {
        actual.save(&golden).unwrap();
    }
    let expected = image::open(&golden).unwrap().to_rgba8();
    assert_eq!(actual.dimensions(), expected.dimensions());
    // The picture is the GPU's own composite (sampling and blending in the plotter's render
    // pass), so it is compared with a budget: a driver may round a blend one level otherwise.
    let off: Vec<u8> = actual
        .pixels()
        .zip(expected.pixels())
        .map(|(a, b)| a.0.iter().zip(b.0).map(|(x, y)| x.abs_diff(y)).max().unwrap_or(0))
        .collect();
    let beyond = off.iter().filter(|&&d| d > 2).count();
    assert!(beyond * 1000 <= off.len(), "{beyond} of {} pixels differ by more than 2 levels", off.len());
    // The chart shows round the range circle, the radar picture inside it.
    let corner = actual.get_pixel(5, 5).0;
    let centre = actual.get_pixel(240, 240).0;
    assert!(corner[2] > corner[0] && corner != centre, "chart {corner:?}, radar {centre:?}");
}
