//! RRT-Connect (Kuffner & LaValle, ICRA 2000) in the arm's joint space: two trees, from the
//! start and from the goal, each new node joined to its parent by a checked edge; after every
//! extension of one tree the other greedily connects toward the new node. Seeded, so the same
//! seed gives the same path on any machine.

use crate::MotionError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A tree of configurations, each with the index of its parent (the root's is itself).
struct Tree {
    nodes: Vec<([f64; 6], usize)>,
}

impl Tree {
    fn new(root: [f64; 6]) -> Self {
        Tree { nodes: vec![(root, 0)] }
    }

    /// The node nearest `q` (Euclidean joint distance; ties: the earliest).
    fn nearest(&self, q: &[f64; 6]) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, (p, _)) in self.nodes.iter().enumerate() {
            let d = distance(p, q);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    /// The configurations from the root to node `i`.
    fn path_to(&self, mut i: usize) -> Vec<[f64; 6]> {
        let mut path = vec![self.nodes[i].0];
        while self.nodes[i].1 != i {
            i = self.nodes[i].1;
            path.push(self.nodes[i].0);
        }
        path.reverse();
        path
    }
}

pub(crate) fn distance(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>().sqrt()
}

enum Extend {
    Reached(usize),
    Advanced(usize),
    Trapped,
}

/// One extension of `tree` toward `target` by at most `step`.
fn extend(
    tree: &mut Tree,
    target: &[f64; 6],
    step: f64,
    edge_free: &mut impl FnMut(&[f64; 6], &[f64; 6]) -> Result<bool, MotionError>,
) -> Result<Extend, MotionError> {
    let near = tree.nearest(target);
    let from = tree.nodes[near].0;
    let d = distance(&from, target);
    let (to, reached) = if d <= step { (*target, true) } else { (crate::edge::lerp(&from, target, step / d), false) };
    if !edge_free(&from, &to)? {
        return Ok(Extend::Trapped);
    }
    tree.nodes.push((to, near));
    let i = tree.nodes.len() - 1;
    Ok(if reached { Extend::Reached(i) } else { Extend::Advanced(i) })
}

/// What [`rrt_connect`] returns: the path (start … goal) if found, and the samples drawn.
pub(crate) struct RrtResult {
    pub path: Option<Vec<[f64; 6]>>,
    pub samples: usize,
}

/// A path from `start` to `goal` through configurations within `limits` whose edges
/// `edge_free` accepts; tries the straight edge first.
pub(crate) fn rrt_connect(
    start: [f64; 6],
    goal: [f64; 6],
    limits: &[(f64, f64); 6],
    (step, max_samples, seed): (f64, usize, u64),
    mut edge_free: impl FnMut(&[f64; 6], &[f64; 6]) -> Result<bool, MotionError>,
) -> Result<RrtResult, MotionError> {
    if edge_free(&start, &goal)? {
        return Ok(RrtResult { path: Some(vec![start, goal]), samples: 0 });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut a, mut b) = (Tree::new(start), Tree::new(goal));
    // `a` is the tree extended next; `swapped` says whether it is the goal's.
    let mut swapped = false;
    for sample in 1..=max_samples {
        let q: [f64; 6] = std::array::from_fn(|i| rng.random_range(limits[i].0..=limits[i].1));
        let new = match extend(&mut a, &q, step, &mut edge_free)? {
            Extend::Trapped => None,
            Extend::Reached(i) | Extend::Advanced(i) => Some(i),
        };
        if let Some(new) = new {
            let target = a.nodes[new].0;
            loop {
                match extend(&mut b, &target, step, &mut edge_free)? {
                    Extend::Advanced(_) => continue,
                    Extend::Trapped => break,
                    Extend::Reached(j) => {
                        let (mut from_a, mut from_b) = (a.path_to(new), b.path_to(j));
                        from_b.reverse();
                        from_a.extend(from_b.into_iter().skip(1));
                        if swapped {
                            from_a.reverse();
                        }
                        return Ok(RrtResult { path: Some(from_a), samples: sample });
                    }
                }
            }
        }
        std::mem::swap(&mut a, &mut b);
        swapped = !swapped;
    }
    Ok(RrtResult { path: None, samples: max_samples })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A wall at q0 ∈ [-0.2, 0.2] with a gap at q1 > 0.5, checked at 0.01 steps.
    fn wall_free(a: &[f64; 6], b: &[f64; 6]) -> Result<bool, MotionError> {
        let n = (distance(a, b) / 0.01).ceil().max(1.0) as usize;
        Ok((0..=n).all(|k| {
            let q = crate::edge::lerp(a, b, k as f64 / n as f64);
            !(q[0].abs() < 0.2 && q[1] < 0.5)
        }))
    }

    #[test]
    fn finds_a_way_through_the_gap_and_repeats_it_for_the_same_seed() {
        let limits = [(-1.0, 1.0); 6];
        let (start, goal) = ([-0.8, 0.0, 0.0, 0.0, 0.0, 0.0], [0.8, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let run = || rrt_connect(start, goal, &limits, (0.2, 5000, 7), wall_free).unwrap();
        let first = run();
        let path = first.path.clone().expect("a path exists");
        assert_eq!(path[0], start);
        assert_eq!(*path.last().unwrap(), goal);
        for w in path.windows(2) {
            assert!(wall_free(&w[0], &w[1]).unwrap(), "every edge is free");
        }
        assert_eq!(run().path, first.path);
    }

    #[test]
    fn a_sealed_wall_exhausts_the_budget() {
        let limits = [(-1.0, 1.0); 6];
        let sealed = |a: &[f64; 6], b: &[f64; 6]| Ok(a[0].signum() == b[0].signum() && a[0].abs() > 0.2 && b[0].abs() > 0.2);
        let r = rrt_connect([-0.8, 0.0, 0.0, 0.0, 0.0, 0.0], [0.8, 0.0, 0.0, 0.0, 0.0, 0.0], &limits, (0.2, 300, 1), sealed).unwrap();
        assert!(r.path.is_none());
        assert_eq!(r.samples, 300);
    }
}
