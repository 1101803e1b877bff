//! Hammer, lying on its side: a handle (none) along x from −x, and a head (pound) at +x whose
//! long axis runs along y with the striking face toward +y. The back of the head is a claw,
//! a ball peen, a cross peen or a second face (mallet).

use super::uniform;
use crate::builder::MeshBuilder;
use crate::profile::{smoothstep, Profile};
use crate::tube::{dome, domed_stations, tube, Section};
use affgrasp_core::Affordance;
use affgrasp_geometry::{Point, Vector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// The back ends of a head.
#[derive(Clone, Copy, PartialEq)]
enum Back {
    Claw,
    BallPeen,
    CrossPeen,
    Mallet,
}

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let length = uniform(rng, 0.15, 0.4);
    let head_len = (length * uniform(rng, 0.35, 0.75)).clamp(0.075, 0.2);
    // Head half-sizes across its long axis scale with its length (a long head is a heavy one).
    let ax = (head_len * uniform(rng, 0.08, 0.14)).clamp(0.008, 0.022);
    let hy = uniform(rng, 0.008, 0.016);
    let hz = hy * uniform(rng, 0.55, 0.85);
    let az = (head_len * uniform(rng, 0.08, 0.14)).clamp(0.008, 0.022).max(1.2 * hz);
    let handle_exponent = uniform(rng, 2.0, 3.2);
    let head_exponent = uniform(rng, 2.0, 4.5);
    let back = match rng.random_range(0..4) {
        0 => Back::Claw,
        1 => Back::BallPeen,
        2 => Back::CrossPeen,
        _ => Back::Mallet,
    };

    let head_x = length - ax;
    // The handle ends inside the head, just past the head's −x side (a short hidden overlap).
    let handle_end = head_x - 0.6 * ax;
    let butt_round = uniform(rng, 0.002, 0.008);
    let handle_profile = Profile::new(&[
        (0.0, uniform(rng, 1.0, 1.3)),
        (0.15, 1.0),
        (uniform(rng, 0.45, 0.65), uniform(rng, 0.85, 1.0)),
        (0.9, uniform(rng, 0.65, 0.9)),
        (1.0, uniform(rng, 0.7, 0.95)),
    ]);

    let mut b = MeshBuilder::new();
    let head = b.part("head", Affordance::Pound);
    let handle = b.part("handle", Affordance::None);

    let sections: Vec<Section> = domed_stations(handle_end, butt_round, 0.0, 5, 26)
        .into_iter()
        .map(|x| {
            let f = handle_profile.eval(x / handle_end) * dome(x, butt_round).max(0.3);
            Section { centre: Point::new(x, 0.0, 0.0), u: Vector::y(), v: Vector::z(), a: hy * f, b: hz * f, exponent: handle_exponent }
        })
        .collect();
    tube(&mut b, handle, Point::origin(), &sections, Point::new(handle_end, 0.0, 0.0), 16);

    // Head stations along y, from the back (−y) to the striking face (+y).
    let face_y = head_len * uniform(rng, 0.4, 0.55);
    let back_y = face_y - head_len;
    let face_neck = uniform(rng, 0.8, 1.0);
    let face_size = uniform(rng, 0.95, 1.15);
    let chamfer = uniform(rng, 0.08, 0.15);
    let curl = if back == Back::Claw { -(head_len - face_y) * uniform(rng, 0.25, 0.8) } else { 0.0 };
    let ball = uniform(rng, 0.8, 1.0) * ax.max(az);
    let ball_neck = uniform(rng, 0.45, 0.7);
    let back_len = -back_y;
    let back_round = if back == Back::BallPeen { ball.min(0.45 * back_len) } else { 0.0 };
    let face_round_exponent = if rng.random_bool(0.5) { 2.0 } else { head_exponent };
    let stations = domed_stations(head_len, back_round, 0.0, 6, 30);
    let head_sections: Vec<Section> = stations
        .into_iter()
        .map(|t| {
            let y = back_y + t;
            // (x scale, z scale, x offset, exponent) of the section at y.
            let (sx, sz, dx, e) = if y >= 0.0 {
                let s = y / face_y;
                let neck = 1.0 + (face_neck - 1.0) * (4.0 * s * (1.0 - s)).min(1.0) * smoothstep(0.0, 0.3, s);
                let size = 1.0 + (face_size - 1.0) * smoothstep(0.5, 0.9, s);
                let bevel = 1.0 - chamfer * smoothstep(1.0 - 0.12, 1.0, s);
                let k = neck * size * bevel;
                let e = head_exponent + (face_round_exponent - head_exponent) * smoothstep(0.3, 0.8, s);
                (k, k, 0.0, e)
            } else {
                let s = -y / back_len;
                match back {
                    Back::Claw => (1.0 - 0.85 * smoothstep(0.0, 1.0, s), 1.0 - 0.25 * s, curl * s * s, head_exponent),
                    Back::CrossPeen => (1.0 - 0.8 * smoothstep(0.1, 1.0, s), 1.0 + 0.1 * s, 0.0, head_exponent),
                    Back::Mallet => {
                        let bevel = 1.0 - chamfer * smoothstep(1.0 - 0.12, 1.0, s);
                        (bevel, bevel, 0.0, head_exponent)
                    }
                    Back::BallPeen => {
                        // A sphere of radius `ball` centred `back_round` from the end, on a neck.
                        let q = (t - back_round) / back_round;
                        let sphere = if q.abs() < 1.0 { ball * (1.0 - q * q).sqrt() } else { 0.0 };
                        let neck = 1.0 + (ball_neck - 1.0) * smoothstep(0.1, 0.5, s);
                        let (sx, sz) =
                            if t < back_round { (sphere / ax, sphere / az) } else { (neck.max(sphere / ax), neck.max(sphere / az)) };
                        let e = head_exponent + (2.0 - head_exponent) * smoothstep(0.3, 0.7, s);
                        (sx, sz, 0.0, e)
                    }
                }
            };
            Section { centre: Point::new(head_x + dx, y, 0.0), u: Vector::z(), v: Vector::x(), a: az * sz, b: ax * sx, exponent: e }
        })
        .collect();
    let back_apex = if back == Back::BallPeen { Point::new(head_x, back_y, 0.0) } else { head_sections[0].centre };
    tube(&mut b, head, back_apex, &head_sections, Point::new(head_x, face_y, 0.0), 20);
    b
}
