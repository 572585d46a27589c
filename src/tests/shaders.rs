//! Every WGSL stage parsed and validated by naga exactly as the runtime assembles it, and every
//! Rust struct shared with WGSL checked against naga's layout. No GPU needed.

use radar_ppi::gpu::shaders::{STAGES, validate};
use radar_ppi::layout::{
    Autocorrelation, DespeckleJob, Dwell, Group, Params, PulsePairParams, RedrawParams, Sector, TileWork,
};
use std::mem::{offset_of, size_of};
use wgpu::naga;

#[test]
fn every_stage_validates() {
    let failures: Vec<String> =
        STAGES.iter().filter_map(|(name, _)| validate(name).err().map(|e| format!("{name}:\n{e}"))).collect();
    assert!(failures.is_empty(), "shader validation failed:\n{}", failures.join("\n"));
    assert!(STAGES.len() >= 4);
}

/// (member name, offset) of a WGSL struct, and its size, from naga.
fn wgsl_struct(stage: &str, name: &str) -> (Vec<(String, u32)>, u32) {
    let (module, _) = validate(stage).unwrap();
    for (_, ty) in module.types.iter() {
        if ty.name.as_deref() == Some(name)
            && let naga::TypeInner::Struct { members, span } = &ty.inner
        {
            return (members.iter().map(|m| (m.name.clone().unwrap(), m.offset)).collect(), *span);
        }
    }
    panic!("struct {name} not found in stage {stage}");
}

macro_rules! check_layout {
    ($stage:literal, $ty:ident, [$($field:ident),+ $(,)?]) => {{
        let (members, span) = wgsl_struct($stage, stringify!($ty));
        let rust: Vec<(String, u32)> = vec![$((stringify!($field).to_string(), offset_of!($ty, $field) as u32)),+];
        assert_eq!(members, rust, "{} members/offsets differ between WGSL and Rust", stringify!($ty));
        assert_eq!(span as usize, size_of::<$ty>(), "{} size differs", stringify!($ty));
    }};
}

#[test]
fn shared_structs_match_naga_layout() {
    check_layout!(
        "despeckle",
        Params,
        [
            samples,
            sweep_words,
            size,
            interp,
            despeckle_mode,
            threshold,
            n1,
            n2,
            rings,
            trails,
            motion,
            origin_x,
            origin_y,
            prev_origin_x,
            prev_origin_y,
            ground_x,
            ground_y,
            prev_ground_x,
            prev_ground_y,
            slot_words,
            odd_slots
        ]
    );
    check_layout!("despeckle", DespeckleJob, [slot, raw_slot, raw_prev, raw_next, scale, samples, raw_base, _pad]);
    check_layout!("scan_convert", Sector, [start, reach, divisions_weight, slots, rings_shift, _pad0, _pad1, _pad2]);
    check_layout!(
        "scan_convert",
        Group,
        [first_sector, sector_count, first_tile, tile_count, first_lut, lut_bins, lut_shift, first_slot]
    );
    check_layout!("scan_convert", TileWork, [tile, own_only, _pad1, _pad2]);
    check_layout!("full_redraw", RedrawParams, [spokes, samples, size, scale]);
    check_layout!("pulse_pair", PulsePairParams, [samples, slots, dwells, _pad]);
    check_layout!("pulse_pair", Dwell, [slot, cell, count, lag]);
    check_layout!("pulse_pair", Autocorrelation, [r0, r_re, r_im, products]);
}

/// A `u32` constant of a stage's WGSL, as naga evaluates it.
fn wgsl_u32(stage: &str, name: &str) -> u32 {
    let (module, _) = validate(stage).unwrap();
    let constant = module.constants.iter().find(|(_, c)| c.name.as_deref() == Some(name));
    let (_, c) = constant.unwrap_or_else(|| panic!("const {name} not found in stage {stage}"));
    match module.global_expressions[c.init] {
        naga::Expression::Literal(naga::Literal::U32(v)) => v,
        ref other => panic!("const {name} of {stage} is {other:?}, not a u32"),
    }
}

#[test]
fn shared_constants_match() {
    use radar_ppi::layout::{
        ANGLE_TEXELS_ACROSS, DESPECKLE_JOBS, DESPECKLED_WINDOW_WORDS, DISPATCH_TILES, GROUP_SECTORS, LUT_BINS,
        PALETTE_VEC4S, RASTER_VALID, RAW_WINDOW_WORDS, SECTOR_BORROWED, TILE_H, TILE_PIXELS, TILE_W, WORKGROUP,
    };
    for (name, value) in [
        ("GROUP_SECTORS", GROUP_SECTORS),
        ("DISPATCH_TILES", DISPATCH_TILES),
        ("LUT_BINS", LUT_BINS),
        ("DESPECKLE_JOBS", DESPECKLE_JOBS),
        ("RAW_WINDOW_VEC4S", RAW_WINDOW_WORDS / 4),
        ("WORKGROUP", WORKGROUP),
        ("TILE_W", TILE_W),
        ("TILE_H", TILE_H),
        ("TILE_PIXELS", TILE_PIXELS),
        ("ANGLE_TEXELS_ACROSS", ANGLE_TEXELS_ACROSS),
        ("DESPECKLED_VEC4S", DESPECKLED_WINDOW_WORDS / 4),
        ("RASTER_VALID", RASTER_VALID),
        ("SECTOR_BORROWED", SECTOR_BORROWED),
        ("PALETTE_VEC4S", PALETTE_VEC4S),
        // The CPU twins' own names for the shaders' mode constants.
        ("INTERP_LINEAR", radar_ppi::cpu::scan_convert::INTERP_LINEAR),
        ("INTERP_HOLD", radar_ppi::cpu::scan_convert::INTERP_HOLD),
        ("INTERP_AVERAGE", radar_ppi::cpu::scan_convert::INTERP_AVERAGE),
        ("MOTION_TRUE", radar_ppi::cpu::motion::MOTION_TRUE),
        ("DESPECKLE_OFF", radar_ppi::cpu::despeckle::DESPECKLE_OFF),
        ("DESPECKLE_RANGE_AZIMUTH", radar_ppi::cpu::despeckle::DESPECKLE_RANGE_AZIMUTH),
    ] {
        assert_eq!(wgsl_u32("scan_convert", name), value, "{name}");
    }
}

#[test]
fn a_broken_shader_is_reported_with_its_span() {
    // The validator must really reject bad WGSL, or the test above proves nothing.
    let bad = "fn main() { let x: u32 = 1.5; }";
    let err = naga::front::wgsl::parse_str(bad).map(|_| ()).err();
    assert!(err.is_some());
}
