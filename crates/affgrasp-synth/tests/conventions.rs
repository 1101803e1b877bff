//! The nominal-frame conventions: openings at +z, handles and functional ends where the
//! class frame puts them, knife edge toward −y, hammer face toward +y, spoon bowl concave up.

use affgrasp_core::ObjectClass;
use affgrasp_geometry::Point;
use affgrasp_synth::{generate, SynthObject};

const SEEDS: u64 = 40;

/// Distinct vertices used by the faces of the part named `name`.
fn part_vertices(o: &SynthObject, name: &str) -> Vec<Point> {
    let index = o.parts.iter().position(|p| p.name == name).unwrap_or_else(|| panic!("{} has no part {name}", o.class));
    let mut used = vec![false; o.mesh.vertices().len()];
    for (f, &p) in o.mesh.faces().iter().zip(&o.face_parts) {
        if p as usize == index {
            for &v in f {
                used[v as usize] = true;
            }
        }
    }
    o.mesh.vertices().iter().zip(used).filter(|(_, u)| *u).map(|(p, _)| *p).collect()
}

fn centroid(points: &[Point]) -> Point {
    Point::from(points.iter().fold(nalgebra::Vector3::zeros(), |s, p| s + p.coords) / points.len() as f64)
}

/// The least and greatest coordinate along `axis`; `points` must not be empty.
fn span(points: &[Point], axis: usize) -> (f64, f64) {
    assert!(!points.is_empty(), "the span of no points along axis {axis}");
    points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p[axis]), hi.max(p[axis])))
}

fn each(class: ObjectClass, mut check: impl FnMut(&SynthObject)) {
    for seed in 0..SEEDS {
        check(&generate(class, seed).unwrap());
    }
}

#[test]
fn containers_are_open_at_plus_z() {
    for (class, part) in
        [(ObjectClass::Mug, "body"), (ObjectClass::Bottle, "container"), (ObjectClass::WineGlass, "bowl"), (ObjectClass::Pan, "pan")]
    {
        each(class, |o| {
            let v = part_vertices(o, part);
            let c = centroid(&v);
            let top = span(&v, 2).1;
            // Near the vertical axis the surface is the bottom of the cavity, well below the rim.
            let axis_top = v
                .iter()
                .filter(|p| ((p.x - c.x).powi(2) + (p.y - c.y).powi(2)).sqrt() < 0.003)
                .map(|p| p.z)
                .reduce(f64::max)
                .unwrap_or_else(|| panic!("{class} seed {}: no vertex within 3 mm of the axis", o.seed));
            assert!(top - axis_top > 0.01, "{class} seed {}: cavity only {:.4} m deep", o.seed, top - axis_top);
        });
    }
}

#[test]
fn handles_point_the_way_the_class_frame_says() {
    for (class, functional, handle, handle_toward_plus_x) in [
        (ObjectClass::Mug, "body", "handle", true),
        (ObjectClass::Pan, "pan", "handle", true),
        (ObjectClass::Knife, "blade", "handle", false),
        (ObjectClass::Screwdriver, "shank", "handle", false),
        (ObjectClass::Spoon, "bowl", "handle", false),
        (ObjectClass::Hammer, "head", "handle", false),
    ] {
        each(class, |o| {
            let f = centroid(&part_vertices(o, functional)).x;
            let h = centroid(&part_vertices(o, handle)).x;
            assert_eq!(h > f, handle_toward_plus_x, "{class} seed {}: handle at x {h:.3}, {functional} at {f:.3}", o.seed);
        });
    }
}

#[test]
fn pen_tip_is_at_plus_x() {
    each(ObjectClass::Pen, |o| {
        let v = part_vertices(o, "body");
        let (_, x_max) = span(&v, 0);
        let near_tip = v.iter().filter(|p| p.x > x_max - 0.002);
        let c = centroid(&v);
        for p in near_tip {
            let r = ((p.y - c.y).powi(2) + (p.z - c.z).powi(2)).sqrt();
            assert!(r < 0.0045, "pen seed {}: {r:.4} m from the axis within 2 mm of the tip", o.seed);
        }
    });
}

#[test]
fn knife_blade_is_flat_with_the_edge_toward_minus_y() {
    each(ObjectClass::Knife, |o| {
        let blade = part_vertices(o, "blade");
        let (z_lo, z_hi) = span(&blade, 2);
        assert!(z_hi - z_lo < 0.004, "knife seed {}: blade {:.4} m thick", o.seed, z_hi - z_lo);
        // Across the blade, the −y side is the sharp one: compare the thickness of the lowest-y
        // and highest-y vertex bands over the blade's first half (away from the tip).
        let (x_lo, x_hi) = span(&blade, 0);
        let body: Vec<Point> = blade.iter().copied().filter(|p| p.x < 0.5 * (x_lo + x_hi)).collect();
        let (y_lo, y_hi) = span(&body, 1);
        let thickness = |band: &dyn Fn(f64) -> bool| {
            let (lo, hi) =
                body.iter().filter(|p| band(p.y)).fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| (lo.min(p.z), hi.max(p.z)));
            hi - lo
        };
        let edge = thickness(&|y| y < y_lo + 0.0005);
        let spine = thickness(&|y| y > y_hi - 0.0005);
        assert!(edge < 0.5 * spine, "knife seed {}: edge {edge:.5} m vs spine {spine:.5} m thick", o.seed);
    });
}

#[test]
fn hammer_head_runs_along_y_with_a_broad_face_at_plus_y() {
    each(ObjectClass::Hammer, |o| {
        let head = part_vertices(o, "head");
        let (x_lo, x_hi) = span(&head, 0);
        let (y_lo, y_hi) = span(&head, 1);
        let (z_lo, z_hi) = span(&head, 2);
        assert!(y_hi - y_lo > 2.0 * (x_hi - x_lo) && y_hi - y_lo > 2.0 * (z_hi - z_lo), "hammer seed {}", o.seed);
        // The face is about as wide as the head where the handle passes through it (the back
        // may be a thin claw, curled toward the handle, or a ball).
        let eye: Vec<Point> = head.iter().copied().filter(|p| p.y.abs() < 0.1 * (y_hi - y_lo)).collect();
        let (ex_lo, ex_hi) = span(&eye, 0);
        let face: Vec<Point> = head.iter().copied().filter(|p| p.y > y_hi - 0.0005).collect();
        let (fx_lo, fx_hi) = span(&face, 0);
        assert!(fx_hi - fx_lo > 0.6 * (ex_hi - ex_lo), "hammer seed {}: striking face only {:.4} m wide", o.seed, fx_hi - fx_lo);
    });
}

#[test]
fn spoon_bowl_is_concave_up() {
    each(ObjectClass::Spoon, |o| {
        let bowl = part_vertices(o, "bowl");
        let c = centroid(&bowl);
        let rim = span(&bowl, 2).1;
        let centre_top = bowl
            .iter()
            .filter(|p| ((p.x - c.x).powi(2) + (p.y - c.y).powi(2)).sqrt() < 0.004)
            .map(|p| p.z)
            .reduce(f64::max)
            .unwrap_or_else(|| panic!("spoon seed {}: no bowl vertex within 4 mm of its centre", o.seed));
        assert!(rim - centre_top > 0.003, "spoon seed {}: bowl only {:.4} m deep", o.seed, rim - centre_top);
    });
}
