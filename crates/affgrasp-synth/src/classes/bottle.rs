//! Bottle: a body of revolution (pour) with shoulder, neck and lip, open at +z with a bore
//! down through the neck. Some bottles are flattened to an elliptic body (like a mustard or
//! shampoo bottle), round again at the neck.

use super::{uniform, AROUND};
use crate::builder::MeshBuilder;
use crate::profile::{smoothstep, steps, Profile};
use crate::revolve::{arc, revolve};
use affgrasp_core::Affordance;
use affgrasp_geometry::Point;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let height = uniform(rng, 0.12, 0.33);
    let radius = uniform(rng, 0.02, 0.055);
    let aspect = if rng.random_bool(0.35) { uniform(rng, 0.5, 0.9) } else { 1.0 };
    let r_neck = (radius * uniform(rng, 0.25, 0.6)).clamp(0.008, 0.02);
    let lip_h = uniform(rng, 0.004, 0.012);
    let lip_out = uniform(rng, 0.0008, 0.003);
    let wall = uniform(rng, 0.0015, 0.003);
    let foot_round = uniform(rng, 0.003, 0.008).min(0.3 * radius);
    let punt = uniform(rng, 0.0, 0.006);
    let s_shoulder = uniform(rng, 0.4, 0.78);
    let s_neck = (s_shoulder + uniform(rng, 0.08, 0.3)).min(0.93);
    let neck_flare = uniform(rng, 1.0, 1.15);
    let body = Profile::new(&[
        (0.0, radius * uniform(rng, 0.88, 1.0)),
        (0.5 * s_shoulder, radius * uniform(rng, 0.9, 1.05)),
        (s_shoulder, radius),
        (s_neck, r_neck * neck_flare),
        (1.0, r_neck),
    ]);
    let body_top = height - lip_h;
    let outer = |z: f64| body.eval(z / body_top);
    let z_shoulder = s_shoulder * body_top;
    let z_neck = s_neck * body_top;
    let flatten = move |z: f64| aspect + (1.0 - aspect) * smoothstep(z_shoulder, z_neck, z);
    let place = move |r: f64, z: f64, theta: f64| Point::new(r * theta.cos(), r * theta.sin() * flatten(z), z);

    let mut b = MeshBuilder::new();
    let part = b.part("container", Affordance::Pour);
    // Meridian: punted bottom → foot rounding → body → lip bead → rim → bore down the neck.
    let mut m: Vec<(f64, f64)> = Vec::new();
    let r0 = outer(foot_round);
    m.extend(steps(0.0, r0 - foot_round, 3).skip(1).map(|r| (r, punt * (1.0 - r / (r0 - foot_round)))));
    m.extend(arc((r0 - foot_round, foot_round), (foot_round, foot_round), -FRAC_PI_2, 0.0, 4).skip(1));
    m.extend(steps(foot_round, body_top, 30).skip(1).map(|z| (outer(z), z)));
    let bead = r_neck + lip_out;
    m.push((bead, body_top + 0.2 * lip_h));
    m.push((bead, height - 0.5 * wall));
    let rim_r = 0.5 * (bead + r_neck - wall);
    let rim_half = 0.5 * (bead - (r_neck - wall));
    m.extend(arc((rim_r, height - 0.5 * wall), (rim_half, 0.5 * wall), 0.0, PI, 4).skip(1));
    let bore = r_neck - wall;
    let bore_bottom = z_neck.min(height - 0.02);
    m.extend(steps(height - 0.5 * wall, bore_bottom, 6).skip(1).map(|z| (bore, z)));
    m.push((0.5 * bore, bore_bottom));
    revolve(&mut b, part, punt, &m, bore_bottom, AROUND, place);
    b
}
