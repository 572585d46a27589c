// Where a pixel of the table is drawn, and where the ground remembers it. Imported by
// scan_convert, colorize and motion (each declares `params`). CPU twin: src/cpu/place.rs.
//
// In true motion the radar's origin is drawn at the raster's centre + (origin_x, origin_y):
// a table pixel (x, y) lands that far off, and past the raster's edge not at all. With true trails
// a pixel's trail memory is the ground cell under it, own ship's displacement
// (ground_x, ground_y) further on, in a buffer that wraps (toroidal): cells that come into
// view as own ship moves are cleared by the motion pass.

// a mod n, in [0, n) for any a (WGSL's % keeps the sign of a).
fn wrap(a: i32, n: u32) -> u32 {
    let r = a % i32(n);
    return u32(select(r, r + i32(n), r < 0));
}

// (p + a) mod n for a pixel p < n: a, the same for every thread, reduced first, then one
// conditional subtraction. A `%` of a value that differs between threads is a scalar division
// a lane on lavapipe.
fn offset_wrap(p: u32, a: i32, n: u32) -> u32 {
    let v = p + wrap(a, n);
    return select(v, v - n, v >= n);
}

struct Place {
    inside: bool,
    x: u32,
    y: u32,
}

fn place(px: u32, py: u32) -> Place {
    var p: Place;
    let x = i32(px) + params.origin_x;
    let y = i32(py) + params.origin_y;
    let n = i32(params.size);
    p.inside = x >= 0 && y >= 0 && x < n && y < n;
    p.x = u32(max(x, 0));
    p.y = u32(max(y, 0));
    return p;
}

// The ground memory's cell of a table pixel (true trails).
fn ground_cell(px: u32, py: u32) -> u32 {
    let gx = offset_wrap(px, params.ground_x, params.size);
    let gy = offset_wrap(py, params.ground_y, params.size);
    return gy * params.size + gx;
}

// 4r², an integer: r is raster pixel (x, y)'s centre's distance from the radar's origin drawn
// (ox, oy) off the raster's centre.
fn four_r2(x: u32, y: u32, ox: i32, oy: i32) -> u32 {
    let n = i32(params.size);
    let dx = 2 * (i32(x) - ox) + 1 - n;
    let dy = 2 * (i32(y) - oy) + 1 - n;
    return u32(dx * dx + dy * dy);
}

// Whether raster pixel (x, y) is inside the radar's coverage with its origin drawn
// (ox, oy) off the centre: the pixel table's own test, r < size/2, in integers.
fn covered(x: u32, y: u32, ox: i32, oy: i32) -> bool {
    return four_r2(x, y, ox, oy) < params.size * params.size;
}
