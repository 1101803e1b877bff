//! A batch gives bitwise the same results on 1, 2 and 4 threads, and the same as one grid at a time.

mod support;

use affgrasp_cnn::CnnModel;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use support::fixture;

#[test]
fn batch_results_are_bitwise_equal_at_any_thread_count() {
    let model = CnnModel::load(fixture("reduced_co_ceil.json")).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let n3 = model.architecture().grid_voxels();
    let grids: Vec<Vec<u8>> = (0..12)
        .map(|i| {
            let density = [0.0, 0.01, 0.05, 0.2][i % 4];
            (0..n3).map(|_| u8::from(rng.random_bool(density))).collect()
        })
        .collect();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| model.forward_batch(&grids).unwrap())
    };
    let one = run(1);
    for threads in [2, 4] {
        let other = run(threads);
        for (a, b) in one.heads.iter().zip(&other.heads) {
            let bits = |h: &affgrasp_cnn::HeadOutput| h.probabilities.iter().map(|p| p.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(a), bits(b), "{} threads, head {}", threads, a.name);
        }
    }
    for (i, grid) in grids.iter().enumerate() {
        let single = model.forward(grid).unwrap();
        for (h, head) in one.heads.iter().enumerate() {
            assert_eq!(head.row(i), single[h].as_slice(), "grid {i}");
        }
    }
}
