//! `radar-ppi-view` (run by `radar-ppi view`): the operator's window, on eframe's wgpu
//! renderer with the device chosen as the library chooses it (Vulkan unless `WGPU_BACKEND`
//! says otherwise), or, with `--screenshot`, N frames to a PNG and exit.

use eframe::{egui, egui_wgpu};
use radar_ppi_viewer::options::{ViewOptions, start, viewer_of};
use radar_ppi_viewer::{Screenshot, Window};
use std::process::ExitCode;
use std::sync::Arc;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let options = match ViewOptions::parse(&args) {
        Ok(o) => o,
        Err(e) => return radar_ppi::cli::clap_exit(e, "radar-ppi view"),
    };
    let started = match start(&options) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("radar-ppi view: {e}");
            return ExitCode::from(1);
        }
    };
    let mut setup = egui_wgpu::WgpuSetupCreateNew::without_display_handle();
    setup.instance_descriptor.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
    // The adapter's own limits, as the library asks for them (egui asks for less on GL).
    setup.device_descriptor = Arc::new(|adapter| wgpu::DeviceDescriptor {
        label: Some("radar-ppi view"),
        required_limits: adapter.limits(),
        ..Default::default()
    });
    let native = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size(options.window.0).with_title("radar-ppi"),
        renderer: eframe::Renderer::Wgpu,
        // The window's size is --window's: only the operator's settings are kept (saved.rs).
        persist_window: false,
        wgpu_options: egui_wgpu::WgpuConfiguration {
            wgpu_setup: egui_wgpu::WgpuSetup::CreateNew(setup),
            ..Default::default()
        },
        ..Default::default()
    };
    let screenshot = options.screenshot.clone().map(|path| Screenshot { path, frames: options.frames });
    let outcome = Arc::new(std::sync::Mutex::new(None));
    let slot = outcome.clone();
    let result = eframe::run_native(
        "radar-ppi",
        native,
        Box::new(move |cc| {
            let rs = cc.wgpu_render_state.as_ref().ok_or("eframe started without its wgpu renderer")?;
            let mut app = viewer_of(started, &options, rs, None)?;
            options.restore(cc.storage, &mut app.settings);
            let mut window = Window::new(app, screenshot);
            window.keep_settings = options.keeps_settings();
            if options.stats {
                window.stats = Some((options.frames, Default::default()));
            }
            *slot.lock().map_err(|_| "poisoned")? = Some(window.outcome.clone());
            Ok(Box::new(window))
        }),
    );
    if let Err(e) = result {
        eprintln!("radar-ppi view: {e}");
        return ExitCode::from(1);
    }
    let written = outcome.lock().ok().and_then(|o| o.clone()).and_then(|o| o.lock().ok().and_then(|r| r.clone()));
    match written {
        Some(Err(e)) => {
            eprintln!("radar-ppi view: {e}");
            ExitCode::from(1)
        }
        Some(Ok(())) => {
            println!("wrote the screenshot");
            ExitCode::SUCCESS
        }
        None => ExitCode::SUCCESS,
    }
}
