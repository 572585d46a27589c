//! CPU twin of shaders/place.wgsl: where a table pixel is drawn (true motion moves the radar's
//! origin off the centre) and which cell of the ground memory holds its trail (true trails).

use crate::layout::Params;

/// a mod n, in [0, n) for any a.
pub fn wrap(a: i32, n: u32) -> u32 {
    let r = a % n as i32;
    (if r < 0 { r + n as i32 } else { r }) as u32
}

/// (p + a) mod n for a pixel p < n: a reduced first, then one conditional subtraction (the
/// shader's way to keep a per-thread division out).
fn offset_wrap(p: u32, a: i32, n: u32) -> u32 {
    let v = p + wrap(a, n);
    if v >= n { v - n } else { v }
}

pub struct Place {
    pub inside: bool,
    pub x: u32,
    pub y: u32,
}

pub fn place(params: &Params, px: u32, py: u32) -> Place {
    let x = px as i32 + params.origin_x;
    let y = py as i32 + params.origin_y;
    let n = params.size as i32;
    Place { inside: x >= 0 && y >= 0 && x < n && y < n, x: x.max(0) as u32, y: y.max(0) as u32 }
}

/// The ground memory's cell of a table pixel (true trails).
pub fn ground_cell(params: &Params, px: u32, py: u32) -> u32 {
    let gx = offset_wrap(px, params.ground_x, params.size);
    let gy = offset_wrap(py, params.ground_y, params.size);
    gy * params.size + gx
}

/// 4r², an integer: r is raster pixel (x, y)'s centre's distance from the radar's origin drawn
/// (ox, oy) off the raster's centre.
pub fn four_r2(params: &Params, x: u32, y: u32, ox: i32, oy: i32) -> u32 {
    let n = params.size as i32;
    let dx = 2 * (x as i32 - ox) + 1 - n;
    let dy = 2 * (y as i32 - oy) + 1 - n;
    (dx * dx + dy * dy) as u32
}

/// Whether raster pixel (x, y) is inside the radar's coverage with its origin drawn (ox, oy)
/// off the centre: the pixel table's own test, r < size/2, in integers.
pub fn covered(params: &Params, x: u32, y: u32, ox: i32, oy: i32) -> bool {
    four_r2(params, x, y, ox, oy) < params.size * params.size
}
