//! Small shared fixtures for the geometry tests.
// Each test file uses only some of these fixtures.
#![allow(dead_code)]

use affgrasp_geometry::TriMesh;

/// A closed axis-aligned box centred at the origin, outward-facing triangles.
pub fn cube(half: [f64; 3]) -> TriMesh {
    TriMesh::cuboid(half).unwrap()
}

#[path = "../../../tests/support/shared_meshes.rs"]
mod shared;
// Like the fixtures above, only the test files that read the real meshes use it.
#[allow(unused_imports)]
pub use shared::shared_meshes;
