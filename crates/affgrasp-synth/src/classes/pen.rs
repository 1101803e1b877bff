//! Pen (poke as a whole): a lying body of revolution along x — ballpoint, marker or pencil —
//! with the writing tip toward +x and, for some pens, a clip.

use super::uniform;
use crate::builder::MeshBuilder;
use crate::profile::{smoothstep, steps, Profile};
use crate::revolve::{along_x, arc, revolve};
use crate::tube::{dome, domed_stations, tube, Section};
use affgrasp_core::Affordance;
use affgrasp_geometry::{Point, Vector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use std::f64::consts::{FRAC_PI_2, PI};

/// Ring size: a multiple of 6, so the corners of a hexagonal barrel are ring points.
const HEX_FRIENDLY_AROUND: usize = 36;

/// The three pen styles.
#[derive(Clone, Copy, PartialEq)]
enum Style {
    Ballpoint,
    Marker,
    Pencil,
}

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let style = match rng.random_range(0..3) {
        0 => Style::Ballpoint,
        1 => Style::Marker,
        _ => Style::Pencil,
    };
    let length = uniform(rng, 0.11, 0.18);
    let radius = match style {
        Style::Ballpoint => uniform(rng, 0.0035, 0.0065),
        Style::Marker => uniform(rng, 0.0055, 0.0098),
        Style::Pencil => uniform(rng, 0.0033, 0.0045),
    };
    let tip_len = match style {
        Style::Ballpoint => uniform(rng, 0.012, 0.028),
        Style::Marker => uniform(rng, 0.008, 0.02),
        Style::Pencil => uniform(rng, 0.015, 0.03),
    };
    let tip_r = match style {
        Style::Ballpoint => uniform(rng, 0.0004, 0.0008),
        Style::Marker => radius * uniform(rng, 0.2, 0.4),
        Style::Pencil => uniform(rng, 0.0003, 0.0007),
    };
    let end_round = radius * uniform(rng, 0.2, 0.85);
    let grip = if style == Style::Pencil { 1.0 } else { uniform(rng, 0.9, 1.1) };
    let taper_end = uniform(rng, 0.92, 1.0);
    let hexagonal = style == Style::Pencil || rng.random_bool(0.15);

    let barrel_end = length - tip_len;
    let grip_start = barrel_end - uniform(rng, 0.015, 0.035);
    let barrel = Profile::new(&[(0.0, radius * taper_end), (0.5 * grip_start, radius), (grip_start, radius)]);
    let radius_at = |x: f64| -> f64 {
        if x <= grip_start {
            barrel.eval(x)
        } else if x <= barrel_end {
            radius * (1.0 + (grip - 1.0) * smoothstep(grip_start, grip_start + 0.004, x))
        } else {
            let s = (x - barrel_end) / tip_len;
            let r_start = radius * grip;
            r_start + (tip_r - r_start) * s.powf(if style == Style::Marker { 0.6 } else { 1.0 })
        }
    };
    // A hexagonal cross-section where the barrel is full size (corners fall on ring points).
    let place = move |r: f64, x: f64, theta: f64| {
        let sector = PI / 3.0;
        let hex = (sector / 2.0).cos() / ((theta.rem_euclid(sector)) - sector / 2.0).cos();
        let k = if hexagonal && x < barrel_end { 1.0 + (hex - 1.0) * smoothstep(0.0, 0.6 * radius, r) } else { 1.0 };
        along_x(r * k, x, theta)
    };

    let mut b = MeshBuilder::new();
    let body = b.part("body", Affordance::Poke);
    // Meridian along x: rounded end cap → barrel → grip → cone → tip.
    let mut m: Vec<(f64, f64)> = Vec::new();
    let r0 = radius_at(end_round);
    m.extend(arc((r0 - end_round, end_round), (end_round, end_round), -FRAC_PI_2, 0.0, 5));
    m.extend(steps(end_round, barrel_end, 24).skip(1).map(|x| (radius_at(x), x)));
    m.extend(steps(barrel_end, length - tip_r, 8).skip(1).map(|x| (radius_at(x), x)));
    m.extend(arc((0.0, length - tip_r), (tip_r, tip_r), 0.0, FRAC_PI_2, 3).skip(1).take(2));
    revolve(&mut b, body, 0.0, &m, length, HEX_FRIENDLY_AROUND, place);

    if style != Style::Pencil && rng.random_bool(0.5) {
        let clip = b.part("clip", Affordance::Poke);
        let clip_len = uniform(rng, 0.03, 0.055).min(0.5 * grip_start);
        let half_w = uniform(rng, 0.0015, 0.003);
        let half_t = uniform(rng, 0.0005, 0.001);
        let x0 = uniform(rng, 0.004, 0.015);
        let top = if hexagonal { radius * (PI / 6.0).cos() } else { radius };
        let z = (top * top - half_w * half_w).max(0.0).sqrt() + 0.4 * half_t;
        let end_r = 1.5 * half_w;
        let sections: Vec<Section> = domed_stations(clip_len, 0.0, end_r, 4, 10)
            .into_iter()
            .map(|x| {
                let f = dome(clip_len - x, end_r);
                Section {
                    centre: Point::new(x0 + x, 0.0, z),
                    u: Vector::y(),
                    v: Vector::z(),
                    a: half_w * f,
                    b: half_t * f.max(0.5),
                    exponent: 4.0,
                }
            })
            .collect();
        tube(&mut b, clip, Point::new(x0, 0.0, z), &sections, Point::new(x0 + clip_len, 0.0, z), 12);
    }
    b
}
