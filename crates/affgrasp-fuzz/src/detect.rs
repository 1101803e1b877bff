//! Arbitrary point clouds through VOXELIZE → sliding windows → the AFF-CNN → per-point scores
//! (Algorithm 1, lines 1–10), with a small random AFF-CNN: the windows' geometry and the voting
//! are the shipped code; the network's size does not change them, and a small one keeps each run
//! fast.

use affgrasp_cnn::{Architecture, CnnModel, ConvSpec, HeadSpec, NetworkKind, NetworkWeights, PoolRounding, PoolSpec};
use affgrasp_core::Task;
use affgrasp_detect::affordance_scores;
use affgrasp_geometry::{Point, PointCloud};
use affgrasp_voxel::{voxelize, GRID};
use std::sync::OnceLock;

/// Bytes per point: three little-endian f32 (metres).
const POINT_BYTES: usize = 12;

fn model() -> &'static CnnModel {
    static MODEL: OnceLock<CnnModel> = OnceLock::new();
    MODEL.get_or_init(|| {
        let arch = Architecture {
            kind: NetworkKind::AffCnn,
            grid_size: GRID,
            conv1: ConvSpec { channels: 1, kernel: 1, padding: 0 },
            pool1: PoolSpec { kernel: 5, stride: 5 },
            conv2: ConvSpec { channels: 1, kernel: 1, padding: 0 },
            pool2: PoolSpec { kernel: 5, stride: 5 },
            pool_rounding: PoolRounding::Floor,
            heads: vec![HeadSpec { name: "affordance".into(), hidden: 4, labels: Task::ALL.iter().map(|t| t.name().into()).collect() }],
        };
        let weights = NetworkWeights::random(&arch, 7).expect("a valid architecture");
        CnnModel::new(arch, weights).expect("random weights fit their architecture")
    })
}

pub(crate) fn detect(data: &[u8]) {
    let points: Vec<Point> = data
        .chunks_exact(POINT_BYTES)
        .map(|c| {
            let f = |i: usize| f64::from(f32::from_le_bytes([c[i], c[i + 1], c[i + 2], c[i + 3]]));
            Point::new(f(0), f(4), f(8))
        })
        .collect();
    let Ok(cloud) = PointCloud::new(points) else { return };
    let Ok(voxels) = voxelize(&cloud) else { return };
    assert!(voxels.grid.occupied_count() > 0, "a voxelized cloud occupies a voxel");
    let scores = affordance_scores(model(), &voxels.grid).expect("the model is an AFF-CNN with finite weights");
    for (p, s) in cloud.points().iter().zip(scores.point_scores(&voxels.transform, cloud.points())) {
        let total: f32 = s.iter().sum();
        assert!(s.iter().all(|v| (0.0..=1.0).contains(v)) && total <= 1.0 + 1e-4, "scores of {p:?} are shares: {s:?}");
    }
}
