// A tile's pixels: pixel `k` (row by row) of the tile at column `tx`, row `ty` of tiles —
// where it is, whether its centre is inside the range circle, its ring (⌊r⌋, in integers) and,
// inside, its angle from the tiled pixel table, read four pixels at a time (`tile_angles`).
// Imported by scan_convert and colorize (each declares `params` and imports place); the table
// is binding 4 of group 0, a texture of four angles a texel, which colorize, reading no angle,
// leaves unbound. CPU twin: src/cpu/tile.rs.

@group(0) @binding(4) var angles: texture_2d<u32>;

struct TilePixel {
    inside: bool,
    x: u32,
    y: u32,
    angle: u32,
    ring: u32,
}

// ⌊√q⌋ exactly: the f32 root is within one of it.
fn isqrt(q: u32) -> u32 {
    var s = u32(sqrt(f32(q)));
    if s * s > q {
        s -= 1u;
    }
    if (s + 1u) * (s + 1u) <= q {
        s += 1u;
    }
    return s;
}

// The table's angles of pixels 4q … 4q + 3 of the tile, four neighbours in a row: one texel
// for four pixels. lavapipe pays a scalar load a lane for any storage read, whatever its size
// (a load a pixel was about 16 ms of a 2048² rotation), and a texel read costs it less than a
// storage read of the same 16 bytes (docs/BENCHMARKS.md).
fn tile_angles(tx: u32, ty: u32, q: u32) -> vec4<u32> {
    let across = (params.size + TILE_W - 1u) / TILE_W;
    let i = (ty * across + tx) * (TILE_PIXELS / 4u) + q;
    return textureLoad(angles, vec2<u32>(i % ANGLE_TEXELS_ACROSS, i / ANGLE_TEXELS_ACROSS), 0);
}

// Pixel k of the tile, `angle` its entry of the table (from `tile_angles`).
fn tile_pixel(tx: u32, ty: u32, k: u32, angle: u32) -> TilePixel {
    var t: TilePixel;
    t.x = tx * TILE_W + k % TILE_W;
    t.y = ty * TILE_H + k / TILE_W;
    // q = 4r² (place.wgsl): inside is r < size/2 (past the raster's edge is outside too), and
    // the ring ⌊r⌋ = ⌊⌊√q⌋ / 2⌋.
    let q = four_r2(t.x, t.y, 0, 0);
    t.inside = q < params.size * params.size;
    if t.inside {
        t.ring = isqrt(q) / 2u;
        t.angle = angle;
    }
    return t;
}
