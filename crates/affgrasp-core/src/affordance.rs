use crate::VocabularyError;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The five tasks, in the paper's order (also the AFF-CNN's output order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Task {
    /// Cutting with a thin part that has a flat edge, such as a blade.
    Cut,
    /// Poking with a long pointy part, such as a screwdriver's shank.
    Poke,
    /// Pounding with a part of compact solid mass, such as a hammer head or a tool handle.
    Pound,
    /// Pouring from a container part, as found on mugs, cups and wine glasses.
    Pour,
    /// Supporting food on a thin, flat part, such as a plate, a pan or a spoon's bowl.
    Support,
}

impl Task {
    /// All tasks in output order.
    pub const ALL: [Task; 5] = [Task::Cut, Task::Poke, Task::Pound, Task::Pour, Task::Support];

    /// Position in [`Task::ALL`] (the AFF-CNN output index).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The lower-case name used on the command line, in files and in Python.
    pub fn name(self) -> &'static str {
        match self {
            Task::Cut => "cut",
            Task::Poke => "poke",
            Task::Pound => "pound",
            Task::Pour => "pour",
            Task::Support => "support",
        }
    }

    /// The part label of parts that afford this task.
    pub fn affordance(self) -> Affordance {
        match self {
            Task::Cut => Affordance::Cut,
            Task::Poke => Affordance::Poke,
            Task::Pound => Affordance::Pound,
            Task::Pour => Affordance::Pour,
            Task::Support => Affordance::Support,
        }
    }
}

impl fmt::Display for Task {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Task {
    type Err = VocabularyError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let norm = s.trim().to_ascii_lowercase();
        Self::ALL.iter().copied().find(|t| t.name() == norm).ok_or_else(|| VocabularyError::UnknownTask(s.to_string()))
    }
}

/// The dominant affordance of an object part. The discriminant is the label id stored in files.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
#[repr(u8)]
pub enum Affordance {
    /// The part affords none of the five tasks (a mug handle, a hammer handle, a glass stem).
    #[default]
    None = 0,
    /// The part affords [`Task::Cut`] (a blade).
    Cut = 1,
    /// The part affords [`Task::Poke`] (a shank or tip).
    Poke = 2,
    /// The part affords [`Task::Pound`] (a hammer head, a solid handle).
    Pound = 3,
    /// The part affords [`Task::Pour`] (a container).
    Pour = 4,
    /// The part affords [`Task::Support`] (a flat vessel such as a pan or a spoon's bowl).
    Support = 5,
}

impl Affordance {
    /// All labels in id order.
    pub const ALL: [Affordance; 6] =
        [Affordance::None, Affordance::Cut, Affordance::Poke, Affordance::Pound, Affordance::Pour, Affordance::Support];

    /// The label id (0 none, 1 cut, 2 poke, 3 pound, 4 pour, 5 support).
    pub fn id(self) -> u8 {
        self as u8
    }

    /// The label with id `id`.
    pub fn from_id(id: u32) -> Result<Self, VocabularyError> {
        Self::ALL.get(id as usize).copied().ok_or(VocabularyError::UnknownAffordance(id))
    }

    /// The task this label affords, if any.
    pub fn task(self) -> Option<Task> {
        match self {
            Affordance::None => None,
            Affordance::Cut => Some(Task::Cut),
            Affordance::Poke => Some(Task::Poke),
            Affordance::Pound => Some(Task::Pound),
            Affordance::Pour => Some(Task::Pour),
            Affordance::Support => Some(Task::Support),
        }
    }

    /// The lower-case name (`none` for [`Affordance::None`]).
    pub fn name(self) -> &'static str {
        self.task().map_or("none", Task::name)
    }
}

impl fmt::Display for Affordance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_and_tasks_agree() {
        for t in Task::ALL {
            assert_eq!(t.affordance().task(), Some(t));
            assert_eq!(t.affordance().id() as usize, t.index() + 1);
            assert_eq!(t.name().parse::<Task>().unwrap(), t);
        }
        for a in Affordance::ALL {
            assert_eq!(Affordance::from_id(a.id() as u32).unwrap(), a);
        }
        assert!(Affordance::from_id(6).is_err());
        assert!("slice".parse::<Task>().unwrap_err().to_string().contains("slice"));
    }
}
