//! Screwdriver: a fluted handle of revolution (pound) at −x and a shank (poke) toward +x that
//! ends in a flat, cross (cone) or hex tip.

use super::{uniform, AROUND};
use crate::builder::MeshBuilder;
use crate::profile::{smoothstep, steps, Profile};
use crate::revolve::{along_x, arc, revolve};
use affgrasp_core::Affordance;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

/// The tip styles.
#[derive(Clone, Copy, PartialEq)]
enum Tip {
    Flat,
    Cross,
    Hex,
}

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let length = uniform(rng, 0.1, 0.32);
    let handle_r = uniform(rng, 0.009, 0.02);
    let handle_len = (length * uniform(rng, 0.38, 0.55)).clamp(0.05, 0.13);
    let flutes = rng.random_range(3..=8) as f64;
    let flute_depth = if rng.random_bool(0.8) { uniform(rng, 0.03, 0.12) } else { 0.0 };
    let butt_round = handle_r * uniform(rng, 0.3, 0.75);
    let front_r = handle_r * uniform(rng, 0.55, 0.85);
    let shank_r = uniform(rng, 0.0015, 0.0045).min(0.4 * front_r);
    let tip = match rng.random_range(0..3) {
        0 => Tip::Flat,
        1 => Tip::Cross,
        _ => Tip::Hex,
    };
    let tip_len = uniform(rng, 0.006, 0.016);

    let handle_profile = Profile::new(&[
        (0.0, handle_r * uniform(rng, 0.85, 1.0)),
        (handle_len * uniform(rng, 0.25, 0.45), handle_r * uniform(rng, 1.0, 1.1)),
        (handle_len * 0.75, handle_r),
        (handle_len * 0.92, front_r),
        (handle_len, front_r * 0.9),
    ]);
    let flute_end = 0.8 * handle_len;
    let handle_place = move |r: f64, x: f64, theta: f64| {
        let fade = smoothstep(0.1 * handle_len, 0.2 * handle_len, x) * (1.0 - smoothstep(flute_end - 0.1 * handle_len, flute_end, x));
        let groove = flute_depth * fade * (0.5 + 0.5 * (flutes * theta).cos()).powi(4) * smoothstep(0.5 * handle_r, handle_r, r);
        along_x(r * (1.0 - groove), x, theta)
    };

    let mut b = MeshBuilder::new();
    let handle = b.part("handle", Affordance::Pound);
    let shank = b.part("shank", Affordance::Poke);

    // Handle meridian along x: domed butt → body → tapered front face.
    let r0 = handle_profile.eval(butt_round);
    let mut m: Vec<(f64, f64)> = arc((r0 - butt_round, butt_round), (butt_round, butt_round), -FRAC_PI_2, 0.0, 6).collect();
    m.extend(steps(butt_round, handle_len, 30).skip(1).map(|x| (handle_profile.eval(x), x)));
    m.push((0.5 * front_r, handle_len));
    revolve(&mut b, handle, 0.0, &m, handle_len, AROUND, handle_place);

    // Shank: from just inside the handle's front face to the tip. The buried length is kept
    // short so that hidden shank (poke) surface hardly enters the handle (pound) volume.
    let shank_start = handle_len - BURIED.min(0.3 * handle_len);
    let tip_start = length - tip_len;
    let tip_profile = move |x: f64| -> f64 {
        let s = ((x - tip_start) / tip_len).clamp(0.0, 1.0);
        match tip {
            Tip::Cross => shank_r * (1.0 - 0.85 * s.powf(0.8)),
            Tip::Flat | Tip::Hex => shank_r,
        }
    };
    let shank_place = move |r: f64, x: f64, theta: f64| {
        let s = ((x - tip_start) / tip_len).clamp(0.0, 1.0);
        let p = along_x(r, x, theta);
        match tip {
            Tip::Flat => {
                let flat = smoothstep(0.0, 1.0, s);
                affgrasp_geometry::Point::new(p.x, p.y * (1.0 + 0.35 * flat), p.z * (1.0 - 0.7 * flat))
            }
            Tip::Hex => {
                let sector = PI / 3.0;
                let hex = (sector / 2.0).cos() / ((theta.rem_euclid(sector)) - sector / 2.0).cos();
                along_x(r * (1.0 + (hex - 1.0) * smoothstep(tip_start - 0.01, tip_start, x)), x, theta)
            }
            Tip::Cross => p,
        }
    };
    let mut m: Vec<(f64, f64)> = vec![(shank_r, shank_start)];
    m.extend(steps(shank_start, tip_start, 6).skip(1).map(|x| (shank_r, x)));
    m.extend(steps(tip_start, length, 8).skip(1).map(|x| (tip_profile(x), x)));
    revolve(&mut b, shank, shank_start, &m, length, SHANK_AROUND, shank_place);
    b
}

/// How far the shank reaches into the handle.
const BURIED: f64 = 0.01;

/// Ring size of the shank: a multiple of 6 so that hex tips have their corners on ring points.
const SHANK_AROUND: usize = 24;
