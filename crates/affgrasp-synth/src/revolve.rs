//! Solids of revolution from a meridian (a profile curve in the `(r, z)` half-plane).
//!
//! A meridian starts on the axis, runs through points with `r > 0` and ends on the axis again;
//! revolving it gives a closed surface (a pole vertex at each end). Walking along it, the
//! material must stay on the left (counter-clockwise around the enclosed region when `r` points
//! right and `z` up): a solid goes bottom pole → outward → up → top pole; a cup goes bottom
//! pole → out → up the outside → across the rim → down the inside → inner bottom pole.
//!
//! The `place(r, z, θ)` map turns meridian coordinates into a 3-D point. It must be
//! orientation-preserving (a rotation, a positive scaling, or a radius modulation that keeps
//! `r > 0`), which keeps the faces outward.

use crate::builder::{MeshBuilder, PartId};
use affgrasp_geometry::Point;
use std::f64::consts::TAU;

/// Upright placement: symmetry axis along +z.
pub(crate) fn upright(r: f64, z: f64, theta: f64) -> Point {
    Point::new(r * theta.cos(), r * theta.sin(), z)
}

/// Lying placement: symmetry axis along +x (a cyclic permutation of the axes, so a rotation).
pub(crate) fn along_x(r: f64, x: f64, theta: f64) -> Point {
    Point::new(x, r * theta.cos(), r * theta.sin())
}

/// Revolves the meridian `(0, start_z)` → `interior` → `(0, end_z)` with `segments` steps
/// around the axis, mapping every meridian point through `place`.
pub(crate) fn revolve(
    builder: &mut MeshBuilder,
    part: PartId,
    start_z: f64,
    interior: &[(f64, f64)],
    end_z: f64,
    segments: usize,
    place: impl Fn(f64, f64, f64) -> Point,
) {
    let mut rings = Vec::with_capacity(interior.len() * segments);
    for &(r, z) in interior {
        for j in 0..segments {
            let theta = TAU * j as f64 / segments as f64;
            rings.push(place(r, z, theta));
        }
    }
    builder.loft(part, place(0.0, start_z, 0.0), segments, &rings, place(0.0, end_z, 0.0));
}

/// Points of a quarter-ellipse corner, for rounding a meridian: the arc about `centre` with
/// radii `(ar, az)` from angle `from` to `to` (radians, measured in the `(r, z)` plane from +r
/// toward +z), `steps + 1` points including both ends.
pub(crate) fn arc(centre: (f64, f64), radii: (f64, f64), from: f64, to: f64, steps: usize) -> impl Iterator<Item = (f64, f64)> {
    (0..=steps).map(move |i| {
        let a = from + (to - from) * i as f64 / steps as f64;
        (centre.0 + radii.0 * a.cos(), centre.1 + radii.1 * a.sin())
    })
}
