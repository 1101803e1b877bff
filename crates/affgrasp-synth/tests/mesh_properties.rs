//! Every class, many seeds: closed, labelled, centred, positive volume, expected affordances,
//! realistic extents, moderate face counts.

use affgrasp_core::{Affordance, ObjectClass};
use affgrasp_synth::{generate, SynthObject};
use std::collections::BTreeSet;

const SEEDS: u64 = 50;

/// The affordances every instance of `class` must show.
fn expected_affordances(class: ObjectClass) -> BTreeSet<Affordance> {
    use Affordance::*;
    let labels: &[Affordance] = match class {
        ObjectClass::Bottle | ObjectClass::Can => &[Pour],
        ObjectClass::Mug => &[Pour, None],
        ObjectClass::WineGlass => &[Pour, None],
        ObjectClass::Pan => &[Support, None],
        ObjectClass::Pen => &[Poke],
        ObjectClass::Knife => &[Cut, Pound],
        ObjectClass::Screwdriver => &[Poke, Pound],
        ObjectClass::Spoon => &[Poke, Support],
        ObjectClass::Hammer => &[Pound, None],
    };
    labels.iter().copied().collect()
}

/// Plausible (min, max) extents in metres along x, y, z of the nominal frame.
fn extent_ranges(class: ObjectClass) -> [(f64, f64); 3] {
    match class {
        ObjectClass::Bottle => [(0.035, 0.115), (0.02, 0.115), (0.11, 0.34)],
        ObjectClass::Can => [(0.045, 0.11), (0.045, 0.11), (0.035, 0.2)],
        ObjectClass::Mug => [(0.07, 0.15), (0.055, 0.11), (0.065, 0.125)],
        ObjectClass::WineGlass => [(0.045, 0.11), (0.045, 0.11), (0.11, 0.26)],
        ObjectClass::Pan => [(0.25, 0.55), (0.14, 0.31), (0.02, 0.11)],
        ObjectClass::Pen => [(0.1, 0.19), (0.006, 0.021), (0.006, 0.024)],
        ObjectClass::Knife => [(0.16, 0.35), (0.011, 0.07), (0.008, 0.022)],
        ObjectClass::Screwdriver => [(0.09, 0.33), (0.016, 0.046), (0.016, 0.046)],
        ObjectClass::Spoon => [(0.12, 0.24), (0.02, 0.055), (0.006, 0.04)],
        ObjectClass::Hammer => [(0.14, 0.41), (0.07, 0.21), (0.015, 0.052)],
    }
}

fn extents(o: &SynthObject) -> [f64; 3] {
    let (lo, hi) = o.mesh.aabb();
    [hi.x - lo.x, hi.y - lo.y, hi.z - lo.z]
}

fn for_all(mut check: impl FnMut(&SynthObject)) {
    for class in ObjectClass::ALL {
        for seed in 0..SEEDS {
            let o = generate(class, seed).unwrap_or_else(|e| panic!("{class} seed {seed}: {e}"));
            check(&o);
        }
    }
}

#[test]
fn every_mesh_is_closed_with_positive_volume() {
    for_all(|o| {
        assert!(o.mesh.is_closed(), "{} seed {} is not closed", o.class, o.seed);
        assert!(o.mesh.signed_volume() > 0.0, "{} seed {} has volume {}", o.class, o.seed, o.mesh.signed_volume());
    });
}

#[test]
fn every_part_is_closed_with_positive_volume() {
    for_all(|o| {
        for (index, part) in o.parts.iter().enumerate() {
            let faces: Vec<[u32; 3]> =
                o.mesh.faces().iter().zip(&o.face_parts).filter(|(_, &p)| p as usize == index).map(|(f, _)| *f).collect();
            let sub = affgrasp_geometry::TriMesh::new(o.mesh.vertices().to_vec(), faces).unwrap();
            assert!(sub.is_closed(), "{} seed {}: part {} is not closed", o.class, o.seed, part.name);
            assert!(sub.signed_volume() > 0.0, "{} seed {}: part {} is inside out", o.class, o.seed, part.name);
        }
    });
}

#[test]
fn every_face_is_labelled_with_a_valid_part() {
    for_all(|o| {
        assert_eq!(o.face_parts.len(), o.mesh.faces().len());
        assert!(o.face_parts.iter().all(|&p| (p as usize) < o.parts.len()));
        assert_eq!(o.face_affordances().len(), o.mesh.faces().len());
    });
}

#[test]
fn bounding_box_is_centred_at_the_origin() {
    for_all(|o| {
        let (lo, hi) = o.mesh.aabb();
        let centre = (lo.coords + hi.coords) * 0.5;
        assert!(centre.norm() < 1e-9, "{} seed {}: centre {centre:?}", o.class, o.seed);
    });
}

#[test]
fn expected_affordances_are_present() {
    for_all(|o| {
        let found: BTreeSet<Affordance> = o.face_affordances().into_iter().collect();
        assert_eq!(found, expected_affordances(o.class), "{} seed {}", o.class, o.seed);
    });
}

#[test]
fn extents_are_realistic() {
    for_all(|o| {
        let e = extents(o);
        for (axis, (&v, (lo, hi))) in e.iter().zip(extent_ranges(o.class)).enumerate() {
            assert!((lo..=hi).contains(&v), "{} seed {}: extent along axis {axis} is {v:.4} m, expected {lo}..{hi}", o.class, o.seed);
        }
    });
}

#[test]
fn face_counts_are_moderate() {
    for_all(|o| {
        let n = o.mesh.faces().len();
        assert!((800..=6500).contains(&n), "{} seed {}: {n} faces", o.class, o.seed);
    });
}

#[test]
fn no_degenerate_faces() {
    for_all(|o| {
        let tiny = (0..o.mesh.faces().len()).filter(|&i| o.mesh.face_area(i) < 1e-14).count();
        assert_eq!(tiny, 0, "{} seed {}: {tiny} zero-area faces", o.class, o.seed);
    });
}
