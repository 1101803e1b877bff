//! Cleaning a bare noisy cloud before detection (`Observation::of_cloud`: outliers, the noise
//! estimate, two smoothing passes and the normals, all neighbour queries), on 30 000 points of a
//! generated knife and mug with σ = 2 mm of Gaussian noise.
//!
//! `cargo bench -p affgrasp-pipeline --bench cloud_cleaning`

use affgrasp_core::ObjectClass;
use affgrasp_geometry::{sample_surface, PointCloud, Vector};
use affgrasp_pipeline::{Observation, PipelineConfig};
use criterion::{criterion_main, Criterion};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use std::hint::black_box;

/// 30 000 surface points of `class` instance 3 with σ = 2 mm on every coordinate, no normals.
fn noisy_cloud(class: ObjectClass) -> PointCloud {
    let mesh = affgrasp_synth::generate(class, 3).expect("generated").mesh;
    let samples = sample_surface(&mesh, 30_000, 1).expect("sampled");
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let noise = Normal::new(0.0, 0.002).expect("finite σ");
    let points = samples.cloud.points().iter().map(|p| p + Vector::from_fn(|_, _| noise.sample(&mut rng))).collect();
    PointCloud::new(points).expect("finite points")
}

fn cloud_cleaning(c: &mut Criterion) {
    let shell_voxel = PipelineConfig::default().shell_voxel;
    let mut group = c.benchmark_group("of_cloud");
    group.sample_size(10);
    for class in [ObjectClass::Knife, ObjectClass::Mug] {
        let cloud = noisy_cloud(class);
        group.bench_function(class.to_string(), |b| {
            b.iter(|| black_box(Observation::of_cloud(black_box(cloud.clone()), shell_voxel).expect("a valid cloud")))
        });
    }
    group.finish();
}

// `criterion_group!` defines an undocumented `pub fn`; in a private module it is no public item.
mod group {
    criterion::criterion_group!(benches, super::cloud_cleaning);
}
criterion_main!(group::benches);
