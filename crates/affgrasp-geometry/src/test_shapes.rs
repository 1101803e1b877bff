//! Meshes the unit tests of this crate share.

use crate::{Point, TriMesh};

/// A closed box, `size` metres a side, centred at the origin.
pub(crate) fn cube(size: f64) -> TriMesh {
    let h = size / 2.0;
    let v = (0..8)
        .map(|k| Point::new(if k & 1 == 0 { -h } else { h }, if k & 2 == 0 { -h } else { h }, if k & 4 == 0 { -h } else { h }))
        .collect();
    let f = vec![
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    TriMesh::new(v, f).unwrap()
}
