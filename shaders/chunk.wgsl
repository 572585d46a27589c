// Which table entry a thread works on: its workgroup's chunk names the sector and where in it
// the workgroup starts. Imported by scan_convert and colorize; bindings 1-4 of group 0.

@group(0) @binding(1) var<uniform> dispatch_group: Group;
@group(0) @binding(2) var<storage, read> sectors: array<Sector>;
@group(0) @binding(3) var<storage, read> chunks: array<Chunk>;
@group(0) @binding(4) var<storage, read> table: array<TableEntry>;

// The chunk of this workgroup; only called for workgroups below the group's chunk count.
fn chunk_of(wid: vec3<u32>, nwg: vec3<u32>) -> Chunk {
    return chunks[dispatch_group.first_chunk + workgroup_index(wid, nwg)];
}
