//! Can: a closed cylinder (pour) with rolled chimes, recessed lids, optional wall beads and an
//! optional beverage-can neck.

use super::{uniform, AROUND};
use crate::builder::MeshBuilder;
use crate::profile::{smoothstep, steps};
use crate::revolve::{revolve, upright};
use affgrasp_core::Affordance;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let diameter = uniform(rng, 0.05, 0.105);
    let height = (diameter * uniform(rng, 0.45, 2.4)).clamp(0.04, 0.19);
    let radius = 0.5 * diameter;
    let chime = uniform(rng, 0.0015, 0.004);
    let recess_bottom = uniform(rng, 0.001, 0.005);
    let recess_top = uniform(rng, 0.001, 0.005);
    // Beads are about 1–2 cm apart, as on food cans.
    let max_beads = ((0.7 * height / 0.012) as u32).clamp(1, 8);
    let beads = if rng.random_bool(0.5) { rng.random_range(1..=max_beads) } else { 0 };
    let bead_depth = uniform(rng, 0.0004, 0.0012);
    let (neck_len, neck_ratio) =
        if rng.random_bool(0.35) { (height * uniform(rng, 0.06, 0.14), uniform(rng, 0.8, 0.93)) } else { (0.0, 1.0) };
    let r_top = radius * neck_ratio;
    let bead_lo = 0.15 * height;
    let bead_hi = height - neck_len - 0.15 * height;
    let wall_r = |z: f64| {
        let neck = if neck_len > 0.0 { smoothstep(height - chime - neck_len, height - chime, z) } else { 0.0 };
        let mut r = radius + (r_top - radius) * neck;
        if beads > 0 && z > bead_lo && z < bead_hi {
            let phase = (z - bead_lo) / (bead_hi - bead_lo) * beads as f64;
            r -= bead_depth * (PI * phase).sin().powi(2);
        }
        r
    };

    let mut b = MeshBuilder::new();
    let body = b.part("container", Affordance::Pour);
    // Meridian: recessed bottom panel → bottom chime → wall → top chime → recessed lid.
    let mut m: Vec<(f64, f64)> = Vec::new();
    m.extend(steps(0.0, radius - 2.0 * chime, 3).skip(1).map(|r| (r, recess_bottom)));
    m.push((radius - 1.5 * chime, 0.0));
    m.push((radius - 0.5 * chime, 0.0));
    let wall_samples = 24 + 4 * beads as usize;
    m.extend(steps(chime, height - chime, wall_samples).map(|z| (wall_r(z), z)));
    m.push((r_top - 0.4 * chime, height));
    m.push((r_top - 1.2 * chime, height));
    m.push((r_top - 1.8 * chime, height - recess_top));
    m.extend(steps(r_top - 1.8 * chime, 0.0, 3).skip(1).take(2).map(|r| (r, height - recess_top)));
    revolve(&mut b, body, recess_bottom, &m, height - recess_top, AROUND, upright);
    b
}
