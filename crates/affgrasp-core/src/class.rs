use crate::VocabularyError;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The ten object classes, in the paper's order (which is also the CO-CNN's output order).
///
/// Nominal poses (see the crate docs for the common frame):
/// * bottle, can, wine glass: upright, symmetry axis along z, opening at +z.
/// * mug: upright, opening at +z, handle toward +x. pan: cooking surface up, handle toward +x.
/// * knife, spoon, pen, screwdriver, hammer: lying, long axis along x, handle toward −x,
///   functional end toward +x. Knife: blade flat, cutting edge toward −y. Spoon: bowl concave
///   side up. Hammer: lying on its side, head's long axis along y, striking face toward +y.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectClass {
    /// A bottle: upright, opening at +z; rotationally symmetric about z.
    Bottle,
    /// A can: upright, opening at +z; rotationally symmetric about z.
    Can,
    /// A hammer: lying on its side, handle toward −x, head's striking face toward +y.
    Hammer,
    /// A knife: lying, blade flat toward +x, cutting edge toward −y.
    Knife,
    /// A mug: upright, opening at +z, handle toward +x.
    Mug,
    /// A pan: cooking surface up, handle toward +x.
    Pan,
    /// A pen: lying, long axis along x, tip toward +x.
    Pen,
    /// A screwdriver: lying, handle toward −x, shank toward +x.
    Screwdriver,
    /// A spoon: lying, handle toward −x, bowl toward +x with its concave side up.
    Spoon,
    /// A wine glass: upright, opening at +z; rotationally symmetric about z.
    WineGlass,
}

impl ObjectClass {
    /// All classes in output order.
    pub const ALL: [ObjectClass; 10] = [
        ObjectClass::Bottle,
        ObjectClass::Can,
        ObjectClass::Hammer,
        ObjectClass::Knife,
        ObjectClass::Mug,
        ObjectClass::Pan,
        ObjectClass::Pen,
        ObjectClass::Screwdriver,
        ObjectClass::Spoon,
        ObjectClass::WineGlass,
    ];

    /// Position in [`ObjectClass::ALL`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// The class at `index` in [`ObjectClass::ALL`].
    pub fn from_index(index: usize) -> Result<Self, VocabularyError> {
        Self::ALL.get(index).copied().ok_or(VocabularyError::ClassIndex(index))
    }

    /// The snake_case name used on the command line, in files and in Python.
    pub fn name(self) -> &'static str {
        match self {
            ObjectClass::Bottle => "bottle",
            ObjectClass::Can => "can",
            ObjectClass::Hammer => "hammer",
            ObjectClass::Knife => "knife",
            ObjectClass::Mug => "mug",
            ObjectClass::Pan => "pan",
            ObjectClass::Pen => "pen",
            ObjectClass::Screwdriver => "screwdriver",
            ObjectClass::Spoon => "spoon",
            ObjectClass::WineGlass => "wine_glass",
        }
    }

    /// Bottle, can and wine glass look the same at every rotation about z: their orientation
    /// bin is undefined and every orientation metric must ignore it.
    pub fn is_rotationally_symmetric(self) -> bool {
        matches!(self, ObjectClass::Bottle | ObjectClass::Can | ObjectClass::WineGlass)
    }
}

impl fmt::Display for ObjectClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ObjectClass {
    type Err = VocabularyError;

    /// Accepts the snake_case name; `wine glass` and `wineglass` are accepted for the wine glass.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let norm = s.trim().to_ascii_lowercase().replace([' ', '-'], "_");
        if norm == "wineglass" {
            return Ok(ObjectClass::WineGlass);
        }
        Self::ALL.iter().copied().find(|c| c.name() == norm).ok_or_else(|| VocabularyError::UnknownClass(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for c in ObjectClass::ALL {
            assert_eq!(c.name().parse::<ObjectClass>().unwrap(), c);
            assert_eq!(ObjectClass::from_index(c.index()).unwrap(), c);
        }
        assert_eq!("Wine Glass".parse::<ObjectClass>().unwrap(), ObjectClass::WineGlass);
    }

    #[test]
    fn unknown_class_is_an_error_naming_it() {
        let err = "teapot".parse::<ObjectClass>().unwrap_err();
        assert!(err.to_string().contains("teapot"));
        assert!(ObjectClass::from_index(10).is_err());
    }
}
