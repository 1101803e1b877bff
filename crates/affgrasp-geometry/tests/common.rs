//! Small shared fixtures for the geometry tests.
// Each test file uses only some of these fixtures.
#![allow(dead_code)]

use affgrasp_geometry::{Point, TriMesh};

/// A closed axis-aligned box centred at the origin, outward-facing triangles.
pub fn cube(half: [f64; 3]) -> TriMesh {
    let [a, b, c] = half;
    let v: Vec<Point> = (0..8)
        .map(|i| Point::new(if i & 1 == 0 { -a } else { a }, if i & 2 == 0 { -b } else { b }, if i & 4 == 0 { -c } else { c }))
        .collect();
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
    TriMesh::new(v, faces).unwrap()
}

#[path = "../../../tests/support/shared_meshes.rs"]
mod shared;
// Like the fixtures above, only the test files that read the real meshes use it.
#[allow(unused_imports)]
pub use shared::shared_meshes;
