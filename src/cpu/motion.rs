//! CPU twin of shaders/motion.wgsl: after own ship moved a pixel or more, true motion blanks
//! the pixels the radar no longer covers, and true trails forget the cells of the wrapping
//! ground memory that came into view.

use super::colorize::{Palette, paint};
use super::pitch::row_pitch;
use super::place::{covered, wrap};
use super::words::Words;
use crate::layout::{MOTION_TRUE_TRAILS, Params};

pub(crate) const MOTION_TRUE: u32 = 2;

// Whether slot s (of n, wrapping) is among those the offset passed over from `before` to `after`:
// [min, max) wrapped, or all of them after a move of n or more.
fn passed(s: u32, before: i32, after: i32, n: u32) -> bool {
    let lo = before.min(after);
    let span = (before.max(after) - lo) as u32;
    if span >= n {
        return true;
    }
    (s + n - wrap(lo, n)) % n < span
}

pub(crate) fn motion(params: &Params, raster: &Words, ground: &Words, palette: &Palette, image: &Words) {
    let (n, pitch) = (params.size, row_pitch(params.size));
    for y in 0..n {
        for x in 0..n {
            if params.motion == MOTION_TRUE {
                let was = covered(params, x, y, params.prev_origin_x, params.prev_origin_y);
                if was && !covered(params, x, y, params.origin_x, params.origin_y) {
                    let at = (y * pitch + x) as usize;
                    raster.set(at, 0);
                    paint(palette, image, at, 0);
                }
            }
            if params.motion == MOTION_TRUE_TRAILS {
                let column = passed(x, params.prev_ground_x, params.ground_x, n);
                let row = passed(y, params.prev_ground_y, params.ground_y, n);
                if column || row {
                    ground.set((y * n + x) as usize, 0);
                }
            }
        }
    }
}
