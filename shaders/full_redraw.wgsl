// The benchmark's baseline, not part of the pipeline: every pixel recomputed each display frame
// from a polar store of the latest sample of every spoke, nearest spoke by angle, the way
// radar_pi and mayara draw. CPU twin: src/cpu/full_redraw.rs.
//#import common

@group(0) @binding(0) var<uniform> redraw: RedrawParams;
@group(0) @binding(1) var<storage, read> table_pixel: array<u32>;
@group(0) @binding(2) var<storage, read> table_angle: array<u32>;
@group(0) @binding(3) var<storage, read> table_radius: array<f32>;
@group(0) @binding(4) var<storage, read> polar: array<u32>;
@group(0) @binding(5) var<storage, read> palette: array<u32>;
@group(0) @binding(6) var out_image: texture_storage_2d<rgba8unorm, write>;

@compute @workgroup_size(256)
fn main(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    let k = thread_index(wid, nwg, lid);
    if k >= arrayLength(&table_pixel) {
        return;
    }
    let pix = table_pixel[k];
    let spoke = min(table_angle[k] / redraw.spoke_width, redraw.spokes - 1u);
    let n = u32(table_radius[k] * redraw.scale);
    var colour = palette[PALETTE_NO_DATA];
    if n < redraw.samples {
        colour = palette[polar[spoke * redraw.samples + n]];
    }
    textureStore(out_image, vec2<i32>(i32(pix & 0xFFFFu), i32(pix >> 16u)), unpack4x8unorm(colour));
}
