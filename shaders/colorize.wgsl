// Repaint after a palette change: every raster word the pixel table draws, through the new
// palette, without any sweep; a workgroup a tile (dispatched as the grid of tiles). CPU twin: src/cpu/colorize.rs.
//#import common
//#import tile
//#import place
//#import paint

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(6) var<storage, read> raster: array<u32>;

@compute @workgroup_size(TILE_PIXELS)
fn main(@builtin(workgroup_id) wid: vec3<u32>, @builtin(local_invocation_index) lid: u32) {
    // A repaint finds no sector: no angle.
    let t = tile_pixel(wid.x, wid.y, lid, 0u);
    if !t.inside {
        return;
    }
    let p = place(t.x, t.y);
    if p.inside {
        paint(p.x, p.y, raster[p.y * params.size + p.x]);
    }
}
