//! The class prior of the window votes agrees with ψ(t, c): a class's training windows are
//! labelled with exactly the tasks its parts afford (and "none" where it has parts that afford
//! nothing).

use affgrasp_constraints::afforded_tasks;
use affgrasp_core::{ObjectClass, Task};
use affgrasp_detect::WINDOW_LABEL_FREQUENCIES;

#[test]
fn every_class_shows_in_its_windows_exactly_the_tasks_psi_defines_for_it() {
    for class in ObjectClass::ALL {
        let shares = WINDOW_LABEL_FREQUENCIES[class.index()];
        let shown: Vec<Task> = Task::ALL.into_iter().filter(|t| shares[t.index()] > 0.0).collect();
        assert_eq!(shown, afforded_tasks(class), "{class}: {shares:?}");
    }
}
