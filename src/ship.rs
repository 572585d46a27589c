//! Ship models (OBJ, read with tobj): where the radar antenna sits relative to the centre of
//! gravity, as the lever arm A of the motion compensation (seed 000, fourth embodiment).
//!
//! Models are in body axes — x forward, y starboard, z down, metres. The antenna mount is the
//! centroid of the object (or group) named `antenna`; the centre of gravity is the centroid
//! of the object named `cog` if there is one, else the volume centroid of the closed mesh
//! named `hull`. A closed object's centroid is its volume centroid; an open one's the mean of
//! its vertices.

use glam::DVec3;
use std::path::Path;

/// The lever arm of a ship model: antenna centroid − centre of gravity.
pub fn lever_arm(path: &Path) -> Result<DVec3, String> {
    let name = path.display();
    let (models, _) =
        tobj::load_obj(path, &tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() })
            .map_err(|e| format!("{name}: {e}"))?;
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
    Ok(centroid(&antenna.mesh) - cog)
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
