use thiserror::Error;

/// A name or number that is not part of affgrasp's vocabulary.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum VocabularyError {
    /// The string names no object class.
    #[error("unknown object class `{0}` (expected one of: bottle, can, hammer, knife, mug, pan, pen, screwdriver, spoon, wine_glass)")]
    UnknownClass(String),
    /// The string names no task.
    #[error("unknown task `{0}` (expected one of: cut, poke, pound, pour, support)")]
    UnknownTask(String),
    /// The number is not an affordance label id.
    #[error("unknown affordance label {0} (expected 0 none, 1 cut, 2 poke, 3 pound, 4 pour, 5 support)")]
    UnknownAffordance(u32),
    /// The index is out of range for the class list.
    #[error("object class index {0} out of range 0..10")]
    ClassIndex(usize),
    /// The number is not an orientation bin.
    #[error("orientation bin {0} out of range 0..36")]
    OrientationBin(u32),
}
