//! How the SDH opens before it closes on an object: the hand comes in open along its approach and
//! closes at the grasp, so the opened hand, and every pose between open and closed, must be clear.

use serde::Serialize;

/// Which flexion joints open ([`crate::Sdh::opened`]).
///
/// With [`Opening::Full`] a finger whose proximal link leans in at the grasp swings through
/// vertical on its way in, lower than where it closes: a fingertip pinching a tool lying on the
/// table strikes the table top (the real marker's thumb by 3–13 mm, issue #17). With
/// [`Opening::Distal`] the proximal links stay at their grasp values, so the distal joints stay
/// where they grasp, and only the fingertips turn outward about them: a fingertip dips below
/// where it closes only by the turn of its 29 mm-thick box (1.5 mm for one that closes pointing
/// straight down). [`Opening::Narrow`] turns the fingertips out only a little, so the hand
/// closes over a short way; tried last, it holds some grasps that the wider openings dropped in
/// the physics check (`docs/results.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Opening {
    /// Every flexion joint opens: the fingers swing wide, clear of a body they wrap.
    Full,
    /// Only the distal joints open: the pinch of a thin part near the table.
    Distal,
    /// Only the distal joints open, by at most [`Opening::NARROW_OPEN_RAD`]: the pads stand just
    /// off the object as the hand moves in.
    Narrow,
}

impl Opening {
    /// How far (radians) [`Opening::Narrow`] turns the distal joints: 20°, which stands a pad
    /// about 2 cm back from the surface it closes on (`tests/workcell.rs`), room for the pads to
    /// move in along the approach beside a handle or a blade.
    pub const NARROW_OPEN_RAD: f64 = 0.35;

    /// The openings tried for a grasp, in order: the wide one first.
    pub const LADDER: [Opening; 3] = [Opening::Full, Opening::Distal, Opening::Narrow];

    /// Whether flexion joint `k` (0 proximal, 1 distal) opens.
    pub(crate) fn opens(self, k: usize) -> bool {
        match self {
            Opening::Full => true,
            Opening::Distal | Opening::Narrow => k == 1,
        }
    }

    /// How far the joints it opens turn, where a full opening turns them `open_rad`.
    pub(crate) fn turn_rad(self, open_rad: f64) -> f64 {
        match self {
            Opening::Full | Opening::Distal => open_rad,
            Opening::Narrow => open_rad.min(Self::NARROW_OPEN_RAD),
        }
    }
}
