//! `Window::majority_label`, the AFF-CNN's window target.

use affgrasp_voxel::{VoxelError, VoxelGrid, Window, GRID};

fn labelled(voxels: &[([usize; 3], u8)]) -> (VoxelGrid, Vec<u8>) {
    let mut grid = VoxelGrid::empty();
    let mut labels = vec![0u8; GRID * GRID * GRID];
    for &(v, id) in voxels {
        grid.set(v);
        labels[VoxelGrid::index(v)] = id;
    }
    (grid, labels)
}

#[test]
fn majority_label_counts_only_occupied_voxels_inside_the_window() {
    // Inside: three voxels of id 4, two of id 0; outside: many of id 1; unoccupied voxels
    // labelled 2 inside must not count either.
    let mut voxels = vec![([1, 1, 1], 4), ([2, 1, 1], 4), ([3, 1, 1], 4), ([1, 2, 1], 0), ([1, 3, 1], 0)];
    voxels.extend((20..30).map(|x| ([x, 20, 20], 1)));
    let (grid, mut labels) = labelled(&voxels);
    labels[VoxelGrid::index([5, 5, 5])] = 2;
    let w = Window { size: 15, start: [0, 0, 0] };
    assert_eq!(w.majority_label(&grid, &labels).unwrap(), Some(4));
}

#[test]
fn majority_label_ties_go_to_the_smaller_id() {
    let (grid, labels) = labelled(&[([1, 1, 1], 5), ([2, 2, 2], 3)]);
    assert_eq!(Window { size: 15, start: [0, 0, 0] }.majority_label(&grid, &labels).unwrap(), Some(3));
    let (grid, labels) = labelled(&[([1, 1, 1], 0), ([2, 2, 2], 3)]);
    assert_eq!(Window { size: 15, start: [0, 0, 0] }.majority_label(&grid, &labels).unwrap(), Some(0));
}

#[test]
fn majority_label_of_an_empty_window_is_none() {
    let (grid, labels) = labelled(&[([40, 40, 40], 1)]);
    assert_eq!(Window { size: 15, start: [0, 0, 0] }.majority_label(&grid, &labels).unwrap(), None);
}

#[test]
fn majority_label_rejects_labels_of_the_wrong_length() {
    let (grid, _) = labelled(&[([1, 1, 1], 1)]);
    let err = Window { size: 15, start: [0, 0, 0] }.majority_label(&grid, &[1, 2, 3]).unwrap_err();
    assert!(matches!(err, VoxelError::Length { got: 3, .. }), "{err}");
}
