// Repaint after a palette change: the raster words of the sectors given (the whole pixel
// table) through the new palette, without any sweep. CPU twin: src/cpu/colorize.rs.
//#import common
//#import chunk
//#import paint

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(6) var<storage, read> raster: array<u32>;

@compute @workgroup_size(256)
fn main(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    let w = work_of(wid, nwg, lid);
    if !w.valid {
        return;
    }
    let x = w.entry.pixel & 0xFFFFu;
    let y = w.entry.pixel >> 16u;
    paint(x, y, raster[y * params.size + x]);
}
