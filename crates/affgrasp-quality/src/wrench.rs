//! From contacts to the wrenches that generate the grasp wrench space.

use crate::linalg::W6;
use crate::params::checked_unit_normal;
use crate::{Contact, QualityError, QualityParams, WrenchSpace};
use nalgebra::{Vector3, Vector6};

/// A wrench (fx, fy, fz, s·τx, s·τy, s·τz): a force and its torque about the centre of mass
/// times the torque scale s.
pub type Wrench = Vector6<f64>;

/// The most points an L∞ wrench space may have: (k + 1)^m for m contacts with k edges.
pub const MAX_LINF_POINTS: usize = 20_000;

/// When the contact force direction is within this sine of ±z, the tangent basis starts from +x.
const TANGENT_POLE_SINE: f64 = 1e-6;

/// The fixed tangent basis (t1, t2) of the contact plane for the inward force direction `n`
/// (unit): t1 is +z projected onto the tangent plane and normalised (+x when `n` is within
/// 1e-6 rad of ±z), t2 = n × t1. Fixing it makes the cone edges, and so ε, reproducible.
pub fn tangent_basis(n: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let mut reference = Vector3::z();
    if n.cross(&reference).norm() <= TANGENT_POLE_SINE {
        reference = Vector3::x();
    }
    let t1 = (reference - n * n.dot(&reference)).normalize();
    let t2 = n.cross(&t1);
    (t1, t2)
}

/// The generators of the grasp wrench space chosen by `params.space`: for L1 the k cone-edge
/// wrenches of every contact (contact-major, edge j at angle 2πj/k); for L∞ every sum of one
/// element of {0, edge wrenches} per contact.
pub fn contact_wrenches(contacts: &[Contact], params: &QualityParams) -> Result<Vec<Wrench>, QualityError> {
    let mut out = Vec::new();
    fill_generators(contacts, params, &mut out)?;
    Ok(out.iter().map(|w| Wrench::from_column_slice(w)).collect())
}

/// Validates the input and writes the generators of `params.space` into `out` (cleared first).
pub(crate) fn fill_generators(contacts: &[Contact], params: &QualityParams, out: &mut Vec<W6>) -> Result<(), QualityError> {
    params.validate()?;
    if contacts.is_empty() {
        return Err(QualityError::NoContacts);
    }
    out.clear();
    match params.space {
        WrenchSpace::L1 => fill_edge_wrenches(contacts, params, out),
        WrenchSpace::LInf => {
            let k = params.cone_edges;
            let count = (0..contacts.len()).try_fold(1usize, |acc, _| acc.checked_mul(k + 1));
            match count {
                Some(count) if count <= MAX_LINF_POINTS => {}
                _ => return Err(QualityError::TooManyMinkowskiPoints { count: count.unwrap_or(usize::MAX), limit: MAX_LINF_POINTS }),
            }
            let mut edges = Vec::with_capacity(contacts.len() * k);
            fill_edge_wrenches(contacts, params, &mut edges)?;
            minkowski_with_zero(&edges, contacts.len(), k, out);
            Ok(())
        }
    }
}

fn fill_edge_wrenches(contacts: &[Contact], params: &QualityParams, out: &mut Vec<W6>) -> Result<(), QualityError> {
    let k = params.cone_edges;
    let mu = params.friction;
    let s = params.torque_scale;
    out.reserve(contacts.len() * k);
    for (index, contact) in contacts.iter().enumerate() {
        let n = -checked_unit_normal(index, contact)?;
        let (t1, t2) = tangent_basis(&n);
        let arm = (contact.position - params.center) * s;
        for j in 0..k {
            let theta = std::f64::consts::TAU * j as f64 / k as f64;
            let f = n + (t1 * theta.cos() + t2 * theta.sin()) * mu;
            let tau = arm.cross(&f);
            out.push([f.x, f.y, f.z, tau.x, tau.y, tau.z]);
        }
    }
    Ok(())
}

/// Every sum Σ_i x_i with x_i ∈ {0} ∪ {edge wrenches of contact i}, in mixed-radix order.
fn minkowski_with_zero(edges: &[W6], contacts: usize, k: usize, out: &mut Vec<W6>) {
    let mut digits = vec![0usize; contacts];
    loop {
        let mut sum = [0.0; 6];
        for (i, &d) in digits.iter().enumerate() {
            if d > 0 {
                let w = &edges[i * k + d - 1];
                for (acc, v) in sum.iter_mut().zip(w) {
                    *acc += v;
                }
            }
        }
        out.push(sum);
        let mut i = 0;
        loop {
            if i == contacts {
                return;
            }
            digits[i] += 1;
            if digits[i] <= k {
                break;
            }
            digits[i] = 0;
            i += 1;
        }
    }
}
