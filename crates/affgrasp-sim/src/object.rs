//! The object's collision shape: a coarse VHACD convex decomposition of its mesh.

use crate::{SettleParams, SimError};
use affgrasp_geometry::parry_bridge::point_to_parry;
use affgrasp_geometry::TriMesh;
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
        let hull = SharedShape::convex_hull(&vertices).ok_or_else(|| SimError::Decomposition {
            reason: "VHACD produced no part and the vertices have no 3-D convex hull".into(),
        })?;
        (hull, 1)
    };
    let unit = shape.mass_properties(1.0);
    let volume = f64::from(unit.mass());
    if !(volume.is_finite() && volume > 0.0) {
        return Err(SimError::Decomposition { reason: format!("the convex parts have volume {volume} m³") });
    }
    Ok(ObjectShape { shape, parts, volume })
}
