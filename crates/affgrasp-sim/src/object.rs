//! The simulated object ([`SimObject`]): a coarse VHACD convex decomposition of its mesh for its
//! mass and the table, and the contact pieces of its surface for the hand.

use crate::contact_shape::{contact_shape, ContactShape};
use crate::{SettleParams, SimError};
use affgrasp_geometry::parry_bridge::point_to_parry;
use affgrasp_geometry::{Point, TriMesh};
use nalgebra::Point3;
use parry3d::shape::SharedShape;
use parry3d::transformation::vhacd::VHACDParameters;
use parry3d::transformation::voxelization::FillMode;

/// Objects thinner than this along any axis are rejected: the decomposition needs a volume.
pub(crate) const MIN_EXTENT_M: f64 = 1.0e-4;

/// The decomposed object: a compound of convex parts in the object frame.
pub(crate) struct ObjectShape {
    pub shape: SharedShape,
    pub parts: usize,
    /// Summed volume of the parts (m³); overlapping parts count twice, as in rapier's mass.
    pub volume: f64,
}

impl ObjectShape {
    /// The uniform density that gives the object its mass: [`SettleParams::mass_kg`] over the
    /// parts' volume where it is set, else [`SettleParams::density`].
    pub fn density(&self, params: &SettleParams) -> f64 {
        params.mass_kg.map_or(params.density, |m| m / self.volume)
    }

    /// Mass, centre of mass and inertia of the parts at [`Self::density`].
    pub fn mass(&self, params: &SettleParams) -> ObjectMass {
        let density = self.density(params);
        let properties = self.shape.mass_properties(density as f32);
        let com = properties.local_com;
        let inertia = properties.reconstruct_inertia_matrix();
        ObjectMass {
            mass_kg: f64::from(properties.mass()),
            center_of_mass: Point3::new(f64::from(com.x), f64::from(com.y), f64::from(com.z)),
            inertia_kg_m2: std::array::from_fn(|r| std::array::from_fn(|c| f64::from(inertia.col(c)[r]))),
            volume_m3: self.volume,
            density_kg_m3: density,
        }
    }
}

/// An object prepared for the physics check: both of its collision shapes, built once and
/// simulated under any number of grasps ([`Self::settle`], [`Self::settle_on_table`]).
///
/// The shapes cost 60–130 ms on a 16 000-triangle scan (the decomposition 40–90 ms, the
/// contact pieces 20–35 ms); a pipeline that simulates several candidates of one object builds
/// them once. The decomposition follows the [`SettleParams`] it was prepared with; simulating
/// with another `decomposition_resolution` or `max_convex_parts` is an error, while the density,
/// the mass override and every other parameter may differ between simulations.
pub struct SimObject {
    pub(crate) shape: ObjectShape,
    pub(crate) contact: ContactShape,
    /// The mesh's bounding box (object frame): where the table goes.
    pub(crate) aabb: (Point, Point),
    /// `(decomposition_resolution, max_convex_parts)` of the decomposition.
    decomposition: (u32, u32),
}

impl SimObject {
    /// Decomposes `mesh` (VHACD at `params`' resolution and part limit) and cuts its surface
    /// into contact pieces. Errors: invalid `params`, a mesh without volume
    /// ([`SimError::DegenerateMesh`]), or a decomposition that yields nothing usable.
    pub fn new(mesh: &TriMesh, params: &SettleParams) -> Result<Self, SimError> {
        params.validate()?;
        Ok(SimObject {
            shape: decompose(mesh, params)?,
            contact: contact_shape(mesh)?,
            aabb: mesh.aabb(),
            decomposition: (params.decomposition_resolution, params.max_convex_parts),
        })
    }

    /// The object's mass, centre of mass and inertia under `params`' density or mass override.
    pub fn mass(&self, params: &SettleParams) -> ObjectMass {
        self.shape.mass(params)
    }

    /// Rejects `params` whose decomposition settings differ from those the object was built with.
    pub(crate) fn check_params(&self, params: &SettleParams) -> Result<(), SimError> {
        let (resolution, parts) = self.decomposition;
        let mismatch = |name, built: u32, given: u32| SimError::InvalidParam {
            name,
            reason: format!(
                "the object was decomposed with {built}, the simulation asks for {given}; prepare the object with these parameters"
            ),
        };
        if params.decomposition_resolution != resolution {
            return Err(mismatch("decomposition_resolution", resolution, params.decomposition_resolution));
        }
        if params.max_convex_parts != parts {
            return Err(mismatch("max_convex_parts", parts, params.max_convex_parts));
        }
        Ok(())
    }
}

/// The shapes' sizes rather than their geometry (thousands of points on a scan).
impl std::fmt::Debug for SimObject {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimObject")
            .field("convex_parts", &self.shape.parts)
            .field("contact_pieces", &self.contact.pieces)
            .field("aabb", &self.aabb)
            .field("decomposition", &self.decomposition)
            .finish()
    }
}

/// The object's mass properties as the physics check simulates them: uniform density over the
/// convex decomposition of its mesh (object frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectMass {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Centre of mass (object frame, metres).
    pub center_of_mass: Point3<f64>,
    /// Inertia tensor about the centre of mass, object-frame axes (kg·m², row-major).
    pub inertia_kg_m2: [[f64; 3]; 3],
    /// Volume of the convex parts (m³).
    pub volume_m3: f64,
    /// The density used (kg/m³): [`SettleParams::density`], or the mass override over the volume.
    pub density_kg_m3: f64,
}

/// The object's mass, centre of mass and inertia as [`crate::settle`] and
/// [`crate::settle_on_table`] simulate them (the same decomposition and density), so that a
/// planner can check a grasp against the load the physics check will put on it.
pub fn object_mass(mesh: &TriMesh, params: &SettleParams) -> Result<ObjectMass, SimError> {
    params.validate()?;
    Ok(decompose(mesh, params)?.mass(params))
}

/// Decomposes `mesh` with VHACD at `params.decomposition_resolution` voxels along its longest
/// side. Flood fill decides the inside; on an open or non-manifold scan the fill leaks and VHACD
/// works on the surface voxels, which still gives hulls around the surface. Where VHACD yields
/// no part at all, the object becomes the single convex hull of its vertices.
pub(crate) fn decompose(mesh: &TriMesh, params: &SettleParams) -> Result<ObjectShape, SimError> {
    let (lo, hi) = mesh.aabb();
    let extent = hi - lo;
    if extent.min() < MIN_EXTENT_M {
        return Err(SimError::DegenerateMesh {
            reason: format!(
                "bounding box {:.2e} × {:.2e} × {:.2e} m is thinner than {MIN_EXTENT_M} m along some axis",
                extent.x, extent.y, extent.z
            ),
        });
    }
    if (0..mesh.faces().len()).all(|i| mesh.face_area(i) <= 0.0) {
        return Err(SimError::DegenerateMesh { reason: "every face has zero area".into() });
    }
    let vertices: Vec<_> = mesh.vertices().iter().map(point_to_parry).collect();
    let vhacd = VHACDParameters {
        resolution: params.decomposition_resolution,
        concavity: 0.02,
        max_convex_hulls: params.max_convex_parts,
        plane_downsampling: 4,
        convex_hull_downsampling: 4,
        convex_hull_approximation: true,
        fill_mode: FillMode::FloodFill { detect_cavities: false },
        ..VHACDParameters::default()
    };
    // VHACD is third-party numerical code run on user meshes; a panic inside it must come back as
    // an error, not take the caller down.
    let decomposed = std::panic::catch_unwind(|| SharedShape::convex_decomposition_with_params(&vertices, mesh.faces(), &vhacd))
        .map_err(|_| SimError::Decomposition { reason: "VHACD panicked on this mesh".into() })?;
    let parts = decomposed.as_compound().map_or(0, |c| c.shapes().len());
    let (shape, parts) = if parts > 0 {
        (decomposed, parts)
    } else {
        let hull = SharedShape::convex_hull(&vertices)
            .ok_or_else(|| SimError::Decomposition { reason: "VHACD produced no part and the vertices have no 3-D convex hull".into() })?;
        (hull, 1)
    };
    let unit = shape.mass_properties(1.0);
    let volume = f64::from(unit.mass());
    if !(volume.is_finite() && volume > 0.0) {
        return Err(SimError::Decomposition { reason: format!("the convex parts have volume {volume} m³") });
    }
    Ok(ObjectShape { shape, parts, volume })
}

#[cfg(test)]
mod tests {
    mod shared {
        include!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/support/shared_meshes.rs"));
    }
    use super::*;
    use affgrasp_geometry::Point;
    use shared::shared_meshes;

    /// The 12 triangles of an axis-aligned box, outward-facing, optionally without its top.
    fn box_mesh(h: [f64; 3], open_top: bool) -> TriMesh {
        let v: Vec<Point> = (0..8)
            .map(|i| {
                Point::new(
                    if i & 1 == 0 { -h[0] } else { h[0] },
                    if i & 2 == 0 { -h[1] } else { h[1] },
                    if i & 4 == 0 { -h[2] } else { h[2] },
                )
            })
            .collect();
        let mut f = vec![[0, 2, 1], [1, 2, 3], [0, 1, 4], [1, 5, 4], [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]];
        if !open_top {
            f.extend([[4, 5, 6], [5, 7, 6]]);
        }
        TriMesh::new(v, f).unwrap()
    }

    #[test]
    fn a_closed_box_decomposes_to_about_its_volume() {
        let mesh = box_mesh([0.03, 0.02, 0.05], false);
        let shape = decompose(&mesh, &SettleParams::default()).unwrap();
        let exact = mesh.signed_volume();
        assert!((shape.volume - exact).abs() < 0.15 * exact, "{} vs {exact}", shape.volume);
    }

    #[test]
    fn an_open_box_still_decomposes() {
        // Not closed: the flood fill leaks, yet the hulls must still wrap the surface.
        let mesh = box_mesh([0.03, 0.02, 0.05], true);
        assert!(!mesh.is_closed());
        let shape = decompose(&mesh, &SettleParams::default()).unwrap();
        assert!(shape.parts >= 1);
        assert!(shape.volume > 0.0 && shape.volume < 2.0 * 0.06 * 0.04 * 0.1, "{}", shape.volume);
    }

    /// The real scans beside the repository (`../shared/meshes`): each decomposes, and the hulls
    /// hold at least the solid's volume (they fill cavities, so they may hold more).
    #[test]
    fn real_scans_decompose() {
        let Some(dir) = shared_meshes() else { return };
        let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
        let mut files: Vec<_> = entries
            .flatten()
            .flat_map(|d| std::fs::read_dir(d.path()).into_iter().flatten().flatten())
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "obj"))
            .collect();
        files.sort();
        assert!(!files.is_empty(), "no .obj file in the class folders of {}", dir.display());
        for file in files {
            let mesh = affgrasp_geometry::io::load_mesh(&file).unwrap();
            let shape = decompose(&mesh, &SettleParams::default()).unwrap();
            let (lo, hi) = mesh.aabb();
            let bbox = (hi - lo).product();
            let solid = mesh.signed_volume().abs();
            assert!(shape.parts >= 1 && shape.parts <= 16, "{}: {} parts", file.display(), shape.parts);
            assert!(
                shape.volume > 0.9 * solid && shape.volume < 1.5 * bbox,
                "{}: {} m³, solid {solid}, box {bbox}",
                file.display(),
                shape.volume
            );
        }
    }
}
