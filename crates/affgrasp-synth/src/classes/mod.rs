//! One generator per object class. Each draws its shape parameters from `rng` and assembles
//! the parts in the class's nominal frame (the builder recentres the bounding box afterwards).

mod bottle;
mod can;
mod hammer;
mod knife;
mod mug;
mod pan;
mod pen;
mod screwdriver;
mod spoon;
mod wine_glass;

use crate::builder::MeshBuilder;
use affgrasp_core::ObjectClass;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Builds the parts of one `class` instance.
pub(crate) fn build(class: ObjectClass, rng: &mut ChaCha8Rng) -> MeshBuilder {
    match class {
        ObjectClass::Bottle => bottle::build(rng),
        ObjectClass::Can => can::build(rng),
        ObjectClass::Hammer => hammer::build(rng),
        ObjectClass::Knife => knife::build(rng),
        ObjectClass::Mug => mug::build(rng),
        ObjectClass::Pan => pan::build(rng),
        ObjectClass::Pen => pen::build(rng),
        ObjectClass::Screwdriver => screwdriver::build(rng),
        ObjectClass::Spoon => spoon::build(rng),
        ObjectClass::WineGlass => wine_glass::build(rng),
    }
}

/// A value drawn uniformly from `[lo, hi]`.
pub(crate) fn uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    rng.random_range(lo..=hi)
}

/// Angular resolution of upright containers and of the lying round tools.
pub(crate) const AROUND: usize = 40;
