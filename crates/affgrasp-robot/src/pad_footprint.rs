//! Which surface points a fingertip pad can touch while its distal link stays above the table.
//!
//! A pad sits on the inner face of a distal link 29 mm thick, 5 mm short of its tip. A pad pressed
//! on the lower half of a tool lying on the table faces up, so the rest of the link lies below
//! the pad, in the table: no grasp through such a point can be executed, however the hand and arm
//! are placed. [`PadFootprint::clears`] tells those points apart, so that the planner never
//! searches among them.

use crate::{ContactTarget, Finger, RobotError, Sdh};
use nalgebra::{Point3, Vector3};

/// Turns of the distal link about the target normal that are tried, evenly spaced (every 10°).
const TURNS: usize = 36;

/// The corners of each finger's distal collision shapes (their bounding boxes), in the finger's
/// pad frame: origin on the pad, z the outward pad normal, x toward the fingertip.
#[derive(Debug, Clone, PartialEq)]
pub struct PadFootprint {
    corners: [Vec<Point3<f64>>; 3],
}

impl PadFootprint {
    /// The footprint of `sdh`'s three distal links (`sdh_<finger>_distal`, with their pads at
    /// `sdh_<finger>_pad_joint`).
    pub fn new(sdh: &Sdh) -> Result<Self, RobotError> {
        let model = sdh.model();
        let corners = Finger::ALL.map(|finger| {
            let name = finger.name();
            let distal = &model.links()[model.link_index(&format!("sdh_{name}_distal"))?];
            let pad = model.joints()[model.joint_index(&format!("sdh_{name}_pad_joint"))?].origin;
            let in_pad = pad.inverse();
            Ok::<_, RobotError>(distal.collision.iter().flat_map(|shape| shape.box_corners()).map(|c| in_pad * c).collect::<Vec<_>>())
        });
        let [one, two, thumb] = corners;
        Ok(PadFootprint { corners: [one?, two?, thumb?] })
    }

    /// Whether some finger's pad can touch `target` facing it squarely (outward pad normal
    /// opposite the target's outward normal) with every corner of its distal link at or above
    /// the plane z = `floor_z`, for one of 36 turns of the link about the normal. Only the
    /// distal link is checked, and only with the pad square to the surface, so `true` does not
    /// promise a grasp; `false` says that no pad placed so reaches the point above the floor.
    pub fn clears(&self, target: &ContactTarget, floor_z: f64) -> bool {
        let pad_z = -target.normal.into_inner();
        let helper = if pad_z.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let b1 = pad_z.cross(&helper).normalize();
        let b2 = pad_z.cross(&b1);
        (0..TURNS).any(|k| {
            let (s, c) = (k as f64 * std::f64::consts::TAU / TURNS as f64).sin_cos();
            let pad_x = b1 * c + b2 * s;
            let pad_y = pad_z.cross(&pad_x);
            // Heights of the corners above the target point.
            let lowest = |corners: &[Point3<f64>]| {
                corners.iter().map(|p| p.x * pad_x.z + p.y * pad_y.z + p.z * pad_z.z).fold(f64::INFINITY, f64::min)
            };
            self.corners.iter().any(|corners| target.position.z + lowest(corners) >= floor_z)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Unit;

    fn target(z: f64, normal: Vector3<f64>) -> ContactTarget {
        ContactTarget { position: Point3::new(0.0, 0.0, z), normal: Unit::new_normalize(normal) }
    }

    #[test]
    fn a_side_face_is_touched_above_the_tip_length_and_not_below() {
        let footprint = PadFootprint::new(&Sdh::new().unwrap()).unwrap();
        // The pad lies 5 mm from the tip end: a vertical face is reached down to 5 mm.
        assert!(footprint.clears(&target(0.0051, Vector3::x()), 0.0));
        assert!(!footprint.clears(&target(0.0049, Vector3::x()), 0.0));
    }

    #[test]
    fn the_lower_half_of_a_lying_handle_is_out_of_reach_and_the_upper_half_is_not() {
        let footprint = PadFootprint::new(&Sdh::new().unwrap()).unwrap();
        // 7 mm up a handle, with the surface facing 30° down or up: facing down, the link behind
        // the pad (29 mm thick) reaches 14.5 mm below the pad.
        assert!(!footprint.clears(&target(0.007, Vector3::new(1.0, 0.0, -0.58)), 0.0));
        assert!(footprint.clears(&target(0.007, Vector3::new(1.0, 0.0, 0.58)), 0.0));
        // The top of a lying tool is reached by a pad facing down; an underside 1 cm above the
        // table by none, and 3 cm above it by a pad facing up.
        assert!(footprint.clears(&target(0.001, Vector3::z()), 0.0));
        assert!(!footprint.clears(&target(0.01, -Vector3::z()), 0.0));
        assert!(footprint.clears(&target(0.03, -Vector3::z()), 0.0));
    }
}
