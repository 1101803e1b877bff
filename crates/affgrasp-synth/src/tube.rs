//! Swept tubes: superellipse cross-sections along a path (handles, shanks, hammer heads).

use crate::builder::{MeshBuilder, PartId};
use affgrasp_geometry::{Point, Vector};
use std::f64::consts::TAU;

/// One cross-section of a tube: a superellipse centred at `centre` in the plane spanned by
/// `u` and `v`, with half-axes `a` (along `u`) and `b` (along `v`).
///
/// `(u, v, tangent)` must be a right-handed orthonormal frame where `tangent` is the direction
/// of travel along the tube, so that rings run counter-clockwise about it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Section {
    pub centre: Point,
    pub u: Vector,
    pub v: Vector,
    pub a: f64,
    pub b: f64,
    /// Superellipse exponent: 2 is an ellipse, larger values approach a rectangle.
    pub exponent: f64,
}

impl Section {
    /// The point at angle `phi` (from `u` toward `v`).
    pub(crate) fn point(&self, phi: f64) -> Point {
        let p = 2.0 / self.exponent;
        let (s, c) = phi.sin_cos();
        let x = self.a * c.signum() * c.abs().powf(p);
        let y = self.b * s.signum() * s.abs().powf(p);
        self.centre + self.u * x + self.v * y
    }
}

/// A frame for a tube whose path runs in the xz plane: `u = +y`, `v = tangent × y`.
pub(crate) fn xz_path_frame(tangent: Vector) -> (Vector, Vector) {
    let y = Vector::y();
    (y, tangent.cross(&y))
}

/// Adds a tube `start` → `sections` (at least one) → `end`, `segments` points per ring. The
/// ends are fans to `start` and `end`: pass the end sections' centres for flat ends, or the
/// apex of a dome when the sections shrink toward the ends (see [`dome`]).
pub(crate) fn tube(builder: &mut MeshBuilder, part: PartId, start: Point, sections: &[Section], end: Point, segments: usize) {
    let mut rings = Vec::with_capacity(sections.len() * segments);
    for s in sections {
        for j in 0..segments {
            rings.push(s.point(TAU * j as f64 / segments as f64));
        }
    }
    builder.loft(part, start, segments, &rings, end);
}

/// Size factor of a rounded (elliptic) end cap: 1 at distance ≥ `radius` from the end,
/// falling to 0 at the end itself.
pub(crate) fn dome(distance_from_end: f64, radius: f64) -> f64 {
    if distance_from_end >= radius {
        return 1.0;
    }
    let s = 1.0 - (distance_from_end / radius).max(0.0);
    (1.0 - s * s).max(0.0).sqrt()
}

/// Positions along `[0, length]` for a tube with domed ends of radius `r0` (at 0) and `r1`
/// (at `length`): dense near the ends so the domes are round, `body_steps` in between. The
/// stations exclude a domed end itself (that is where the dome's apex, the cap point, goes);
/// a radius of 0 means a flat end, whose station (0 or `length`) is included.
pub(crate) fn domed_stations(length: f64, r0: f64, r1: f64, dome_steps: usize, body_steps: usize) -> Vec<f64> {
    // Cosine spacing inside each dome puts more stations where the curvature is highest.
    let dome_offset = |r: f64, i: usize| r * (1.0 - (std::f64::consts::FRAC_PI_2 * i as f64 / dome_steps as f64).cos());
    let mut xs = Vec::with_capacity(2 * dome_steps + body_steps + 1);
    if r0 > 0.0 {
        xs.extend((1..=dome_steps).map(|i| dome_offset(r0, i)));
    } else {
        xs.push(0.0);
    }
    xs.extend((1..body_steps).map(|i| r0 + (length - r0 - r1) * i as f64 / body_steps as f64));
    if r1 > 0.0 {
        xs.extend((1..=dome_steps).rev().map(|i| length - dome_offset(r1, i)));
    } else {
        xs.push(length);
    }
    xs
}
