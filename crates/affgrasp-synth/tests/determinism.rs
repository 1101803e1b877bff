//! Same `(class, seed)` → identical object, at any thread count; different seeds → different shapes.

use affgrasp_core::ObjectClass;
use affgrasp_synth::generate;

#[test]
fn same_seed_gives_identical_objects() {
    for class in ObjectClass::ALL {
        for seed in [0, 1, 17, u64::MAX] {
            let a = generate(class, seed).unwrap();
            let b = generate(class, seed).unwrap();
            assert_eq!(a, b, "{class} seed {seed}");
            assert_eq!(a.seed, seed);
            assert_eq!(a.class, class);
        }
    }
}

#[test]
fn generation_on_other_threads_matches() {
    let reference: Vec<_> = ObjectClass::ALL.iter().map(|&c| generate(c, 42).unwrap()).collect();
    let handles: Vec<_> = ObjectClass::ALL.iter().map(|&c| std::thread::spawn(move || generate(c, 42).unwrap())).collect();
    for (h, r) in handles.into_iter().zip(&reference) {
        assert_eq!(&h.join().unwrap(), r);
    }
}

#[test]
fn distinct_seeds_give_distinct_shapes() {
    for class in ObjectClass::ALL {
        let objects: Vec<_> = (0..40).map(|seed| generate(class, seed).unwrap()).collect();
        for i in 0..objects.len() {
            for j in i + 1..objects.len() {
                assert_ne!(objects[i].mesh, objects[j].mesh, "{class}: seeds {i} and {j} give the same mesh");
            }
        }
        // Not just different in the last digit: the bounding boxes differ by a visible amount.
        let mut sizes: Vec<f64> = objects
            .iter()
            .map(|o| {
                let (lo, hi) = o.mesh.aabb();
                (hi - lo).norm()
            })
            .collect();
        sizes.sort_by(f64::total_cmp);
        let spread = sizes[sizes.len() - 1] / sizes[0];
        assert!(spread > 1.2, "{class}: bounding-box diagonals only vary by a factor {spread:.3}");
    }
}

#[test]
fn a_thousand_seeds_give_a_thousand_distinct_shapes_per_class() {
    for class in ObjectClass::ALL {
        let fingerprints: std::collections::HashSet<[u64; 4]> = (0..1000)
            .map(|seed| {
                let o = generate(class, seed).unwrap();
                let (lo, hi) = o.mesh.aabb();
                let e = hi - lo;
                [e.x.to_bits(), e.y.to_bits(), e.z.to_bits(), o.mesh.faces().len() as u64]
            })
            .collect();
        assert_eq!(fingerprints.len(), 1000, "{class}: only {} distinct shapes among 1000 seeds", fingerprints.len());
    }
}
