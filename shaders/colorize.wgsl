// Repaint after a palette change: the raster words of the sectors given (the whole pixel
// table) through the new palette, without any sweep. CPU twin: src/cpu/colorize.rs.
//#import common
//#import sector_walk
//#import paint

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(3) var<storage, read> table_pixel: array<u32>;
@group(0) @binding(7) var<storage, read> raster: array<u32>;

@compute @workgroup_size(256)
fn main(
    @builtin(workgroup_id) wid: vec3<u32>,
    @builtin(num_workgroups) nwg: vec3<u32>,
    @builtin(local_invocation_index) lid: u32,
) {
    let gid = thread_index(wid, nwg, lid);
    if gid >= dispatch_group.thread_count {
        return;
    }
    let s = sectors[find_sector(gid)];
    let pix = table_pixel[s.first + (gid - s.offset)];
    let x = pix & 0xFFFFu;
    let y = pix >> 16u;
    paint(x, y, raster[y * params.size + x]);
}
