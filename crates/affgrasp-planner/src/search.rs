//! One restart of the multilevel stochastic search: hill climbing over ordered node triples of
//! the contact hierarchy, from a coarse level down to single points.

use crate::hierarchy::ContactHierarchy;
use crate::objective::{Objective, SearchStats, Verdict};
use crate::PlannerError;
use affgrasp_robot::HandFit;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::HashMap;

/// Probability that a proposal permutes two slots (trying another finger assignment) instead of
/// moving one contact.
const SWAP_PROBABILITY: f64 = 0.15;

/// A feasible force-closure triple found by the search (residual and approach cone within
/// limits), handed to validation.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Candidate {
    /// Cloud indices in finger order (finger 1, finger 2, thumb).
    pub triple: [usize; 3],
    pub epsilon: f64,
    pub fit: HandFit,
    pub objective: f64,
    /// The fraction of the drives' limits holding the load takes, as the search found it
    /// (`None`: no load given).
    pub drive_load: Option<f64>,
}

/// Orders candidates best first; equal objectives by triple, so the order never depends on
/// which thread found what.
pub(crate) fn sort_candidates(candidates: &mut Vec<Candidate>) {
    candidates.sort_by(|a, b| b.objective.total_cmp(&a.objective).then(a.triple.cmp(&b.triple)));
    candidates.dedup_by(|a, b| a.triple == b.triple);
}

/// A triple the arm turned down: how far short it fell (metres), the triple, the hand fit.
pub(crate) type ArmNearMiss = (f64, [usize; 3], HandFit);

/// The nearer of two misses, the smaller triple on a tie (so the result never depends on which
/// thread found what).
pub(crate) fn nearer(a: Option<ArmNearMiss>, b: Option<ArmNearMiss>) -> Option<ArmNearMiss> {
    match (a, b) {
        (Some(a), Some(b)) => Some(if b.0.total_cmp(&a.0).then(b.1.cmp(&a.1)).is_lt() { b } else { a }),
        (a, b) => a.or(b),
    }
}

pub(crate) struct RestartResult {
    pub candidates: Vec<Candidate>,
    pub stats: SearchStats,
    /// Of the triples the arm turned down, the one it fell least short of (shortfall, triple,
    /// fit; the smaller triple on a tie), for saying why when it turned down all of them.
    pub nearest_miss: Option<ArmNearMiss>,
    /// After each evaluated triple (the first: the start triple; a proposal that repeats a
    /// contact is skipped unevaluated): the best feasible
    /// candidate's (objective, ε) so far, (0, 0) before the first, and the evaluations so far.
    pub trace: Vec<(f64, f64, usize)>,
}

/// Runs restart number `restart` (its own ChaCha8 stream of `seed`) from hierarchy level
/// `start_depth` to the deepest level, keeping the best `keep` distinct force-closure triples.
pub(crate) fn run_restart(
    objective: &Objective<'_>,
    hierarchy: &ContactHierarchy,
    start_depth: usize,
    restart: u64,
    keep: usize,
) -> Result<RestartResult, PlannerError> {
    let params = objective.params;
    let mut rng = ChaCha8Rng::seed_from_u64(params.seed);
    rng.set_stream(restart + 1);
    let mut stats = SearchStats::default();
    let mut cache: HashMap<[usize; 3], Verdict> = HashMap::new();
    let mut candidates: Vec<Candidate> = Vec::new();
    let mut trace: Vec<(f64, f64, usize)> = Vec::new();
    let mut best = (0.0, 0.0);
    let mut nearest_miss: Option<ArmNearMiss> = None;
    let mut evaluate = |nodes: [usize; 3], stats: &mut SearchStats| -> Result<f64, PlannerError> {
        let triple = nodes.map(|n| hierarchy.nodes[n].representative);
        let verdict = match cache.get(&triple) {
            Some(v) => {
                stats.cache_hits += 1;
                *v
            }
            None => {
                let v = objective.evaluate(triple, stats)?;
                cache.insert(triple, v);
                match v {
                    Verdict::Scored { epsilon, fit, objective, feasible: true, drive_load, .. } => {
                        candidates.push(Candidate { triple, epsilon, fit, objective, drive_load });
                        if objective > best.0 {
                            best = (objective, epsilon);
                        }
                    }
                    Verdict::Scored { fit, arm_shortfall: Some(shortfall), .. } => {
                        nearest_miss = nearer(nearest_miss, Some((shortfall, triple, fit)));
                    }
                    _ => {}
                }
                v
            }
        };
        trace.push((best.0, best.1, stats.evaluations));
        Ok(verdict.score())
    };

    let start = &hierarchy.frontiers[start_depth];
    let mut nodes = [0usize; 3];
    for slot in 0..3 {
        loop {
            let n = start[rng.random_range(0..start.len())];
            if !nodes[..slot].contains(&n) {
                nodes[slot] = n;
                break;
            }
        }
    }
    let mut current = evaluate(nodes, &mut stats)?;
    for depth in start_depth..hierarchy.frontiers.len() {
        if depth > start_depth {
            nodes = nodes.map(|n| hierarchy.child_holding_representative(n));
            current = evaluate(nodes, &mut stats)?;
        }
        for _ in 0..params.iterations_per_level {
            let mut proposal = nodes;
            if rng.random::<f64>() < SWAP_PROBABILITY {
                let a = rng.random_range(0..3);
                let b = (a + 1 + rng.random_range(0..2)) % 3;
                proposal.swap(a, b);
            } else {
                let slot = rng.random_range(0..3);
                let global = depth == start_depth && rng.random::<f64>() < params.global_jump_probability;
                let pool = if global { &hierarchy.frontiers[depth][..] } else { hierarchy.siblings(nodes[slot]) };
                let n = pool[rng.random_range(0..pool.len())];
                if nodes.contains(&n) {
                    continue;
                }
                proposal[slot] = n;
            }
            let score = evaluate(proposal, &mut stats)?;
            if score >= current {
                nodes = proposal;
                current = score;
            }
        }
    }
    sort_candidates(&mut candidates);
    candidates.truncate(keep);
    Ok(RestartResult { candidates, stats, nearest_miss, trace })
}
