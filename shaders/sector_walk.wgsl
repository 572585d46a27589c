// The sectors of one dispatch group, and which sector a thread works on.
// Imported by scan_convert and colorize; bindings 1 and 2 of group 0.

@group(0) @binding(1) var<uniform> dispatch_group: Group;
@group(0) @binding(2) var<storage, read> sectors: array<Sector>;

// The sector holding thread `gid` of the group: the last one whose offset is <= gid.
fn find_sector(gid: u32) -> u32 {
    var lo = dispatch_group.first_sector;
    var hi = dispatch_group.first_sector + dispatch_group.sector_count;
    while hi - lo > 1u {
        let mid = (lo + hi) / 2u;
        if sectors[mid].offset <= gid {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return lo;
}
