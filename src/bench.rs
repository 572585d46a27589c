//! `radar-ppi bench`: the pipeline on the GPU and on the CPU reference, in one process, against
//! a full-redraw baseline.
//!
//! Scene: assets/scenarios/bench.toml, 2048 spokes × 1024 samples at 24 rpm, 2048² raster.
//! (a) sustained spokes/s fed as fast as possible (despeckle + scan conversion + colour, GPU
//! work waited for), 8 rotations after a warm-up rotation, median of three displays; (b) process CPU-seconds per radar-second when paced at the real-time rate
//! with a 20 fps display: every 50 ms of wall time the frame's sweeps are pushed (the display
//! samples the texture on the GPU queue, so nothing blocks); (c) the same for the baseline,
//! paced the same way: each frame stores the new spokes in a polar store and recomputes every
//! pixel of the square raster, its range and bearing by sqrt and atan2, as the fragment shaders
//! of radar_pi and mayara do; (d) peak RSS after each backend. CPU time is the whole process's
//! (getrusage), so lavapipe's worker threads count: on this machine "GPU" work is CPU work too.
//! (e) each frame's latency in a second paced run, from its sweeps pushed to the texture ready
//! (median and 99th percentile), and (f) the 2048² picture read back into memory.

use crate::config::{PaletteKind, PpiConfig};
use crate::cpu::full_redraw::full_redraw;
use crate::gpu::GpuContext;
use crate::gpu::full_redraw::FullRedraw;
use crate::layout::RedrawParams;
use crate::palette::palette;
use crate::ppi::Ppi;
use crate::raster::RasterGeometry;
use crate::scenario::Scenario;
use crate::sim::Simulator;
use crate::sweep::Sweep;
use std::time::{Duration, Instant};

const SCENE: &str = include_str!("../assets/scenarios/bench.toml");
const SIZE: u32 = 2048;
const FPS: f64 = 20.0;

/// One backend's figures.
pub struct Row {
    /// Which backend ("gpu: adapter" or "cpu reference").
    pub backend: String,
    /// (a) Sustained spokes per second.
    pub spokes_per_s: f64,
    /// (b) CPU seconds per second of radar at real time.
    pub cpu_per_radar_s: f64,
    /// (c) The full-redraw baseline's CPU seconds per second of radar.
    pub baseline_cpu_per_radar_s: f64,
    /// (d) Peak resident memory of the whole process so far (before any (f)), MiB.
    pub peak_rss_mib: f64,
    /// (e) From a frame's sweeps handed to the display to its texture ready (the GPU's work
    /// waited for), paced at 20 fps after a warm-up rotation: median and 99th percentile, ms.
    pub latency_p50_ms: f64,
    /// (e), 99th percentile.
    pub latency_p99_ms: f64,
    /// (f) Reading the 2048² picture back into memory (RGBA8), median of five, ms.
    pub readback_ms: f64,
}

/// The benchmark's figures on this machine.
pub struct Report {
    /// The CPU the figures were taken on.
    pub machine: String,
    /// One row per backend.
    pub rows: Vec<Row>,
}

/// Process CPU time (user + system, all threads), seconds (NaN where not known).
#[cfg(unix)]
fn cpu_seconds() -> f64 {
    // SAFETY: getrusage only writes the struct we pass.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut u) };
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(u.ru_utime) + tv(u.ru_stime)
}

#[cfg(not(unix))]
fn cpu_seconds() -> f64 {
    f64::NAN
}

/// Peak resident set size of this process so far, MiB (Linux; NaN elsewhere).
pub fn peak_rss_mib() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kib| kib / 1024.0)
}

fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    format!("{cpu}, {cores} cores")
}

/// `rotations` rotations of the bench scene (the first one simulated, the rest copies of it
/// with their time and heading carried on, so the stream is valid and generation is cheap).
fn sweeps(rotations: u32) -> (Vec<Sweep>, f64) {
    let scenario = Scenario::parse(SCENE).expect("the bench scene is valid");
    let rate = scenario.radar.prf_hz;
    let mut sim = Simulator::new(scenario);
    let per = sim.sweeps_per_rotation();
    let first = sim.take(per);
    let period = per as f64 / rate;
    let mut out = Vec::with_capacity(first.len() * rotations as usize);
    for r in 0..rotations {
        out.extend(first.iter().map(|s| Sweep { time_s: s.time_s + r as f64 * period, ..s.clone() }));
    }
    (out, rate)
}

fn config(samples: u32) -> PpiConfig {
    let mut c = PpiConfig::new(SIZE, 3000.0, samples);
    c.palette = PaletteKind::Day;
    c
}

/// (a): spokes per second, fed as fast as possible.
/// Three fresh displays, each warmed up on the first rotation (first-touch page faults, driver
/// caches) and then timed on the rest; the median.
fn sustained(
    make: impl Fn() -> Result<Ppi, crate::PpiError>,
    sweeps: &[Sweep],
    per_rotation: usize,
) -> Result<f64, String> {
    let mut rates = Vec::new();
    for _ in 0..3 {
        let mut ppi = make().map_err(|e| e.to_string())?;
        ppi.push(&sweeps[..per_rotation]);
        ppi.finish().map_err(|e| e.to_string())?;
        let timed = &sweeps[per_rotation..];
        let t = Instant::now();
        ppi.push(timed);
        ppi.finish().map_err(|e| e.to_string())?;
        rates.push(timed.len() as f64 / t.elapsed().as_secs_f64());
    }
    rates.sort_by(f64::total_cmp);
    Ok(rates[1])
}

/// Calls `frame` once per display frame on a real-time 20 fps clock with that frame's sweeps;
/// returns process CPU-seconds per radar-second.
fn paced(sweeps: &[Sweep], rate: f64, mut frame: impl FnMut(&[Sweep]) -> Result<(), String>) -> Result<f64, String> {
    let per_frame = (rate / FPS).round() as usize;
    let start = Instant::now();
    let c = cpu_seconds();
    for (i, chunk) in sweeps.chunks(per_frame).enumerate() {
        frame(chunk)?;
        let due = Duration::from_secs_f64((i + 1) as f64 / FPS);
        if let Some(wait) = due.checked_sub(start.elapsed()) {
            std::thread::sleep(wait);
        }
    }
    Ok((cpu_seconds() - c) / (sweeps.len() as f64 / rate))
}

/// (b): the pipeline at the real-time rate.
fn real_time(ppi: &mut Ppi, sweeps: &[Sweep], rate: f64) -> Result<f64, String> {
    let cost = paced(sweeps, rate, |frame| {
        ppi.push(frame);
        Ok(())
    })?;
    ppi.finish().map_err(|e| e.to_string())?;
    Ok(cost)
}

/// (e): each frame's latency at the real-time rate, from its sweeps pushed to the texture
/// ready: (median, 99th percentile) in ms.
fn frame_latency(ppi: &mut Ppi, sweeps: &[Sweep], rate: f64) -> Result<(f64, f64), String> {
    let mut ms = Vec::new();
    paced(sweeps, rate, |frame| {
        let t = Instant::now();
        ppi.push(frame);
        ppi.finish().map_err(|e| e.to_string())?;
        ms.push(t.elapsed().as_secs_f64() * 1e3);
        Ok(())
    })?;
    ms.sort_by(f64::total_cmp);
    let at = |q: f64| ms.get(((ms.len() as f64 * q) as usize).min(ms.len().saturating_sub(1))).copied();
    Ok((at(0.5).unwrap_or(f64::NAN), at(0.99).unwrap_or(f64::NAN)))
}

/// A display that has drawn `sweeps`.
fn drawn(ppi: Result<Ppi, crate::PpiError>, sweeps: &[Sweep]) -> Result<Ppi, String> {
    let mut ppi = ppi.map_err(|e| e.to_string())?;
    ppi.push(sweeps);
    ppi.finish().map_err(|e| e.to_string())?;
    Ok(ppi)
}

/// (f): the picture read back (median of five), ms.
fn readback(ppi: &Ppi) -> Result<f64, String> {
    let mut ms = Vec::new();
    for _ in 0..5 {
        let t = Instant::now();
        ppi.image().map_err(|e| e.to_string())?;
        ms.push(t.elapsed().as_secs_f64() * 1e3);
    }
    ms.sort_by(f64::total_cmp);
    Ok(ms[2])
}

/// (a), (b), (e) and (d) of one backend, `make` building its display; (c) and (f) are the
/// caller's.
fn measure(
    make: impl Fn() -> Result<Ppi, crate::PpiError>,
    stream: &[Sweep],
    per_rotation: usize,
    realtime: &[Sweep],
    rate: f64,
) -> Result<Row, String> {
    let spokes_per_s = sustained(&make, stream, per_rotation)?;
    let cpu_per_radar_s = real_time(&mut make().map_err(|e| e.to_string())?, realtime, rate)?;
    // Latency in the steady state: a display warmed on the first rotation (first-touch page
    // faults, driver caches), then the frames after it.
    let mut ppi = make().map_err(|e| e.to_string())?;
    ppi.push(&stream[..per_rotation]);
    ppi.finish().map_err(|e| e.to_string())?;
    let after = &stream[per_rotation..(per_rotation + realtime.len()).min(stream.len())];
    let (latency_p50_ms, latency_p99_ms) = frame_latency(&mut ppi, after, rate)?;
    Ok(Row {
        backend: String::new(),
        spokes_per_s,
        cpu_per_radar_s,
        baseline_cpu_per_radar_s: f64::NAN,
        peak_rss_mib: peak_rss_mib(),
        latency_p50_ms,
        latency_p99_ms,
        // (f) comes last (`run`), so its copies of the picture are in no backend's (d).
        readback_ms: f64::NAN,
    })
}

/// (c): CPU-seconds per radar-second of the full-redraw baseline at 20 fps.
fn baseline(sweeps: &[Sweep], rate: f64, gpu: Option<&GpuContext>) -> Result<f64, String> {
    let samples = sweeps[0].amplitude.len() as u32;
    let spokes = (rate * 60.0 / 24.0).round() as u32;
    let geometry = RasterGeometry { size: SIZE, display_range_m: 3000.0 };
    let colours = palette(PaletteKind::Day);
    let redraw = RedrawParams { spokes, samples, size: SIZE, scale: geometry.sample_scale(samples, sweeps[0].range_m) };
    // The spoke a sweep lands in: nearest below its display azimuth, as the polar store is
    // indexed (north-up).
    let spoke_of = |s: &Sweep| {
        let turns = (s.azimuth_deg as f64 + s.heading_deg.unwrap_or(0.0) as f64).rem_euclid(360.0) / 360.0;
        (turns * spokes as f64) as u32 % spokes
    };
    match gpu {
        Some(ctx) => {
            let mut redrawer = FullRedraw::new(ctx, redraw, &colours);
            let cost = paced(sweeps, rate, |frame| {
                let rows: Vec<(u32, Vec<u32>)> =
                    frame.iter().map(|s| (spoke_of(s), s.amplitude.iter().map(|&v| v as u32).collect())).collect();
                redrawer.frame(&rows);
                Ok(())
            })?;
            redrawer.finish().map_err(|e| e.to_string())?;
            Ok(cost)
        }
        None => {
            let mut polar = vec![0u32; (spokes * samples) as usize];
            let mut image = image::RgbaImage::new(SIZE, SIZE);
            paced(sweeps, rate, |frame| {
                for s in frame {
                    let at = (spoke_of(s) * samples) as usize;
                    for (d, &v) in polar[at..at + samples as usize].iter_mut().zip(&s.amplitude) {
                        *d = v as u32;
                    }
                }
                full_redraw(&redraw, &polar, &colours, &mut image);
                Ok(())
            })
        }
    }
}

/// Runs the whole benchmark; `seconds` of radar data for (b) and (c). `step(done, total)`
/// is called as each measurement finishes (for a progress bar).
pub fn run(seconds: f64, step: &mut dyn FnMut(u64, u64)) -> Result<Report, String> {
    let (stream, rate) = sweeps(9);
    let per_rotation = stream.len() / 9;
    let samples = stream[0].amplitude.len() as u32;
    let realtime_n = ((seconds * rate) as usize).clamp(1, stream.len());
    let mut rows = Vec::new();

    let gpu = GpuContext::new();
    let total = if gpu.is_ok() { 4 } else { 2 };
    step(0, total);
    let realtime = &stream[..realtime_n];
    match &gpu {
        Ok(ctx) => {
            let row = measure(|| Ppi::new_gpu(config(samples), ctx), &stream, per_rotation, realtime, rate)?;
            step(1, total);
            let baseline_cpu_per_radar_s = baseline(realtime, rate, Some(ctx))?;
            step(2, total);
            rows.push(Row { backend: format!("gpu ({})", ctx.adapter_info.name), baseline_cpu_per_radar_s, ..row });
        }
        Err(e) => eprintln!("bench: {e}; measuring the CPU reference only"),
    }
    let row = measure(|| Ppi::new_cpu(config(samples)), &stream, per_rotation, realtime, rate)?;
    step(total - 1, total);
    let baseline_cpu_per_radar_s = baseline(realtime, rate, None)?;
    step(total, total);
    rows.push(Row { backend: "cpu reference".into(), baseline_cpu_per_radar_s, ..row });
    // (f), after every (d): a display drawn with a rotation, read back.
    let first = &stream[..per_rotation];
    if let Ok(ctx) = &gpu {
        rows[0].readback_ms = readback(&drawn(Ppi::new_gpu(config(samples), ctx), first)?)?;
    }
    let cpu = rows.len() - 1;
    rows[cpu].readback_ms = readback(&drawn(Ppi::new_cpu(config(samples)), first)?)?;
    Ok(Report { machine: machine(), rows })
}

impl Report {
    /// The figures as a Markdown table.
    pub fn to_table(&self) -> String {
        let mut s = format!(
            "radar-ppi bench: 2048 spokes × 1024 samples, 24 rpm, {SIZE}² raster; {}\n\
             | backend | (a) spokes/s | × real time | (b) CPU-s per radar-s | (c) full redraw CPU-s per radar-s | (b)/(c) | (d) peak RSS MiB | (e) frame latency p50 / p99 ms | (f) readback ms |\n\
             |---|---|---|---|---|---|---|---|---|\n",
            self.machine
        );
        for r in &self.rows {
            s += &format!(
                "| {} | {:.0} | {:.1} | {:.4} | {:.3} | 1/{:.0} | {:.0} | {:.1} / {:.1} | {:.1} |\n",
                r.backend,
                r.spokes_per_s,
                r.spokes_per_s / 819.2,
                r.cpu_per_radar_s,
                r.baseline_cpu_per_radar_s,
                r.baseline_cpu_per_radar_s / r.cpu_per_radar_s,
                r.peak_rss_mib,
                r.latency_p50_ms,
                r.latency_p99_ms,
                r.readback_ms
            );
        }
        s
    }

    /// The figures as JSON.
    pub fn to_json(&self) -> String {
        let rows: Vec<String> = self
            .rows
            .iter()
            .map(|r| {
                format!(
                    "{{\"backend\":{:?},\"spokes_per_s\":{:.1},\"cpu_s_per_radar_s\":{:.5},\"full_redraw_cpu_s_per_radar_s\":{:.5},\"peak_rss_mib\":{:.1},\"frame_latency_ms\":{{\"p50\":{:.2},\"p99\":{:.2}}},\"readback_ms\":{:.2}}}",
                    r.backend,
                    r.spokes_per_s,
                    r.cpu_per_radar_s,
                    r.baseline_cpu_per_radar_s,
                    r.peak_rss_mib,
                    r.latency_p50_ms,
                    r.latency_p99_ms,
                    r.readback_ms
                )
            })
            .collect();
        format!(
            "{{\"machine\":{:?},\"spokes\":2048,\"samples\":1024,\"rpm\":24,\"raster\":{SIZE},\"rows\":[{}]}}",
            self.machine,
            rows.join(",")
        )
    }
}
