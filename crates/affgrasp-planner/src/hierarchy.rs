//! The hierarchical contact space: recursive k-means over the O_t points on position and normal
//! (the idea of Hang et al.'s hierarchical fingertip space). Every node's representative is one
//! of its member points — the member nearest its centroid — so every triple the search evaluates,
//! at any level, is a triple of real O_t points with their real normals.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Lloyd iterations per split.
const LLOYD_ITERATIONS: usize = 8;

/// One node: a cluster of contact candidates.
#[derive(Debug, Clone)]
pub(crate) struct Node {
    /// Index (into the cloud) of the representative point.
    pub representative: usize,
    pub parent: Option<usize>,
    pub children: Vec<usize>,
    /// Cloud indices of all points in the cluster.
    pub members: Vec<usize>,
}

/// The tree, nodes in breadth-first order; `frontiers[d]` lists the nodes a search at depth d
/// chooses from (the nodes at depth d and the leaves above it).
#[derive(Debug, Clone)]
pub(crate) struct ContactHierarchy {
    pub nodes: Vec<Node>,
    pub frontiers: Vec<Vec<usize>>,
}

impl ContactHierarchy {
    /// Builds the tree over `members` (cloud indices) with 6-D features
    /// `[p / size, normal_weight · n]`, splitting every node of more than one point into at most
    /// `branching` clusters. Deterministic in `seed`.
    pub fn build(features: &[[f64; 6]], members: &[usize], branching: usize, seed: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut nodes =
            vec![Node { representative: representative(features, members), parent: None, children: Vec::new(), members: members.to_vec() }];
        let mut pending: Vec<(usize, Vec<usize>)> = vec![(0, members.to_vec())];
        let mut depth_of = vec![0usize];
        let mut next = 0;
        while next < pending.len() {
            let (id, set) = std::mem::take(&mut pending[next]);
            next += 1;
            if set.len() <= 1 {
                continue;
            }
            let clusters =
                if set.len() <= branching { set.iter().map(|&i| vec![i]).collect() } else { kmeans(features, &set, branching, &mut rng) };
            if clusters.len() <= 1 {
                continue; // identical features: the node stays a leaf
            }
            for cluster in clusters {
                let child = nodes.len();
                nodes.push(Node {
                    representative: representative(features, &cluster),
                    parent: Some(id),
                    children: Vec::new(),
                    members: cluster.clone(),
                });
                depth_of.push(depth_of[id] + 1);
                nodes[id].children.push(child);
                pending.push((child, cluster));
            }
        }
        let max_depth = depth_of.iter().copied().max().unwrap_or(0);
        let frontiers = (0..=max_depth)
            .map(|d| (0..nodes.len()).filter(|&n| depth_of[n] == d || (depth_of[n] < d && nodes[n].children.is_empty())).collect())
            .collect();
        ContactHierarchy { nodes, frontiers }
    }

    /// The child of `node` whose cluster holds `node`'s representative (descending stays at
    /// the same place on the object); `node` itself for a leaf.
    pub fn child_holding_representative(&self, node: usize) -> usize {
        let rep = self.nodes[node].representative;
        self.nodes[node].children.iter().copied().find(|&c| self.nodes[c].members.contains(&rep)).unwrap_or(node)
    }

    /// The nodes sharing `node`'s parent (including `node`); the root alone for the root.
    pub fn siblings(&self, node: usize) -> &[usize] {
        match self.nodes[node].parent {
            Some(p) => &self.nodes[p].children,
            None => &self.frontiers[0],
        }
    }
}

fn distance_sq(a: &[f64; 6], b: &[f64; 6]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

fn centroid(features: &[[f64; 6]], set: &[usize]) -> [f64; 6] {
    let mut c = [0.0; 6];
    for &i in set {
        for (k, v) in features[i].iter().enumerate() {
            c[k] += v;
        }
    }
    c.map(|v| v / set.len() as f64)
}

/// The member nearest the centroid (lowest index on ties).
fn representative(features: &[[f64; 6]], set: &[usize]) -> usize {
    let c = centroid(features, set);
    let mut best = (f64::INFINITY, usize::MAX);
    for &i in set {
        let d = distance_sq(&features[i], &c);
        if d < best.0 || (d == best.0 && i < best.1) {
            best = (d, i);
        }
    }
    best.1
}

/// k-means++ seeding and Lloyd iterations; empty clusters are dropped.
fn kmeans(features: &[[f64; 6]], set: &[usize], k: usize, rng: &mut ChaCha8Rng) -> Vec<Vec<usize>> {
    let mut centres: Vec<[f64; 6]> = vec![features[set[rng.random_range(0..set.len())]]];
    let mut nearest: Vec<f64> = set.iter().map(|&i| distance_sq(&features[i], &centres[0])).collect();
    while centres.len() < k {
        let total: f64 = nearest.iter().sum();
        if total <= 0.0 {
            break;
        }
        let mut r = rng.random::<f64>() * total;
        let mut pick = set.len() - 1;
        for (j, d) in nearest.iter().enumerate() {
            if r < *d {
                pick = j;
                break;
            }
            r -= d;
        }
        let c = features[set[pick]];
        for (j, &i) in set.iter().enumerate() {
            nearest[j] = nearest[j].min(distance_sq(&features[i], &c));
        }
        centres.push(c);
    }
    let mut assignment = vec![0usize; set.len()];
    for _ in 0..LLOYD_ITERATIONS {
        for (j, &i) in set.iter().enumerate() {
            let mut best = (f64::INFINITY, 0);
            for (c, centre) in centres.iter().enumerate() {
                let d = distance_sq(&features[i], centre);
                if d < best.0 {
                    best = (d, c);
                }
            }
            assignment[j] = best.1;
        }
        for (c, centre) in centres.iter_mut().enumerate() {
            let cluster: Vec<usize> = set.iter().zip(&assignment).filter(|(_, &a)| a == c).map(|(&i, _)| i).collect();
            if !cluster.is_empty() {
                *centre = centroid(features, &cluster);
            }
        }
    }
    (0..centres.len())
        .map(|c| set.iter().zip(&assignment).filter(|(_, &a)| a == c).map(|(&i, _)| i).collect::<Vec<_>>())
        .filter(|cluster| !cluster.is_empty())
        .collect()
}
