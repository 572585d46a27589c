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
    let dir = std::env::temp_dir().join(format!("radar-ppi-ship-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("no_antenna.obj");
    std::fs::write(&path, "o hull\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    assert!(lever_arm(&path).unwrap_err().contains("antenna"));
    assert!(lever_arm(&dir.join("missing.obj")).unwrap_err().contains("missing.obj"));
}
