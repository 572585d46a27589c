//! The PNG of `bench-track --plot`: one scenario's six 95th-percentile errors against time
//! since acquisition, a panel each (row 1: relative course °, relative speed kn, CPA NM;
//! row 2: TCPA min, true course °, true speed kn), without Doppler aiding in blue and with it
//! in orange, the 3-minute limit as a red line and the 1-minute limit as a dark red one.
//! Axes: 0 to the run's minutes across, 0 to three times the 3-minute limit up, labelled
//! with the overlay's digits. Drawn with `image`: a few lines, no font or plotting crate.

use crate::overlay::{fill, text};
use image::{Rgba, RgbaImage};

const PANEL: (i64, i64) = (360, 240);
const MARGIN: (i64, i64) = (48, 24);
const BLUE: [u8; 3] = [40, 90, 220];
const ORANGE: [u8; 3] = [240, 140, 20];
const RED: [u8; 3] = [220, 30, 30];
const DARK_RED: [u8; 3] = [120, 20, 20];
const GREY: [u8; 3] = [90, 90, 90];

/// The chart of two curves (without, with Doppler) against the (1-minute, 3-minute) limits.
pub fn draw(without: &[[f64; 6]], with: &[[f64; 6]], limits: &([f64; 6], [f64; 6]), scan_s: f64) -> RgbaImage {
    let (w, h) = (3 * (PANEL.0 + MARGIN.0) + 8, 2 * (PANEL.1 + MARGIN.1) + 16);
    let mut image = RgbaImage::from_pixel(w as u32, h as u32, Rgba([255, 255, 255, 255]));
    let minutes = without.len().max(with.len()) as f64 * scan_s / 60.0;
    for e in 0..6 {
        let origin = ((e as i64 % 3) * (PANEL.0 + MARGIN.0) + MARGIN.0, (e as i64 / 3) * (PANEL.1 + MARGIN.1) + 8);
        let top = 3.0 * limits.1[e];
        let panel = Panel { origin, x_max: minutes.max(1e-9), y_max: top };
        panel.axes(&mut image);
        for (limit, colour) in [(limits.1[e], RED), (limits.0[e], DARK_RED)] {
            if limit.is_finite() && limit <= top {
                panel.line(&mut image, &[(0.0, limit), (minutes, limit)], colour);
            }
        }
        for (curve, colour) in [(without, BLUE), (with, ORANGE)] {
            let points: Vec<(f64, f64)> =
                curve.iter().enumerate().map(|(k, c)| (k as f64 * scan_s / 60.0, c[e].min(top))).collect();
            panel.line(&mut image, &points, colour);
        }
    }
    image
}

struct Panel {
    origin: (i64, i64),
    x_max: f64,
    y_max: f64,
}

impl Panel {
    fn at(&self, x: f64, y: f64) -> (i64, i64) {
        let px = self.origin.0 + (x / self.x_max * PANEL.0 as f64).round() as i64;
        let py = self.origin.1 + PANEL.1 - (y / self.y_max * PANEL.1 as f64).round() as i64;
        (px, py)
    }

    /// The frame, and the axes' end values: minutes across, the error up.
    fn axes(&self, image: &mut RgbaImage) {
        let (x0, y0) = self.origin;
        fill(image, x0, y0, 1, PANEL.1, GREY);
        fill(image, x0, y0 + PANEL.1, PANEL.0, 1, GREY);
        for i in 0..=self.x_max.floor() as i64 {
            let (x, y) = self.at(i as f64, 0.0);
            fill(image, x, y, 1, 5, GREY);
            text(image, x - 2, y + 7, 2, &i.to_string(), GREY);
        }
        for i in 0..=3 {
            let v = self.y_max * i as f64 / 3.0;
            let (x, y) = self.at(0.0, v);
            fill(image, x - 4, y, 4, 1, GREY);
            text(image, x - 44, y - 4, 2, &format!("{v:.2}"), GREY);
        }
    }

    /// A polyline through the points (values), two pixels wide.
    fn line(&self, image: &mut RgbaImage, points: &[(f64, f64)], colour: [u8; 3]) {
        for pair in points.windows(2) {
            let (a, b) = (self.at(pair[0].0, pair[0].1), self.at(pair[1].0, pair[1].1));
            let steps = (b.0 - a.0).abs().max((b.1 - a.1).abs()).max(1);
            for s in 0..=steps {
                let x = a.0 + (b.0 - a.0) * s / steps;
                let y = a.1 + (b.1 - a.1) * s / steps;
                fill(image, x, y, 2, 2, colour);
            }
        }
    }
}
