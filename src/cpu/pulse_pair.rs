//! CPU twin of shaders/pulse_pair.wgsl: each dwell's autocorrelation at lag 0 and Δm.

use crate::layout::{Autocorrelation, Dwell, PulsePairParams};

fn z(pp: &PulsePairParams, iq: &[[f32; 2]], d: &Dwell, m: u32) -> [f32; 2] {
    iq[(((d.slot + m) % pp.slots) * pp.samples + d.cell) as usize]
}

pub fn pulse_pair(pp: &PulsePairParams, dwells: &[Dwell], iq: &[[f32; 2]], out: &mut [Autocorrelation]) {
    for id in 0..pp.dwells as usize {
        let d = &dwells[id];
        let mut r0 = 0.0f32;
        for m in 0..d.count {
            let a = z(pp, iq, d, m);
            r0 += a[0] * a[0] + a[1] * a[1];
        }
        let mut re = 0.0f32;
        let mut im = 0.0f32;
        let mut products = 0;
        if d.lag >= 1 && d.count > d.lag {
            products = d.count - d.lag;
            for m in 0..products {
                let a = z(pp, iq, d, m);
                let b = z(pp, iq, d, m + d.lag);
                // conj(a)·b
                re += a[0] * b[0] + a[1] * b[1];
                im += a[0] * b[1] - a[1] * b[0];
            }
        }
        out[id] = Autocorrelation {
            r0: r0 / d.count.max(1) as f32,
            r_re: re / products.max(1) as f32,
            r_im: im / products.max(1) as f32,
            products,
        };
    }
}
