//! Knife: a handle (pound) at −x and a flat blade (cut) toward +x, thin along z, its cutting
//! edge toward −y. Blade outlines range from narrow round-tipped table knives to wide pointed
//! chef's knives.

use super::uniform;
use crate::builder::MeshBuilder;
use crate::profile::Profile;
use crate::tube::{dome, domed_stations, tube, Section};
use affgrasp_core::Affordance;
use affgrasp_geometry::{Point, Vector};
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Points across the blade per side (edge to spine).
const ACROSS: usize = 7;

pub(crate) fn build(rng: &mut ChaCha8Rng) -> MeshBuilder {
    let length = uniform(rng, 0.17, 0.34);
    let handle_len = length * uniform(rng, 0.34, 0.5);
    let blade_len = length - handle_len;
    let hy = uniform(rng, 0.006, 0.013);
    let hz = (hy * uniform(rng, 0.45, 0.9)).max(0.0045);
    let handle_exponent = uniform(rng, 2.0, 4.0);
    let butt_round = uniform(rng, 0.003, 0.012);
    let handle_profile =
        Profile::new(&[(0.0, uniform(rng, 0.9, 1.15)), (0.5 * handle_len, uniform(rng, 0.95, 1.1)), (handle_len, uniform(rng, 0.75, 1.0))]);

    let width = uniform(rng, 0.012, 0.055);
    let spine_y = hy * uniform(rng, -0.2, 0.9);
    let edge_y = spine_y - width;
    let rounded_tip = rng.random_bool(0.35);
    let tip_y = if rounded_tip { spine_y - width * uniform(rng, 0.35, 0.6) } else { spine_y - width * uniform(rng, 0.0, 0.45) };
    let spine_drop_at = uniform(rng, 0.4, 0.9);
    let spine_drop_power = uniform(rng, 1.0, 2.5);
    let belly_at = if rounded_tip { uniform(rng, 0.55, 0.85) } else { uniform(rng, 0.2, 0.75) };
    let spine_t = uniform(rng, 0.0012, 0.0032);
    let grind = uniform(rng, 0.7, 1.6);
    const EDGE_HALF: f64 = 0.0001;

    let mut b = MeshBuilder::new();
    let blade = b.part("blade", Affordance::Cut);
    let handle = b.part("handle", Affordance::Pound);

    // Handle: superellipse sections along x, domed butt, flat front face.
    let sections: Vec<Section> = domed_stations(handle_len, butt_round, 0.0, 5, 14)
        .into_iter()
        .map(|x| {
            let f = handle_profile.eval(x) * dome(x, butt_round);
            Section { centre: Point::new(x, 0.0, 0.0), u: Vector::y(), v: Vector::z(), a: hy * f, b: hz * f, exponent: handle_exponent }
        })
        .collect();
    tube(&mut b, handle, Point::origin(), &sections, Point::new(handle_len, 0.0, 0.0), 20);

    // Blade: lens-shaped sections (edge → spine → edge) from inside the handle to the tip.
    let rise = |xi: f64, start: f64, power: f64| -> f64 {
        if xi <= start {
            0.0
        } else {
            ((xi - start) / (1.0 - start)).powf(power)
        }
    };
    let belly = |xi: f64| -> f64 {
        let s = rise(xi, belly_at, 1.0);
        1.0 - (1.0 - s * s).max(0.0).sqrt()
    };
    let spine_curve = |xi: f64| -> f64 {
        if rounded_tip {
            belly(xi.min(1.0))
        } else {
            rise(xi, spine_drop_at, spine_drop_power)
        }
    };
    // The blade's heel is buried only a few millimetres in the handle, so that hidden blade
    // (cut) surface hardly enters the handle (pound) volume.
    let x0 = handle_len - 0.004;
    let stations = 40;
    let mut rings = Vec::with_capacity(stations * 2 * ACROSS);
    let tip_gap = 0.002 * blade_len.min(0.2) / 0.2;
    for k in 0..stations {
        let xi = k as f64 / stations as f64 * (1.0 - tip_gap / blade_len);
        let x = handle_len + xi * blade_len;
        let x = if k == 0 { x0 } else { x };
        let spine = spine_y + (tip_y - spine_y) * spine_curve(xi);
        let edge = edge_y + (tip_y - edge_y) * belly(xi);
        let half_spine = 0.5 * spine_t * (1.0 - 0.6 * xi);
        let half_t = |u: f64| EDGE_HALF + (half_spine - EDGE_HALF) * u.powf(grind);
        // Counter-clockwise about +x (y toward z): bottom face edge → spine, then top face back.
        for i in 0..ACROSS {
            let u = i as f64 / (ACROSS - 1) as f64;
            rings.push(Point::new(x, edge + (spine - edge) * u, -half_t(u)));
        }
        for i in (0..ACROSS).rev() {
            let u = i as f64 / (ACROSS - 1) as f64;
            rings.push(Point::new(x, edge + (spine - edge) * u, half_t(u)));
        }
    }
    let heel = Point::new(x0, 0.5 * (spine_y + edge_y), 0.0);
    let tip = Point::new(handle_len + blade_len, tip_y, 0.0);
    b.loft(blade, heel, 2 * ACROSS, &rings, tip);
    b
}
