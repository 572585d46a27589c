// Shared structs and constants. Each mirrors a type in src/layout.rs; tests/shaders.rs checks
// the two layouts against each other through naga.

const WORKGROUP: u32 = 256u;
const NO_SLOT: u32 = 0xFFFFFFFFu;
const RASTER_VALID: u32 = 0x100u;
const SECTOR_INTERPOLATE: u32 = 0u;
const SECTOR_NO_DATA: u32 = 1u;
const INTERP_LINEAR: u32 = 0u;
const INTERP_HOLD: u32 = 1u;
const INTERP_AVERAGE: u32 = 2u;
const DESPECKLE_OFF: u32 = 0u;
const DESPECKLE_RANGE: u32 = 1u;
const DESPECKLE_RANGE_AZIMUTH: u32 = 2u;
// Index of the no-data colour in the palette buffer, after the 256 amplitude colours.
const PALETTE_NO_DATA: u32 = 256u;

struct Params {
    samples: u32,
    sweep_words: u32,
    size: u32,
    interp: u32,
    despeckle_mode: u32,
    threshold: u32,
    n1: u32,
    n2: u32,
}

struct DespeckleJob {
    slot: u32,
    prev_slot: u32,
    next_slot: u32,
    _pad: u32,
}

struct Sector {
    first: u32,
    count: u32,
    offset: u32,
    kind: u32,
    beta: u32,
    delta: u32,
    divisions: u32,
    slot_a: u32,
    slot_b: u32,
    scale_a: f32,
    scale_b: f32,
    span: u32,
}

struct Group {
    first_sector: u32,
    sector_count: u32,
    thread_count: u32,
    _pad: u32,
}

// Linear thread index of a 1-D pass that may spill into y (see Group::workgroups).
fn thread_index(wid: vec3<u32>, nwg: vec3<u32>, lid: u32) -> u32 {
    return (wid.y * nwg.x + wid.x) * WORKGROUP + lid;
}

struct RedrawParams {
    spokes: u32,
    samples: u32,
    size: u32,
    spoke_width: u32,
    scale: f32,
    _pad0: u32,
    _pad1: u32,
    _pad2: u32,
}
