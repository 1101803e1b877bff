//! Accumulates closed components, each tagged with the part it belongs to, into one mesh.

use crate::{Part, SynthError, SynthObject};
use affgrasp_core::{Affordance, ObjectClass};
use affgrasp_geometry::{Point, TriMesh, Vector};

/// Index of a part in [`MeshBuilder`]'s part list (the value stored in `face_parts`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct PartId(usize);

/// A growing multi-part mesh. Every component added is closed by construction: a loft of rings
/// capped at both ends by a fan to a single vertex.
#[derive(Debug, Default)]
pub(crate) struct MeshBuilder {
    vertices: Vec<Point>,
    faces: Vec<[u32; 3]>,
    face_parts: Vec<usize>,
    parts: Vec<Part>,
}

impl MeshBuilder {
    pub(crate) fn new() -> Self {
        Self::default()
    }

    /// Registers a part and returns its id.
    pub(crate) fn part(&mut self, name: &'static str, affordance: Affordance) -> PartId {
        self.parts.push(Part { name, affordance });
        PartId(self.parts.len() - 1)
    }

    /// Adds a closed tube: `start` — ring 0 — ring 1 — … — ring k−1 — `end`, where `rings` holds
    /// `k` rings of `ring_size` points each, one after another.
    ///
    /// Orientation convention: walking from `start` to `end`, each ring must run
    /// counter-clockwise seen from ahead (right-handed about the direction of travel). Then for
    /// a tube whose rings grow away from `start` and shrink toward `end`, faces point outward.
    /// (For solids of revolution this is the same as the meridian keeping the material on its
    /// left, see [`crate::revolve`].)
    pub(crate) fn loft(&mut self, part: PartId, start: Point, ring_size: usize, rings: &[Point], end: Point) {
        let ring_count = rings.len() / ring_size;
        debug_assert!(ring_size >= 3 && ring_count >= 1 && ring_count * ring_size == rings.len());
        let (n, ring_count) = (ring_size as u32, ring_count as u32);
        let base = self.vertices.len() as u32;
        self.vertices.push(start);
        self.vertices.extend_from_slice(rings);
        self.vertices.push(end);
        let ring_vertex = |ring: u32, j: u32| base + 1 + ring * n + (j % n);
        let first_face = self.faces.len();
        for j in 0..n {
            self.faces.push([base, ring_vertex(0, j + 1), ring_vertex(0, j)]);
        }
        for ring in 0..ring_count - 1 {
            for j in 0..n {
                let a = ring_vertex(ring, j);
                let b = ring_vertex(ring, j + 1);
                let c = ring_vertex(ring + 1, j + 1);
                let d = ring_vertex(ring + 1, j);
                self.faces.push([a, b, c]);
                self.faces.push([a, c, d]);
            }
        }
        let end_index = base + 1 + ring_count * n;
        for j in 0..n {
            self.faces.push([end_index, ring_vertex(ring_count - 1, j), ring_vertex(ring_count - 1, j + 1)]);
        }
        let added = self.faces.len() - first_face;
        self.face_parts.extend(std::iter::repeat_n(part.0, added));
    }

    /// Moves everything so that the axis-aligned bounding box is centred at the origin, and
    /// packages the result.
    pub(crate) fn finish(self, class: ObjectClass, seed: u64) -> Result<SynthObject, SynthError> {
        if self.parts.len() > u16::MAX as usize + 1 {
            return Err(SynthError::TooManyParts { class, seed, count: self.parts.len() });
        }
        let mesh = TriMesh::new(self.vertices, self.faces).map_err(|source| SynthError::InvalidMesh { class, seed, source })?;
        let (lo, hi) = mesh.aabb();
        let centre: Vector = (lo.coords + hi.coords) * 0.5;
        let mesh = mesh.map_vertices(|p| p - centre);
        let face_parts = self.face_parts.into_iter().map(|p| p as u16).collect();
        Ok(SynthObject { class, seed, mesh, parts: self.parts, face_parts })
    }
}
