//! Facets of the convex hull of a 6-D point set: incremental quickhull over simplicial facets.
//!
//! [`HullWorkspace::build`] builds the whole hull (for [`crate::wrench_hull`]);
//! [`HullWorkspace::nearest_facet_support`] adds only the points that lie beyond the facet
//! nearest the origin, which is all ε needs. Both share the point insertion below.
//!
//! * Start from a full-dimensional simplex of 7 input points ([`spanning_simplex`]).
//! * Every remaining point is assigned to the simplex facet it lies farthest above (its
//!   "owner"), or dropped when it is above none by more than the tolerance.
//! * Repeatedly take the pending point farthest above its owner, collect the facets it sees
//!   (signed distance > tolerance) by a walk over facet neighbours from the owner, replace them
//!   by a cone of new facets from the horizon ridges to the point, and reassign the points the
//!   removed facets owned to the first new facet they are above.
//!
//! Degenerate input (the coplanar cone edges of one contact, symmetric grasps) is handled by
//! the tolerance: a point within it of a facet's hyperplane does not see that facet, so the
//! point either ends up inside or on a hyperplane already present. Non-simplicial facets come
//! out triangulated: several simplices share the same hyperplane, which is harmless for ε.
//! Every new facet is at least a tolerance high above its horizon ridge (its apex sees the
//! removed facet that contained the ridge), so no new facet is degenerate.

use crate::linalg::{dot, hyperplane_normal, norm, spanning_simplex, W6};

/// Below this ratio of the combined normal's length to its weights, the pencil formula of
/// [`HullWorkspace::make_cone_facet`] is considered to cancel and is not used.
const PENCIL_CANCELLATION: f64 = 1e-2;

const NONE: u32 = u32::MAX;

/// One simplicial facet: six vertices, the neighbour across the ridge opposite each vertex,
/// and the outward unit normal and offset of its hyperplane (`normal · x = offset`).
#[derive(Debug, Clone)]
pub(crate) struct Facet {
    pub vertices: [u32; 6],
    pub neighbours: [u32; 6],
    pub normal: W6,
    pub offset: f64,
    pub alive: bool,
    visit: u32,
    visible: bool,
    /// Signed distance of the point being added, valid for facets visited in this step.
    apex_distance: f64,
}

impl Facet {
    #[inline]
    pub fn distance(&self, p: &W6) -> f64 {
        dot(&self.normal, p) - self.offset
    }
}

/// What [`HullWorkspace::build`] found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum HullShape {
    /// The points span 6-D; [`HullWorkspace::facets`] are the hull's facets.
    Full,
    /// The points lie in an affine subspace of this dimension (< 6): there are no facets.
    Flat { dimension: usize },
}

/// Reusable buffers for hull construction, so repeated calls do not allocate.
#[derive(Debug, Default)]
pub(crate) struct HullWorkspace {
    facets: Vec<Facet>,
    free: Vec<u32>,
    owner: Vec<u32>,
    owner_distance: Vec<f64>,
    pending: Vec<u32>,
    stack: Vec<u32>,
    visible: Vec<u32>,
    horizon: Vec<(u32, u8)>,
    new_facets: Vec<u32>,
    /// Per facet id, valid for this step's visible facets: the new facet standing on the
    /// horizon ridge opposite each slot, or `NONE`.
    cone_of: Vec<[u32; 6]>,
    epoch: u32,
    interior: W6,
}

impl HullWorkspace {
    /// The live facets of the last successful full-dimensional build.
    pub fn facets(&self) -> impl Iterator<Item = &Facet> {
        self.facets.iter().filter(|f| f.alive)
    }

    /// Builds the hull of `points`. `tolerance` is the distance below which a point counts as
    /// on a hyperplane (both for flatness and for visibility).
    pub fn build(&mut self, points: &[W6], tolerance: f64) -> Result<HullShape, &'static str> {
        self.reset(points.len());
        let (simplex, count) = spanning_simplex(points, tolerance);
        if count < 7 {
            return Ok(HullShape::Flat { dimension: count.saturating_sub(1) });
        }
        self.start_simplex(points, &simplex)?;
        for (i, p) in points.iter().enumerate() {
            if simplex.contains(&i) {
                continue;
            }
            let (best, d) = self.highest_facet(p);
            if d > tolerance {
                self.owner[i] = best;
                self.owner_distance[i] = d;
                self.pending.push(i as u32);
            }
        }
        while let Some(slot) = self.farthest_pending() {
            let apex = self.pending.swap_remove(slot);
            self.add_point(points, apex, tolerance)?;
        }
        Ok(HullShape::Full)
    }

    /// The exact inner radius min_f h(n_f) of conv(`points`) without building the whole hull.
    ///
    /// Grows the hull of a subset S from the start simplex, each time adding the point that
    /// lies farthest beyond the facet F of conv(S) nearest the origin (lowest offset). It stops
    /// when F supports every point: h(n_F) = max_i n_F·w_i ≤ offset_F + tolerance. Then, with
    /// the origin inside, conv(S) ⊆ conv(points) gives ε ≥ offset_F and F's hyperplane gives
    /// ε ≤ h(n_F), so ε = h(n_F) to the tolerance; with the origin outside, F separates it (a
    /// negative value). Points that never lie beyond the nearest facet are never added, which
    /// saves most of the hull for grasps whose nearest facet is found early.
    ///
    /// Returns `None` for a flat point set, else `Some(h(n_F))`.
    pub fn nearest_facet_support(&mut self, points: &[W6], tolerance: f64) -> Result<Option<f64>, &'static str> {
        self.reset(points.len());
        let (simplex, count) = spanning_simplex(points, tolerance);
        if count < 7 {
            return Ok(None);
        }
        self.start_simplex(points, &simplex)?;
        loop {
            let (nearest, facet) = self
                .facets
                .iter()
                .enumerate()
                .filter(|(_, f)| f.alive)
                .min_by(|a, b| a.1.offset.total_cmp(&b.1.offset))
                .ok_or("the hull has no facets")?;
            let (beyond, support) = points
                .iter()
                .enumerate()
                .map(|(i, p)| (i, dot(&facet.normal, p)))
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .ok_or("the point set is empty")?;
            if support <= facet.offset + tolerance {
                return Ok(Some(support));
            }
            self.owner[beyond] = nearest as u32;
            self.add_point(points, beyond as u32, tolerance)?;
        }
    }

    fn reset(&mut self, n: usize) {
        self.facets.clear();
        self.free.clear();
        self.pending.clear();
        self.owner.clear();
        self.owner.resize(n, NONE);
        self.owner_distance.clear();
        self.owner_distance.resize(n, 0.0);
        self.epoch = 0;
    }

    fn start_simplex(&mut self, points: &[W6], simplex: &[usize]) -> Result<(), &'static str> {
        let mut interior = [0.0; 6];
        for &i in simplex {
            for (c, v) in interior.iter_mut().zip(&points[i]) {
                *c += v / 7.0;
            }
        }
        self.interior = interior;
        // Facet `omit` leaves out simplex vertex `omit`; the ridge opposite vertex `v` of it is
        // shared with the facet that leaves out `v`.
        for omit in 0..7 {
            let mut vertices = [0u32; 6];
            let mut neighbours = [0u32; 6];
            let mut slot = 0;
            for (j, &v) in simplex.iter().enumerate() {
                if j != omit {
                    vertices[slot] = v as u32;
                    neighbours[slot] = j as u32;
                    slot += 1;
                }
            }
            let id = self.make_facet(points, vertices)?;
            debug_assert_eq!(id as usize, omit);
            self.facets[id as usize].neighbours = neighbours;
        }
        Ok(())
    }

    /// Index into `pending` of the point farthest above its owner facet.
    fn farthest_pending(&self) -> Option<usize> {
        let mut best: Option<(usize, f64)> = None;
        for (slot, &p) in self.pending.iter().enumerate() {
            let d = self.owner_distance[p as usize];
            if best.is_none_or(|(_, bd)| d > bd) {
                best = Some((slot, d));
            }
        }
        best.map(|(slot, _)| slot)
    }

    /// The live facet `p` is highest above, and its distance.
    fn highest_facet(&self, p: &W6) -> (u32, f64) {
        let mut best = (NONE, f64::NEG_INFINITY);
        for (id, facet) in self.facets.iter().enumerate() {
            let d = facet.distance(p);
            if d > best.1 {
                best = (id as u32, d);
            }
        }
        best
    }

    /// Links the new facets to each other. The new facet on horizon ridge (f, s) shares its
    /// ridge opposite vertex j with the new facet on the next horizon ridge met when rotating
    /// about the 4-face σ = f \ {v_s, v_j} through the visible facets (see [`Self::rotate`]).
    fn link_cone(&mut self) -> Result<(), &'static str> {
        for h in 0..self.horizon.len() {
            let (f, s) = self.horizon[h];
            let id = self.new_facets[h];
            for j in 0..6 {
                if j == s as usize || self.facets[id as usize].neighbours[j] != NONE {
                    continue;
                }
                let (g, cross, keep) = self.rotate(f, j, s as usize)?;
                let other = self.cone_of[g as usize][cross];
                if other == NONE {
                    return Err("a rotation ended on a ridge that is not on the horizon");
                }
                let back = &mut self.facets[other as usize].neighbours[keep];
                if *back != NONE {
                    return Err("a ridge through the new point has more than two facets");
                }
                *back = id;
                self.facets[id as usize].neighbours[j] = other;
            }
        }
        Ok(())
    }

    /// Rotates about the 4-face σ = f \ {v_cross, v_keep}: crosses the ridge of visible facet
    /// `g` opposite `cross` (keeping `keep`) while the facet beyond is visible. Returns the
    /// visible facet and slots where the ridge crossed leads to a hidden facet: a horizon ridge.
    fn rotate(&self, f: u32, cross: usize, keep: usize) -> Result<(u32, usize, usize), &'static str> {
        let (mut g, mut cross, mut keep) = (f, cross, keep);
        for _ in 0..=self.visible.len() {
            let next = self.facets[g as usize].neighbours[cross];
            let facet = &self.facets[next as usize];
            if !facet.visible {
                return Ok((g, cross, keep));
            }
            let kept = self.facets[g as usize].vertices[keep];
            cross = facet.vertices.iter().position(|&v| v == kept).ok_or("a rotation lost its 4-face")?;
            keep = facet.neighbours.iter().position(|&x| x == g).ok_or("a visible neighbour does not point back")?;
            g = next;
        }
        Err("a rotation about a 4-face did not reach the horizon")
    }

    /// A facet through `vertices` whose normal is computed from scratch and oriented away from
    /// the interior point.
    fn make_facet(&mut self, points: &[W6], vertices: [u32; 6]) -> Result<u32, &'static str> {
        let refs = vertices.map(|v| &points[v as usize]);
        let mut normal = hyperplane_normal(&refs).ok_or("a new facet's vertices are affinely dependent")?;
        let mut offset = mean_offset(&normal, &refs);
        if dot(&normal, &self.interior) > offset {
            normal = normal.map(|v| -v);
            offset = -offset;
        }
        Ok(self.store_facet(vertices, normal, offset))
    }

    /// The new facet through a horizon ridge and the apex. Its hyperplane is in the pencil of
    /// the two hyperplanes through the ridge (the visible facet's, distance `d_v > 0` from the
    /// apex, and the hidden neighbour's, distance `d_n`, at most the tolerance):
    /// `−d_n·H_v + d_v·H_n` vanishes on the ridge and at the apex. This costs a few flops
    /// instead of an elimination. When the two normals nearly cancel, or the result does not
    /// face away from the interior point, the normal is computed from scratch instead.
    fn make_cone_facet(&mut self, points: &[W6], vertices: [u32; 6], visible: u32, hidden: u32) -> Result<u32, &'static str> {
        let (v, h) = (&self.facets[visible as usize], &self.facets[hidden as usize]);
        let (wv, wh) = (-h.apex_distance, v.apex_distance);
        let normal: W6 = std::array::from_fn(|i| wv * v.normal[i] + wh * h.normal[i]);
        let len = norm(&normal);
        if len > PENCIL_CANCELLATION * (wv.abs() + wh) {
            let normal = normal.map(|x| x / len);
            let offset = (wv * v.offset + wh * h.offset) / len;
            if dot(&normal, &self.interior) < offset {
                return Ok(self.store_facet(vertices, normal, offset));
            }
        }
        self.make_facet(points, vertices)
    }

    fn store_facet(&mut self, vertices: [u32; 6], normal: W6, offset: f64) -> u32 {
        let facet = Facet { vertices, neighbours: [NONE; 6], normal, offset, alive: true, visit: 0, visible: false, apex_distance: 0.0 };
        match self.free.pop() {
            Some(id) => {
                self.facets[id as usize] = facet;
                id
            }
            None => {
                self.facets.push(facet);
                (self.facets.len() - 1) as u32
            }
        }
    }

    fn add_point(&mut self, points: &[W6], apex: u32, tolerance: f64) -> Result<(), &'static str> {
        let p = &points[apex as usize];
        let start = self.owner[apex as usize];
        self.owner[apex as usize] = NONE;
        self.epoch += 1;
        let epoch = self.epoch;

        // Walk the facets the apex sees.
        self.visible.clear();
        self.stack.clear();
        self.stack.push(start);
        let first = &mut self.facets[start as usize];
        first.visit = epoch;
        first.visible = true;
        first.apex_distance = first.distance(p);
        while let Some(f) = self.stack.pop() {
            self.visible.push(f);
            for s in 0..6 {
                let nb = self.facets[f as usize].neighbours[s] as usize;
                let facet = &mut self.facets[nb];
                if facet.visit != epoch {
                    facet.visit = epoch;
                    facet.apex_distance = facet.distance(p);
                    facet.visible = facet.apex_distance > tolerance;
                    if facet.visible {
                        self.stack.push(nb as u32);
                    }
                }
            }
        }

        // Horizon ridges: visible facet + slot whose neighbour is not visible.
        self.horizon.clear();
        if self.cone_of.len() < self.facets.len() {
            self.cone_of.resize(self.facets.len(), [NONE; 6]);
        }
        for &f in &self.visible {
            self.cone_of[f as usize] = [NONE; 6];
            for s in 0..6 {
                if !self.facets[self.facets[f as usize].neighbours[s] as usize].visible {
                    self.horizon.push((f, s as u8));
                }
            }
        }

        // Cone of new facets from the horizon to the apex; `new_facets[h]` stands on `horizon[h]`
        // and `cone_of[f][s]` names the new facet standing on ridge (f, s).
        self.new_facets.clear();
        for h in 0..self.horizon.len() {
            let (f, s) = self.horizon[h];
            let s = s as usize;
            let mut vertices = self.facets[f as usize].vertices;
            vertices[s] = apex;
            let outside = self.facets[f as usize].neighbours[s];
            let id = self.make_cone_facet(points, vertices, f, outside)?;
            self.facets[id as usize].neighbours[s] = outside;
            let back =
                self.facets[outside as usize].neighbours.iter().position(|&x| x == f).ok_or("a horizon neighbour does not point back")?;
            self.facets[outside as usize].neighbours[back] = id;
            self.new_facets.push(id);
            self.cone_of[f as usize][s] = id;
        }
        self.link_cone()?;

        for &f in &self.visible {
            self.facets[f as usize].alive = false;
        }

        // Points owned by removed facets move to the first new facet they are above, if any
        // (outside the new hull means above one of the new facets).
        let mut slot = 0;
        while slot < self.pending.len() {
            let q = self.pending[slot] as usize;
            if self.facets[self.owner[q] as usize].alive {
                slot += 1;
                continue;
            }
            let p = &points[q];
            let found = self.new_facets.iter().find_map(|&id| {
                let d = self.facets[id as usize].distance(p);
                (d > tolerance).then_some((id, d))
            });
            if let Some((owner, d)) = found {
                self.owner[q] = owner;
                self.owner_distance[q] = d;
                slot += 1;
            } else {
                self.owner[q] = NONE;
                self.pending.swap_remove(slot);
            }
        }
        self.free.extend_from_slice(&self.visible);
        Ok(())
    }
}

/// Mean of `normal · v` over a facet's vertices (they agree to rounding for an exact facet).
fn mean_offset(normal: &W6, vertices: &[&W6; 6]) -> f64 {
    vertices.iter().map(|p| dot(normal, p)).sum::<f64>() / 6.0
}

#[cfg(test)]
#[path = "hull_tests.rs"]
mod tests;
