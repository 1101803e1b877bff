//! Times the AFF-CNN over a paper-style sliding-window pass on a synthetic object, so the engine's
//! speed can be measured without meshes or a voxeliser.
//!
//! The object is a one-voxel-thick surface (a sphere shell or a box surface) in a 50³ grid. The
//! windows are cubes of side λ ∈ {15, 20, 25, 30, 35, 40} placed with stride ⌊0.7 λ⌋ (≥ 30 %
//! overlap, paper Sec. V-B.3), each rescaled to 50³ by nearest-neighbour sampling.
//!
//! `cargo run --release -p affgrasp-cnn --example sliding_window_timing -- [sphere|box] [floor|ceil] [threads]`

use affgrasp_cnn::{Architecture, CnnModel, NetworkWeights, PoolRounding};
use std::time::Instant;

const N: usize = 50;

fn object(shape: &str) -> Vec<u8> {
    let mut grid = vec![0u8; N * N * N];
    for x in 0..N {
        for y in 0..N {
            for z in 0..N {
                let on_surface = match shape {
                    "sphere" => {
                        let d = [x, y, z].map(|c| c as f64 - 24.5);
                        let r = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                        (r - 22.0).abs() < 0.5
                    }
                    _ => {
                        let inside = [x, y, z].iter().all(|&c| (4..=45).contains(&c));
                        inside && [x, y, z].iter().any(|&c| c == 4 || c == 45)
                    }
                };
                grid[(x * N + y) * N + z] = u8::from(on_surface);
            }
        }
    }
    grid
}

fn windows(object: &[u8]) -> Vec<Vec<u8>> {
    let mut out = Vec::new();
    for side in [15usize, 20, 25, 30, 35, 40] {
        let step = side * 7 / 10;
        let starts: Vec<usize> = (0..=N - side).step_by(step).collect();
        for &x0 in &starts {
            for &y0 in &starts {
                for &z0 in &starts {
                    let mut w = vec![0u8; N * N * N];
                    for x in 0..N {
                        for y in 0..N {
                            for z in 0..N {
                                let [sx, sy, sz] = [x, y, z].map(|c| c * side / N);
                                w[(x * N + y) * N + z] = object[((x0 + sx) * N + y0 + sy) * N + z0 + sz];
                            }
                        }
                    }
                    out.push(w);
                }
            }
        }
    }
    out
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let shape = args.get(1).map_or("sphere", String::as_str);
    let rounding = if args.get(2).map(String::as_str) == Some("floor") { PoolRounding::Floor } else { PoolRounding::Ceil };
    let threads: usize = args.get(3).map_or(Ok(std::thread::available_parallelism()?.get()), |t| t.parse())?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;

    let arch = Architecture::aff_cnn(rounding);
    let model = CnnModel::new(arch.clone(), NetworkWeights::random(&arch, 1)?)?;
    let all = windows(&object(shape));
    let occupied: Vec<&Vec<u8>> = all.iter().filter(|w| w.iter().any(|&v| v != 0)).collect();
    let occupancy =
        occupied.iter().map(|w| w.iter().filter(|&&v| v != 0).count()).sum::<usize>() as f64 / (occupied.len() * N * N * N) as f64;

    pool.install(|| model.forward_batch(&all[..threads.min(all.len())]))?; // warm-up
    let mut best = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        pool.install(|| model.forward_batch(&all))?;
        best = best.min(start.elapsed().as_secs_f64());
    }
    println!(
        "{shape} {rounding:?} threads={threads}: {} windows ({} non-empty, mean occupancy {:.1} %), \
         {:.1} ms per object, {:.3} ms per window, {:.3} ms per non-empty window",
        all.len(),
        occupied.len(),
        100.0 * occupancy,
        best * 1e3,
        best * 1e3 / all.len() as f64,
        best * 1e3 / occupied.len() as f64,
    );
    Ok(())
}
