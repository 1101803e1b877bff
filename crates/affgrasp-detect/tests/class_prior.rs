//! The class prior on the window votes: a sure class removes the outputs its parts cannot show,
//! an unsure one mixes the restricted readings, and a prior that allows everything changes
//! nothing.

use affgrasp_core::{ObjectClass, Task};
use affgrasp_detect::*;
use affgrasp_voxel::Window;

/// The tasks of Fig. 3's ψ table, written out here rather than taken from the constraints crate.
fn tasks_of(class: ObjectClass) -> Vec<Task> {
    use ObjectClass as C;
    match class {
        C::Bottle | C::Can | C::Mug | C::WineGlass => vec![Task::Pour],
        C::Hammer => vec![Task::Pound],
        C::Knife => vec![Task::Cut, Task::Pound],
        C::Pan => vec![Task::Support],
        C::Pen => vec![Task::Poke],
        C::Screwdriver => vec![Task::Poke, Task::Pound],
        C::Spoon => vec![Task::Poke, Task::Support],
    }
}

fn certain(class: ObjectClass) -> Vec<f32> {
    ObjectClass::ALL.iter().map(|&c| if c == class { 1.0 } else { 0.0 }).collect()
}

fn close(a: &[f32; 6], b: &[f32; 6]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-6)
}

/// cut, poke, pound, pour, support, none: a flat bar most windows call poke.
const BLADE_READ_AS_POKE: [f32; 6] = [0.2, 0.6, 0.1, 0.0, 0.0, 0.1];

#[test]
fn a_sure_class_keeps_only_its_parts_and_none() {
    let prior = ClassPrior::new(&certain(ObjectClass::Knife), tasks_of).unwrap();
    let q = prior.restrict(&BLADE_READ_AS_POKE);
    assert!(close(&q, &[0.5, 0.0, 0.25, 0.0, 0.0, 0.25]), "{q:?}");
}

#[test]
fn an_unsure_class_mixes_the_restricted_readings_by_its_probabilities() {
    let mut p = vec![0.0; 10];
    p[ObjectClass::Knife.index()] = 0.75;
    p[ObjectClass::Pen.index()] = 0.25;
    let q = ClassPrior::new(&p, tasks_of).unwrap().restrict(&BLADE_READ_AS_POKE);
    // As a pen: poke 0.6 / 0.7, none 0.1 / 0.7.
    let expected = [0.75 * 0.5, 0.25 * 0.6 / 0.7, 0.75 * 0.25, 0.0, 0.0, 0.75 * 0.25 + 0.25 * 0.1 / 0.7];
    assert!(close(&q, &expected), "{q:?} vs {expected:?}");
    assert!((q.iter().sum::<f32>() - 1.0).abs() < 1e-6);
}

#[test]
fn a_prior_that_allows_every_output_changes_no_score() {
    let uniform = vec![0.1; 10];
    let prior = ClassPrior::new(&uniform, |_| Task::ALL.to_vec()).unwrap();
    let votes: Vec<WindowVote> = [
        ([0, 0, 0], [0.1, 0.1, 0.1, 0.6, 0.1, 0.0]),
        ([10, 0, 0], [0.2, 0.5, 0.1, 0.1, 0.05, 0.05]),
        ([5, 5, 0], [0.0, 0.1, 0.1, 0.1, 0.0, 0.7]),
    ]
    .into_iter()
    .map(|(start, probabilities)| WindowVote { window: Window { size: 15, start }, probabilities })
    .collect();
    for v in &votes {
        assert!(close(&prior.restrict(&v.probabilities), &v.probabilities));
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
    let prior = ClassPrior::new(&certain(ObjectClass::Knife), tasks_of).unwrap();
    let s = accumulate_scores_given_class(&votes, &prior).voxel([3, 3, 3]);
    assert_eq!((s[Task::Cut.index()], s[Task::Poke.index()]), (1.0, 0.0), "{s:?}");
}

#[test]
fn a_class_whose_outputs_got_no_probability_adds_nothing() {
    let prior = ClassPrior::new(&certain(ObjectClass::Bottle), tasks_of).unwrap();
    assert_eq!(prior.restrict(&[0.5, 0.5, 0.0, 0.0, 0.0, 0.0]), [0.0; 6]);
}

#[test]
fn bad_class_distributions_are_refused_with_the_reason() {
    let message = |p: &[f32]| ClassPrior::new(p, tasks_of).unwrap_err().to_string();
    assert!(message(&[1.0]).contains("expected 10 class probabilities, got 1"), "{}", message(&[1.0]));
    let mut nan = certain(ObjectClass::Pen);
    nan[3] = f32::NAN;
    assert!(message(&nan).contains("finite and non-negative"));
    let mut negative = certain(ObjectClass::Pen);
    negative[3] = -0.1;
    assert!(message(&negative).contains("finite and non-negative"));
    assert!(message(&[0.5; 10]).contains("must sum to 1, got 5"), "{}", message(&[0.5; 10]));
}
