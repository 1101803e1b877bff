//! What the planner is asked: the object's dense cloud with normals, which points O_t allows,
//! the approach constraint, and the mesh for collision checks.

use crate::{ObjectLoad, PlannerError};
use affgrasp_constraints::{allowed_points, ApproachConstraint};
use affgrasp_core::{ObjectClass, Task};
use affgrasp_geometry::TriMesh;
use affgrasp_quality::{torque_scale_for_surface, QualityParams};
use affgrasp_robot::{BoxObstacle, ObjectPlacement};
use nalgebra::{Point3, Unit, Vector3};

/// One planning query, in the observed object frame (metres, z up, the object resting on the
/// table plane z = lowest mesh vertex).
#[derive(Debug, Clone)]
pub struct GraspProblem {
    pub(crate) points: Vec<Point3<f64>>,
    pub(crate) normals: Vec<Unit<Vector3<f64>>>,
    /// O_t membership per point.
    pub(crate) allowed: Vec<bool>,
    pub(crate) approach: Option<ApproachConstraint>,
    pub(crate) mesh: TriMesh,
    pub(crate) quality: QualityParams,
    pub(crate) table_z: f64,
    /// Where the object rests on the workcell's table (`None`: the workcell's default).
    pub(crate) placement: Option<ObjectPlacement>,
    /// Boxes on the table the arm must avoid (world frame).
    pub(crate) obstacles: Vec<BoxObstacle>,
    /// The object's mass and centre of mass (`None`: the grasp is not checked against its weight).
    pub(crate) load: Option<ObjectLoad>,
}

impl GraspProblem {
    /// A query over the dense cloud `points` with outward unit `normals`; `allowed[i]` says
    /// whether point i is in O_t; `approach` is D (`None`: no approach constraint); `mesh` is the
    /// object's surface in the same frame (collision and the table height).
    ///
    /// The ε centre of mass is the mean of the dense cloud (area-weighted samples of the surface:
    /// the surface centroid, which for the generated objects' interpenetrating parts is better
    /// defined than the mesh's volume centroid), and the torque scale is 1 / the largest distance
    /// from it to a cloud point ([`torque_scale_for_surface`]).
    pub fn new(
        points: Vec<Point3<f64>>,
        normals: Vec<Vector3<f64>>,
        allowed: Vec<bool>,
        approach: Option<ApproachConstraint>,
        mesh: TriMesh,
    ) -> Result<Self, PlannerError> {
        if points.is_empty() || normals.len() != points.len() || allowed.len() != points.len() {
            return Err(PlannerError::InvalidInput {
                name: "points",
                reason: format!(
                    "need a non-empty cloud with one normal and one O_t flag per point: {} points, {} normals, {} flags",
                    points.len(),
                    normals.len(),
                    allowed.len()
                ),
            });
        }
        let mut units = Vec::with_capacity(normals.len());
        for (i, (p, n)) in points.iter().zip(&normals).enumerate() {
            let finite = p.coords.iter().chain(n.iter()).all(|v| v.is_finite());
            let unit = Unit::try_new(*n, 1e-9).filter(|_| finite && (n.norm() - 1.0).abs() < 1e-3);
            let Some(unit) = unit else {
                return Err(PlannerError::InvalidInput {
                    name: "normals",
                    reason: format!("point {i} has a non-finite coordinate or a normal that is not unit length"),
                });
            };
            units.push(unit);
        }
        let center = Point3::from(points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / points.len() as f64);
        let scale = torque_scale_for_surface(&center, &points)?;
        let table_z = mesh.aabb().0.z;
        Ok(GraspProblem {
            points,
            normals: units,
            allowed,
            approach,
            mesh,
            quality: QualityParams::new(center, scale),
            table_z,
            placement: None,
            obstacles: Vec::new(),
            load: None,
        })
    }

    /// The O_t flags from a per-point affordance predicate A_t (Eq. 2 via
    /// [`affgrasp_constraints::allowed_points`]): every point for ψ = 0, the non-affording ones
    /// for ψ = −1.
    pub fn allowed_from_affordances(task: Task, class: ObjectClass, affords: &[bool]) -> Result<Vec<bool>, PlannerError> {
        let mut allowed = vec![false; affords.len()];
        for i in allowed_points(task, class, affords)? {
            allowed[i] = true;
        }
        Ok(allowed)
    }

    /// The cloud's points.
    pub fn points(&self) -> &[Point3<f64>] {
        &self.points
    }

    /// O_t membership per point.
    pub fn allowed(&self) -> &[bool] {
        &self.allowed
    }

    /// The approach constraint D, if any.
    pub fn approach(&self) -> Option<&ApproachConstraint> {
        self.approach.as_ref()
    }

    /// The Ferrari–Canny parameters (centre, torque scale, μ = 0.5, 8 cone edges, L1).
    pub fn quality_params(&self) -> &QualityParams {
        &self.quality
    }

    /// Height of the table plane in the object frame: the lowest mesh vertex, or the rest plane
    /// given ([`Self::with_rest_plane`]).
    pub fn table_z(&self) -> f64 {
        self.table_z
    }

    /// The same problem with the object resting on the plane z = `z` of its frame when that lies
    /// below its lowest vertex (a scene's object, whose lowest millimetres the camera could not
    /// tell from the table).
    pub fn with_rest_plane(self, z: f64) -> Self {
        GraspProblem { table_z: self.table_z.min(z), ..self }
    }

    /// The same problem with the object resting at `placement` on the workcell's table (checked
    /// when planning: off the table or inside the robot's base is an error).
    pub fn with_placement(self, placement: ObjectPlacement) -> Self {
        GraspProblem { placement: Some(placement), ..self }
    }

    /// The same problem with box obstacles on the table (world frame) that the arm must avoid.
    pub fn with_obstacles(self, obstacles: Vec<BoxObstacle>) -> Self {
        GraspProblem { obstacles, ..self }
    }

    /// The object's weight the grasp must hold with the SDH's finger drives
    /// while the arm lifts and carries it ([`crate::PlannerParams::hold_acceleration_g`],
    /// `docs/planner.md`).
    pub fn with_load(self, load: ObjectLoad) -> Self {
        GraspProblem { load: Some(load), ..self }
    }

    /// The object's mass and centre of mass, if given.
    pub fn load(&self) -> Option<&ObjectLoad> {
        self.load.as_ref()
    }

    /// Where the object rests (`None`: the workcell's default placement).
    pub fn placement(&self) -> Option<&ObjectPlacement> {
        self.placement.as_ref()
    }

    /// The box obstacles on the table.
    pub fn obstacles(&self) -> &[BoxObstacle] {
        &self.obstacles
    }

    /// The object's surface mesh (object frame).
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The same problem with another O_t (ablations) or approach constraint.
    pub fn with_constraints(&self, allowed: Vec<bool>, approach: Option<ApproachConstraint>) -> Result<Self, PlannerError> {
        if allowed.len() != self.points.len() {
            return Err(PlannerError::InvalidInput {
                name: "allowed",
                reason: format!("{} O_t flags for {} points", allowed.len(), self.points.len()),
            });
        }
        Ok(GraspProblem { allowed, approach, ..self.clone() })
    }
}
