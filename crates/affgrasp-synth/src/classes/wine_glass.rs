//! Wine glass: a walled bowl of revolution (pour) opening at +z, on a stem and a foot (none).

use super::{uniform, AROUND};
use crate::builder::MeshBuilder;
use crate::profile::{smoothstep, steps, Profile};
use crate::revolve::{arc, revolve, upright};
use affgrasp_core::Affordance;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let height = uniform(rng, 0.12, 0.25);
    let bowl_h = height * uniform(rng, 0.4, 0.62);
    let r_widest = uniform(rng, 0.025, 0.05).min(0.45 * bowl_h + 0.01);
    let rim_ratio = uniform(rng, 0.65, 1.05);
    let s_widest = uniform(rng, 0.3, 0.75);
    let conical = rng.random_bool(0.2);
    let cone_power = uniform(rng, 0.75, 1.25);
    let wall = uniform(rng, 0.0015, 0.003);
    let bowl_floor = uniform(rng, 0.004, 0.012);
    let r_foot = uniform(rng, 0.025, 0.045);
    let foot_t = uniform(rng, 0.0025, 0.006);
    let r_stem = uniform(rng, 0.0028, 0.0055);
    let knop = if rng.random_bool(0.4) { uniform(rng, 1.3, 2.0) } else { 1.0 };
    let knop_at = uniform(rng, 0.2, 0.8);

    let z_bowl = height - bowl_h;
    let r_neck = 1.5 * r_stem;
    let r_rim = r_widest * rim_ratio;
    // Outer bowl radius at fraction s ∈ [0, 1] of the bowl height.
    let outer_s = move |s: f64| -> f64 {
        let r = if conical {
            r_rim * s.powf(cone_power)
        } else if s < s_widest {
            let q = 1.0 - s / s_widest;
            r_widest * (1.0 - q * q).max(0.0).sqrt()
        } else {
            r_widest + (r_rim - r_widest) * smoothstep(s_widest, 1.0, s)
        };
        r.max(r_neck)
    };
    let outer = move |z: f64| outer_s((z - z_bowl) / bowl_h);

    let mut b = MeshBuilder::new();
    let bowl = b.part("bowl", Affordance::Pour);
    let stem = b.part("stem", Affordance::None);
    let foot = b.part("foot", Affordance::None);

    // Bowl meridian: bottom pole → outside (cosine spacing: dense near the round bottom) →
    // rim → inside, down to a flat inner floor.
    let mut m: Vec<(f64, f64)> = vec![(r_neck, z_bowl)];
    let rim_z = height - 0.5 * wall;
    m.extend(steps(0.0, 1.0, 22).skip(1).map(|t| z_bowl + (rim_z - z_bowl) * (1.0 - (FRAC_PI_2 * t).cos())).map(|z| (outer(z), z)));
    let rim_r = outer(rim_z) - 0.5 * wall;
    m.extend(arc((rim_r, rim_z), (0.5 * wall, 0.5 * wall), 0.0, PI, 5).skip(1));
    let floor_z = z_bowl + bowl_floor;
    let inside: Vec<(f64, f64)> =
        steps(rim_z, floor_z, 22).skip(1).map(|z| (outer(z) - wall, z)).filter(|&(r, _)| r > 0.6 * r_neck).collect();
    let inner_floor = inside.last().map_or(floor_z, |p| p.1);
    m.extend(inside);
    revolve(&mut b, bowl, z_bowl, &m, inner_floor, AROUND, upright);

    // Stem: from inside the foot to inside the bowl's solid bottom, with an optional knop.
    let stem_lo = 0.5 * foot_t;
    let stem_hi = z_bowl + 0.5 * bowl_floor;
    let knop_z = foot_t + (z_bowl - foot_t) * knop_at;
    let knop_half = 0.12 * (z_bowl - foot_t);
    let stem_profile = Profile::new(&[
        (stem_lo, r_stem * 1.25),
        (knop_z - knop_half, r_stem),
        (knop_z, r_stem * knop),
        (knop_z + knop_half, r_stem),
        (stem_hi, r_stem * 1.2),
    ]);
    let m: Vec<(f64, f64)> = steps(stem_lo, stem_hi, 16).map(|z| (stem_profile.eval(z), z)).collect();
    revolve(&mut b, stem, stem_lo, &m, stem_hi, 20, upright);

    // Foot: a low cone with a rounded edge.
    let edge = 0.45 * foot_t;
    let m: Vec<(f64, f64)> = [(0.5 * r_foot, 0.0), (r_foot - edge, 0.0)]
        .into_iter()
        .chain(arc((r_foot - edge, edge), (edge, edge), -FRAC_PI_2, FRAC_PI_2, 4).skip(1))
        .chain([(0.6 * r_foot, 0.6 * foot_t + edge), (2.2 * r_stem, foot_t + edge), (1.4 * r_stem, foot_t + 1.5 * edge)])
        .collect();
    revolve(&mut b, foot, 0.0, &m, foot_t + 1.5 * edge, AROUND, upright);
    b
}
