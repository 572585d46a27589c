// Shared structs and constants. Each mirrors a type in src/layout.rs; src/tests/shaders.rs checks
// the two layouts against each other through naga.

const WORKGROUP: u32 = 256u;
// Scan conversion's tiles of the raster, one workgroup each, a thread four pixels of a row
// (layout::TILE_W, TILE_H; the threads are the shaders' own).
const TILE_W: u32 = 16u;
const TILE_H: u32 = 16u;
const TILE_PIXELS: u32 = TILE_W * TILE_H;
const TILE_THREADS: u32 = TILE_PIXELS / 4u;
// The pixel table's texture: texels a row (layout::ANGLE_TEXELS_ACROSS).
const ANGLE_TEXELS_ACROSS: u32 = 1024u;
// The uniform windows of one scan_convert dispatch (layout::GROUP_SECTORS, DISPATCH_TILES).
const GROUP_SECTORS: u32 = 1024u;
const DISPATCH_TILES: u32 = 4096u;
// The uniform window of a group's sector lookup table (layout::LUT_BINS).
const LUT_BINS: u32 = 4096u;
// The uniform windows of one despeckle dispatch: its jobs, and the raw ring in vec4s (64 KiB)
// (layout::DESPECKLE_JOBS, RAW_WINDOW_WORDS).
const DESPECKLE_JOBS: u32 = 2048u;
const RAW_WINDOW_VEC4S: u32 = 4096u;
// The uniform window of the despeckled ring one scan_convert dispatch reads, in vec4s (64 KiB;
// layout::DESPECKLED_WINDOW_WORDS).
const DESPECKLED_VEC4S: u32 = 4096u;
const NO_SLOT: u32 = 0xFFFFFFFFu;
const RASTER_VALID: u32 = 0x100u;
// Sector::rings_shift's bit for a sector borrowed from the group before (layout::SECTOR_BORROWED).
const SECTOR_BORROWED: u32 = 0x80000000u;
const INTERP_LINEAR: u32 = 0u;
const INTERP_HOLD: u32 = 1u;
const INTERP_AVERAGE: u32 = 2u;
const MOTION_RELATIVE: u32 = 0u;
const MOTION_TRUE_TRAILS: u32 = 1u;
const MOTION_TRUE: u32 = 2u;
const DESPECKLE_OFF: u32 = 0u;
const DESPECKLE_RANGE: u32 = 1u;
const DESPECKLE_RANGE_AZIMUTH: u32 = 2u;
// Index of the no-data colour in the palette buffer, after the 256 amplitude colours; the
// 256 trail colours follow it.
const PALETTE_NO_DATA: u32 = 256u;
const PALETTE_TRAILS: u32 = 257u;
const PALETTE_VEC4S: u32 = 129u;
// A raster word: amplitude in bits 0-7, RASTER_VALID, the trail level in bits 16-23.
const TRAIL_SHIFT: u32 = 16u;

struct Params {
    samples: u32,
    sweep_words: u32,
    size: u32,
    interp: u32,
    despeckle_mode: u32,
    threshold: u32,
    n1: u32,
    n2: u32,
    rings: u32,
    // Trail persistence: the share (of 256) of a pixel's last level kept after a rotation; 0 = off.
    trails: u32,
    motion: u32,
    // True motion: the radar's origin in pixels from the raster's centre, now and before.
    origin_x: i32,
    origin_y: i32,
    prev_origin_x: i32,
    prev_origin_y: i32,
    // True trails: own ship's ground displacement in pixels (x east, y south), now and before.
    ground_x: i32,
    ground_y: i32,
    prev_ground_x: i32,
    prev_ground_y: i32,
    // u32 words of a despeckled slot: its rings a byte each, four to a word.
    slot_words: u32,
    odd_slots: u32,
}

struct DespeckleJob {
    // Its despeckled slot; it and its neighbours in the raw window from raw_base (NO_SLOT: none).
    slot: u32,
    raw_slot: u32,
    raw_prev: u32,
    raw_next: u32,
    scale: f32,
    samples: u32,
    raw_base: u32,
    _pad: u32,
}

struct Sector {
    start: u32,
    reach: u32,
    // N in bits 0–14, round(2^16 / N) in bits 15–31.
    divisions_weight: u32,
    // The sweeps' despeckled slots in the group's two windows (layout::window_pair): the even
    // one's in bits 0–14, the odd one's in bits 16–30, bit 15 set where a is the odd one, bit 31
    // where b is.
    slots: u32,
    // The rings each sweep's samples reach (none for a gap in the data), a's in bits 0–11 and
    // b's in bits 12–23, log2 δ in bits 24–30, and SECTOR_BORROWED.
    rings_shift: u32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}

struct TileWork {
    tile: u32,
    // 1 where the group before drew the tile too: only the group's own sectors are drawn here,
    // not those it borrowed (layout::TileWork::own_only).
    own_only: u32,
    _pad1: u32,
    _pad2: u32,
}

struct Group {
    first_sector: u32,
    sector_count: u32,
    first_tile: u32,
    tile_count: u32,
    first_lut: u32,
    lut_bins: u32,
    lut_shift: u32,
    // The despeckled window's first slot.
    first_slot: u32,
}

struct RedrawParams {
    spokes: u32,
    samples: u32,
    size: u32,
    scale: f32,
}

struct PulsePairParams {
    samples: u32,
    slots: u32,
    dwells: u32,
    _pad: u32,
}

struct Dwell {
    slot: u32,
    cell: u32,
    count: u32,
    lag: u32,
}

struct Autocorrelation {
    r0: f32,
    r_re: f32,
    r_im: f32,
    products: u32,
}
