//! The PPI on the screen: the compute pipeline's texture filling the central panel at its
//! aspect ratio, and what an operator draws over it — range rings with labels, the heading
//! line, the bearing scale, own ship, EBLs and VRMs, Doppler targets, the tracker's tracks
//! (symbols, vectors, past positions) and guard zones, the cursor readout — and the clicks
//! that select a track or a target, or acquire one.

use crate::app::ViewerApp;
use crate::scales::{self, KNOT};
use eframe::egui::{self, Align2, Color32, FontId, Pos2, Rect, Sense, Shape, Stroke, Vec2};
use radar_ppi::PaletteKind;
use radar_ppi::doppler::processor::OPERATOR_IDS;

/// Room outside the circle for the bearing scale's labels, points.
/// Room around the PPI circle, points: the bearing scale is drawn inside its rim.
const SCALE_MARGIN: f32 = 4.0;
/// Full colour of a target's marker at this radial speed.
pub const COLOUR_SCALE_MPS: f64 = 10.0 * KNOT;
/// A knot in m/s (for the legend's velocity colours).
pub const KNOT_MPS: f64 = KNOT;
/// A click this close to a target (points) selects it rather than acquiring a new one.
const PICK_RADIUS: f32 = 12.0;
/// Own ship is drawn to scale from this length on (points), else as a symbol.
const SHIP_TO_SCALE: f32 = 10.0;

/// Screen geometry of the PPI: centre, radius, range on the circle, and the true bearing of up.
#[derive(Clone, Copy, Debug)]
pub struct Scope {
    pub centre: Pos2,
    pub radius: f32,
    pub range_m: f64,
    pub up_deg: f64,
}

impl Scope {
    /// The screen point at a range and true bearing.
    pub fn point(&self, range_m: f64, bearing_deg: f64) -> Pos2 {
        let r = (range_m / self.range_m) as f32 * self.radius;
        let a = ((bearing_deg - self.up_deg) as f32).to_radians();
        self.centre + Vec2::new(r * a.sin(), -r * a.cos())
    }

    /// Range and true bearing of a screen point.
    pub fn polar(&self, p: Pos2) -> (f64, f64) {
        let d = p - self.centre;
        let range = (d.length() / self.radius) as f64 * self.range_m;
        let bearing = scales::wrap360((d.x as f64).atan2(-d.y as f64).to_degrees() + self.up_deg);
        (range, bearing)
    }
}

/// The brightest any element of the screen may be in the night palette, as relative
/// luminance: the night palette's own strongest echo (200, 110, 0) is 0.23. Night vision on a
/// bridge needs nothing brighter than the picture itself.
pub const NIGHT_MAX_LUMINANCE: f32 = 0.24;

/// A colour as the palette shows it: at night dimmed (its hue kept) to `NIGHT_MAX_LUMINANCE`
/// when brighter; as it is otherwise.
pub fn tone(palette: PaletteKind, c: Color32) -> Color32 {
    if palette != PaletteKind::Night {
        return c;
    }
    let l = luminance(c);
    if l <= NIGHT_MAX_LUMINANCE * 0.95 {
        return c;
    }
    let k = NIGHT_MAX_LUMINANCE * 0.95 / l;
    let lin = egui::Rgba::from(c);
    Color32::from(egui::Rgba::from_rgba_premultiplied(lin.r() * k, lin.g() * k, lin.b() * k, lin.a()))
}

/// EBL1/VRM1 and EBL2/VRM2.
pub fn marker_colours(palette: PaletteKind) -> [Color32; 2] {
    [Color32::from_rgb(255, 170, 60), Color32::from_rgb(120, 255, 140)].map(|c| tone(palette, c))
}

/// WCAG relative luminance of an sRGB colour.
pub fn luminance(c: Color32) -> f32 {
    let lin = egui::Rgba::from(Color32::from_rgb(c.r(), c.g(), c.b()));
    0.2126 * lin.r() + 0.7152 * lin.g() + 0.0722 * lin.b()
}

/// Line colour of the overlays for a palette: readable on it, and dim at night.
pub fn overlay_colour(palette: PaletteKind) -> Color32 {
    match palette {
        PaletteKind::Gray => Color32::from_rgb(200, 200, 200),
        PaletteKind::Day => Color32::from_rgb(170, 215, 255),
        PaletteKind::Dusk => Color32::from_rgb(150, 180, 190),
        PaletteKind::Night => Color32::from_rgb(200, 80, 45),
    }
}

/// The screen's background colour: level 0 of the palette.
fn background(palette: PaletteKind) -> Color32 {
    let [r, g, b, _] = radar_ppi::palette::palette(palette)[0].to_le_bytes();
    Color32::from_rgb(r, g, b)
}

pub fn show(app: &mut ViewerApp, ui: &mut egui::Ui) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
    let rect = response.rect;
    let radius = (rect.width().min(rect.height()) / 2.0 - SCALE_MARGIN).max(16.0);
    let picture = Scope { centre: rect.center(), radius, range_m: app.settings.range_m(), up_deg: app.up_deg() };
    // The raster matches the circle's size in pixels.
    let pixels = (2.0 * radius * ui.ctx().pixels_per_point()).round() as u32;
    if let Err(e) = app.ensure_display(pixels) {
        app.error = Some(e);
        return;
    }
    // Own ship's overlays (rings, markers, targets, tracks) centre on own ship, which true
    // motion draws off the picture's centre; the bearing scale stays on the picture's edge.
    let scope = Scope { centre: own_ship_point(app, &picture), ..picture };
    app.last_scope = Some(scope);
    let colour = overlay_colour(app.settings.palette);
    let image_rect = Rect::from_center_size(picture.centre, Vec2::splat(2.0 * radius));
    let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
    // The PPI paints its own background wherever a sweep has been; the circle shows where
    // none has yet (drawn only then: each layer is a pass over the pixels on a CPU rasteriser).
    match app.ppi_texture() {
        Some((texture, _)) if app.stats.sweeps > 0 => painter.image(texture, image_rect, uv, Color32::WHITE),
        _ => painter.circle_filled(picture.centre, radius, background(app.settings.palette)),
    };
    if app.settings.doppler_overlay
        && let Some(marks) = &app.marks
    {
        painter.image(marks.id(), image_rect, uv, Color32::WHITE);
    }
    let backing = background(app.settings.palette).gamma_multiply(0.8);
    rings(app, &painter, &scope, colour, backing);
    bearing_scale(&painter, &picture, colour, backing);
    heading_line(app, &painter, &scope, colour);
    own_ship(app, &painter, &scope, colour);
    markers(app, &painter, &scope);
    if app.settings.doppler_overlay {
        targets(app, &painter, &scope);
    }
    zones(app, &painter, &scope, colour);
    tracks(app, &painter, &scope, colour);
    // The cursor readout, and clicks: near a target selects it, elsewhere acquires one.
    app.cursor = response.hover_pos().filter(|p| (*p - picture.centre).length() <= radius).map(|p| scope.polar(p));
    if let (Some((range, bearing)), Some(p)) = (app.cursor, response.hover_pos()) {
        let text = format!("{}  {bearing:05.1}°", scales::range_text(app.settings.units, range));
        painter.text(p + Vec2::new(14.0, 14.0), Align2::LEFT_TOP, text, FontId::monospace(12.0), colour);
    }
    drag_markers(app, &scope, &response);
    float_origin(app, &scope, &response);
    if response.clicked()
        && let Some(p) = response.interact_pointer_pos()
        && (p - picture.centre).length() <= radius
    {
        let near_track = app
            .tracks
            .iter()
            .map(|t| (t.id, (scope.point(t.range_m, t.bearing_deg) - p).length()))
            .filter(|(_, d)| *d <= PICK_RADIUS)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        let near = app
            .targets
            .values()
            .map(|t| (t.id, (scope.point(t.range_m, t.bearing_deg) - p).length()))
            .filter(|(_, d)| *d <= PICK_RADIUS)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match (near_track, near) {
            (Some((id, _)), _) => app.selected_track = Some(id),
            (None, Some((id, _))) => app.selected = Some(id),
            (None, None) => {
                let (range, bearing) = scope.polar(p);
                app.acquire(range, bearing);
            }
        }
    }
}

/// Where own ship is on the screen: the picture's centre, moved by the display's true-motion
/// origin (raster pixels, scaled to the circle).
fn own_ship_point(app: &ViewerApp, picture: &Scope) -> Pos2 {
    let engine = app.engine();
    let Some(ppi) = engine.display() else { return picture.centre };
    let [x, y] = ppi.origin_px();
    let scale = picture.radius / (ppi.config().size as f32 / 2.0);
    picture.centre + Vec2::new(x as f32, y as f32) * scale
}

/// Ring labels lie on this line, degrees clockwise from the screen's up: clear of the
/// bearing scale's labels (every 30°) and of the EBLs' defaults (045°, 315°).
const RING_LABEL_DEG: f64 = 15.0;

fn rings(app: &ViewerApp, painter: &egui::Painter, scope: &Scope, colour: Color32, backing: Color32) {
    let s = scales::scale(app.settings.units, app.settings.scale);
    let stroke = Stroke::new(1.0, colour.gamma_multiply(0.6));
    let n = (s.range_m / s.ring_m).round() as usize;
    for k in 1..=n {
        let r = k as f64 * s.ring_m;
        painter.circle_stroke(scope.centre, (r / scope.range_m) as f32 * scope.radius, stroke);
        // The outermost ring is the range scale itself (in the top bar), and its label would
        // sit under the bearing scale.
        if k < n {
            let at = scope.point(r, scope.up_deg + RING_LABEL_DEG);
            label(painter, at, Align2::LEFT_BOTTOM, &scales::ring_text(app.settings.units, r), colour, backing);
        }
    }
}

/// Text on the picture with a backing of the PPI's background, so it stays readable over
/// echoes.
fn label(painter: &egui::Painter, at: Pos2, align: Align2, text: &str, colour: Color32, backing: Color32) {
    let galley = painter.layout_no_wrap(text.to_string(), FontId::proportional(11.0), colour);
    let rect = align.anchor_size(at, galley.size()).expand(1.5);
    painter.rect_filled(rect, 2.0, backing);
    painter.galley(rect.min + Vec2::splat(1.5), galley, colour);
}

fn bearing_scale(painter: &egui::Painter, scope: &Scope, colour: Color32, backing: Color32) {
    for deg in (0..360).step_by(5) {
        let b = deg as f64;
        let len = if deg % 30 == 0 {
            9.0
        } else if deg % 10 == 0 {
            6.0
        } else {
            3.0
        };
        // Inside the rim, so the circle can fill the panel.
        let inner = scope.radius - len;
        let a = ((b - scope.up_deg) as f32).to_radians();
        let dir = Vec2::new(a.sin(), -a.cos());
        painter.line_segment([scope.centre + dir * inner, scope.centre + dir * scope.radius], Stroke::new(1.0, colour));
        if deg % 30 == 0 {
            let at = scope.centre + dir * (scope.radius - 20.0);
            label(painter, at, Align2::CENTER_CENTER, &format!("{deg:03}"), colour, backing);
        }
    }
}

fn heading_line(app: &ViewerApp, painter: &egui::Painter, scope: &Scope, colour: Color32) {
    if let Some(h) = app.ownship.heading_deg {
        painter.line_segment([scope.centre, scope.point(scope.range_m, h)], Stroke::new(1.5, colour));
    }
}

fn own_ship(app: &ViewerApp, painter: &egui::Painter, scope: &Scope, colour: Color32) {
    let heading = app.ownship.heading_deg.unwrap_or(0.0);
    let px_per_m = scope.radius / scope.range_m as f32;
    if let Some(ship) = &app.ship {
        let length = ship.outline.iter().map(|p| p[0]).fold(f64::MIN, f64::max)
            - ship.outline.iter().map(|p| p[0]).fold(f64::MAX, f64::min);
        if length as f32 * px_per_m >= SHIP_TO_SCALE {
            let points: Vec<Pos2> = ship
                .outline
                .iter()
                .map(|&[x, y]| {
                    let (range, angle) = (x.hypot(y), y.atan2(x).to_degrees());
                    scope.point(range, heading + angle)
                })
                .collect();
            painter.add(Shape::closed_line(points, Stroke::new(1.5, colour)));
            return;
        }
    }
    // Too small to see at this range: a fixed symbol, a circle with the bow marked.
    painter.circle_stroke(scope.centre, 5.0, Stroke::new(1.5, colour));
    let a = ((heading - scope.up_deg) as f32).to_radians();
    painter.line_segment([scope.centre, scope.centre + Vec2::new(a.sin(), -a.cos()) * 10.0], Stroke::new(1.5, colour));
}

fn markers(app: &ViewerApp, painter: &egui::Painter, scope: &Scope) {
    let colours = marker_colours(app.settings.palette);
    for (k, m) in app.settings.ebl.iter().enumerate().filter(|(_, m)| m.on) {
        let stroke = Stroke::new(1.2, colours[k]);
        let [from, end] = ebl_ends(app, scope, m);
        painter.extend(Shape::dashed_line(&[from, end], stroke, 8.0, 5.0));
        let unit = if m.relative { "°R" } else { app.heading.bearing_unit(app.ownship.heading_deg.is_some()) };
        let label = format!("EBL{} {:05.1}{unit}", k + 1, m.value);
        painter.text(from + (end - from) * 0.8, Align2::LEFT_BOTTOM, label, FontId::proportional(11.0), colours[k]);
        if m.origin.is_some() {
            painter.circle_stroke(from, 3.0, stroke);
        }
    }
    for (k, m) in app.settings.vrm.iter().enumerate().filter(|(_, m)| m.on && m.value <= scope.range_m) {
        let stroke = Stroke::new(1.2, colours[k]);
        let points: Vec<Pos2> = (0..=180).map(|i| scope.point(m.value, i as f64 * 2.0)).collect();
        painter.extend(Shape::dashed_line(&points, stroke, 6.0, 4.0));
        let label = format!("VRM{} {}", k + 1, scales::range_text(app.settings.units, m.value));
        painter.text(
            scope.point(m.value, scope.up_deg + 135.0),
            Align2::LEFT_TOP,
            label,
            FontId::proportional(11.0),
            colours[k],
        );
    }
}

fn targets(app: &ViewerApp, painter: &egui::Painter, scope: &Scope) {
    for t in app.targets.values() {
        let p = scope.point(t.range_m, t.bearing_deg);
        if (p - scope.centre).length() > scope.radius {
            continue;
        }
        let selected = app.selected == Some(t.id);
        if t.valid {
            let [r, g, b] = radar_ppi::overlay::velocity_colour(t.v_comp_mps, COLOUR_SCALE_MPS);
            let c = tone(app.settings.palette, Color32::from_rgb(r, g, b));
            if t.id >= OPERATOR_IDS {
                let d = 6.0;
                let diamond =
                    vec![p + Vec2::new(0.0, -d), p + Vec2::new(d, 0.0), p + Vec2::new(0.0, d), p + Vec2::new(-d, 0.0)];
                painter.add(Shape::closed_line(diamond, Stroke::new(2.0, c)));
            } else {
                painter.circle_stroke(p, 6.0, Stroke::new(2.0, c));
            }
        } else if t.id >= OPERATOR_IDS || selected {
            painter.circle_stroke(p, 5.0, Stroke::new(1.0, tone(app.settings.palette, Color32::GRAY)));
        }
        if selected {
            let r = Rect::from_center_size(p, Vec2::splat(20.0));
            painter.rect_stroke(
                r,
                2.0,
                Stroke::new(2.0, tone(app.settings.palette, Color32::YELLOW)),
                egui::StrokeKind::Outside,
            );
            painter.text(
                r.right_top(),
                Align2::LEFT_BOTTOM,
                scales::target_name(t.id),
                FontId::proportional(11.0),
                tone(app.settings.palette, Color32::YELLOW),
            );
        }
    }
}

/// An EBL's origin (own ship, or its floating origin) and its end a picture's radius away
/// along its true bearing.
fn ebl_ends(app: &ViewerApp, scope: &Scope, m: &crate::app::Marker) -> [Pos2; 2] {
    let from = m.origin.map_or(scope.centre, |o| at_offset(scope, o));
    let b = ((m.true_bearing(app.ownship.heading_deg) - scope.up_deg) as f32).to_radians();
    [from, from + Vec2::new(b.sin(), -b.cos()) * 2.0 * scope.radius]
}

/// The marker under the pointer (within `PICK_RADIUS` of an EBL's line or a VRM's circle).
fn marker_at(app: &ViewerApp, scope: &Scope, p: Pos2) -> Option<crate::app::Drag> {
    use crate::app::Drag;
    let s = &app.settings;
    let ebl = s.ebl.iter().enumerate().filter(|(_, m)| m.on).find_map(|(k, m)| {
        let [a, b] = ebl_ends(app, scope, m);
        let t = ((p - a).dot(b - a) / (b - a).length_sq()).clamp(0.0, 1.0);
        ((a + (b - a) * t - p).length() <= PICK_RADIUS / 2.0).then_some(Drag::Ebl(k))
    });
    let vrm = || {
        s.vrm.iter().enumerate().filter(|(_, m)| m.on).find_map(|(k, m)| {
            let r = (m.value / scope.range_m) as f32 * scope.radius;
            (((p - scope.centre).length() - r).abs() <= PICK_RADIUS / 2.0).then_some(Drag::Vrm(k))
        })
    };
    ebl.or_else(vrm)
}

/// Dragging an EBL turns it to the pointer; dragging a VRM sets its range to it.
fn drag_markers(app: &mut ViewerApp, scope: &Scope, response: &egui::Response) {
    use crate::app::Drag;
    // Where the press began: a drag starts only once the pointer has moved away from it.
    if response.drag_started()
        && let Some(p) = response.ctx.input(|i| i.pointer.press_origin())
    {
        app.dragging = marker_at(app, scope, p);
    }
    if response.drag_stopped() {
        app.dragging = None;
    }
    let (Some(drag), Some(p)) = (app.dragging, response.interact_pointer_pos()) else { return };
    match drag {
        Drag::Ebl(k) => {
            let m = app.settings.ebl[k];
            let from = m.origin.map_or(scope.centre, |o| at_offset(scope, o));
            let d = p - from;
            let bearing = scales::wrap360((d.x as f64).atan2(-d.y as f64).to_degrees() + scope.up_deg);
            let heading = app.ownship.heading_deg.filter(|_| m.relative).unwrap_or(0.0);
            app.settings.ebl[k].value = (scales::wrap360(bearing - heading) * 10.0).round() / 10.0 % 360.0;
        }
        Drag::Vrm(k) => app.settings.vrm[k].value = scope.polar(p).0,
    }
}

/// A floating EBL's origin: where the operator right-clicks (the first EBL set to float).
fn float_origin(app: &mut ViewerApp, scope: &Scope, response: &egui::Response) {
    if !response.secondary_clicked() {
        return;
    }
    let (Some(p), Some(m)) =
        (response.interact_pointer_pos(), app.settings.ebl.iter_mut().find(|m| m.on && m.origin.is_some()))
    else {
        return;
    };
    let (range, bearing) = scope.polar(p);
    let b = bearing.to_radians();
    m.origin = Some([range * b.sin(), range * b.cos()]);
}

/// Where a point `offset` metres (east, north) from own ship is on the screen.
fn at_offset(scope: &Scope, offset: [f64; 2]) -> Pos2 {
    scope.point(offset[0].hypot(offset[1]), offset[0].atan2(offset[1]).to_degrees())
}

/// The guard zones on: ring sectors, dashed, turning with the bow when bow-relative.
fn zones(app: &ViewerApp, painter: &egui::Painter, scope: &Scope, colour: Color32) {
    let heading = app.ownship.heading_deg.unwrap_or(0.0);
    let stroke = Stroke::new(1.2, colour.gamma_multiply(0.8));
    for (on, z) in &app.settings.tracking.zones {
        if !*on || z.validate().is_err() {
            continue;
        }
        let base = if z.reference == radar_ppi::track::ZoneReference::Bow { heading } else { 0.0 };
        let width = match (z.to_deg - z.from_deg).rem_euclid(360.0) {
            0.0 => 360.0,
            w => w,
        };
        let arc = |r: f64| -> Vec<Pos2> {
            (0..=72).map(|i| scope.point(r.min(scope.range_m), base + z.from_deg + width * i as f64 / 72.0)).collect()
        };
        let mut outline = arc(z.inner_m);
        outline.extend(arc(z.outer_m).into_iter().rev());
        if width < 360.0 {
            outline.push(outline[0]);
        }
        painter.extend(Shape::dashed_line(&outline, stroke, 6.0, 4.0));
    }
}

/// The tracks: acquiring a broken circle, tracked a circle with its vector (true or
/// relative, of the length set) and past positions as dots, lost a circle crossed out;
/// red while its CPA alarm holds; the selected one boxed with its number.
fn tracks(app: &ViewerApp, painter: &egui::Painter, scope: &Scope, colour: Color32) {
    use radar_ppi::track::AlarmKind;
    let t_set = &app.settings.tracking;
    let seconds = t_set.vector_min as f64 * 60.0;
    let red = tone(app.settings.palette, Color32::from_rgb(255, 60, 40));
    if t_set.true_vectors
        && let (Some(c), Some(v)) = (app.ownship.course_deg, app.ownship.speed_mps)
    {
        // Own ship's true vector, from the centre.
        painter.line_segment([scope.centre, scope.point(v * seconds, c)], Stroke::new(1.5, colour));
    }
    for t in &app.tracks {
        let p = at_offset(scope, t.offset_m);
        if (p - scope.centre).length() > scope.radius {
            continue;
        }
        let danger = app.alarms.iter().any(|a| a.track == t.id && a.kind == AlarmKind::Cpa && a.active);
        let c = if danger { red } else { colour };
        if t_set.past_positions {
            for q in &t.past_m {
                painter.circle_filled(at_offset(scope, *q), 1.5, c.gamma_multiply(0.7));
            }
        }
        symbol(painter, p, t, t_set, seconds, [c, red], scope);
        if app.selected_track == Some(t.id) {
            let r = Rect::from_center_size(p, Vec2::splat(18.0));
            painter.rect_stroke(
                r,
                0.0,
                Stroke::new(1.5, tone(app.settings.palette, Color32::YELLOW)),
                egui::StrokeKind::Outside,
            );
            painter.text(
                r.right_top(),
                Align2::LEFT_BOTTOM,
                format!("{:02}", t.id),
                FontId::proportional(11.0),
                tone(app.settings.palette, Color32::YELLOW),
            );
        }
    }
}

/// A track's symbol at `p`: acquiring a broken circle, tracked a circle with its vector once
/// the velocity is sure (true or relative, `seconds` long), lost a red circle crossed out.
fn symbol(
    painter: &egui::Painter,
    p: Pos2,
    t: &radar_ppi::track::TrackReport,
    settings: &crate::app::TrackingSettings,
    seconds: f64,
    [colour, lost]: [Color32; 2],
    scope: &Scope,
) {
    use radar_ppi::track::TrackState;
    let stroke = Stroke::new(1.8, colour);
    match t.state {
        TrackState::Acquiring => {
            for k in 0..4 {
                let a0 = k as f32 * std::f32::consts::FRAC_PI_2 + 0.3;
                let points: Vec<Pos2> = (0..=6).map(|i| p + Vec2::angled(a0 + i as f32 * 0.16) * 7.0).collect();
                painter.add(Shape::line(points, stroke));
            }
        }
        TrackState::Tracking => {
            painter.circle_stroke(p, 6.0, stroke);
            if t.vector {
                let v = if settings.true_vectors { t.velocity_mps } else { t.rel_velocity_mps };
                let end = at_offset(scope, [t.offset_m[0] + v[0] * seconds, t.offset_m[1] + v[1] * seconds]);
                painter.line_segment([p, end], stroke);
            }
        }
        TrackState::Lost | TrackState::Dropped => {
            let red = Stroke::new(1.8, lost);
            painter.circle_stroke(p, 6.0, red);
            painter.line_segment([p - Vec2::splat(6.0), p + Vec2::splat(6.0)], red);
            painter.line_segment([p + Vec2::new(-6.0, 6.0), p + Vec2::new(6.0, -6.0)], red);
        }
    }
}
