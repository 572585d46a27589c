// The benchmark's baseline, not part of the pipeline: the way radar_pi and mayara draw. Each
// display frame every pixel of the square raster recomputes its own range and bearing
// (sqrt, atan2, as their fragment shaders do) and looks up the nearest spoke's latest sample
// in a polar store. CPU twin: src/cpu/full_redraw.rs.
//#import common

@group(0) @binding(0) var<uniform> redraw: RedrawParams;
@group(0) @binding(1) var<storage, read> polar: array<u32>;
@group(0) @binding(2) var<storage, read> palette: array<u32>;
@group(0) @binding(3) var out_image: texture_storage_2d<rgba8unorm, write>;

const TAU: f32 = 6.28318530717958647692;

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= redraw.size || id.y >= redraw.size {
        return;
    }
    let c = f32(redraw.size) * 0.5;
    let dx = f32(id.x) + 0.5 - c;
    let dy = f32(id.y) + 0.5 - c;
    let r = sqrt(dx * dx + dy * dy);
    var colour = palette[PALETTE_NO_DATA];
    if r < c {
        var turns = atan2(dx, -dy) / TAU;
        if turns < 0.0 {
            turns += 1.0;
        }
        let spoke = min(u32(turns * f32(redraw.spokes)), redraw.spokes - 1u);
        let n = u32(r * redraw.scale);
        if n < redraw.samples {
            colour = palette[polar[spoke * redraw.samples + n]];
        }
    }
    textureStore(out_image, vec2<i32>(id.xy), unpack4x8unorm(colour));
}
