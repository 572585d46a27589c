// Pulse-pair autocorrelation (seed 000, equation 2), one thread per target dwell: R(0) over
// the dwell's M sweeps and R(Δm) over its L = M − Δm lagged products, from the I/Q ring.
// The velocity, its sign and the quality index are derived on the CPU from these (a few per
// target). CPU twin: src/cpu/pulse_pair.rs.
//#import common

@group(0) @binding(0) var<uniform> pp: PulsePairParams;
@group(0) @binding(1) var<storage, read> dwells: array<Dwell>;
@group(0) @binding(2) var<storage, read> iq: array<vec2<f32>>;
@group(0) @binding(3) var<storage, read_write> out: array<Autocorrelation>;

fn z(d: Dwell, m: u32) -> vec2<f32> {
    return iq[((d.slot + m) % pp.slots) * pp.samples + d.cell];
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= pp.dwells {
        return;
    }
    let d = dwells[id.x];
    var r0 = 0.0;
    for (var m = 0u; m < d.count; m++) {
        let a = z(d, m);
        r0 += a.x * a.x + a.y * a.y;
    }
    var re = 0.0;
    var im = 0.0;
    var products = 0u;
    if d.lag >= 1u && d.count > d.lag {
        products = d.count - d.lag;
        for (var m = 0u; m < products; m++) {
            let a = z(d, m);
            let b = z(d, m + d.lag);
            // conj(a)·b
            re += a.x * b.x + a.y * b.y;
            im += a.x * b.y - a.y * b.x;
        }
    }
    var result: Autocorrelation;
    result.r0 = r0 / f32(max(d.count, 1u));
    result.r_re = re / f32(max(products, 1u));
    result.r_im = im / f32(max(products, 1u));
    result.products = products;
    out[id.x] = result;
}
