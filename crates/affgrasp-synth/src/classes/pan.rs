//! Pan: a walled body of revolution (support), cooking surface up, and a long handle (none)
//! toward +x that may rise at an angle.

use super::{uniform, AROUND};
use crate::builder::MeshBuilder;
use crate::profile::{steps, Profile};
use crate::revolve::{arc, revolve, upright};
use crate::tube::{dome, domed_stations, Section};
use affgrasp_core::Affordance;
use affgrasp_geometry::{Point, Vector};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let r_top = uniform(rng, 0.075, 0.15);
    let r_floor = r_top * uniform(rng, 0.7, 0.92);
    let height = uniform(rng, 0.025, 0.07).min(0.45 * r_top);
    let wall = uniform(rng, 0.0025, 0.005);
    let base = uniform(rng, 0.003, 0.007);
    let corner = uniform(rng, 0.004, 0.02).min(0.6 * height);
    let sag = uniform(rng, -0.3, 0.3);
    let wall_profile =
        Profile::new(&[(corner, r_floor), (0.5 * (corner + height), r_floor + (r_top - r_floor) * (0.5 + 0.5 * sag)), (height, r_top)]);
    let outer = |z: f64| wall_profile.eval(z);

    let mut b = MeshBuilder::new();
    let body = b.part("pan", Affordance::Support);
    let handle = b.part("handle", Affordance::None);

    // Meridian: flat bottom → rounded corner → flared wall → rim → inside wall → cooking floor.
    let mut m: Vec<(f64, f64)> = steps(0.0, r_floor - corner, 4).skip(1).map(|r| (r, 0.0)).collect();
    m.extend(arc((r_floor - corner, corner), (corner, corner), -FRAC_PI_2, 0.0, 6).skip(1));
    let rim_z = height - 0.5 * wall;
    m.extend(steps(corner, rim_z, 10).skip(1).map(|z| (outer(z), z)));
    m.extend(arc((outer(rim_z) - 0.5 * wall, rim_z), (0.5 * wall, 0.5 * wall), 0.0, PI, 5).skip(1));
    let inner_corner = (corner - 0.5 * wall).max(0.002);
    let floor_z = base + inner_corner;
    m.extend(steps(rim_z, floor_z, 10).skip(1).map(|z| (outer(z) - wall, z)));
    let ri = outer(floor_z) - wall;
    m.extend(arc((ri - inner_corner, floor_z), (inner_corner, inner_corner), 0.0, -FRAC_PI_2, 6).skip(1));
    m.extend(steps(ri - inner_corner, 0.0, 4).skip(1).take(3).map(|r| (r, base)));
    revolve(&mut b, body, 0.0, &m, base, AROUND, upright);

    // Handle: rounded-rectangle sections from the mid-wall outward, tilted up by `tilt`.
    let handle_len = uniform(rng, 0.11, 0.22);
    let tilt = uniform(rng, 0.0, 18f64.to_radians());
    let half_w = uniform(rng, 0.008, 0.016);
    let half_h = uniform(rng, 0.005, 0.011).min(0.3 * height + 0.002);
    let exponent = uniform(rng, 2.5, 5.0);
    let end_growth = uniform(rng, 0.9, 1.5);
    let end_round = half_w * end_growth * uniform(rng, 0.8, 1.2);
    let attach_z = (height - half_h - 0.002).max(0.5 * height);
    let tangent = Vector::new(tilt.cos(), 0.0, tilt.sin());
    let (u, v) = (Vector::y(), tangent.cross(&Vector::y()));
    let x_start = outer((attach_z + half_h).min(height)) + 0.002;
    let sections: Vec<Section> = domed_stations(handle_len, 0.0, end_round, 6, 18)
        .into_iter()
        .map(|d| {
            let grow = 1.0 + (end_growth - 1.0) * (d / handle_len);
            let f = dome(handle_len - d, end_round);
            let centre = Point::new(x_start, 0.0, attach_z) + tangent * d;
            Section { centre, u, v, a: half_w * grow * f, b: half_h * f.max(0.3), exponent }
        })
        .collect();
    // The first ring lies on the wall's mid-surface, so the handle meets the wall flush.
    let mut rings: Vec<Point> = Vec::with_capacity((sections.len() + 1) * HANDLE_AROUND);
    let mid_wall = |z: f64| outer(z.clamp(corner, height)) - 0.5 * wall;
    for j in 0..HANDLE_AROUND {
        let p = sections[0].point(TAU * j as f64 / HANDLE_AROUND as f64);
        rings.push(Point::new((mid_wall(p.z).powi(2) - p.y * p.y).sqrt(), p.y, p.z));
    }
    for s in &sections {
        for j in 0..HANDLE_AROUND {
            rings.push(s.point(TAU * j as f64 / HANDLE_AROUND as f64));
        }
    }
    let start = Point::new(mid_wall(attach_z), 0.0, attach_z);
    let end = Point::new(x_start, 0.0, attach_z) + tangent * handle_len;
    b.loft(handle, start, HANDLE_AROUND, &rings, end);
    b
}

/// Ring size of the handle.
const HANDLE_AROUND: usize = 20;
