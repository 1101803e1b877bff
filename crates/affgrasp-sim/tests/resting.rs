//! An object resting on the table before the hand closes: it stays still while it should, and
//! its place is judged by where it comes to rest and where the pads will meet it.

#[path = "../../../tests/support/shared_meshes.rs"]
mod shared_meshes;

use affgrasp_geometry::io::load_mesh;
use affgrasp_robot::{HandJoints, Opening, Sdh};
use affgrasp_sim::{settle_on_table, SettleParams, SettleReport, TableGrasp};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// The whole table protocol on the shared real mesh at `path` (`None` without ../shared), with a
/// top-down hand 40 cm to the side of it, closing on air: what the object does with no hand near it.
fn settled_beside_the_hand(path: &str) -> Option<SettleReport> {
    let mesh = load_mesh(shared_meshes::shared_meshes()?.join(path)).unwrap();
    let (lo, hi) = mesh.aabb();
    let down = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
    let palm = Isometry3::from_parts(Translation3::new(hi.x + 0.4, 0.0, hi.z + 0.25), down);
    let table = TableGrasp { table_z: lo.z, pregrasp_palm_pose: Translation3::new(0.0, 0.0, 0.1) * palm, opening: Opening::Full };
    let joints = HandJoints { swivel: 0.0, flexion: [[0.0, 0.0]; 3] };
    Some(settle_on_table(&Sdh::new().unwrap(), &mesh, &palm, &joints, &table, &SettleParams::default()).unwrap())
}

/// Regression: with the convex decomposition at 20 voxels along the longest side, the bottom of
/// the standing mustard bottle came out rounded, and the bottle rocked 4–8° on the table with no
/// hand near it, so that a grasp at mid-height saw its pads' targets swing by 2 cm.
#[test]
fn a_standing_bottle_does_not_rock_on_the_table() {
    let Some(report) = settled_beside_the_hand("bottle/ycb_006_mustard_bottle.obj") else { return };
    for phase in &report.phases[..2] {
        assert!(phase.held, "{phase:?}");
        assert!(phase.max_rotation_deg < 2.0 && phase.max_drift_m < 0.003, "{phase:?}");
    }
}

/// Regression: rapier's contacts never quite stilled the decomposed real wine glass. Damped
/// during the settle, it still turned 5–8° on its foot while the hand approached 40 cm away, and
/// at every grasp on its bowl the pads' targets moved by more than 2 cm, failing `approach`. The
/// object now falls asleep once it is still, until the hand touches it or closes.
#[test]
fn a_wine_glass_rests_while_the_hand_approaches_without_touching_it() {
    let Some(report) = settled_beside_the_hand("wine_glass/sketchfab-urdfmodels_wine_glass.obj") else { return };
    let (settle, approach) = (&report.phases[0], &report.phases[1]);
    assert_eq!((settle.name, approach.name), ("table settle", "approach"));
    assert!(settle.max_rotation_deg < 2.0, "{settle:?}");
    assert!(approach.max_rotation_deg < 0.1 && approach.max_drift_m < 1e-4, "{approach:?}");
}
