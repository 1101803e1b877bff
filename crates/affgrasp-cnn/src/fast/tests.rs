//! Property tests: the fast path against the naive [`crate::reference`] layers.

use super::kernels::Kernel;
use super::{Engine, Workspace};
use crate::{reference, Architecture, ConvSpec, HeadSpec, NetworkKind, NetworkWeights, PoolRounding, PoolSpec};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn small_architecture() -> impl Strategy<Value = Architecture> {
    // Channel counts include the multiples of 8 and 16 that take the SIMD paths (conv1 rows in
    // registers; conv2 blocks of 64 channels).
    let conv = |channels: BoxedStrategy<usize>| {
        (channels, 1usize..=4, 0usize..=3).prop_map(|(channels, kernel, padding)| ConvSpec { channels, kernel, padding })
    };
    let conv1_channels = prop_oneof![1usize..=5, Just(8), Just(16), Just(32)].boxed();
    let conv2_channels = prop_oneof![1usize..=19, Just(24), Just(64), Just(72)].boxed();
    let pool = (1usize..=3, 1usize..=3).prop_map(|(kernel, stride)| PoolSpec { kernel, stride });
    (
        3usize..=11,
        conv(conv1_channels),
        pool.clone(),
        conv(conv2_channels),
        pool,
        prop::bool::ANY,
        prop::collection::vec((1usize..=5, 1usize..=4), 1..=2),
    )
        .prop_map(|(grid_size, conv1, pool1, conv2, pool2, ceil, heads)| Architecture {
            kind: if heads.len() == 1 { NetworkKind::AffCnn } else { NetworkKind::CoCnn },
            grid_size,
            conv1,
            pool1,
            conv2,
            pool2,
            pool_rounding: if ceil { PoolRounding::Ceil } else { PoolRounding::Floor },
            heads: heads
                .into_iter()
                .enumerate()
                .map(|(i, (hidden, labels))| HeadSpec {
                    name: format!("head{i}"),
                    hidden,
                    labels: (0..labels).map(|l| l.to_string()).collect(),
                })
                .collect(),
        })
        .prop_filter("layers must not vanish", |a| a.dims().is_ok())
}

fn random_grid(side: usize, density: f64, seed: u64) -> Vec<u8> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..side.pow(3)).map(|_| u8::from(rng.random_bool(density))).collect()
}

/// The fast path's trunk features (ReLU + pool2 output) for one grid.
fn fast_features(engine: &Engine, grid: &[u8]) -> Vec<f32> {
    let mut ws = Workspace::default();
    if engine.conv1.scan(grid, 0, &mut ws.cells).unwrap() {
        engine.conv1.deviations(engine.kernel, &mut ws.cells);
    }
    engine.conv2.output(engine.kernel, &ws.cells.coords, &ws.cells.deviation, &mut ws.pairs, &mut ws.conv2);
    engine.heads.pool(&ws.conv2, engine.conv2.needed, engine.conv2.stride, &mut ws.features);
    ws.features
}

fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn fast_features_and_probabilities_match_the_reference(
        arch in small_architecture(),
        density in 0.0f64..0.4,
        seed in any::<u64>(),
    ) {
        let weights = NetworkWeights::random(&arch, seed).unwrap();
        let grid = random_grid(arch.grid_size, density, seed ^ 0x5eed);
        let expected_features = reference::trunk_features(&arch, &weights, &grid);
        let expected = reference::forward(&arch, &weights, &grid).unwrap();
        for kernel in Kernel::available() {
            let engine = Engine::with_kernel(&arch, &weights, kernel).unwrap();
            let features = fast_features(&engine, &grid);
            let scale = expected_features.iter().fold(1.0f32, |m, v| m.max(v.abs()));
            prop_assert!(max_abs_diff(&features, &expected_features) <= 2e-6 * scale, "{kernel:?} features");
            let got = engine.forward(&grid, 0, &mut Workspace::default()).unwrap();
            for (g, e) in got.iter().zip(&expected) {
                prop_assert!(max_abs_diff(g, e) <= 1e-5, "{kernel:?}: {g:?} vs {e:?}");
            }
        }
    }
}

#[test]
fn the_empty_grid_output_is_the_reference_output_of_an_empty_grid() {
    for rounding in [PoolRounding::Floor, PoolRounding::Ceil] {
        let arch = Architecture::co_cnn(rounding);
        let weights = NetworkWeights::random(&arch, 11).unwrap();
        let engine = Engine::new(&arch, &weights).unwrap();
        let empty = vec![0u8; arch.grid_voxels()];
        let expected = reference::forward(&arch, &weights, &empty).unwrap();
        for (g, e) in engine.empty_output.iter().zip(&expected) {
            assert!(max_abs_diff(g, e) <= 1e-6, "{rounding:?}");
        }
    }
}

#[test]
fn kernels_agree_on_a_paper_size_block() {
    // c1 = 32, stride 64 (two 16-lane passes), full 6-row block and a 1-row remainder.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (c1, stride) = (32, 64);
    let deviation: Vec<f32> = (0..7 * c1).map(|_| rng.random_range(-1.0..1.0)).collect();
    let slab: Vec<f32> = (0..c1 * stride).map(|_| rng.random_range(-1.0..1.0)).collect();
    let block: Vec<(usize, usize)> = (0..7).map(|r| (r * c1, (6 - r) * stride)).collect();
    let mut results = Vec::new();
    for kernel in Kernel::available() {
        let mut out = vec![0.5f32; 7 * stride];
        kernel.accumulate_block(&deviation, c1, &block[..6], &slab, stride, &mut out);
        kernel.accumulate_block(&deviation, c1, &block[6..], &slab, stride, &mut out);
        results.push(out);
    }
    for (r, &(d, o)) in block.iter().enumerate() {
        for j in 0..stride {
            let exact: f64 = 0.5 + (0..c1).map(|c| f64::from(deviation[d + c]) * f64::from(slab[c * stride + j])).sum::<f64>();
            for out in &results {
                assert!((f64::from(out[o + j]) - exact).abs() < 1e-5, "row {r} lane {j}");
            }
        }
    }
}
