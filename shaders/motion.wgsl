// Own ship moved by a pixel or more: one thread per raster pixel. CPU twin: src/cpu/motion.rs.
// True motion: a pixel the radar covered with its origin where it was, and covers no longer,
// becomes no-data (else the picture's trailing edge would keep old echoes). True trails: a
// cell of the wrapping ground memory whose column or row came into view (own ship moved
// towards it) is forgotten (it held the opposite edge's ground).
//#import common
//#import place
//#import paint

@group(0) @binding(0) var<uniform> params: Params;
@group(0) @binding(6) var<storage, read_write> raster: array<u32>;
@group(0) @binding(7) var<storage, read_write> ground: array<u32>;

// Whether slot s (of n, wrapping) is among those the offset passed over from `before` to `after`:
// [min, max) wrapped, or all of them after a move of n or more.
fn passed(s: u32, before: i32, after: i32, n: u32) -> bool {
    let lo = min(before, after);
    let span = u32(max(before, after) - lo);
    if span >= n {
        return true;
    }
    return (s + n - wrap(lo, n)) % n < span;
}

@compute @workgroup_size(16, 16)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let n = params.size;
    if id.x >= n || id.y >= n {
        return;
    }
    if params.motion == MOTION_TRUE {
        let was = covered(id.x, id.y, params.prev_origin_x, params.prev_origin_y);
        if was && !covered(id.x, id.y, params.origin_x, params.origin_y) {
            raster[id.y * n + id.x] = 0u;
            paint(id.x, id.y, 0u);
        }
    }
    if params.motion == MOTION_TRUE_TRAILS {
        let column = passed(id.x, params.prev_ground_x, params.ground_x, n);
        let row = passed(id.y, params.prev_ground_y, params.ground_y, n);
        if column || row {
            ground[id.y * n + id.x] = 0u;
        }
    }
}
