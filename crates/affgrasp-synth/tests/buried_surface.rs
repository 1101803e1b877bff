//! Parts interpenetrate where they join (a shank inside a handle, a handle sunk into a mug
//! wall). Surface of one part hidden inside a part with another affordance would carry the
//! wrong label into dense surface samples and voxels, so the overlaps are kept short: only a
//! small share of an object's surface area may lie inside a differently labelled part.

use affgrasp_core::ObjectClass;
use affgrasp_geometry::{Point, TriMesh};
use affgrasp_synth::{generate, SynthObject};

/// Largest share of the object's surface area allowed inside a differently labelled part.
const MAX_BURIED_SHARE: f64 = 0.04;

/// Generalised winding number of `mesh` at `p` (≈1 inside a closed outward mesh, ≈0 outside).
fn winding_number(mesh: &TriMesh, p: &Point) -> f64 {
    let mut total = 0.0;
    for i in 0..mesh.faces().len() {
        let [a, b, c] = mesh.triangle(i);
        let (a, b, c) = (a - p, b - p, c - p);
        let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
        let numerator = a.dot(&b.cross(&c));
        let denominator = la * lb * lc + a.dot(&b) * lc + a.dot(&c) * lb + b.dot(&c) * la;
        total += 2.0 * numerator.atan2(denominator);
    }
    total / (4.0 * std::f64::consts::PI)
}

/// The faces of part `index` as their own mesh.
fn part_mesh(o: &SynthObject, index: usize) -> TriMesh {
    let faces = o.mesh.faces().iter().zip(&o.face_parts).filter(|(_, &p)| p as usize == index).map(|(f, _)| *f).collect();
    TriMesh::new(o.mesh.vertices().to_vec(), faces).unwrap()
}

fn buried_share(o: &SynthObject) -> f64 {
    let parts: Vec<TriMesh> = (0..o.parts.len()).map(|i| part_mesh(o, i)).collect();
    let mut buried = 0.0;
    let mut total = 0.0;
    for (i, &part) in o.face_parts.iter().enumerate() {
        let area = o.mesh.face_area(i);
        total += area;
        let [a, b, c] = o.mesh.triangle(i);
        let centroid = Point::from((a.coords + b.coords + c.coords) / 3.0);
        let label = o.parts[part as usize].affordance;
        let inside_other = parts.iter().enumerate().any(|(j, m)| o.parts[j].affordance != label && winding_number(m, &centroid) > 0.5);
        if inside_other {
            buried += area;
        }
    }
    buried / total
}

#[test]
fn little_surface_is_buried_inside_other_parts() {
    for class in ObjectClass::ALL {
        for seed in 0..3 {
            let o = generate(class, seed).unwrap();
            let share = buried_share(&o);
            println!("{:<12} seed {seed}: {:.2} % of the surface is inside a differently labelled part", class.name(), 100.0 * share);
            assert!(share < MAX_BURIED_SHARE, "{class} seed {seed}: {:.1} % of the surface is buried", 100.0 * share);
        }
    }
}
