//! Lever arms from ship models.

mod common;

use glam::DVec3;
use radar_ppi::ship::lever_arm;

#[test]
fn lever_arm_from_the_hull_volume_centroid() {
    // No cog object: the hull box x −6..6, y −2..2, z −0.5..1.5 has its centroid at z 0.5.
    let a = lever_arm(&common::repo("assets/ships/fishing_boat.obj")).unwrap();
    assert!((a - DVec3::new(1.0, 0.0, -7.0)).length() < 1e-4, "{a}");
}

#[test]
fn lever_arm_from_a_cog_object() {
    let a = lever_arm(&common::repo("assets/ships/patrol_boat.obj")).unwrap();
    assert!((a - DVec3::new(3.0, 0.0, -9.8)).length() < 1e-4, "{a}");
}

#[test]
fn a_model_without_an_antenna_or_a_file_is_a_clear_error() {
    let dir = common::scratch("ship");
    let path = dir.join("no_antenna.obj");
    std::fs::write(&path, "o hull\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    assert!(lever_arm(&path).unwrap_err().contains("antenna"));
    assert!(lever_arm(&dir.join("missing.obj")).unwrap_err().contains("missing.obj"));
}

#[test]
fn the_outline_is_the_hull_from_above_around_the_antenna() {
    let path = common::repo("assets/ships/patrol_boat.obj");
    let model = radar_ppi::ship::load(&path).unwrap();
    // Hull: stern at x = −10, shoulders at 6, bow at 10, beam 6 m; the antenna at x = 2.
    let mut outline: Vec<[f64; 2]> = model.outline.iter().map(|p| p.map(|v| (v * 1e6).round() / 1e6)).collect();
    outline.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    assert_eq!(outline, vec![[-12.0, -3.0], [-12.0, 3.0], [4.0, -3.0], [4.0, 3.0], [8.0, 0.0]]);
    // The same model from text (as the viewer embeds it) reads the same.
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(radar_ppi::ship::parse(&text, "patrol_boat.obj").unwrap(), model);
    assert!(radar_ppi::ship::parse("o hull\nv 0 0 0\n", "bad.obj").is_err());
}
