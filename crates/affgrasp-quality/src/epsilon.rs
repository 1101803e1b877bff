//! The Ferrari–Canny ε: exact, from the facets of the 6-D wrench hull.

use crate::hull::{HullShape, HullWorkspace};
use crate::linalg::{norm, W6};
use crate::wolfe::{wolfe, MinNormPoint};
use crate::wrench::{fill_generators, Wrench};
use crate::wrench_programs::{balancing_weight, hull_distance_from, to_w6, FORCE_CLOSURE_WEIGHT_TOLERANCE};
use crate::{Contact, QualityError, QualityParams};
use std::cell::RefCell;

/// Hull tolerance relative to the largest wrench norm: a point closer than this to a
/// hyperplane counts as on it, and a set thinner than this counts as flat.
pub const HULL_TOLERANCE: f64 = 1e-11;

/// When the origin is not strictly inside the hull, a distance to the hull below this
/// (relative to the largest wrench norm) is reported as ε = 0: the origin is on the boundary
/// to clarabel's accuracy.
pub const BOUNDARY_TOLERANCE: f64 = 1e-7;

/// One facet of the wrench hull: `normal · w ≤ offset` for every wrench `w` of the set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullFacet {
    /// Outward unit normal.
    pub normal: Wrench,
    /// Signed distance of the hyperplane from the origin (positive when the origin is inside).
    pub offset: f64,
}

/// The wrench hull of a grasp: its generator wrenches and, when they span 6-D, its facets
/// (triangulated: a non-simplicial facet appears once per simplex, with the same hyperplane).
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchHull {
    /// The generators ([`crate::contact_wrenches`]).
    pub wrenches: Vec<Wrench>,
    /// Affine dimension of the generators (6 when the hull has facets).
    pub dimension: usize,
    /// The facets; empty when `dimension < 6`.
    pub facets: Vec<HullFacet>,
}

#[derive(Default)]
struct Workspace {
    generators: Vec<W6>,
    hull: HullWorkspace,
}

thread_local! {
    static WORKSPACE: RefCell<Workspace> = RefCell::new(Workspace::default());
}

/// The Ferrari–Canny quality ε of a grasp.
///
/// * Origin strictly inside the wrench hull (force closure): ε > 0 is the distance from the
///   origin to the nearest facet hyperplane, the radius of the largest origin-centred ball in
///   the hull.
/// * Origin on the boundary (to [`BOUNDARY_TOLERANCE`]), including every flat wrench set that
///   contains it (two contacts, collinear contacts): ε = 0.
/// * Origin outside: ε = −(distance from the origin to the hull) < 0.
///
/// The hull's facets come from an incremental 6-D quickhull; the negative branch solves the
/// minimum-norm-point SOCP with clarabel. Buffers are reused per thread, so the force-closure
/// path does not allocate after the first call.
pub fn ferrari_canny(contacts: &[Contact], params: &QualityParams) -> Result<f64, QualityError> {
    WORKSPACE.with(|cell| {
        let mut ws = cell.borrow_mut();
        let Workspace { generators, hull } = &mut *ws;
        fill_generators(contacts, params, generators)?;
        epsilon_of(generators, hull)
    })
}

/// ε when the grasp is force closure, `None` otherwise — [`ferrari_canny`] without the
/// clarabel distance computation of the non-closure branch. This is the planner's hot path:
/// after the first call on a thread it does not allocate.
pub fn epsilon_if_force_closure(contacts: &[Contact], params: &QualityParams) -> Result<Option<f64>, QualityError> {
    WORKSPACE.with(|cell| {
        let mut ws = cell.borrow_mut();
        let Workspace { generators, hull } = &mut *ws;
        fill_generators(contacts, params, generators)?;
        let scale = largest_norm(generators);
        let nearest = nearest_point(generators, scale)?;
        inner_radius(generators, &nearest, hull, scale)
    })
}

/// ε (as in [`ferrari_canny`]) of an arbitrary wrench set: the convex hull of `wrenches`.
pub fn epsilon_from_wrenches(wrenches: &[Wrench]) -> Result<f64, QualityError> {
    let w = to_w6(wrenches)?;
    WORKSPACE.with(|cell| epsilon_of(&w, &mut cell.borrow_mut().hull))
}

/// Whether the grasp is force closure, decided by clarabel independently of the hull: the
/// generators span 6-D and the LP `max t s.t. Wᵀα = 0, 1ᵀα = 1, α ≥ t` has t* above
/// [`FORCE_CLOSURE_WEIGHT_TOLERANCE`].
pub fn is_force_closure(contacts: &[Contact], params: &QualityParams) -> Result<bool, QualityError> {
    let mut w = Vec::new();
    fill_generators(contacts, params, &mut w)?;
    let scale = largest_norm(&w);
    if crate::linalg::spanning_simplex(&w, HULL_TOLERANCE * scale).1 < 7 {
        return Ok(false);
    }
    Ok(balancing_weight(&w)?.is_some_and(|t| t > FORCE_CLOSURE_WEIGHT_TOLERANCE))
}

/// The grasp's wrench hull with its facets.
pub fn wrench_hull(contacts: &[Contact], params: &QualityParams) -> Result<WrenchHull, QualityError> {
    let mut w = Vec::new();
    fill_generators(contacts, params, &mut w)?;
    let mut ws = HullWorkspace::default();
    let scale = largest_norm(&w);
    let shape = ws.build(&w, HULL_TOLERANCE * scale).map_err(QualityError::HullFailed)?;
    let (dimension, facets) = match shape {
        HullShape::Flat { dimension } => (dimension, Vec::new()),
        HullShape::Full => (6, ws.facets().map(|f| HullFacet { normal: Wrench::from_column_slice(&f.normal), offset: f.offset }).collect()),
    };
    Ok(WrenchHull { wrenches: w.iter().map(|x| Wrench::from_column_slice(x)).collect(), dimension, facets })
}

fn largest_norm(w: &[W6]) -> f64 {
    w.iter().map(norm).fold(0.0, f64::max)
}

fn epsilon_of(w: &[W6], hull: &mut HullWorkspace) -> Result<f64, QualityError> {
    let scale = largest_norm(w);
    let nearest = nearest_point(w, scale)?;
    if let Some(eps) = inner_radius(w, &nearest, hull, scale)? {
        return Ok(eps);
    }
    // Any distance at most the boundary tolerance gives ε = 0, so an upper bound that small
    // is all the boundary case needs.
    let boundary = BOUNDARY_TOLERANCE * scale;
    let distance = hull_distance_from(w, &nearest, boundary)?;
    Ok(if distance <= boundary { 0.0 } else { -distance })
}

/// Wolfe's minimum-norm point of conv(w), with the hull tolerance as its zero.
fn nearest_point(w: &[W6], scale: f64) -> Result<MinNormPoint, QualityError> {
    wolfe(w, HULL_TOLERANCE * scale).ok_or(QualityError::InvalidWrenches("the wrench set is empty"))
}

/// The radius of the largest origin-centred ball in conv(w) when the origin is inside by more
/// than the hull tolerance, else `None`. When Wolfe's nearest point already certifies the
/// origin outside, the hull is not built.
fn inner_radius(w: &[W6], nearest: &MinNormPoint, hull: &mut HullWorkspace, scale: f64) -> Result<Option<f64>, QualityError> {
    let tolerance = HULL_TOLERANCE * scale;
    if scale == 0.0 || nearest.separates {
        return Ok(None);
    }
    let inner = hull.nearest_facet_support(w, tolerance).map_err(QualityError::HullFailed)?;
    Ok(inner.filter(|&h| h > tolerance))
}
