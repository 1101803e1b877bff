//! The class prior on the window votes: a sure class drops the outputs it never shows and weighs
//! the rest by how much more often it shows them than the training mixture, an unsure one mixes
//! the corrected readings, and label shares alike for every class change nothing.

use affgrasp_core::{ObjectClass, Task};
use affgrasp_detect::*;
use affgrasp_voxel::Window;

fn certain(class: ObjectClass) -> Vec<f32> {
    ObjectClass::ALL.iter().map(|&c| if c == class { 1.0 } else { 0.0 }).collect()
}

fn close(a: &[f32; 6], b: &[f32; 6]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6)
}

/// Knives' windows half blade, half handle; pens' all poke; every other class's all "none".
/// The mean over the ten classes: cut 0.05, poke 0.1, pound 0.05, none 0.8.
fn toy_shares() -> [[f32; 6]; 10] {
    std::array::from_fn(|c| match ObjectClass::ALL[c] {
        ObjectClass::Knife => [0.5, 0.0, 0.5, 0.0, 0.0, 0.0],
        ObjectClass::Pen => [0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
        _ => [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
    })
}

/// cut, poke, pound, pour, support, none: a flat bar most windows call poke.
const BLADE_READ_AS_POKE: [f32; 6] = [0.2, 0.6, 0.1, 0.0, 0.0, 0.1];

#[test]
fn a_sure_class_drops_what_it_never_shows_and_weighs_the_rest_by_its_shares() {
    let prior = ClassPrior::new(&certain(ObjectClass::Knife), &toy_shares()).unwrap();
    // Factors π_knife / π: cut 0.5 / 0.05 = 10, pound 10, poke and none 0.
    let q = prior.correct(&BLADE_READ_AS_POKE);
    assert!(close(&q, &[2.0 / 3.0, 0.0, 1.0 / 3.0, 0.0, 0.0, 0.0]), "{q:?}");
}

#[test]
fn an_unsure_class_mixes_the_corrected_readings_by_its_probabilities() {
    let mut p = vec![0.0; 10];
    p[ObjectClass::Knife.index()] = 0.75;
    p[ObjectClass::Pen.index()] = 0.25;
    let q = ClassPrior::new(&p, &toy_shares()).unwrap().correct(&BLADE_READ_AS_POKE);
    // As a pen only poke remains.
    let expected = [0.75 * 2.0 / 3.0, 0.25, 0.75 / 3.0, 0.0, 0.0, 0.0];
    assert!(close(&q, &expected), "{q:?} vs {expected:?}");
}

#[test]
fn label_shares_alike_for_every_class_change_no_score() {
    let shares = [[0.1, 0.2, 0.1, 0.3, 0.2, 0.1]; 10];
    let prior = ClassPrior::new(&[0.1; 10], &shares).unwrap();
    let votes: Vec<WindowVote> = [
        ([0, 0, 0], [0.1, 0.1, 0.1, 0.6, 0.1, 0.0]),
        ([10, 0, 0], [0.2, 0.5, 0.1, 0.1, 0.05, 0.05]),
        ([5, 5, 0], [0.0, 0.1, 0.1, 0.1, 0.0, 0.7]),
    ]
    .into_iter()
    .map(|(start, probabilities)| WindowVote { window: Window { size: 15, start }, probabilities })
    .collect();
    for v in &votes {
        assert!(close(&prior.correct(&v.probabilities), &v.probabilities));
    }
    let (with, without) = (accumulate_scores_given_class(&votes, &prior), accumulate_scores(&votes));
    for v in [[0, 0, 0], [12, 3, 3], [7, 7, 3], [40, 40, 40]] {
        let (a, b) = (with.voxel(v), without.voxel(v));
        assert!(a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-6), "{v:?}: {a:?} vs {b:?}");
    }
}

#[test]
fn regression_a_knife_blade_that_windows_call_poke_votes_cut_once_the_knife_is_known() {
    // The real knife's blade, as wide as its handle, reads as a flat poke bar window by window
    // (mean scores over the mesh: cut 0.11, poke 0.66); the CO-CNN is sure it is a knife.
    let votes = [WindowVote { window: Window { size: 15, start: [0, 0, 0] }, probabilities: BLADE_READ_AS_POKE }];
    assert_eq!(accumulate_scores(&votes).voxel([3, 3, 3])[Task::Poke.index()], 1.0);
    let prior = ClassPrior::new(&certain(ObjectClass::Knife), &WINDOW_LABEL_FREQUENCIES).unwrap();
    let s = accumulate_scores_given_class(&votes, &prior).voxel([3, 3, 3]);
    assert_eq!((s[Task::Cut.index()], s[Task::Poke.index()]), (1.0, 0.0), "{s:?}");
}

#[test]
fn the_shipped_shares_are_distributions_and_a_knife_never_shows_poke() {
    for row in WINDOW_LABEL_FREQUENCIES {
        assert!((row.iter().sum::<f32>() - 1.0).abs() < 1e-3, "{row:?}");
    }
    let knife = WINDOW_LABEL_FREQUENCIES[ObjectClass::Knife.index()];
    assert_eq!(knife[Task::Poke.index()], 0.0);
    assert!(knife[Task::Cut.index()] > 0.0 && knife[Task::Pound.index()] > 0.0);
}

#[test]
fn a_class_that_gives_every_probable_output_factor_zero_adds_nothing() {
    let prior = ClassPrior::new(&certain(ObjectClass::Bottle), &toy_shares()).unwrap();
    assert_eq!(prior.correct(&[0.5, 0.5, 0.0, 0.0, 0.0, 0.0]), [0.0; 6]);
}

#[test]
fn bad_distributions_are_refused_with_the_reason() {
    let message = |p: &[f32], shares: &[[f32; 6]; 10]| ClassPrior::new(p, shares).unwrap_err().to_string();
    let shares = toy_shares();
    let m = message(&[1.0], &shares);
    assert!(m.contains("expected 10 class probabilities, got 1"), "{m}");
    let mut nan = certain(ObjectClass::Pen);
    nan[3] = f32::NAN;
    assert!(message(&nan, &shares).contains("finite and non-negative"));
    let mut negative = certain(ObjectClass::Pen);
    negative[3] = -0.1;
    assert!(message(&negative, &shares).contains("finite and non-negative"));
    let m = message(&[0.5; 10], &shares);
    assert!(m.contains("class probabilities must sum to 1, got 5"), "{m}");
    let mut bad_row = shares;
    bad_row[ObjectClass::Mug.index()] = [0.5; 6];
    let m = message(&certain(ObjectClass::Pen), &bad_row);
    assert!(m.contains("window label shares of mug must sum to 1, got 3"), "{m}");
}
