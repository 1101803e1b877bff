use crate::{GeometryError, Point, Real, Vector};
use nalgebra::Point3;

/// A triangle mesh in metres, with shared (welded) vertices and counter-clockwise faces seen
/// from outside. Construct it with [`TriMesh::new`], which validates it.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMesh {
    vertices: Vec<Point>,
    faces: Vec<[u32; 3]>,
}

impl TriMesh {
    /// A closed axis-aligned box centred at the origin with half-extents `half` (metres):
    /// 8 vertices, 12 outward-facing triangles. A table top, an obstacle, a test object.
    pub fn cuboid(half: [f64; 3]) -> Result<Self, GeometryError> {
        let [a, b, c] = half;
        let corner =
            |i: usize| Point::new(if i & 1 == 0 { -a } else { a }, if i & 2 == 0 { -b } else { b }, if i & 4 == 0 { -c } else { c });
        let faces = vec![
            [0, 2, 1],
            [1, 2, 3], // -z
            [4, 5, 6],
            [5, 7, 6], // +z
            [0, 1, 4],
            [1, 5, 4], // -y
            [2, 6, 3],
            [3, 6, 7], // +y
            [0, 4, 2],
            [2, 4, 6], // -x
            [1, 3, 5],
            [3, 7, 5], // +x
        ];
        TriMesh::new((0..8).map(corner).collect(), faces)
    }

    /// A mesh from vertices and faces; fails on non-finite coordinates, out-of-range indices, or
    /// a mesh without any face.
    pub fn new(vertices: Vec<Point>, faces: Vec<[u32; 3]>) -> Result<Self, GeometryError> {
        if let Some(index) = vertices.iter().position(|p| !p.coords.iter().all(|c| c.is_finite())) {
            return Err(GeometryError::NonFinite { what: "mesh vertices", index });
        }
        for (face, f) in faces.iter().enumerate() {
            for &v in f {
                if v as usize >= vertices.len() {
                    return Err(GeometryError::FaceIndex { face, vertex: v as usize, vertex_count: vertices.len() });
                }
            }
        }
        if faces.is_empty() {
            return Err(GeometryError::TooSmall { what: "mesh", count: 0, unit: "faces", min: 1 });
        }
        Ok(Self { vertices, faces })
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Point] {
        &self.vertices
    }

    /// The faces, as indices into [`TriMesh::vertices`].
    pub fn faces(&self) -> &[[u32; 3]] {
        &self.faces
    }

    /// The three corners of face `i`.
    pub fn triangle(&self, i: usize) -> [Point; 3] {
        let f = self.faces[i];
        [self.vertices[f[0] as usize], self.vertices[f[1] as usize], self.vertices[f[2] as usize]]
    }

    /// Area of face `i` in m².
    pub fn face_area(&self, i: usize) -> Real {
        let [a, b, c] = self.triangle(i);
        0.5 * (b - a).cross(&(c - a)).norm()
    }

    /// Unit outward normal of face `i` (zero for a degenerate face).
    pub fn face_normal(&self, i: usize) -> Vector {
        let [a, b, c] = self.triangle(i);
        (b - a).cross(&(c - a)).try_normalize(0.0).unwrap_or_else(Vector::zeros)
    }

    /// Axis-aligned bounding box `(min, max)`.
    pub fn aabb(&self) -> (Point, Point) {
        bounding_box(&self.vertices)
    }

    /// Merges vertices closer than `tolerance` (metres) and drops faces that collapse.
    /// Loaders that return one vertex per triangle corner need this before topology or normals.
    /// Fails when every face collapses.
    pub fn welded(&self, tolerance: Real) -> Result<TriMesh, GeometryError> {
        let (vertices, remap) = weld_points(&self.vertices, tolerance);
        let faces = self
            .faces
            .iter()
            .map(|f| [remap[f[0] as usize], remap[f[1] as usize], remap[f[2] as usize]])
            .filter(|f| f[0] != f[1] && f[1] != f[2] && f[0] != f[2])
            .collect::<Vec<_>>();
        if faces.is_empty() {
            return Err(GeometryError::TooSmall { what: "welded mesh", count: 0, unit: "non-degenerate faces", min: 1 });
        }
        Ok(TriMesh { vertices, faces })
    }

    /// True when every edge is shared by exactly two faces with opposite orientation: the mesh
    /// bounds a volume.
    pub fn is_closed(&self) -> bool {
        use std::collections::HashMap;
        let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
        for f in &self.faces {
            for k in 0..3 {
                let (a, b) = (f[k], f[(k + 1) % 3]);
                *edges.entry((a, b)).or_default() += 1;
            }
        }
        edges.iter().all(|(&(a, b), &n)| n == 1 && edges.get(&(b, a)) == Some(&1))
    }

    /// Signed volume in m³ (positive for an outward-oriented closed mesh).
    pub fn signed_volume(&self) -> Real {
        (0..self.faces.len())
            .map(|i| {
                let [a, b, c] = self.triangle(i);
                a.coords.dot(&b.coords.cross(&c.coords)) / 6.0
            })
            .sum()
    }

    /// The mesh with every vertex mapped by `f`.
    pub fn map_vertices(&self, f: impl Fn(&Point) -> Point) -> TriMesh {
        TriMesh { vertices: self.vertices.iter().map(f).collect(), faces: self.faces.clone() }
    }
}

/// Axis-aligned bounding box of a non-empty point set.
pub(crate) fn bounding_box(points: &[Point]) -> (Point, Point) {
    let mut lo = Point3::new(Real::INFINITY, Real::INFINITY, Real::INFINITY);
    let mut hi = Point3::new(Real::NEG_INFINITY, Real::NEG_INFINITY, Real::NEG_INFINITY);
    for p in points {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    (lo, hi)
}

/// Welds points on a grid of cell `tolerance`, checking neighbouring cells so that two points
/// closer than `tolerance` always merge. Returns the welded points and the old → new map.
fn weld_points(points: &[Point], tolerance: Real) -> (Vec<Point>, Vec<u32>) {
    use std::collections::HashMap;
    let tol = tolerance.max(Real::MIN_POSITIVE);
    let key = |p: &Point| [(p.x / tol).floor() as i64, (p.y / tol).floor() as i64, (p.z / tol).floor() as i64];
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut out: Vec<Point> = Vec::new();
    let mut remap = Vec::with_capacity(points.len());
    for p in points {
        let k = key(p);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    // Saturating: a coordinate far beyond the tolerance's grid saturates its key.
                    if let Some(ids) = grid.get(&[k[0].saturating_add(dx), k[1].saturating_add(dy), k[2].saturating_add(dz)]) {
                        for &id in ids {
                            if (out[id as usize] - p).norm() <= tolerance {
                                found = Some(id);
                                break 'search;
                            }
                        }
                    }
                }
            }
        }
        let id = found.unwrap_or_else(|| {
            let id = out.len() as u32;
            out.push(*p);
            grid.entry(k).or_default().push(id);
            id
        });
        remap.push(id);
    }
    (out, remap)
}
