//! Own ship's movement as the display needs it for true trails and true motion: its
//! displacement over the ground, dead-reckoned from the log (course and speed over ground)
//! between readings, turned into the picture's frame and its pixels; and, in true motion,
//! where own ship is drawn, reset to the far side when it nears the edge.

use crate::config::Motion;
use crate::raster::RasterGeometry;

/// True motion resets when own ship is drawn this share of the radius off the centre…
const RESET_AT: f64 = 0.6;
/// …to this share of the radius astern of the centre, so it crosses the picture again.
const RESET_TO: f64 = 0.5;

/// Own ship's offsets for `Ppi::set_motion`, pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Offsets {
    pub origin_px: [i32; 2],
    pub ground_px: [i32; 2],
}

#[derive(Clone, Debug, Default)]
pub(crate) struct OwnMotion {
    /// Time the displacement is at.
    t_s: Option<f64>,
    /// Displacement over the ground since the stream began, metres east and north.
    east_m: f64,
    north_m: f64,
    /// The log's last velocity, m/s east and north.
    velocity: [f64; 2],
    /// True motion: the displacement (m) at which own ship was drawn at the centre.
    centre_m: [f64; 2],
}

impl OwnMotion {
    /// A log reading at `t_s`: the movement so far at the old velocity, then the new one.
    pub fn velocity(&mut self, t_s: f64, speed_mps: f64, course_deg: f64) {
        if !(speed_mps.is_finite() && course_deg.is_finite()) {
            return;
        }
        self.advance(t_s);
        let c = course_deg.to_radians();
        self.velocity = [speed_mps * c.sin(), speed_mps * c.cos()];
    }

    /// Dead reckoning to `t_s` (a clock going back restarts it there).
    pub fn advance(&mut self, t_s: f64) {
        if !t_s.is_finite() {
            return;
        }
        if let Some(t) = self.t_s.filter(|&t| t_s >= t) {
            self.east_m += self.velocity[0] * (t_s - t);
            self.north_m += self.velocity[1] * (t_s - t);
        }
        self.t_s = Some(t_s);
    }

    /// The offsets for a picture of `geometry` whose up is true bearing `up_deg`; and whether
    /// true motion was reset (the picture must be drawn again around the new origin).
    pub fn offsets(&mut self, motion: Motion, geometry: &RasterGeometry, up_deg: f64) -> (Offsets, bool) {
        let mpp = geometry.metres_per_px();
        let picture = |east: f64, north: f64| {
            let u = up_deg.to_radians();
            // Right and down on the picture, metres.
            [east * u.cos() - north * u.sin(), -(north * u.cos() + east * u.sin())]
        };
        let px = |m: [f64; 2]| m.map(|v| (v / mpp).round().clamp(-1e9, 1e9) as i32);
        let ground_px = px(picture(self.east_m, self.north_m));
        if motion != Motion::True {
            return (Offsets { origin_px: [0, 0], ground_px }, false);
        }
        let radius = geometry.radius_px();
        let off = picture(self.east_m - self.centre_m[0], self.north_m - self.centre_m[1]);
        let reset = off[0].hypot(off[1]) / mpp > RESET_AT * radius;
        if reset {
            // Astern along the way it is heading on the picture, so it crosses the picture.
            let way = picture(self.velocity[0], self.velocity[1]);
            let speed = way[0].hypot(way[1]);
            let astern = if speed > 0.0 { way.map(|w| -w / speed * RESET_TO * radius * mpp) } else { [0.0, 0.0] };
            // centre_m is in ground metres: turn the picture offset back (the inverse rotation).
            let u = up_deg.to_radians();
            let (east, north) =
                (astern[0] * u.cos() - astern[1] * u.sin(), -(astern[1] * u.cos()) - astern[0] * u.sin());
            self.centre_m = [self.east_m - east, self.north_m - north];
        }
        let origin = picture(self.east_m - self.centre_m[0], self.north_m - self.centre_m[1]);
        (Offsets { origin_px: px(origin), ground_px }, reset)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geometry() -> RasterGeometry {
        RasterGeometry { size: 200, display_range_m: 1000.0 } // 10 m a pixel, radius 100 px
    }

    #[test]
    fn own_ship_steaming_north_moves_up_the_true_motion_picture_and_resets_astern() {
        let mut m = OwnMotion::default();
        m.velocity(0.0, 10.0, 0.0);
        m.advance(30.0); // 300 m north: 30 px up
        let (o, reset) = m.offsets(Motion::True, &geometry(), 0.0);
        assert_eq!((o.origin_px, o.ground_px, reset), ([0, -30], [0, -30], false));
        m.advance(61.0); // 610 m: past 60 % of the radius, reset to 50 px astern (below)
        let (o, reset) = m.offsets(Motion::True, &geometry(), 0.0);
        assert!(reset);
        assert_eq!(o.origin_px, [0, 50]);
        m.advance(71.0);
        let (o, _) = m.offsets(Motion::True, &geometry(), 0.0);
        assert_eq!(o.origin_px, [0, 40]);
    }

    #[test]
    fn course_up_turns_the_ground_into_the_picture() {
        let mut m = OwnMotion::default();
        m.velocity(0.0, 10.0, 90.0); // east
        m.advance(10.0); // 100 m east
        // With 090° up, east is up the picture.
        let (o, _) = m.offsets(Motion::TrueTrails, &geometry(), 90.0);
        assert_eq!(o.ground_px, [0, -10]);
    }
}
