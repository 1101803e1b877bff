//! Palm axes for three target contacts, from the SDH's mirror symmetry.
//!
//! Every SDH finger flexes in a plane that contains the palm z axis. The thumb's is the palm xz
//! plane, and the flexion planes of fingers 1 and 2 are mirror images of each other in it at every
//! swivel. A pad contact and its normal lie in their finger's plane, so a hand that touches the
//! targets exactly (points `p_i`, normals `n_i`, thumb `T`) satisfies:
//!
//! * the thumb plane passes through `p_T` and contains `n_T`: its unit normal (palm ±y) is
//!   `y(α) = cos α u + sin α v` for an orthonormal basis `(u, v)` of the plane ⟂ `n_T`;
//! * finger 2's plane holds the normal line `L_2 = {p_2 + t n_2}` and the mirror image `M_y(L_1)`
//!   of finger 1's (`M_y` the reflection in the thumb plane), so those two lines are coplanar:
//!   `h(α) = det(M_y n_1, M_y p_1 − p_2, n_2) = 0`;
//! * the palm z axis lies in the thumb plane and in that common plane: `z ∥ y × N`, `N` the common
//!   plane's normal.
//!
//! `M_y` is quadratic in `y` and the same for `±y`, so `h` is a trigonometric polynomial of degree
//! 2 in `θ = 2α`: five samples give it exactly, and its (at most four) roots are bracketed by a
//! scan and polished by safeguarded Newton steps. Every root yields palm axes up to the signs of
//! y and z, which the caller settles (swivel range, finger heights). Targets that no hand pose
//! reaches exactly give `h` without a root near the best pose; its near-zero minima are offered
//! too. Where the contacts are mirror-symmetric themselves (`M_y(L_1) = L_2`) the common plane is
//! undetermined, and the caller searches the whole thumb plane for the palm axis.

use nalgebra::Vector3;
use std::f64::consts::PI;

/// One hypothesis for the palm axes (each up to sign) and finger 2's flexion plane.
#[derive(Debug, Clone, Copy)]
pub(super) struct PalmPlanes {
    /// Unit normal of the thumb's flexion plane: palm ±y.
    pub thumb_plane_normal: Vector3<f64>,
    /// Unit palm ±z, in the thumb plane.
    pub palm_axis: Vector3<f64>,
    /// Unit normal of finger 2's flexion plane where the targets fix it (it sets the swivel).
    pub finger_two_plane_normal: Option<Vector3<f64>>,
    /// How well `palm_axis` is known.
    pub axis: AxisKnowledge,
}

/// How well a hypothesis knows the palm axis within the thumb plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum AxisKnowledge {
    /// Given by the targets (up to sign).
    Known,
    /// Ill-determined (finger 2's plane nearly parallel to the thumb's, as at small swivels, or
    /// its normal from a near-degenerate cross product): search around it.
    Rough,
    /// Not fixed by the planes at all (mirror-symmetric contacts): search the whole thumb plane.
    Anywhere,
}

/// Samples of `h` scanned for roots and minima over `θ ∈ [0, 2π)` (9° apart).
const SCAN: usize = 40;
/// A minimum of `|h|` at most this fraction of `h`'s coefficient scale counts as a near root.
const NEAR_ROOT: f64 = 0.05;
/// Below this length (unit normals, so dimensionless) finger 2's plane counts as undetermined by
/// the targets, and a search of the whole thumb plane for the palm axis is offered as well.
const SYMMETRIC_CONTACTS: f64 = 0.05;
/// Thumb planes tried where `h` vanishes identically (every 15°).
const SPREAD: usize = 12;
/// Below this sine of the angle between finger 2's plane and the thumb's, the palm axis (their
/// intersection) is ill-determined by the planes and searched for.
const NEARLY_PARALLEL: f64 = 0.3;
/// Below this length of the cross product giving the common plane's normal (sine of the angle
/// between the two unit vectors crossed), a small error in the thumb plane's angle turns that
/// normal far, so the palm axis is searched for as well.
const ILL_CONDITIONED: f64 = 0.3;
/// Two common-plane normals this close (radians between the palm axes they give) count as one.
const SAME_AXIS: f64 = 0.05;

/// The coplanarity equation in `θ = 2α`: `h(θ) = a₀ + a₁ cos θ + b₁ sin θ + a₂ cos 2θ + b₂ sin 2θ`.
#[derive(Debug, Clone, Copy)]
struct MirrorEquation {
    coefficients: [f64; 5],
}

impl MirrorEquation {
    /// The exact interpolant of five equispaced samples.
    fn from_samples(samples: &[f64; 5]) -> Self {
        let mut c = [0.0; 5];
        for (k, h) in samples.iter().enumerate() {
            let (s1, c1) = (2.0 * PI * k as f64 / 5.0).sin_cos();
            let (s2, c2) = (2.0 * s1 * c1, c1 * c1 - s1 * s1);
            c[0] += h / 5.0;
            c[1] += 0.4 * h * c1;
            c[2] += 0.4 * h * s1;
            c[3] += 0.4 * h * c2;
            c[4] += 0.4 * h * s2;
        }
        MirrorEquation { coefficients: c }
    }

    fn scale(&self) -> f64 {
        self.coefficients.iter().map(|c| c.abs()).sum()
    }

    /// `(h, h′, h″)` at `θ`.
    fn evaluate(&self, theta: f64) -> [f64; 3] {
        let [a0, a1, b1, a2, b2] = self.coefficients;
        let (s1, c1) = theta.sin_cos();
        let (s2, c2) = (2.0 * s1 * c1, c1 * c1 - s1 * s1);
        [
            a0 + a1 * c1 + b1 * s1 + a2 * c2 + b2 * s2,
            -a1 * s1 + b1 * c1 - 2.0 * a2 * s2 + 2.0 * b2 * c2,
            -a1 * c1 - b1 * s1 - 4.0 * a2 * c2 - 4.0 * b2 * s2,
        ]
    }

    /// The roots of `h` and its near-zero minima of `|h|`, in `[0, 2π)`, each reported once
    /// (at most four of each: a degree-2 trigonometric polynomial has at most four zeros); the
    /// smallest minimum of `|h|` where there is neither.
    fn near_roots(&self, mut visit: impl FnMut(f64)) {
        let step = 2.0 * PI / SCAN as f64;
        let (sin_step, cos_step) = step.sin_cos();
        let [a0, a1, b1, a2, b2] = self.coefficients;
        let mut values = [0.0; SCAN];
        let (mut s, mut c) = (0.0f64, 1.0f64);
        for value in &mut values {
            *value = a0 + a1 * c + b1 * s + a2 * (c * c - s * s) + b2 * (2.0 * s * c);
            (s, c) = (s * cos_step + c * sin_step, c * cos_step - s * sin_step);
        }
        let threshold = NEAR_ROOT * self.scale();
        let reported = std::cell::Cell::new(false);
        let mut visit = |theta: f64| {
            reported.set(true);
            visit(theta);
        };
        for k in 0..SCAN {
            let (before, here, after) = (values[(k + SCAN - 1) % SCAN], values[k], values[(k + 1) % SCAN]);
            let theta = step * k as f64;
            if here == 0.0 {
                visit(theta);
            } else if here * after < 0.0 {
                visit(polish(
                    |t| {
                        let [h, d1, _] = self.evaluate(t);
                        [h, d1]
                    },
                    theta,
                    theta + step,
                ));
            } else if here.abs() <= before.abs() && here.abs() < after.abs() && here * before > 0.0 && here.abs() <= threshold {
                // A minimum of |h| without a sign change: polish the extremum h′ = 0.
                let extremum = polish(
                    |t| {
                        let [_, d1, d2] = self.evaluate(t);
                        [d1, d2]
                    },
                    theta - step,
                    theta + step,
                );
                let value = self.evaluate(extremum)[0];
                if value * here < 0.0 && value.abs() > 1e-12 * self.scale() {
                    // Two roots closer than the scan spacing, on either side of the extremum.
                    let root_function = |t: f64| {
                        let [h, d1, _] = self.evaluate(t);
                        [h, d1]
                    };
                    visit(polish(root_function, theta - step, extremum));
                    visit(polish(root_function, extremum, theta + step));
                } else if value.abs() <= threshold {
                    visit(extremum);
                }
            }
        }
        if !reported.get() {
            let k = (0..SCAN).min_by(|&a, &b| values[a].abs().total_cmp(&values[b].abs())).unwrap_or(0);
            let theta = step * k as f64;
            visit(polish(
                |t| {
                    let [_, d1, d2] = self.evaluate(t);
                    [d1, d2]
                },
                theta - step,
                theta + step,
            ));
        }
    }
}

/// A zero of `f` (returning value and derivative) bracketed by `[lo, hi]`: Newton steps, with
/// bisection whenever a step would leave the shrinking bracket.
fn polish(f: impl Fn(f64) -> [f64; 2], mut lo: f64, mut hi: f64) -> f64 {
    const ITERATIONS: usize = 40;
    const RESOLUTION: f64 = 1e-14;
    let lo_sign = f(lo)[0].signum();
    let mut t = 0.5 * (lo + hi);
    for _ in 0..ITERATIONS {
        let [value, slope] = f(t);
        if value == 0.0 {
            return t;
        }
        if value.signum() == lo_sign {
            lo = t;
        } else {
            hi = t;
        }
        let newton = t - value / slope;
        let next = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        let moved = (next - t).abs();
        t = next;
        if moved < RESOLUTION || hi - lo < RESOLUTION {
            break;
        }
    }
    t
}

/// A unit vector perpendicular to `v` (non-zero).
fn any_perpendicular(v: &Vector3<f64>) -> Vector3<f64> {
    let helper = if v.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    v.cross(&helper).normalize()
}

/// The reflection in the plane through `origin` with unit normal `y`.
fn reflect_point(p: &Vector3<f64>, origin: &Vector3<f64>, y: &Vector3<f64>) -> Vector3<f64> {
    p - y * (2.0 * (p - origin).dot(y))
}

fn reflect_direction(v: &Vector3<f64>, y: &Vector3<f64>) -> Vector3<f64> {
    v - y * (2.0 * v.dot(y))
}

/// Offers every palm-axes hypothesis under which a hand could touch the targets
/// (`[finger 1, finger 2, thumb]`, normals outward from the object, unit) exactly; see the module
/// documentation. Allocation-free.
pub(super) fn exact_hypotheses(positions: &[Vector3<f64>; 3], normals: &[Vector3<f64>; 3], mut visit: impl FnMut(&PalmPlanes)) {
    let [p1, p2, pt] = positions;
    let [n1, n2, nt] = normals;
    let u = any_perpendicular(nt);
    let v = nt.cross(&u);
    let thumb_plane_normal = |theta: f64| {
        let (s, c) = (0.5 * theta).sin_cos();
        u * c + v * s
    };
    let coplanarity = |y: &Vector3<f64>| {
        let mirrored_direction = reflect_direction(n1, y);
        let offset = reflect_point(p1, pt, y) - p2;
        mirrored_direction.cross(&offset).dot(n2)
    };
    let samples: [f64; 5] = std::array::from_fn(|k| coplanarity(&thumb_plane_normal(2.0 * PI * k as f64 / 5.0)));
    let equation = MirrorEquation::from_samples(&samples);
    let mut offer = |theta: f64| {
        let y = thumb_plane_normal(theta);
        let from_normals = reflect_direction(n1, &y).cross(n2);
        let offset = reflect_point(p1, pt, &y) - p2;
        // Mirrored contacts closer than this (metres) say nothing about the plane's direction.
        const COINCIDENT: f64 = 1e-6;
        let from_points = if offset.norm() > COINCIDENT { offset.normalize().cross(n2) } else { Vector3::zeros() };
        // Both normals are the common plane's for exact contacts; where both are well-conditioned
        // and still disagree, the root is (near-)double and both palm axes are only rough. An
        // ill-conditioned normal centres a search at most, and does not set the swivel.
        let candidates = [from_normals, from_points].map(|normal| {
            let magnitude = normal.norm();
            let normal = normal / magnitude.max(1e-300);
            let axis = y.cross(&normal);
            let sine = axis.norm();
            (magnitude > 1e-12 && sine > 1e-9).then(|| (normal, magnitude >= ILL_CONDITIONED, axis / sine, sine))
        });
        let [first, second] = candidates;
        let disagree = match (first, second) {
            (Some((_, true, a, _)), Some((_, true, b, _))) => a.cross(&b).norm() >= SAME_AXIS,
            _ => false,
        };
        let primary = match (first, second) {
            (Some(a), Some(b)) => Some(if b.1 && !a.1 { b } else { a }),
            (a, b) => a.or(b),
        };
        if let Some((normal, reliable, axis, sine)) = primary {
            let known = reliable && sine >= NEARLY_PARALLEL && !disagree;
            visit(&PalmPlanes {
                thumb_plane_normal: y,
                palm_axis: axis,
                finger_two_plane_normal: reliable.then_some(normal),
                axis: if known { AxisKnowledge::Known } else { AxisKnowledge::Rough },
            });
        }
        if disagree {
            let other = if primary.map(|p| p.2) == first.map(|f| f.2) { second } else { first };
            if let Some((normal, _, axis, _)) = other {
                visit(&PalmPlanes {
                    thumb_plane_normal: y,
                    palm_axis: axis,
                    finger_two_plane_normal: Some(normal),
                    axis: AxisKnowledge::Rough,
                });
            }
        }
        if from_normals.norm().max(from_points.norm()) < SYMMETRIC_CONTACTS {
            visit(&PalmPlanes {
                thumb_plane_normal: y,
                palm_axis: any_perpendicular(&y),
                finger_two_plane_normal: None,
                axis: AxisKnowledge::Anywhere,
            });
        }
    };
    if equation.scale() <= 1e-12 {
        // h vanishes for every thumb plane (e.g. all normals parallel): spread the thumb plane too.
        for k in 0..SPREAD {
            offer(2.0 * PI * k as f64 / SPREAD as f64);
        }
    } else {
        equation.near_roots(&mut offer);
    }
}

/// Palm z directions of [`scanned_hypotheses`], on a hemisphere (mean spacing ≈ 18°; the caller
/// tries both signs).
const SCANNED_AXES: usize = 32;

/// Palm axes spread over all orientations, for targets no hand reaches exactly (noisy or
/// unreachable contacts move the roots of `h` far from the best fit): palm ±z on a Fibonacci
/// hemisphere, the thumb plane through each and the thumb target's normal `thumb_normal` (unit).
pub(super) fn scanned_hypotheses(thumb_normal: &Vector3<f64>, mut visit: impl FnMut(&PalmPlanes)) {
    let golden = PI * (3.0 - 5f64.sqrt());
    for i in 0..SCANNED_AXES {
        let z = 1.0 - (i as f64 + 0.5) / SCANNED_AXES as f64;
        let r = (1.0 - z * z).sqrt();
        let (s, c) = (golden * i as f64).sin_cos();
        let axis = Vector3::new(r * c, r * s, z);
        let normal = axis.cross(thumb_normal);
        let thumb_plane_normal = if normal.norm() > 1e-6 { normal.normalize() } else { any_perpendicular(&axis) };
        visit(&PalmPlanes { thumb_plane_normal, palm_axis: axis, finger_two_plane_normal: None, axis: AxisKnowledge::Known });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn five_samples_reproduce_the_trigonometric_polynomial() {
        let truth = |t: f64| 0.3 - 1.2 * t.cos() + 0.5 * t.sin() + 0.7 * (2.0 * t).cos() - 0.1 * (2.0 * t).sin();
        let samples: [f64; 5] = std::array::from_fn(|k| truth(2.0 * PI * k as f64 / 5.0));
        let equation = MirrorEquation::from_samples(&samples);
        for t in [0.1, 1.0, 2.5, 4.0, 6.0] {
            assert!((equation.evaluate(t)[0] - truth(t)).abs() < 1e-12);
        }
    }

    #[test]
    fn splits_two_roots_closer_than_the_scan_spacing() {
        // (θ − 1)² − 0.03² in cosine form: 1 − cos(θ − 1) − 0.00045 has roots ≈ 1 ± 0.03, both
        // inside one 9° scan step.
        let (s, c) = 1.0f64.sin_cos();
        let equation = MirrorEquation { coefficients: [1.0 - 0.00045, -c, -s, 0.0, 0.0] };
        let mut roots = Vec::new();
        equation.near_roots(|t| roots.push(t));
        assert_eq!(roots.len(), 2, "{roots:?}");
        for r in &roots {
            assert!(equation.evaluate(*r)[0].abs() < 1e-14, "{roots:?}");
        }
        assert!((roots[1] - roots[0] - 0.06).abs() < 1e-3, "{roots:?}");
    }

    #[test]
    fn finds_all_four_roots() {
        // cos 2θ has roots at π/4 + kπ/2.
        let equation = MirrorEquation { coefficients: [0.0, 0.0, 0.0, 1.0, 0.0] };
        let mut roots = Vec::new();
        equation.near_roots(|t| roots.push(t));
        assert_eq!(roots.len(), 4, "{roots:?}");
        for (k, r) in roots.iter().enumerate() {
            assert!((r - (PI / 4.0 + k as f64 * PI / 2.0)).abs() < 1e-12, "{roots:?}");
        }
    }

    #[test]
    fn reports_a_double_root_as_a_near_root() {
        // 1 − cos(θ − 0.1) touches zero at θ = 0.1, between two scan samples, without changing sign.
        let (s, c) = 0.1f64.sin_cos();
        let equation = MirrorEquation { coefficients: [1.0, -c, -s, 0.0, 0.0] };
        let mut roots = Vec::new();
        equation.near_roots(|t| roots.push(t));
        assert_eq!(roots.len(), 1, "{roots:?}");
        assert!((roots[0] - 0.1).abs() < 1e-9, "{roots:?}");
    }
}
