use affgrasp_cnn::{Architecture, CnnModel, NetworkWeights, PoolRounding};
use affgrasp_core::Task;
use affgrasp_detect::*;
use affgrasp_geometry::{Point, PointCloud};
use affgrasp_voxel::{voxelize, VoxelGrid, Window, GRID};

fn model(arch: Architecture, seed: u64) -> CnnModel {
    let weights = NetworkWeights::random(&arch, seed).unwrap();
    CnnModel::new(arch, weights).unwrap()
}

fn vote(size: usize, start: [usize; 3], probabilities: [f32; 5]) -> WindowVote {
    WindowVote { window: Window { size, start }, probabilities }
}

#[test]
fn scores_follow_eq_3_and_4_and_are_shares_per_voxel() {
    let votes = [
        vote(15, [0, 0, 0], [0.1, 0.1, 0.1, 0.6, 0.1]),  // pour wins with 0.6
        vote(15, [10, 0, 0], [0.2, 0.5, 0.1, 0.1, 0.1]), // poke wins with 0.5
    ];
    let s = accumulate_scores(&votes);
    assert_eq!(s.voxel([0, 0, 0]), [0.0, 0.0, 0.0, 1.0, 0.0], "only the winner counts (δ of Eq. 4)");
    let shared = s.voxel([12, 3, 3]);
    assert!((shared[Task::Pour.index()] - 0.6 / 1.1).abs() < 1e-6);
    assert!((shared[Task::Poke.index()] - 0.5 / 1.1).abs() < 1e-6);
    assert_eq!(s.voxel([40, 40, 40]), [0.0; 5], "no window voted here");
}

#[test]
fn real_network_scores_cover_every_occupied_voxel() {
    let aff = model(Architecture::aff_cnn(PoolRounding::Ceil), 3);
    let pts: Vec<Point> = (0..4000)
        .map(|i| {
            let t = i as f64 * 0.01;
            Point::new(t.cos() * 0.05, t.sin() * 0.05, (i as f64 / 4000.0) * 0.12)
        })
        .collect();
    let v = voxelize(&PointCloud::new(pts.clone()).unwrap()).unwrap();
    let scores = affordance_scores(&aff, &v.grid).unwrap();
    for voxel in v.grid.occupied() {
        let total: f32 = scores.voxel(voxel).iter().sum();
        assert!((total - 1.0).abs() < 1e-5, "occupied voxel {voxel:?} lies in a non-empty window");
    }
    let afforded = scores.afforded(&v.transform, &pts, Task::Pour, 0.5);
    assert_eq!(afforded.len(), pts.len());
    let again = affordance_scores(&aff, &v.grid).unwrap();
    assert_eq!(scores, again, "deterministic");
}

#[test]
fn classify_reads_both_towers() {
    let co = model(Architecture::co_cnn(PoolRounding::Ceil), 5);
    let mut grid = VoxelGrid::empty();
    for i in 0..GRID {
        grid.set([i, i, GRID / 2]);
    }
    let c = classify(&co, &grid).unwrap();
    assert_eq!(c.class_probabilities.len(), 10);
    assert_eq!(c.orientation_probabilities.len(), 36);
    assert!((c.class_probabilities.iter().sum::<f32>() - 1.0).abs() < 1e-5);
    let best = c.class_probabilities.iter().cloned().fold(0.0, f32::max);
    assert_eq!(c.class_probabilities[c.class.index()], best);
}

#[test]
fn the_wrong_network_is_a_clear_error() {
    let co = model(Architecture::co_cnn(PoolRounding::Floor), 1);
    let aff = model(Architecture::aff_cnn(PoolRounding::Floor), 1);
    let grid = VoxelGrid::empty();
    let e = affordance_scores(&co, &grid).unwrap_err();
    assert!(e.to_string().contains("AFF-CNN") && e.to_string().contains("affordance"), "{e}");
    let e = classify(&aff, &grid).unwrap_err();
    assert!(e.to_string().contains("CO-CNN"), "{e}");
}
