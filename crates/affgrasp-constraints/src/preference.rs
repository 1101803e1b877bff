//! ψ(t, c): where the fingertips may go on the part that affords the task (the paper's Fig. 3).

use crate::ConstraintError;
use affgrasp_core::{ObjectClass, Task};

/// The fingertip preference for the part that affords the task.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Preference {
    /// ψ = 0: the fingers may touch the affording part (a pen must be held by its poking part).
    Neutral,
    /// ψ = −1: the fingers must avoid the affording part (hold a knife by the handle, not the blade).
    Avoid,
}

impl Preference {
    /// The paper's numeric value: 0 or −1.
    pub fn value(self) -> i8 {
        match self {
            Preference::Neutral => 0,
            Preference::Avoid => -1,
        }
    }
}

/// ψ(t, c) of Fig. 3; [`ConstraintError::UndefinedPair`] for the empty cells (the class does not
/// afford the task).
pub fn psi(task: Task, class: ObjectClass) -> Result<Preference, ConstraintError> {
    use ObjectClass as C;
    use Preference::{Avoid, Neutral};
    use Task as T;
    match (class, task) {
        (C::Bottle | C::Can | C::Mug | C::WineGlass, T::Pour) => Ok(Neutral),
        (C::Hammer, T::Pound) => Ok(Avoid),
        (C::Knife, T::Cut | T::Pound) => Ok(Avoid),
        (C::Pan, T::Support) => Ok(Avoid),
        (C::Pen, T::Poke) => Ok(Neutral),
        (C::Screwdriver, T::Poke | T::Pound) => Ok(Avoid),
        (C::Spoon, T::Poke | T::Support) => Ok(Avoid),
        _ => Err(ConstraintError::UndefinedPair { class, task }),
    }
}

/// The tasks `class` affords (those with ψ defined), in task order.
pub fn afforded_tasks(class: ObjectClass) -> Vec<Task> {
    Task::ALL.into_iter().filter(|&t| psi(t, class).is_ok()).collect()
}
