//! The legend: every symbol and colour the PPI draws, drawn as the PPI draws it, with what it
//! means (the operator should never have to guess what a yellow box or a crossed circle is).

use crate::app::ViewerApp;
use crate::scope::{self, tone};
use eframe::egui::{self, Color32, Pos2, Shape, Stroke, Vec2};

/// One row: a 28×16 swatch painted by `draw` at its centre, and the text.
fn row(ui: &mut egui::Ui, text: &str, draw: impl FnOnce(&egui::Painter, Pos2)) {
    ui.horizontal(|ui| {
        let (rect, _) = ui.allocate_exact_size(Vec2::new(28.0, 16.0), egui::Sense::hover());
        draw(ui.painter(), rect.center());
        ui.label(text);
    });
}

pub fn legend(app: &ViewerApp, ui: &mut egui::Ui) {
    let p = app.settings.palette;
    let overlay = scope::overlay_colour(p);
    let red = tone(p, Color32::from_rgb(255, 60, 40));
    egui::CollapsingHeader::new("Legend").default_open(false).show(ui, |ui| {
        row(ui, "own ship, heading line", |pt, c| {
            pt.circle_stroke(c, 5.0, Stroke::new(1.5, overlay));
            pt.line_segment([c, c + Vec2::new(0.0, -8.0)], Stroke::new(1.5, overlay));
        });
        row(ui, "track acquiring", |pt, c| {
            for k in 0..4 {
                let a0 = k as f32 * std::f32::consts::FRAC_PI_2 + 0.3;
                let pts: Vec<Pos2> = (0..=6).map(|i| c + Vec2::angled(a0 + i as f32 * 0.16) * 6.0).collect();
                pt.add(Shape::line(pts, Stroke::new(1.8, overlay)));
            }
        });
        row(ui, "track, with its true or relative vector", |pt, c| {
            pt.circle_stroke(c - Vec2::new(6.0, 0.0), 5.0, Stroke::new(1.8, overlay));
            pt.line_segment([c - Vec2::new(6.0, 0.0), c + Vec2::new(12.0, -5.0)], Stroke::new(1.8, overlay));
        });
        row(ui, "track inside the CPA/TCPA limits (alarm)", |pt, c| {
            pt.circle_stroke(c, 5.0, Stroke::new(1.8, red));
        });
        row(ui, "track lost", |pt, c| {
            pt.circle_stroke(c, 5.0, Stroke::new(1.8, red));
            pt.line_segment([c - Vec2::splat(5.0), c + Vec2::splat(5.0)], Stroke::new(1.8, red));
            pt.line_segment([c + Vec2::new(-5.0, 5.0), c + Vec2::new(5.0, -5.0)], Stroke::new(1.8, red));
        });
        row(ui, "selected track or target", |pt, c| {
            let r = egui::Rect::from_center_size(c, Vec2::splat(12.0));
            pt.rect_stroke(r, 2.0, Stroke::new(2.0, tone(p, Color32::YELLOW)), egui::StrokeKind::Outside);
        });
        for (v, text) in [(-10.0, "Doppler target approaching 10 kn"), (0.0, "… at rest"), (10.0, "… receding 10 kn")]
        {
            let [r, g, b] = radar_ppi::overlay::velocity_colour(v * scope::KNOT_MPS, scope::COLOUR_SCALE_MPS);
            row(ui, text, |pt, c| {
                pt.circle_stroke(c, 5.0, Stroke::new(2.0, tone(p, Color32::from_rgb(r, g, b))));
            });
        }
        row(ui, "operator's mark (clicked, no echo tracked)", |pt, c| {
            let d = 5.0;
            let pts =
                vec![c + Vec2::new(0.0, -d), c + Vec2::new(d, 0.0), c + Vec2::new(0.0, d), c + Vec2::new(-d, 0.0)];
            pt.add(Shape::closed_line(pts, Stroke::new(2.0, tone(p, Color32::WHITE))));
        });
        for (k, text) in [(0, "EBL1 / VRM1"), (1, "EBL2 / VRM2")] {
            let colour = scope::marker_colours(p)[k];
            row(ui, text, |pt, c| {
                let line = [c - Vec2::new(12.0, 0.0), c + Vec2::new(12.0, 0.0)];
                pt.extend(Shape::dashed_line(&line, Stroke::new(1.2, colour), 5.0, 3.0));
            });
        }
        row(ui, "guard zone", |pt, c| {
            let line = [c - Vec2::new(12.0, 4.0), c + Vec2::new(12.0, 4.0)];
            pt.extend(Shape::dashed_line(&line, Stroke::new(1.2, overlay), 3.0, 3.0));
        });
        let palette = radar_ppi::palette::palette(p);
        let colour = |k: usize| {
            let [r, g, b, _] = palette[k].to_le_bytes();
            Color32::from_rgb(r, g, b)
        };
        row(ui, "echo, weak to strong", |pt, c| {
            for i in 0..6 {
                let r = egui::Rect::from_min_size(c + Vec2::new(-12.0 + 4.0 * i as f32, -5.0), Vec2::new(4.0, 10.0));
                pt.rect_filled(r, 0.0, colour(40 + 43 * i));
            }
        });
        row(ui, "trail (where an echo was)", |pt, c| {
            let r = egui::Rect::from_center_size(c, Vec2::new(24.0, 10.0));
            pt.rect_filled(r, 0.0, colour(radar_ppi::palette::TRAILS + 200));
        });
    });
}
