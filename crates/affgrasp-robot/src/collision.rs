//! Collision queries with parry: robot links against an object, against the table plane, and
//! against each other. Every query returns the smallest signed distance and which links gave it.
//!
//! Sign convention: positive = separated by that distance; negative = penetrating by that depth
//! (parry's contact depth for convex pairs; for a triangle-mesh object, the deepest triangle's
//! penetration, or minus the distance to the surface when a link lies wholly inside a closed mesh).

use crate::model::{JointKind, KinematicModel};
use crate::RobotError;
use affgrasp_geometry::parry_bridge::{isometry_to_parry, point_to_parry, trimesh_to_parry};
use affgrasp_geometry::TriMesh;
use nalgebra::Isometry3;
use parry3d::query;
use parry3d::shape::{HalfSpace, Shape, SharedShape, TriMeshFlags};

/// The closest approach found by a query.
#[derive(Debug, Clone, PartialEq)]
pub struct Proximity {
    /// Signed distance (metres), see the module documentation.
    pub distance: f64,
    /// The robot link involved.
    pub link: String,
    /// The other link for self-collision; `None` for the table or the object.
    pub other_link: Option<String>,
}

/// An object to test the robot against, placed in the robot's world frame.
#[derive(Clone)]
pub struct ObjectCollider {
    pub(crate) shape: SharedShape,
    pose: Isometry3<f64>,
    /// Closed triangle meshes can tell when a link is wholly inside.
    closed_mesh: bool,
}

impl std::fmt::Debug for ObjectCollider {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObjectCollider").field("pose", &self.pose).field("closed_mesh", &self.closed_mesh).finish()
    }
}

impl ObjectCollider {
    /// The object's triangle mesh (vertices in its own frame) at `pose`. Closed meshes are built
    /// with oriented pseudo-normals so containment is detected.
    pub fn from_mesh(mesh: &TriMesh, pose: Isometry3<f64>) -> Result<Self, RobotError> {
        let mut parry_mesh = trimesh_to_parry(mesh)?;
        let closed_mesh = mesh.is_closed();
        if closed_mesh {
            parry_mesh
                .set_flags(TriMeshFlags::ORIENTED)
                .map_err(|e| RobotError::InvalidInput { name: "mesh", reason: format!("closed mesh has inconsistent topology: {e:?}") })?;
        }
        Ok(ObjectCollider { shape: SharedShape::new(parry_mesh), pose, closed_mesh })
    }

    /// The convex hull of the mesh's vertices at `pose`: exact signed distances, conservative shape.
    pub fn convex_hull(mesh: &TriMesh, pose: Isometry3<f64>) -> Result<Self, RobotError> {
        let points: Vec<_> = mesh.vertices().iter().map(point_to_parry).collect();
        let shape = SharedShape::convex_hull(&points).ok_or_else(|| RobotError::InvalidInput {
            name: "mesh",
            reason: "the vertices span no volume, so they have no convex hull".into(),
        })?;
        Ok(ObjectCollider { shape, pose, closed_mesh: false })
    }
}

/// The robot's collision shapes and which link pairs may touch (and are never checked).
#[derive(Clone)]
pub struct CollisionModel {
    pub(crate) link_names: Vec<String>,
    /// (link index, shape pose in the link frame, shape).
    pub(crate) shapes: Vec<(usize, Isometry3<f64>, SharedShape)>,
    /// `ignored[a * n + b]`: the pair (a, b) is skipped by self-collision.
    ignored: Vec<bool>,
}

impl std::fmt::Debug for CollisionModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionModel").field("links", &self.link_names).field("shapes", &self.shapes.len()).finish()
    }
}

/// Link pairs of our SDH model that touch by construction: a proximal box's lower corners sweep
/// through the top of the palm box as the finger flexes, where the real finger's rounded base sits
/// inside the knuckle housing.
pub const SDH_ALLOWED_PAIRS: [(&str, &str); 3] =
    [("sdh_palm", "sdh_finger_1_proximal"), ("sdh_palm", "sdh_finger_2_proximal"), ("sdh_palm", "sdh_thumb_proximal")];

/// [`SDH_ALLOWED_PAIRS`] and the KR5's wrist housings A4 and A6: on the real arm A5's ±120°
/// limit keeps them apart, while our boxes around them overlap by up to 2.5 mm beyond |A5| ≈ 115°.
pub const KR5_SDH_ALLOWED_PAIRS: [(&str, &str); 4] =
    [SDH_ALLOWED_PAIRS[0], SDH_ALLOWED_PAIRS[1], SDH_ALLOWED_PAIRS[2], ("kr5_link_4", "kr5_link_6")];

impl CollisionModel {
    /// Collision shapes of `model`. Self-collision skips links that are rigidly joined (through
    /// fixed joints), links joined by one movable joint, and the named `allowed` pairs (names
    /// absent from the model are ignored, so [`SDH_ALLOWED_PAIRS`] serves the hand and the arm).
    pub fn new(model: &KinematicModel, allowed: &[(&str, &str)]) -> Self {
        let n = model.links().len();
        // Rigid bodies: union of links joined by fixed joints.
        let mut group: Vec<usize> = (0..n).collect();
        fn find(group: &mut [usize], mut i: usize) -> usize {
            while group[i] != i {
                group[i] = group[group[i]];
                i = group[i];
            }
            i
        }
        for j in model.joints() {
            if j.kind == JointKind::Fixed {
                let (a, b) = (find(&mut group, j.parent), find(&mut group, j.child));
                group[a] = b;
            }
        }
        let body: Vec<usize> = (0..n).map(|i| find(&mut group, i)).collect();
        let mut ignored = vec![false; n * n];
        let mut ignore = |a: usize, b: usize| {
            ignored[a * n + b] = true;
            ignored[b * n + a] = true;
        };
        for a in 0..n {
            for b in 0..n {
                if body[a] == body[b] {
                    ignore(a, b);
                }
            }
        }
        for j in model.joints().iter().filter(|j| j.kind != JointKind::Fixed) {
            for a in (0..n).filter(|&a| body[a] == body[j.parent]) {
                for b in (0..n).filter(|&b| body[b] == body[j.child]) {
                    ignore(a, b);
                }
            }
        }
        for (a, b) in allowed {
            if let (Ok(a), Ok(b)) = (model.link_index(a), model.link_index(b)) {
                ignore(a, b);
            }
        }
        let shapes = model
            .links()
            .iter()
            .enumerate()
            .flat_map(|(i, l)| {
                l.collision.iter().map(move |s| {
                    let (pose, shape) = s.to_parry();
                    (i, pose, shape)
                })
            })
            .collect();
        CollisionModel { link_names: model.links().iter().map(|l| l.name.clone()).collect(), shapes, ignored }
    }

    /// Whether self-collision checks the pair of links (by index).
    pub fn checks_pair(&self, a: usize, b: usize) -> bool {
        !self.ignored[a * self.link_names.len() + b]
    }

    fn check_poses(&self, link_poses: &[Isometry3<f64>]) -> Result<(), RobotError> {
        if link_poses.len() != self.link_names.len() {
            return Err(RobotError::InvalidInput {
                name: "link_poses",
                reason: format!("{} poses for {} links", link_poses.len(), self.link_names.len()),
            });
        }
        Ok(())
    }

    fn world_shapes<'a>(
        &'a self,
        link_poses: &'a [Isometry3<f64>],
        links: Option<&'a [usize]>,
    ) -> impl Iterator<Item = (usize, parry3d::math::Pose, &'a dyn Shape)> + 'a {
        self.shapes
            .iter()
            .filter(move |(l, _, _)| links.is_none_or(|set| set.contains(l)))
            .map(move |(l, pose, shape)| (*l, isometry_to_parry(&(link_poses[*l] * pose)), shape.as_ref()))
    }

    /// Smallest signed distance between two checked links (`None` if no pair is checked).
    pub fn self_collision(&self, link_poses: &[Isometry3<f64>]) -> Result<Option<Proximity>, RobotError> {
        self.check_poses(link_poses)?;
        let placed: Vec<_> = self.world_shapes(link_poses, None).collect();
        let mut best: Option<(f64, usize, usize)> = None;
        for (i, (la, pa, sa)) in placed.iter().enumerate() {
            for (lb, pb, sb) in &placed[i + 1..] {
                if !self.checks_pair(*la, *lb) {
                    continue;
                }
                let d = signed_distance(pa, *sa, pb, *sb)?;
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, *la, *lb));
                }
            }
        }
        Ok(best.map(|(d, a, b)| Proximity { distance: d, link: self.link_names[a].clone(), other_link: Some(self.link_names[b].clone()) }))
    }

    /// Smallest signed distance from the plane z = `table_z` (solid below) to any link shape,
    /// skipping the links in `skip` (e.g. the robot base standing on the table).
    pub fn table_distance(&self, link_poses: &[Isometry3<f64>], table_z: f64, skip: &[&str]) -> Result<Option<Proximity>, RobotError> {
        self.check_poses(link_poses)?;
        let plane = HalfSpace::new(parry3d::math::Vector::Z);
        let plane_pose = isometry_to_parry(&Isometry3::translation(0.0, 0.0, table_z));
        let mut best: Option<(f64, usize)> = None;
        for (l, pose, shape) in self.world_shapes(link_poses, None) {
            if skip.contains(&self.link_names[l].as_str()) {
                continue;
            }
            let d = signed_distance(&plane_pose, &plane, &pose, shape)?;
            if best.is_none_or(|b| d < b.0) {
                best = Some((d, l));
            }
        }
        Ok(best.map(|(d, l)| Proximity { distance: d, link: self.link_names[l].clone(), other_link: None }))
    }

    /// Smallest signed distance between the object and the links named in `links` (all links if
    /// empty), e.g. the hand's links.
    pub fn object_distance(
        &self,
        link_poses: &[Isometry3<f64>],
        object: &ObjectCollider,
        links: &[&str],
    ) -> Result<Option<Proximity>, RobotError> {
        self.check_poses(link_poses)?;
        let selected: Vec<usize> = links.iter().filter_map(|name| self.link_names.iter().position(|l| l == name)).collect();
        if selected.len() != links.len() {
            return Err(RobotError::InvalidInput { name: "links", reason: format!("unknown link among {links:?}") });
        }
        let filter = (!links.is_empty()).then_some(selected.as_slice());
        let object_pose = isometry_to_parry(&object.pose);
        let mut best: Option<(f64, usize)> = None;
        for (l, pose, shape) in self.world_shapes(link_poses, filter) {
            let mut d = signed_distance(&object_pose, object.shape.as_ref(), &pose, shape)?;
            if d > 0.0 && object.closed_mesh && object.shape.contains_point(&object_pose, pose.translation) {
                d = -d;
            }
            if best.is_none_or(|b| d < b.0) {
                best = Some((d, l));
            }
        }
        Ok(best.map(|(d, l)| Proximity { distance: d, link: self.link_names[l].clone(), other_link: None }))
    }
}

/// Signed distance between two placed shapes: parry's distance when apart, minus the contact
/// depth when they overlap.
pub(crate) fn signed_distance(
    p1: &parry3d::math::Pose,
    s1: &dyn Shape,
    p2: &parry3d::math::Pose,
    s2: &dyn Shape,
) -> Result<f64, RobotError> {
    let unsupported = || RobotError::InvalidInput { name: "shapes", reason: "parry has no distance query for this shape pair".into() };
    let d = query::distance(p1, s1, p2, s2).map_err(|_| unsupported())?.distance;
    if d > 0.0 {
        return Ok(d as f64);
    }
    let contact = query::contact(p1, s1, p2, s2, 0.0).map_err(|_| unsupported())?;
    Ok(contact.map_or(0.0, |c| c.dist.min(0.0) as f64))
}
