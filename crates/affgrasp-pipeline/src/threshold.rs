//! ε for A_t when the fingers must avoid the affording part (ψ = −1).
//!
//! Each task's ε is chosen for detection quality over all voxels of generated training objects
//! (the task's largest F1).
//! On one object the same ε can mark too much or too little to plan with, while the ranking of
//! the scores is still right: a generated pan's handle scores lower for "support" than its body
//! even when both pass ε, and a scanned knife's blade scores higher for "cut" than its handle
//! even when neither reaches ε. For ψ = −1 pairs ε is therefore moved, in steps of 0.1, until
//! the part to avoid and the part to hold are both there (see
//! [`PipelineConfig::min_allowed_fraction`](crate::PipelineConfig::min_allowed_fraction) and
//! [`PipelineConfig::min_avoided_fraction`](crate::PipelineConfig::min_avoided_fraction)).
//!
//! **Even odds.** The move starts from ε or [`EVEN_ODDS`], whichever is lower. ε is chosen for
//! F1, which weighs a missed affording voxel and a false one alike; the constraint does not: a
//! finger on a blade breaks the task, a finger kept off some of the handle only narrows the
//! choice. A point whose score says it lies more likely on the part to avoid than off it is
//! avoided, whatever ε the detection chose.

/// Bounds of the search: ε never leaves `[LOWEST, HIGHEST]` (a point "affords" when its score is
/// above ε, so 0 would mark every point with any score at all).
const LOWEST: f32 = 0.1;
const HIGHEST: f32 = 0.95;

/// The score above which a point lies more likely on the part to avoid than off it (the scores
/// are probabilities: the class-corrected window votes, see `affgrasp_detect::ClassPrior`).
const EVEN_ODDS: f32 = 0.5;

/// The fractions of the planner's points that must stay on each side of ε.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AvoidFractions {
    /// Not affording: where the fingers may go.
    pub allowed: f64,
    /// Affording: the part whose absence means the detector missed it.
    pub avoided: f64,
}

/// ε for a ψ = −1 pair, from the task scores of the planner's points: raised while fewer than
/// `fractions.allowed` of them are left to hold (up to 0.95), otherwise lowered while fewer than
/// `fractions.avoided` afford the task (down to 0.1, and never so far that the hand would lose
/// what it needs to hold). Starts from the lower of `epsilon` and [`EVEN_ODDS`], and returns that
/// when both hold already.
pub(crate) fn avoid_threshold(scores: &[f32], epsilon: f32, fractions: AvoidFractions) -> f32 {
    let needed = |fraction: f64| (fraction * scores.len() as f64).ceil() as usize;
    let allowed_at = |eps: f32| scores.iter().filter(|&&s| s <= eps).count();
    let (need_allowed, need_avoided) = (needed(fractions.allowed), needed(fractions.avoided));
    let step = |eps: f32, by: f32| ((eps * 10.0).round() + by) / 10.0;

    let mut eps = epsilon.min(EVEN_ODDS);
    if allowed_at(eps) < need_allowed {
        while allowed_at(eps) < need_allowed && eps < HIGHEST {
            eps = step(eps, 1.0).min(HIGHEST);
        }
        return eps;
    }
    while scores.len() - allowed_at(eps) < need_avoided {
        let lower = step(eps, -1.0);
        if lower < LOWEST - 1e-6 || allowed_at(lower) < need_allowed {
            break;
        }
        eps = lower;
    }
    eps
}

#[cfg(test)]
mod tests {
    use super::*;

    const FRACTIONS: AvoidFractions = AvoidFractions { allowed: 0.1, avoided: 0.05 };

    /// `n` scores: `high` of them at `hi`, the rest at `lo`.
    fn scores(n: usize, high: usize, hi: f32, lo: f32) -> Vec<f32> {
        (0..n).map(|i| if i < high { hi } else { lo }).collect()
    }

    #[test]
    fn a_detection_with_both_parts_keeps_the_chosen_epsilon() {
        assert_eq!(avoid_threshold(&scores(100, 40, 0.9, 0.1), 0.4, FRACTIONS), 0.4);
    }

    /// The scanned knife of `../shared/meshes`: the AFF-CNN's cut score falls from the blade's
    /// tip (0.85) to where the blade meets the handle (0.5–0.7), below ε_cut = 0.7 chosen for
    /// F1 on generated objects. The blade's tip alone was enough avoided part, so ε stayed, and
    /// the hand held the blade at its base in 3 of 8 runs of `bench-grasp`.
    #[test]
    fn regression_a_blade_base_scoring_between_even_odds_and_epsilon_is_avoided() {
        // 30 tip points at 0.85, 30 base points at 0.6, 40 handle points at 0.1.
        let s: Vec<f32> = (0..100).map(|i| [0.85, 0.6, 0.1][(i >= 30) as usize + (i >= 60) as usize]).collect();
        let eps = avoid_threshold(&s, 0.7, FRACTIONS);
        assert_eq!(eps, EVEN_ODDS);
        assert_eq!(s.iter().filter(|&&x| x > eps).count(), 60, "the base is avoided with the tip");
    }

    #[test]
    fn an_avoided_part_covering_the_object_raises_epsilon_until_a_tenth_is_free() {
        // 95 points at 0.75, 5 at 0.2: at 0.6 only 5 % are free; at 0.8 all are.
        let s: Vec<f32> = (0..100).map(|i| if i < 95 { 0.75 } else { 0.2 }).collect();
        assert!((avoid_threshold(&s, 0.6, FRACTIONS) - 0.8).abs() < 1e-6);
    }

    #[test]
    fn raising_stops_at_the_highest_threshold() {
        assert_eq!(avoid_threshold(&scores(100, 100, 0.99, 0.0), 0.6, FRACTIONS), HIGHEST);
    }

    /// The scanned knife of `../shared/meshes`: its blade scored below the ε chosen on
    /// generated objects, so nothing was avoided and the hand held the blade.
    #[test]
    fn regression_a_blade_scoring_below_epsilon_is_still_avoided() {
        // 30 blade points at 0.45, the handle at 0.05.
        let s = scores(100, 30, 0.45, 0.05);
        let eps = avoid_threshold(&s, 0.6, FRACTIONS);
        assert!((eps - 0.4).abs() < 1e-6, "{eps}");
        assert_eq!(s.iter().filter(|&&x| x > eps).count(), 30);
    }

    #[test]
    fn lowering_stops_at_the_lowest_threshold() {
        let s = scores(100, 0, 0.0, 0.05);
        assert!((avoid_threshold(&s, 0.6, FRACTIONS) - LOWEST).abs() < 1e-6);
    }

    #[test]
    fn lowering_never_takes_away_what_the_hand_holds() {
        // 3 points at 0.55, 90 at 0.35, 7 at 0.0: lowering to 0.5 finds 3 % avoided, 0.3 would
        // leave only 7 % free, so ε stops at 0.4.
        let s: Vec<f32> = (0..100)
            .map(|i| {
                if i < 3 {
                    0.55
                } else if i < 93 {
                    0.35
                } else {
                    0.0
                }
            })
            .collect();
        assert!((avoid_threshold(&s, 0.6, FRACTIONS) - 0.4).abs() < 1e-6);
    }
}
