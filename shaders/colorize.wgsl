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
    if workgroup_index(wid, nwg) >= dispatch_group.chunk_count {
        return;
    }
    let c = chunk_of(wid, nwg);
    let s = sectors[c.sector];
    let local = c.start + lid;
    if local >= s.count {
        return;
    }
    let pixel = table[s.first + local].pixel;
    let x = pixel & 0xFFFFu;
    let y = pixel >> 16u;
    paint(x, y, raster[y * params.size + x]);
}
