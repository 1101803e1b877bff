//! Mug: a walled body of revolution (pour) opening at +z, and a handle (none) toward +x.

use super::{uniform, AROUND};
use crate::builder::MeshBuilder;
use crate::profile::{steps, Profile};
use crate::revolve::{arc, revolve, upright};
use crate::tube::{tube, xz_path_frame, Section};
use affgrasp_core::Affordance;
use affgrasp_geometry::{Point, Vector};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let height = uniform(rng, 0.07, 0.12);
    let r_bottom = uniform(rng, 0.03, 0.048);
    let r_top = r_bottom * uniform(rng, 0.85, 1.2);
    let bulge = uniform(rng, -0.06, 0.1);
    let r_mid = 0.5 * (r_bottom + r_top) * (1.0 + bulge);
    let wall = uniform(rng, 0.003, 0.006);
    let base = uniform(rng, 0.004, 0.01);
    let foot_round = uniform(rng, 0.002, 0.006);
    let outer = Profile::new(&[(0.0, r_bottom), (0.5 * height, r_mid), (height, r_top)]);

    let mut b = MeshBuilder::new();
    let body = b.part("body", Affordance::Pour);
    let handle = b.part("handle", Affordance::None);

    // Meridian: bottom → foot rounding → outside wall → rounded rim → inside wall → inner floor.
    let mut m: Vec<(f64, f64)> = Vec::new();
    let r0 = outer.eval(foot_round);
    m.extend(steps(0.0, r0 - foot_round, 3).skip(1).map(|r| (r, 0.0)));
    m.extend(arc((r0 - foot_round, foot_round), (foot_round, foot_round), -FRAC_PI_2, 0.0, 4).skip(1));
    let rim_z = height - 0.5 * wall;
    m.extend(steps(foot_round, rim_z, 14).skip(1).map(|z| (outer.eval(z), z)));
    let rim_r = outer.eval(rim_z) - 0.5 * wall;
    m.extend(arc((rim_r, rim_z), (0.5 * wall, 0.5 * wall), 0.0, PI, 6).skip(1));
    let inner_round = (foot_round + 0.002).min(0.5 * (r_bottom - wall));
    let floor_z = base + inner_round;
    m.extend(steps(rim_z, floor_z, 14).skip(1).map(|z| (outer.eval(z) - wall, z)));
    let ri = outer.eval(floor_z) - wall;
    m.extend(arc((ri - inner_round, floor_z), (inner_round, inner_round), 0.0, -FRAC_PI_2, 4).skip(1));
    m.extend(steps(ri - inner_round, 0.0, 3).skip(1).take(2).map(|r| (r, base)));
    revolve(&mut b, body, 0.0, &m, base, AROUND, upright);

    // Handle: a superellipse arc in the xz plane whose ends are sunk into the wall.
    let span = height * uniform(rng, 0.45, 0.78);
    let z_mid = height * uniform(rng, 0.45, 0.6);
    let (z_hi, z_lo) = ((z_mid + 0.5 * span).min(height - 0.012), (z_mid - 0.5 * span).max(0.012));
    let reach_top = uniform(rng, 0.018, 0.04);
    let reach_bottom = reach_top * uniform(rng, 0.7, 1.1);
    let squareness = uniform(rng, 2.0, 5.0);
    let half_width = uniform(rng, 0.004, 0.009);
    let half_depth = uniform(rng, 0.003, 0.0055);
    let section_exponent = uniform(rng, 2.0, 4.0);
    let sink = 0.5 * wall + 0.001;
    let e = 2.0 / squareness;
    let path: Vec<Point> = steps(FRAC_PI_2, -FRAC_PI_2, 28)
        .map(|t| {
            let (s, c) = (f64::sin(t), f64::cos(t));
            let up = 0.5 * (s + 1.0);
            let z = 0.5 * (z_hi + z_lo) + 0.5 * (z_hi - z_lo) * s.signum() * s.abs().powf(e);
            let reach = reach_bottom + (reach_top - reach_bottom) * up;
            let x0 = outer.eval(z) - sink;
            Point::new(x0 + (reach + sink) * c.abs().powf(e), 0.0, z)
        })
        .collect();
    let sections: Vec<Section> = (0..path.len())
        .map(|i| {
            let prev = path[i.saturating_sub(1)];
            let next = path[(i + 1).min(path.len() - 1)];
            let tangent: Vector = (next - prev).normalize();
            let (u, v) = xz_path_frame(tangent);
            Section { centre: path[i], u, v, a: half_width, b: half_depth, exponent: section_exponent }
        })
        .collect();
    tube(&mut b, handle, path[0], &sections, path[path.len() - 1], 16);
    b
}
