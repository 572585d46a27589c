// Colour after interpolation: a raster word through the palette into the display texture.
// Imported by scan_convert (which paints each pixel as it writes it), colorize (which
// repaints after a palette change) and motion (which blanks what true motion uncovers);
// bindings 8 and 9 of group 0.

// 256 amplitude colours, the no-data colour, 256 trail colours; RGBA8 packed low byte first
// (sRGB-encoded), four to a vec4. A trail stronger than the pixel's echo shows in the trail
// colours. A uniform buffer: lavapipe reads one almost for free, where a storage word costs a
// load per lane (docs/BENCHMARKS.md).
@group(0) @binding(8) var<uniform> palette: array<vec4<u32>, PALETTE_VEC4S>;
@group(0) @binding(9) var out_image: texture_storage_2d<rgba8unorm, write>;

fn colour(i: u32) -> u32 {
    return palette[i / 4u][i % 4u];
}

// The colour's index is chosen first and the palette read once: lavapipe reads every load
// written in a shader for every lane, whichever branch the lane takes (docs/BENCHMARKS.md).
fn paint(x: u32, y: u32, word: u32) {
    var i = PALETTE_NO_DATA;
    if (word & RASTER_VALID) != 0u {
        let level = word & 0xFFu;
        let trail = (word >> TRAIL_SHIFT) & 0xFFu;
        i = select(level, PALETTE_TRAILS + trail, trail > level);
    }
    textureStore(out_image, vec2<i32>(i32(x), i32(y)), unpack4x8unorm(colour(i)));
}
