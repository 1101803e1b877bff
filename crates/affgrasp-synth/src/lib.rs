#![doc = include_str!("../README.md")]

mod builder;
mod classes;
mod error;
mod profile;
mod revolve;
mod tube;

pub use error::SynthError;

use affgrasp_core::{Affordance, ObjectClass};
use affgrasp_geometry::TriMesh;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// One functional part of a generated object and the dominant affordance it carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Part {
    /// Part name, e.g. `"blade"`, `"handle"`, `"body"`.
    pub name: &'static str,
    /// The part's dominant affordance (the label of all its faces).
    pub affordance: Affordance,
}

/// A generated object: one mesh made of closed part components, and a part label per face.
#[derive(Debug, Clone, PartialEq)]
pub struct SynthObject {
    /// The object class.
    pub class: ObjectClass,
    /// The seed it was generated from; `generate(class, seed)` reproduces it exactly.
    pub seed: u64,
    /// All parts together, in the nominal class frame, axis-aligned bounding box centred at the
    /// origin. Closed and outward-oriented; parts may interpenetrate.
    pub mesh: TriMesh,
    /// The parts, indexed by `face_parts`.
    pub parts: Vec<Part>,
    /// Part index (into `parts`) of every face of `mesh`.
    pub face_parts: Vec<u16>,
}

impl SynthObject {
    /// The affordance label of every face of [`SynthObject::mesh`].
    pub fn face_affordances(&self) -> Vec<Affordance> {
        self.face_parts.iter().map(|&p| self.parts[p as usize].affordance).collect()
    }
}

/// Generates the object of `class` for `seed`. Deterministic: the same `(class, seed)` gives a
/// bit-identical object on every machine and thread count; different seeds give different
/// shapes (every shape parameter is drawn from a continuous range).
pub fn generate(class: ObjectClass, seed: u64) -> Result<SynthObject, SynthError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(class.index() as u64);
    let builder = classes::build(class, &mut rng);
    builder.finish(class, seed)
}
