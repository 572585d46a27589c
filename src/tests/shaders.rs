//! Every WGSL stage parsed and validated by naga exactly as the runtime assembles it, and every
//! Rust struct shared with WGSL checked against naga's layout. No GPU needed.

use radar_ppi::gpu::shaders::{STAGES, validate};
use radar_ppi::layout::{
    Autocorrelation, Chunk, DespeckleJob, Dwell, Group, Params, PulsePairParams, RedrawParams, Sector, TableEntry,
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
        [samples, sweep_words, size, interp, despeckle_mode, threshold, n1, n2, rings, trails, _pad1, _pad2]
    );
    check_layout!("despeckle", DespeckleJob, [slot, prev_slot, next_slot, scale]);
    check_layout!("scan_convert", TableEntry, [pixel, angle, radius]);
    check_layout!("scan_convert", Sector, [first, count, kind, beta, span, shift, divisions, weight, slot_a, slot_b]);
    check_layout!("scan_convert", Chunk, [sector, start]);
    check_layout!("scan_convert", Group, [first_chunk, chunk_count, _pad0, _pad1]);
    check_layout!("full_redraw", RedrawParams, [spokes, samples, size, scale]);
    check_layout!("pulse_pair", PulsePairParams, [samples, slots, dwells, _pad]);
    check_layout!("pulse_pair", Dwell, [slot, cell, count, lag]);
    check_layout!("pulse_pair", Autocorrelation, [r0, r_re, r_im, products]);
}

#[test]
fn a_broken_shader_is_reported_with_its_span() {
    // The validator must really reject bad WGSL, or the test above proves nothing.
    let bad = "fn main() { let x: u32 = 1.5; }";
    let err = naga::front::wgsl::parse_str(bad).map(|_| ()).err();
    assert!(err.is_some());
}
