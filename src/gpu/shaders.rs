//! The shader table: every WGSL stage by name, assembled with its `//#import`s.
//!
//! A line `//#import NAME` is replaced by shaders/NAME.wgsl (once per module). The runtime and
//! `src/tests/shaders.rs` both go through `assemble`, so what naga validates in plain `cargo test`
//! is exactly what the GPU compiles.

#[cfg(test)]
use wgpu::naga;

/// The compute stages, by name (each has its CPU twin in src/cpu/NAME.rs).
pub const STAGES: &[(&str, &str)] = &[
    ("despeckle", include_str!("../../shaders/despeckle.wgsl")),
    ("scan_convert", include_str!("../../shaders/scan_convert.wgsl")),
    ("colorize", include_str!("../../shaders/colorize.wgsl")),
    ("motion", include_str!("../../shaders/motion.wgsl")),
    ("full_redraw", include_str!("../../shaders/full_redraw.wgsl")),
    ("pulse_pair", include_str!("../../shaders/pulse_pair.wgsl")),
];

/// Files that stages import.
pub const IMPORTS: &[(&str, &str)] = &[
    ("common", include_str!("../../shaders/common.wgsl")),
    ("tile", include_str!("../../shaders/tile.wgsl")),
    ("paint", include_str!("../../shaders/paint.wgsl")),
    ("place", include_str!("../../shaders/place.wgsl")),
];

/// The full source of a stage, imports expanded.
pub fn assemble(stage: &str) -> Result<String, String> {
    let (_, source) = STAGES.iter().find(|(n, _)| *n == stage).ok_or_else(|| format!("no shader stage '{stage}'"))?;
    let mut out = String::new();
    let mut seen: Vec<&str> = Vec::new();
    expand(source, &mut out, &mut seen)?;
    Ok(out)
}

fn expand<'a>(source: &'a str, out: &mut String, seen: &mut Vec<&'a str>) -> Result<(), String> {
    for line in source.lines() {
        if let Some(name) = line.trim().strip_prefix("//#import ") {
            let name = name.trim();
            let (n, text) =
                IMPORTS.iter().find(|(n, _)| *n == name).ok_or_else(|| format!("unknown import '{name}'"))?;
            if !seen.contains(n) {
                seen.push(n);
                expand(text, out, seen)?;
            }
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    Ok(())
}

/// Parses and validates a stage with naga; the error carries source spans. (The tests call it
/// for every stage; at run time wgpu validates as it builds the pipelines.)
#[cfg(test)]
pub fn validate(stage: &str) -> Result<(naga::Module, naga::valid::ModuleInfo), String> {
    let source = assemble(stage)?;
    let module = naga::front::wgsl::parse_str(&source).map_err(|e| e.emit_to_string_with_path(&source, stage))?;
    let info = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .map_err(|e| e.emit_to_string_with_path(&source, stage))?;
    Ok((module, info))
}

/// Creates the shader module of a stage on a device.
pub fn create_module(device: &wgpu::Device, stage: &str) -> wgpu::ShaderModule {
    let source = assemble(stage).expect("stage names are constants of this crate");
    device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(stage),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    })
}
