//! Spoon: an egg-shaped bowl (support), concave side up, toward +x, and a flat handle (poke)
//! toward −x that may rise away from the bowl.

use super::uniform;
use crate::builder::MeshBuilder;
use crate::profile::{steps, Profile};
use crate::revolve::revolve;
use crate::tube::{dome, domed_stations, tube, xz_path_frame, Section};
use affgrasp_core::Affordance;
use affgrasp_geometry::{Point, Vector};
use rand_chacha::ChaCha8Rng;

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let length = uniform(rng, 0.13, 0.23);
    let bowl_len = length * uniform(rng, 0.26, 0.38);
    let half_width = (bowl_len * uniform(rng, 0.3, 0.45)).clamp(0.012, 0.026);
    let front_share = uniform(rng, 0.42, 0.55);
    let (a_front, a_back) = (bowl_len * front_share, bowl_len * (1.0 - front_share));
    let egg = uniform(rng, 0.0, 0.35);
    let depth = uniform(rng, 0.004, 0.012).min(0.4 * half_width);
    let bowl_power = uniform(rng, 1.6, 2.6);
    let shell = uniform(rng, 0.0012, 0.002);

    let neck_x = length - bowl_len + 0.003;
    let centre_x = length - a_front;
    let half_thick = uniform(rng, 0.001, 0.002);
    let end_half_width = uniform(rng, 0.005, 0.014);
    let neck_half_width = uniform(rng, 0.002, 0.004);
    let handle_exponent = uniform(rng, 2.5, 6.0);
    let width_profile = Profile::new(&[
        (0.0, end_half_width),
        (uniform(rng, 0.12, 0.3), end_half_width * uniform(rng, 0.9, 1.1)),
        (uniform(rng, 0.6, 0.8), neck_half_width * uniform(rng, 1.0, 1.6)),
        (1.0, neck_half_width),
    ]);
    let z_neck = -0.5 * shell;
    let z_table = -depth - shell + half_thick;
    let z_end = z_table + uniform(rng, 0.0, 0.022);
    let bend = uniform(rng, 1.0, 2.5);
    let end_round = end_half_width * uniform(rng, 0.6, 1.2);

    let mut b = MeshBuilder::new();
    let bowl = b.part("bowl", Affordance::Support);
    let handle = b.part("handle", Affordance::Poke);

    // Bowl: a shell over an egg-shaped outline; `u` is the outline-normalised radius.
    let place = move |u: f64, z: f64, theta: f64| {
        let (s, c) = theta.sin_cos();
        let a = if c >= 0.0 { a_front } else { a_back };
        let narrow = 1.0 - egg * (-c).max(0.0);
        Point::new(centre_x + u * a * c, u * half_width * narrow * s, z)
    };
    let inner = |u: f64| -depth * (1.0 - u.powf(bowl_power));
    let mut m: Vec<(f64, f64)> = steps(0.0, 1.0, 12).skip(1).map(|u| (u, inner(u) - shell)).collect();
    m.extend(steps(1.0, 0.0, 12).take(12).map(|u| (u, inner(u))));
    revolve(&mut b, bowl, -depth - shell, &m, -depth, 48, place);

    // Handle: flat superellipse sections on a path in the xz plane, domed at the free end.
    let path_z = |x: f64| z_neck + (z_end - z_neck) * (1.0 - x / neck_x).clamp(0.0, 1.0).powf(bend);
    let sections: Vec<Section> = domed_stations(neck_x, end_round, 0.0, 6, 26)
        .into_iter()
        .map(|x| {
            let f = dome(x, end_round);
            let h = 1e-4;
            let tangent: Vector = Vector::new(2.0 * h, 0.0, path_z(x + h) - path_z(x - h)).normalize();
            let (u, v) = xz_path_frame(tangent);
            Section {
                centre: Point::new(x, 0.0, path_z(x)),
                u,
                v,
                a: width_profile.eval(x / neck_x) * f,
                b: half_thick * f.max(0.4),
                exponent: handle_exponent,
            }
        })
        .collect();
    tube(&mut b, handle, Point::new(0.0, 0.0, z_end), &sections, Point::new(neck_x, 0.0, z_neck), 16);
    b
}
