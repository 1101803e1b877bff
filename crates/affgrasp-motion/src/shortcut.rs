//! Shortcutting: replace a stretch of the path by a straight edge wherever that edge is free.

use crate::MotionError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Tries `attempts` random shortcuts (seeded) between two non-neighbouring waypoints, then one
/// greedy pass from the start (each waypoint joined to the furthest one it sees).
pub(crate) fn shortcut(
    mut path: Vec<[f64; 6]>,
    attempts: usize,
    seed: u64,
    mut edge_free: impl FnMut(&[f64; 6], &[f64; 6]) -> Result<bool, MotionError>,
) -> Result<Vec<[f64; 6]>, MotionError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for _ in 0..attempts {
        if path.len() < 3 {
            break;
        }
        let i = rng.random_range(0..path.len() - 2);
        let j = rng.random_range(i + 2..path.len());
        if edge_free(&path[i], &path[j])? {
            path.drain(i + 1..j);
        }
    }
    let mut greedy = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut next = i + 1;
        for j in (i + 2..path.len()).rev() {
            if edge_free(&path[i], &path[j])? {
                next = j;
                break;
            }
        }
        greedy.push(path[next]);
        i = next;
    }
    Ok(greedy)
}
