//! Ship models (OBJ, read with tobj): where the radar antenna sits relative to the centre of
//! gravity, as the lever arm A of the motion compensation (seed 000, fourth embodiment), and
//! the hull's outline seen from above, for the display's own-ship symbol.
//!
//! Models are in body axes — x forward, y starboard, z down, metres. The antenna mount is the
//! centroid of the object (or group) named `antenna`; the centre of gravity is the centroid
//! of the object named `cog` if there is one, else the volume centroid of the closed mesh
//! named `hull`. A closed object's centroid is its volume centroid; an open one's the mean of
//! its vertices.

use glam::DVec3;
use std::path::Path;

/// What the pipeline uses of a ship model.
#[derive(Clone, Debug, PartialEq)]
pub struct ShipModel {
    /// Antenna centroid − centre of gravity, body axes.
    pub lever_arm: DVec3,
    /// The hull seen from above: its convex outline, (forward, starboard) metres from the
    /// antenna (the display's centre), in order round the hull.
    pub outline: Vec<[f64; 2]>,
}

const LOAD: tobj::LoadOptions =
    tobj::LoadOptions { triangulate: true, single_index: true, ignore_points: true, ignore_lines: true };

/// The lever arm of a ship model: antenna centroid − centre of gravity.
pub fn lever_arm(path: &Path) -> Result<DVec3, String> {
    Ok(load(path)?.lever_arm)
}

/// Largest ship model read, bytes (a detailed hull is a few MB; `/dev/zero` is refused).
pub const MAX_FILE: u64 = 64 << 20;

/// Reads a ship model file (at most `MAX_FILE` bytes).
pub fn load(path: &Path) -> Result<ShipModel, String> {
    let text = crate::files::read_capped(path, MAX_FILE)?;
    parse(&text, &path.display().to_string())
}

/// A ship model from OBJ text (materials are not read).
pub fn parse(text: &str, name: &str) -> Result<ShipModel, String> {
    let (models, _) = tobj::load_obj_buf(&mut text.as_bytes(), &LOAD, |_| Err(tobj::LoadError::OpenFileFailed))
        .map_err(|e| format!("{name}: {e}"))?;
    model(&models, name)
}

fn model(models: &[tobj::Model], name: &str) -> Result<ShipModel, String> {
    let find = |wanted: &str| models.iter().find(|m| m.name == wanted);
    let antenna = find("antenna").ok_or_else(|| format!("{name}: no object or group named 'antenna'"))?;
    let cog = match find("cog") {
        Some(m) => centroid(&m.mesh),
        None => {
            let hull = find("hull")
                .ok_or_else(|| format!("{name}: neither a 'cog' nor a 'hull' object to find the centre of gravity"))?;
            volume_centroid(&hull.mesh).ok_or_else(|| format!("{name}: the hull is not a closed mesh (no volume)"))?
        }
    };
    let mount = centroid(&antenna.mesh);
    let hull = find("hull").ok_or_else(|| format!("{name}: no object named 'hull' for the outline"))?;
    let n = hull.mesh.positions.len() / 3;
    let points: Vec<[f64; 2]> = (0..n as u32)
        .map(|i| {
            let v = vertex(&hull.mesh, i) - mount;
            [v.x, v.y]
        })
        .collect();
    Ok(ShipModel { lever_arm: mount - cog, outline: convex_hull(points) })
}

/// The convex hull of points in the plane (monotone chain), in order round it.
fn convex_hull(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let points: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in points {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

fn vertex(mesh: &tobj::Mesh, i: u32) -> DVec3 {
    let p = &mesh.positions[3 * i as usize..3 * i as usize + 3];
    DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)
}

/// Volume centroid of a closed triangle mesh (signed tetrahedra from the origin), or None
/// when it encloses no volume.
fn volume_centroid(mesh: &tobj::Mesh) -> Option<DVec3> {
    let (mut volume, mut moment) = (0.0, DVec3::ZERO);
    for t in mesh.indices.chunks_exact(3) {
        let (a, b, c) = (vertex(mesh, t[0]), vertex(mesh, t[1]), vertex(mesh, t[2]));
        let v = a.dot(b.cross(c)) / 6.0;
        volume += v;
        moment += v * (a + b + c) / 4.0;
    }
    (volume.abs() > 1e-9).then(|| moment / volume)
}

/// Volume centroid if closed, else the mean of the vertices.
fn centroid(mesh: &tobj::Mesh) -> DVec3 {
    volume_centroid(mesh).unwrap_or_else(|| {
        let n = mesh.positions.len() / 3;
        (0..n as u32).map(|i| vertex(mesh, i)).sum::<DVec3>() / n.max(1) as f64
    })
}
