//! radar-ppi's C ABI (`include/radar_ppi.h`, made by cbindgen from this file): a display a
//! C or C++ program — a chart plotter such as OpenCPN — creates from a configuration, pushes
//! spokes, heading, own ship's velocity and attitude into, reads back as RGBA, re-ranges and
//! turns, and asks for its counters; and, once `rpp_enable_tracking` is called, the tracker's
//! tracks (ARPA: range, bearing, course, speed, CPA, TCPA) and alarms. Behind it is the
//! library's engine with one display (CPU reference or GPU).
//!
//! Every entry point returns a status (`RPP_OK` or an error code); the reason for the last
//! error on the calling thread is `rpp_last_error`. No panic crosses the boundary: each entry
//! point catches unwinding and returns `RPP_ERROR_INTERNAL`. Not covered: Doppler rows, guard
//! zones (set them through the Rust API), the
//! GPU texture handle (a C caller has no wgpu to use it with), and several displays sharing
//! one engine. A display is used from one thread at a time (it is not synchronised).

#![warn(missing_docs)]

use radar_ppi::engine::{DisplayBackend, DisplaySetup, Engine, EngineConfig, TrackSetup};
use radar_ppi::event::Event;
use radar_ppi::gpu::GpuContext;
use radar_ppi::motion::Attitude;
use radar_ppi::track::{AlarmKind, TrackState};
use radar_ppi::{Orientation, PaletteKind, PpiConfig, Sweep};
use std::cell::RefCell;
use std::ffi::{CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Done.
pub const RPP_OK: i32 = 0;
/// An argument was out of range or a pointer was null.
pub const RPP_ERROR_ARGUMENT: i32 = 1;
/// The data pushed could not be used (a spoke the display refuses is counted, not an error).
pub const RPP_ERROR_INPUT: i32 = 2;
/// The GPU refused or failed (no adapter, beyond its limits, device lost).
pub const RPP_ERROR_GPU: i32 = 3;
/// An internal error (a panic caught at the boundary).
pub const RPP_ERROR_INTERNAL: i32 = 4;

/// North at the top (each spoke's heading added to its azimuth).
pub const RPP_NORTH_UP: u32 = 0;
/// The bow at the top.
pub const RPP_HEAD_UP: u32 = 1;
/// North-up while a heading at most 5 s old is known, head-up otherwise (MSC.192(79)'s
/// fall-back when the heading fails; `rpp_heading_failed` says when it has).
pub const RPP_AUTO_UP: u32 = 2;

/// Grey levels on black.
pub const RPP_PALETTE_GRAY: u32 = 0;
/// Daylight: bright echoes on a dark blue screen.
pub const RPP_PALETTE_DAY: u32 = 1;
/// Amber and green on dark slate, for twilight.
pub const RPP_PALETTE_DUSK: u32 = 2;
/// Dim red-amber on black, to keep night vision.
pub const RPP_PALETTE_NIGHT: u32 = 3;

/// What a display is built from.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct RppConfig {
    /// Raster width and height, pixels (16..=4096).
    pub size: u32,
    /// Display range, metres; 0 takes the first spoke's own range.
    pub range_m: f32,
    /// `RPP_NORTH_UP`, `RPP_HEAD_UP` or `RPP_AUTO_UP`.
    pub orientation: u32,
    /// `RPP_PALETTE_*`.
    pub palette: u32,
    /// 1 to draw on the GPU (falls back to an error if there is none), 0 for the CPU reference.
    pub use_gpu: u32,
}

/// What the display did with the spokes pushed.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct RppCounters {
    /// Spokes pushed.
    pub received: u64,
    /// Spokes drawn.
    pub drawn: u64,
    /// Spokes refused (wrong sample count, bad values, no heading for north-up, time back).
    pub skipped: u64,
    /// Whole rotations of the antenna seen.
    pub rotations: u64,
}

/// A track as `rpp_tracks` gives it (metres, degrees true, m/s, seconds).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct RppTrack {
    /// Its number (1…, reused once dropped).
    pub id: u32,
    /// `RPP_TRACK_ACQUIRING`, `RPP_TRACK_TRACKING` or `RPP_TRACK_LOST`.
    pub state: u32,
    /// Range from own ship, metres.
    pub range_m: f64,
    /// True bearing from own ship, degrees.
    pub bearing_deg: f64,
    /// True course over ground, degrees.
    pub course_deg: f64,
    /// True speed over ground, m/s.
    pub speed_mps: f64,
    /// Course relative to own ship, degrees.
    pub rel_course_deg: f64,
    /// Speed relative to own ship, m/s.
    pub rel_speed_mps: f64,
    /// Closest point of approach, metres.
    pub cpa_m: f64,
    /// Time to it, seconds (negative: passed).
    pub tcpa_s: f64,
}

/// An alarm as `rpp_alarms` gives it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct RppAlarm {
    /// Its number, for `rpp_acknowledge`.
    pub serial: u64,
    /// When it was raised, seconds.
    pub time_s: f64,
    /// `RPP_ALARM_CPA`, `RPP_ALARM_GUARD` or `RPP_ALARM_LOST`.
    pub kind: u32,
    /// The track it is about.
    pub track: u32,
    /// 1 once acknowledged.
    pub acknowledged: u32,
    /// 1 while its condition holds.
    pub active: u32,
}

/// A track acquired, not yet seen three times.
pub const RPP_TRACK_ACQUIRING: u32 = 0;
/// A track followed.
pub const RPP_TRACK_TRACKING: u32 = 1;
/// A track seen in fewer than 5 of the last 10 scans.
pub const RPP_TRACK_LOST: u32 = 2;
/// CPA inside its limit within the TCPA limit.
pub const RPP_ALARM_CPA: u32 = 0;
/// A target entered a guard zone.
pub const RPP_ALARM_GUARD: u32 = 1;
/// A target was lost.
pub const RPP_ALARM_LOST: u32 = 2;

/// A display (opaque to C).
pub struct RppDisplay {
    engine: Engine,
    config: PpiConfig,
    range_from_input: bool,
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_error(message: &str) {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = text);
}

/// Runs an entry point: its error becomes the thread's last error and its code; a panic is
/// caught here and returned as `RPP_ERROR_INTERNAL`.
fn guard(f: impl FnOnce() -> Result<(), (i32, String)>) -> i32 {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => RPP_OK,
        Ok(Err((code, message))) => {
            set_error(&message);
            code
        }
        Err(panic) => {
            let what = panic.downcast_ref::<&str>().map(|s| s.to_string()).or(panic.downcast_ref::<String>().cloned());
            set_error(&format!("internal error: {}", what.unwrap_or_else(|| "panic".into())));
            RPP_ERROR_INTERNAL
        }
    }
}

fn argument(message: impl Into<String>) -> (i32, String) {
    (RPP_ERROR_ARGUMENT, message.into())
}

/// The display behind a pointer, or an argument error for a null one.
///
/// # Safety
/// `display` is null or came from `rpp_display_new` and has not been freed.
unsafe fn display_of<'a>(display: *mut RppDisplay) -> Result<&'a mut RppDisplay, (i32, String)> {
    // SAFETY: the caller's contract above.
    unsafe { display.as_mut() }.ok_or_else(|| argument("display is null"))
}

fn ppi_config(c: &RppConfig) -> Result<PpiConfig, (i32, String)> {
    let mut config = PpiConfig::new(c.size, if c.range_m > 0.0 { c.range_m } else { 1.0 }, 1);
    config.orientation = match c.orientation {
        RPP_NORTH_UP | RPP_AUTO_UP => Orientation::NorthUp,
        RPP_HEAD_UP => Orientation::HeadUp,
        other => {
            return Err(argument(format!("orientation {other}: expected RPP_NORTH_UP, RPP_HEAD_UP or RPP_AUTO_UP")));
        }
    };
    config.palette = match c.palette {
        RPP_PALETTE_GRAY => PaletteKind::Gray,
        RPP_PALETTE_DAY => PaletteKind::Day,
        RPP_PALETTE_DUSK => PaletteKind::Dusk,
        RPP_PALETTE_NIGHT => PaletteKind::Night,
        other => return Err(argument(format!("palette {other}: expected one of RPP_PALETTE_*"))),
    };
    config.validate().map_err(argument)?;
    Ok(config)
}

/// Creates a display; `*out` is set to it on success (free it with `rpp_display_free`).
///
/// # Safety
/// `config` points to an `RppConfig` and `out` to writable storage for a pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_display_new(config: *const RppConfig, out: *mut *mut RppDisplay) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above; null pointers are refused.
        let (config, out) = unsafe { (config.as_ref(), out.as_mut()) };
        let (Some(c), Some(out)) = (config, out) else { return Err(argument("config or out is null")) };
        let ppi = ppi_config(c)?;
        let backend = match c.use_gpu {
            0 => DisplayBackend::Cpu,
            _ => DisplayBackend::Gpu(Box::new(GpuContext::new().map_err(|e| (RPP_ERROR_GPU, e.to_string()))?)),
        };
        let range_from_input = c.range_m <= 0.0;
        let auto_orientation = c.orientation == RPP_AUTO_UP;
        let setup = DisplaySetup { config: ppi.clone(), range_from_input, backend, auto_orientation };
        let engine = Engine::new(EngineConfig::default()).with_display(setup);
        *out = Box::into_raw(Box::new(RppDisplay { engine, config: ppi, range_from_input }));
        Ok(())
    })
}

/// Frees a display (null is allowed).
///
/// # Safety
/// `display` is null or came from `rpp_display_new` and is not used again.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_display_free(display: *mut RppDisplay) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        if !display.is_null() {
            // SAFETY: the caller's contract above: ours, from Box::into_raw, freed once.
            drop(unsafe { Box::from_raw(display) });
        }
    }));
}

fn push(d: &mut RppDisplay, event: Event) -> Result<(), (i32, String)> {
    d.engine.push(event).map(|_| ()).map_err(|e| match e {
        radar_ppi::engine::EngineError::Gpu(g) => (RPP_ERROR_GPU, g.to_string()),
        other => (RPP_ERROR_INPUT, other.to_string()),
    })
}

/// Pushes one spoke: its time (seconds, any epoch, not going back), antenna azimuth (degrees
/// clockwise from the bow), own ship's heading (degrees true; NaN when there is none), the
/// range of its last sample (metres) and its `len` amplitude samples (0–255; 4-bit radars ×17).
/// The first spoke fixes the sample count; spokes the display cannot draw are counted.
///
/// # Safety
/// `display` came from `rpp_display_new`; `samples` points to `len` readable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_push_spoke(
    display: *mut RppDisplay,
    time_s: f64,
    azimuth_deg: f32,
    heading_deg: f32,
    range_m: f32,
    samples: *const u8,
    len: usize,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        if samples.is_null() || len == 0 || len > 65_536 {
            return Err(argument(format!("samples: expected 1..=65536 of them, got {len}")));
        }
        if !(azimuth_deg.is_finite() && range_m.is_finite() && range_m > 0.0 && time_s.is_finite()) {
            return Err(argument(format!(
                "spoke: azimuth {azimuth_deg}, range {range_m} and time {time_s} must be finite, the range positive"
            )));
        }
        // SAFETY: `samples` points to `len` bytes (the caller's contract), checked non-null.
        let amplitude = unsafe { std::slice::from_raw_parts(samples, len) }.to_vec();
        let sweep = Sweep {
            time_s,
            azimuth_deg,
            heading_deg: heading_deg.is_finite().then_some(heading_deg),
            range_m,
            selected_range_m: None,
            amplitude,
            iq: None,
            doppler: Vec::new(),
            source: Default::default(),
        };
        push(d, Event::Sweep(sweep))
    })
}

/// Pushes a compass heading (degrees true): spokes without their own heading take it for
/// north-up while it is fresh (5 s).
///
/// # Safety
/// `display` came from `rpp_display_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_push_heading(display: *mut RppDisplay, time_s: f64, degrees: f64) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        push(d, Event::Heading { t_s: time_s, degrees })
    })
}

/// Pushes an attitude reading: roll (+ starboard down) and pitch (+ bow up), degrees.
///
/// # Safety
/// `display` came from `rpp_display_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_push_attitude(
    display: *mut RppDisplay,
    time_s: f64,
    roll_deg: f64,
    pitch_deg: f64,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        push(d, Event::Attitude(Attitude { t_s: time_s, roll_deg, pitch_deg }))
    })
}

/// Copies the picture into `out`: `size`×`size` RGBA pixels, rows from the top, 8 bits a
/// channel (gamma-encoded); `len` must be `size * size * 4`. Before the first spoke the
/// picture is transparent.
///
/// # Safety
/// `display` came from `rpp_display_new`; `out` points to `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_read_rgba(display: *mut RppDisplay, out: *mut u8, len: usize) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        let size = d.config.size as usize;
        if out.is_null() || len != size * size * 4 {
            return Err(argument(format!("out: expected {} bytes ({size}×{size}×4), got {len}", size * size * 4)));
        }
        // SAFETY: `out` points to `len` writable bytes (the caller's contract), checked non-null.
        let dst = unsafe { std::slice::from_raw_parts_mut(out, len) };
        match d.engine.image().map_err(|e| (RPP_ERROR_GPU, e.to_string()))? {
            Some(image) => dst.copy_from_slice(image.as_raw()),
            None => dst.fill(0),
        }
        Ok(())
    })
}

fn reconfigure(d: &mut RppDisplay, change: impl FnOnce(&mut PpiConfig)) -> Result<(), (i32, String)> {
    let mut config = d.engine.display_settings().unwrap_or_else(|| d.config.clone());
    change(&mut config);
    config.validate().map_err(argument)?;
    d.engine.reconfigure_display(config.clone(), 0.0).map_err(|e| (RPP_ERROR_GPU, e.to_string()))?;
    d.config = config;
    Ok(())
}

/// Changes the display range (metres) and redraws the last rotation at it.
///
/// # Safety
/// `display` came from `rpp_display_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_set_range(display: *mut RppDisplay, range_m: f32) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        d.range_from_input = false;
        reconfigure(d, |c| c.display_range_m = range_m)
    })
}

/// Changes the orientation (`RPP_NORTH_UP`, `RPP_HEAD_UP`, `RPP_AUTO_UP`) and redraws the
/// last rotation.
///
/// # Safety
/// `display` came from `rpp_display_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_set_orientation(display: *mut RppDisplay, orientation: u32) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        let chosen = match orientation {
            RPP_NORTH_UP | RPP_AUTO_UP => Orientation::NorthUp,
            RPP_HEAD_UP => Orientation::HeadUp,
            other => {
                return Err(argument(format!(
                    "orientation {other}: expected RPP_NORTH_UP, RPP_HEAD_UP or RPP_AUTO_UP"
                )));
            }
        };
        reconfigure(d, |c| c.orientation = chosen)?;
        d.engine.set_auto_orientation(orientation == RPP_AUTO_UP).map_err(|e| (RPP_ERROR_GPU, e.to_string()))
    })
}

/// 1 while the display draws head-up because north-up (`RPP_AUTO_UP`) was asked and the
/// heading has failed (none for 5 s, or none at all), 0 otherwise: the alarm a plotter shows.
///
/// # Safety
/// `display` came from `rpp_display_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_heading_failed(display: *const RppDisplay) -> i32 {
    // SAFETY: the caller's contract above; null gives 0.
    unsafe { display.as_ref() }.is_some_and(|d| d.engine.heading_failed()) as i32
}

/// The display's counters.
///
/// # Safety
/// `display` came from `rpp_display_new`; `out` points to a writable `RppCounters`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_counters(display: *mut RppDisplay, out: *mut RppCounters) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        // SAFETY: the caller's contract above; null is refused.
        let out = unsafe { out.as_mut() }.ok_or_else(|| argument("out is null"))?;
        // Spokes waiting for a full batch are drawn first, so the counts cover every one.
        d.engine.flush_display().map_err(|e| (RPP_ERROR_GPU, e.to_string()))?;
        let c = d.engine.display().map(|p| p.counters()).unwrap_or_default();
        *out = RppCounters {
            received: c.received,
            drawn: c.accepted,
            skipped: c.skipped(),
            rotations: d.engine.rotation().rotations(),
        };
        Ok(())
    })
}

/// Pushes own ship's velocity over ground (the log): speed m/s, course degrees true. The
/// tracker dead-reckons own ship from it, so tracks are over ground.
///
/// # Safety
/// `display` came from `rpp_display_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_push_velocity(
    display: *mut RppDisplay,
    time_s: f64,
    speed_mps: f64,
    course_deg: f64,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        push(d, Event::Velocity { t_s: time_s, speed_mps, course_deg })
    })
}

/// Starts tracking targets from the next rotation on: `auto_acquire` 1 acquires every echo,
/// 0 only what `rpp_acquire` points at; CPA alarm limits in metres and seconds.
///
/// # Safety
/// `display` came from `rpp_display_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_enable_tracking(
    display: *mut RppDisplay,
    auto_acquire: u32,
    cpa_limit_m: f64,
    tcpa_limit_s: f64,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        if !(cpa_limit_m.is_finite() && tcpa_limit_s.is_finite() && cpa_limit_m >= 0.0 && tcpa_limit_s >= 0.0) {
            return Err(argument("CPA and TCPA limits must be finite and not negative"));
        }
        let mut setup = TrackSetup::default();
        setup.tracker.auto_acquire = auto_acquire != 0;
        setup.tracker.cpa_limit_m = cpa_limit_m;
        setup.tracker.tcpa_limit_s = tcpa_limit_s;
        d.engine.set_tracking(Some(setup));
        Ok(())
    })
}

fn tracker(d: &mut RppDisplay) -> Result<&mut radar_ppi::track::Tracker, (i32, String)> {
    match d.engine.tracking_mut() {
        Some(t) => Ok(t.tracker_mut()),
        None => Err(argument("tracking is off: call rpp_enable_tracking first")),
    }
}

/// Acquires the echo nearest to (range m, true bearing °) in the next scans.
///
/// # Safety
/// `display` came from `rpp_display_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_acquire(display: *mut RppDisplay, range_m: f64, bearing_deg: f64) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        match tracker(d)?.acquire(range_m, bearing_deg) {
            true => Ok(()),
            false => Err(argument("the track table is full, or the place is not a number")),
        }
    })
}

/// Copies the tracks of the last scan into `out` (at most `capacity`) and their number into
/// `count` (which may be more than `capacity`: call again with room for them all).
///
/// # Safety
/// `display` came from `rpp_display_new`; `out` points to `capacity` writable `RppTrack`s
/// (or is null with `capacity` 0); `count` points to a writable `size_t`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_tracks(
    display: *mut RppDisplay,
    out: *mut RppTrack,
    capacity: usize,
    count: *mut usize,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        // SAFETY: the caller's contract above; null is refused.
        let count = unsafe { count.as_mut() }.ok_or_else(|| argument("count is null"))?;
        let reports = tracker(d)?.reports();
        let rows = reports.iter().map(|r| RppTrack {
            id: r.id,
            state: match r.state {
                TrackState::Acquiring => RPP_TRACK_ACQUIRING,
                TrackState::Tracking => RPP_TRACK_TRACKING,
                TrackState::Lost | TrackState::Dropped => RPP_TRACK_LOST,
            },
            range_m: r.range_m,
            bearing_deg: r.bearing_deg,
            course_deg: r.course_deg,
            speed_mps: r.speed_mps,
            rel_course_deg: r.rel_course_deg,
            rel_speed_mps: r.rel_speed_mps,
            cpa_m: r.cpa_m,
            tcpa_s: r.tcpa_s,
        });
        *count = reports.len();
        // SAFETY: `out` points to `capacity` writable entries (the caller's contract).
        unsafe { copy_out(rows, out, capacity) }
    })
}

/// Copies the alarm list (oldest first) into `out` (at most `capacity`) and its length into
/// `count`.
///
/// # Safety
/// As `rpp_tracks`, with `RppAlarm`s.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_alarms(
    display: *mut RppDisplay,
    out: *mut RppAlarm,
    capacity: usize,
    count: *mut usize,
) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        // SAFETY: the caller's contract above; null is refused.
        let count = unsafe { count.as_mut() }.ok_or_else(|| argument("count is null"))?;
        let list = tracker(d)?.alarms().list();
        let rows = list.iter().map(|a| RppAlarm {
            serial: a.serial,
            time_s: a.time_s,
            kind: match a.kind {
                AlarmKind::Cpa => RPP_ALARM_CPA,
                AlarmKind::Guard(_) => RPP_ALARM_GUARD,
                AlarmKind::Lost => RPP_ALARM_LOST,
            },
            track: a.track,
            acknowledged: a.acknowledged as u32,
            active: a.active as u32,
        });
        *count = list.len();
        // SAFETY: `out` points to `capacity` writable entries (the caller's contract).
        unsafe { copy_out(rows, out, capacity) }
    })
}

/// Writes the first `capacity` items into `out`.
///
/// # Safety
/// `out` points to `capacity` writable `T`s, or `capacity` is 0.
unsafe fn copy_out<T>(items: impl Iterator<Item = T>, out: *mut T, capacity: usize) -> Result<(), (i32, String)> {
    if capacity == 0 {
        return Ok(());
    }
    if out.is_null() {
        return Err(argument("out is null"));
    }
    for (i, item) in items.take(capacity).enumerate() {
        // SAFETY: i < capacity, within the caller's buffer.
        unsafe { out.add(i).write(item) };
    }
    Ok(())
}

/// Acknowledges alarm `serial` (0: every alarm).
///
/// # Safety
/// `display` came from `rpp_display_new`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_acknowledge(display: *mut RppDisplay, serial: u64) -> i32 {
    guard(|| {
        // SAFETY: the caller's contract above.
        let d = unsafe { display_of(display) }?;
        let alarms = tracker(d)?.alarms_mut();
        if serial == 0 {
            alarms.acknowledge_all();
            return Ok(());
        }
        match alarms.acknowledge(serial) {
            true => Ok(()),
            false => Err(argument(format!("no alarm {serial}"))),
        }
    })
}

/// Copies the calling thread's last error message, NUL-terminated and cut to fit, into
/// `buf` (`len` bytes; may be null to ask the length); the message's full length in bytes.
///
/// # Safety
/// `buf` is null or points to `len` writable bytes.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn rpp_last_error(buf: *mut c_char, len: usize) -> usize {
    catch_unwind(AssertUnwindSafe(|| {
        LAST_ERROR.with(|e| {
            let message = e.borrow();
            let bytes = message.as_bytes();
            if !buf.is_null() && len > 0 {
                let n = bytes.len().min(len - 1);
                // SAFETY: `buf` points to `len` writable bytes (the caller's contract); n < len.
                let dst = unsafe { std::slice::from_raw_parts_mut(buf as *mut u8, len) };
                dst[..n].copy_from_slice(&bytes[..n]);
                dst[n] = 0;
            }
            bytes.len()
        })
    }))
    .unwrap_or(0)
}

/// The library's version, as a static NUL-terminated string.
#[unsafe(no_mangle)]
pub extern "C" fn rpp_version() -> *const c_char {
    concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr() as *const c_char
}
