//! The CPU twins' storage buffers: u32 words that the workgroups of one dispatch, run in
//! parallel on the CPU's cores (rayon), read and write as the shaders' invocations do.
//!
//! Relaxed atomics, so sharing them needs no `unsafe` (on x86 and ARM they are plain loads and
//! stores). The stages keep the shaders' own rule — no two invocations of one dispatch write
//! one word, and none reads a word another writes — so the result is the same in any order
//! and the same as the GPU's. The one reader that is not an atomic load, scan_convert's SIMD
//! loop loading blocks of the despeckled ring (`cells`), reads words no stage writes while it
//! runs.

use rayon::prelude::*;
use std::sync::atomic::{AtomicU32, Ordering::Relaxed};

/// Runs `workgroup(k)` for k in 0..n: on every core when there are at least `parallel_from`,
/// else in turn on this thread. A small dispatch (a real-time display's frame) stays on one
/// core: rayon's workers spin a while after each call, which cost the paced `radar-ppi bench`
/// about a third more CPU time than the work itself.
pub fn dispatch(n: u32, parallel_from: u32, workgroup: impl Fn(u32) + Sync + Send) {
    if n >= parallel_from {
        (0..n).into_par_iter().for_each(workgroup);
    } else {
        (0..n).for_each(workgroup);
    }
}

pub struct Words(Vec<AtomicU32>);

impl Words {
    pub fn zeroed(len: usize) -> Self {
        Words((0..len).map(|_| AtomicU32::new(0)).collect())
    }

    pub fn get(&self, i: usize) -> u32 {
        self.0[i].load(Relaxed)
    }

    pub fn set(&self, i: usize, word: u32) {
        self.0[i].store(word, Relaxed)
    }

    /// The words themselves, for the SIMD pixel loop's block loads and stores
    /// (`scan_convert::simd`).
    pub(crate) fn cells(&self) -> &[AtomicU32] {
        &self.0
    }

    pub fn to_vec(&self) -> Vec<u32> {
        self.0.iter().map(|w| w.load(Relaxed)).collect()
    }
}
