//! Affordance scores (Eq. 3 and 4, with and without the "none" output), classification over
//! four quarter turns, and clear errors for the wrong network.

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
    let [a, b, c, d, e] = probabilities;
    WindowVote { window: Window { size, start }, probabilities: [a, b, c, d, e, 0.0] }
}

/// An AFF-CNN with the sixth output "none" (what `python/train` trains).
fn aff_with_none(seed: u64) -> CnnModel {
    let mut arch = Architecture::aff_cnn(PoolRounding::Ceil);
    arch.heads[0].labels.push(NONE_LABEL.to_string());
    model(arch, seed)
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
fn none_votes_take_their_share_of_a_voxel() {
    let votes = [
        vote(15, [0, 0, 0], [0.1, 0.1, 0.1, 0.6, 0.1]),
        WindowVote { window: Window { size: 15, start: [10, 0, 0] }, probabilities: [0.0, 0.1, 0.1, 0.1, 0.0, 0.7] },
    ];
    assert_eq!(votes[1].winner(), (None, 0.7));
    let s = accumulate_scores(&votes);
    let shared = s.voxel([12, 3, 3]);
    assert!((shared[Task::Pour.index()] - 0.6 / 1.3).abs() < 1e-6, "{shared:?}");
    assert!((shared.iter().sum::<f32>() - 0.6 / 1.3).abs() < 1e-6, "the rest of the evidence says none");
    assert_eq!(s.voxel([20, 3, 3]), [0.0; 5], "voted only none: no task");
}

#[test]
fn a_six_output_aff_cnn_is_accepted_and_its_none_share_is_used() {
    let aff = aff_with_none(4);
    let mut grid = VoxelGrid::empty();
    for i in 5..45 {
        grid.set([i, 25, 25]);
    }
    let votes = window_probabilities(&aff, &grid).unwrap();
    assert!(!votes.is_empty());
    for v in &votes {
        assert!((v.probabilities.iter().sum::<f32>() - 1.0).abs() < 1e-5, "six softmax outputs");
    }
    let scores = accumulate_scores(&votes);
    let none_won = votes.iter().any(|v| v.winner().0.is_none());
    let all_voxels_sum_to_one = grid.occupied().all(|v| (scores.voxel(v).iter().sum::<f32>() - 1.0).abs() < 1e-5);
    assert_eq!(all_voxels_sum_to_one, !none_won, "task shares fall short of 1 exactly where none won somewhere");
}

#[test]
fn an_aff_cnn_with_unknown_extra_labels_is_refused() {
    let mut arch = Architecture::aff_cnn(PoolRounding::Ceil);
    arch.heads[0].labels.push("grasp".to_string());
    let e = affordance_scores(&model(arch, 2), &VoxelGrid::empty()).unwrap_err();
    assert!(e.to_string().contains("grasp"), "{e}");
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
fn classify_averages_four_quarter_turns_and_turns_orientation_back() {
    let co = model(Architecture::co_cnn(PoolRounding::Ceil), 9);
    let mut grid = VoxelGrid::empty();
    for i in 0..GRID {
        grid.set([i, GRID / 3, i / 2]);
        grid.set([GRID / 4, i, 3]);
    }
    let r = classify_readings(&co, &grid).unwrap();
    let out: Vec<Vec<Vec<f32>>> = (0..4).map(|k| co.forward(grid.quarter_turns(k).cells()).unwrap()).collect();
    assert_eq!(r.single_pass.class_probabilities, out[0][0]);
    assert_eq!(r.single_pass.orientation_probabilities, out[0][1]);
    for c in 0..10 {
        let mean = out.iter().map(|o| o[0][c]).sum::<f32>() / 4.0;
        assert!((r.quarter_turns.class_probabilities[c] - mean).abs() < 1e-6);
    }
    for b in 0..36 {
        // Turned k quarter turns, the object's bin b reads as bin b + 9k.
        let mean = (0..4).map(|k| out[k][1][(b + 9 * k) % 36]).sum::<f32>() / 4.0;
        assert!((r.quarter_turns.orientation_probabilities[b] - mean).abs() < 1e-6);
    }
    assert_eq!(classify(&co, &grid).unwrap(), r.quarter_turns);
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
