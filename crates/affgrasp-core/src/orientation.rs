use crate::{ObjectClass, VocabularyError};
use serde::{Deserialize, Serialize};

/// A rotation of `10° · bin` about +z away from the nominal class frame, `bin ∈ 0..36`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(try_from = "u32", into = "u32")]
pub struct OrientationBin(u8);

impl OrientationBin {
    /// Number of bins.
    pub const COUNT: usize = 36;
    /// Width of one bin in degrees.
    pub const DEGREES_PER_BIN: f64 = 10.0;

    /// The bin `bin`, or an error when it is not in `0..36`.
    pub fn new(bin: u32) -> Result<Self, VocabularyError> {
        if (bin as usize) < Self::COUNT {
            Ok(Self(bin as u8))
        } else {
            Err(VocabularyError::OrientationBin(bin))
        }
    }

    /// The bin's index.
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The rotation about +z, in radians.
    pub fn angle_rad(self) -> f64 {
        (self.0 as f64 * Self::DEGREES_PER_BIN).to_radians()
    }

    /// The nearest bin to a rotation of `deg` degrees about +z (any real angle).
    pub fn nearest(deg: f64) -> Self {
        let bins = (deg / Self::DEGREES_PER_BIN).round().rem_euclid(Self::COUNT as f64);
        Self(bins as u8 % Self::COUNT as u8)
    }

    /// Smallest absolute angle in degrees between two bins, taking the class's symmetry into
    /// account: `None` for rotationally symmetric classes, whose orientation is undefined.
    pub fn error_deg(self, other: OrientationBin, class: ObjectClass) -> Option<f64> {
        if class.is_rotationally_symmetric() {
            return None;
        }
        let d = (self.0 as i32 - other.0 as i32).rem_euclid(Self::COUNT as i32);
        let d = d.min(Self::COUNT as i32 - d);
        Some(d as f64 * Self::DEGREES_PER_BIN)
    }
}

impl TryFrom<u32> for OrientationBin {
    type Error = VocabularyError;
    fn try_from(v: u32) -> Result<Self, Self::Error> {
        Self::new(v)
    }
}

impl From<OrientationBin> for u32 {
    fn from(b: OrientationBin) -> u32 {
        b.0 as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wraps_and_measures_error() {
        assert_eq!(OrientationBin::nearest(355.0).index(), 0);
        assert_eq!(OrientationBin::nearest(-10.0).index(), 35);
        let a = OrientationBin::new(1).unwrap();
        let b = OrientationBin::new(35).unwrap();
        assert_eq!(a.error_deg(b, ObjectClass::Mug), Some(20.0));
        assert_eq!(a.error_deg(b, ObjectClass::Can), None);
        assert!(OrientationBin::new(36).is_err());
    }
}
