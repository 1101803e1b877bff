//! ψ(t, c) cell by cell against the paper's Fig. 3.

use affgrasp_constraints::{afforded_tasks, nominal_approach, psi, ConstraintError, Preference};
use affgrasp_core::{ObjectClass as C, Task as T};

/// Fig. 3, row by row: the defined cells.
const FIG3: [(C, T, i8); 13] = [
    (C::Bottle, T::Pour, 0),
    (C::Can, T::Pour, 0),
    (C::Hammer, T::Pound, -1),
    (C::Knife, T::Cut, -1),
    (C::Knife, T::Pound, -1),
    (C::Mug, T::Pour, 0),
    (C::Pan, T::Support, -1),
    (C::Pen, T::Poke, 0),
    (C::Screwdriver, T::Poke, -1),
    (C::Screwdriver, T::Pound, -1),
    (C::Spoon, T::Poke, -1),
    (C::Spoon, T::Support, -1),
    (C::WineGlass, T::Pour, 0),
];

#[test]
fn every_defined_cell_has_the_papers_value() {
    for (class, task, value) in FIG3 {
        assert_eq!(psi(task, class).unwrap().value(), value, "ψ({task}, {class})");
    }
}

#[test]
fn every_other_pair_is_undefined_and_named() {
    let mut undefined = 0;
    for class in C::ALL {
        for task in T::ALL {
            let defined = FIG3.iter().any(|&(c, t, _)| c == class && t == task);
            match psi(task, class) {
                Ok(_) => assert!(defined, "ψ({task}, {class}) should be undefined"),
                Err(err) => {
                    assert!(!defined);
                    assert_eq!(err, ConstraintError::UndefinedPair { class, task });
                    let msg = err.to_string();
                    assert!(msg.contains(class.name()) && msg.contains(task.name()), "{msg}");
                    assert!(nominal_approach(class, task).is_err());
                    undefined += 1;
                }
            }
        }
    }
    assert_eq!(undefined, 50 - FIG3.len());
}

#[test]
fn afforded_tasks_follow_the_table() {
    assert_eq!(afforded_tasks(C::Knife), vec![T::Cut, T::Pound]);
    assert_eq!(afforded_tasks(C::Spoon), vec![T::Poke, T::Support]);
    assert_eq!(afforded_tasks(C::Mug), vec![T::Pour]);
    assert_eq!(C::ALL.iter().map(|&c| afforded_tasks(c).len()).sum::<usize>(), 13);
    assert_eq!(Preference::Avoid.value(), -1);
}
