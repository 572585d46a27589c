// Which table entry a thread works on: its workgroup's chunk names the sector and where in it
// the workgroup starts. Imported by scan_convert and colorize; bindings 1-4 of group 0.

@group(0) @binding(1) var<uniform> dispatch_group: Group;
@group(0) @binding(2) var<storage, read> sectors: array<Sector>;
@group(0) @binding(3) var<storage, read> chunks: array<Chunk>;
@group(0) @binding(4) var<storage, read> table: array<TableEntry>;

// A thread's pixel: its sector and table entry; `valid` is false for threads past the last
// chunk or past the end of their sector.
struct Work {
    valid: bool,
    sector: Sector,
    entry: TableEntry,
}

fn work_of(wid: vec3<u32>, nwg: vec3<u32>, lid: u32) -> Work {
    var w: Work;
    let index = workgroup_index(wid, nwg);
    if index >= dispatch_group.chunk_count {
        return w;
    }
    let c = chunks[dispatch_group.first_chunk + index];
    w.sector = sectors[c.sector];
    let local = c.start + lid;
    if local >= w.sector.count {
        return w;
    }
    w.entry = table[w.sector.first + local];
    w.valid = true;
    return w;
}
