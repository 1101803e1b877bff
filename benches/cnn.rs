//! Criterion benchmarks of the affgrasp-cnn engine on paper-size networks with random weights.
//!
//! `cargo bench -p affgrasp-cnn --bench cnn`
//!
//! Inputs are synthetic surface-like 50³ grids (a one-voxel sphere shell, ~4 % occupied, and the
//! same shell seen through a λ = 20 window rescaled to 50³, ~9 % occupied), so the numbers are
//! comparable with the sliding-window example and `python/bench/bench_cnn.py`.

use affgrasp_cnn::{Architecture, CnnModel, NetworkWeights, PoolRounding};
use criterion::{criterion_main, BenchmarkId, Criterion, Throughput};

const N: usize = 50;

/// A sphere shell of radius `radius` (voxels) centred at `centre`, sampled with `scale` voxels of
/// the object per grid voxel (scale < 1 zooms in like a sliding window rescaled to 50³).
fn shell(radius: f64, centre: [f64; 3], scale: f64) -> Vec<u8> {
    let mut grid = vec![0u8; N * N * N];
    for x in 0..N {
        for y in 0..N {
            for z in 0..N {
                let p = [x, y, z].map(|c| (c as f64 * scale).floor());
                let d = (0..3).map(|i| (p[i] - centre[i]).powi(2)).sum::<f64>().sqrt();
                grid[(x * N + y) * N + z] = u8::from((d - radius).abs() < 0.5);
            }
        }
    }
    grid
}

fn model(arch: Architecture) -> CnnModel {
    let weights = NetworkWeights::random(&arch, 1).expect("valid architecture");
    CnnModel::new(arch, weights).expect("random weights are valid")
}

fn bench(c: &mut Criterion) {
    let object = shell(22.0, [24.5; 3], 1.0);
    let window = shell(22.0, [24.5, 24.5, 4.0], 0.4);
    let empty = vec![0u8; N * N * N];
    let mut group = c.benchmark_group("cnn");
    group.sample_size(10);
    for rounding in [PoolRounding::Ceil, PoolRounding::Floor] {
        let aff = model(Architecture::aff_cnn(rounding));
        for (name, grid) in [("shell", &object), ("window", &window), ("empty", &empty)] {
            group.bench_with_input(BenchmarkId::new(format!("aff_{rounding:?}"), name), grid, |b, g| {
                b.iter(|| aff.forward(g).expect("valid grid"))
            });
        }
    }
    let co = model(Architecture::co_cnn(PoolRounding::Ceil));
    group.bench_with_input(BenchmarkId::new("co_Ceil", "shell"), &object, |b, g| b.iter(|| co.forward(g).expect("valid grid")));
    let aff = model(Architecture::aff_cnn(PoolRounding::Ceil));
    let batch: Vec<&[u8]> = (0..32).map(|i| if i % 2 == 0 { &object[..] } else { &window[..] }).collect();
    group.throughput(Throughput::Elements(batch.len() as u64));
    group.bench_function("aff_Ceil_batch32_all_threads", |b| b.iter(|| aff.forward_batch(&batch).expect("valid grids")));
    group.finish();
}

// `criterion_group!` defines an undocumented `pub fn`; in a private module it is no public item.
mod group {
    criterion::criterion_group!(benches, super::bench);
}
criterion_main!(group::benches);
