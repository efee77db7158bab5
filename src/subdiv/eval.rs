//! Exact evaluation of the Catmull–Clark limit surface at `(face, u, v)` of a quad base face,
//! with first and second derivatives.
//!
//! The face is refined locally until the sub-face holding `(u, v)` is a regular patch,
//! which is evaluated exactly as a bicubic B-spline (Stam 1998 notes that regular faces are
//! B-spline patches; boundary and crease patches use the phantom points `2 P1 - P2` that
//! reproduce the cubic B-spline boundary rule, corner patches the same in both directions).
//! Each step refines only a two-ring neighbourhood of the current sub-face, since the limit
//! surface over a face depends on its one-ring alone and the artificial border of the
//! neighbourhood disturbs no more than its outer ring. This is the *exact* mode of the
//! surface; it agrees with the limit positions of every refined vertex (at dyadic `(u, v)`).
//!
//! Parameters: corner `j` of a quad face is `(0,0), (1,0), (1,1), (0,1)` for `j = 0..4` in
//! the face's winding. At an irregular vertex hit exactly (after refinement), the position is
//! the vertex's limit position and the derivatives, which the parameterization does not
//! define there, are NaN.

use std::collections::HashSet;

use crate::error::{Error, Result};
use crate::subdiv::bfr::surface::{
    bspline_eval_into, bspline_points, face_parameterization, Parameterization,
};
use crate::subdiv::primvar::{limit_terms, LimitKind, Work};
use crate::subdiv::refiner::Refiner;
use crate::subdiv::sdc::crease::{self, Rule};
use crate::subdiv::sdc::options::{Options, Scheme};
use crate::subdiv::sdc::scheme::Rules;
use crate::subdiv::topo::build::sub_level;
use crate::subdiv::topo::descriptor::TopologyDescriptor;
use crate::subdiv::topo::{Index, Level};

/// The most local refinement steps for one evaluation: enough to separate every double in
/// `[0, 1]` from the edges and corners of the face (the smallest positive double is
/// 2^-1074), so a query fails to reach a patch only on a feature no refinement makes
/// regular (a non-manifold edge).
pub const MAX_DEPTH: usize = 1100;

/// A limit-surface sample: position and derivatives with respect to the base face's `u`, `v`.
#[derive(Debug, Clone, PartialEq)]
pub struct LimitSample {
    /// Position.
    pub p: Vec<f64>,
    /// dS/du.
    pub du: Vec<f64>,
    /// dS/dv.
    pub dv: Vec<f64>,
    /// d²S/du².
    pub duu: Vec<f64>,
    /// d²S/du dv.
    pub duv: Vec<f64>,
    /// d²S/dv².
    pub dvv: Vec<f64>,
}

impl LimitSample {
    /// The sample from a packed row of its six parts (`p`, `du`, `dv`, `duu`, `duv`, `dvv`,
    /// `w` values each).
    pub(crate) fn from_row(row: &[f64], w: usize) -> LimitSample {
        let part = |k: usize| row[k * w..(k + 1) * w].to_vec();
        LimitSample {
            p: part(0),
            du: part(1),
            dv: part(2),
            duu: part(3),
            duv: part(4),
            dvv: part(5),
        }
    }

    /// Packs the first `row.len() / w` parts into `row`, in [`LimitSample::from_row`]'s
    /// order (the layout of [`ExactSurface::evaluate_many`]).
    pub(crate) fn pack(&self, row: &mut [f64], w: usize) {
        let parts: [&[f64]; 6] = [&self.p, &self.du, &self.dv, &self.duu, &self.duv, &self.dvv];
        for (dst, part) in row.chunks_exact_mut(w).zip(parts) {
            dst.copy_from_slice(part);
        }
    }
}

/// Scales a packed row (as [`LimitSample::from_row`] reads it, `w` values per part): the
/// first derivatives by `first`, the second ones twice by `scale` (the chain rule of a face's
/// parameters `k` levels down: `±2^k` and `4^k`; `4^k` itself overflows below level 512,
/// where the second derivatives in the sub-face's units are small).
pub(crate) fn scale_derivatives(row: &mut [f64], w: usize, first: f64, scale: f64) {
    for (k, part) in row.chunks_exact_mut(w).enumerate().skip(1) {
        for x in part {
            *x = if k < 3 {
                *x * first
            } else {
                *x * scale * scale
            };
        }
    }
}

/// Moves the origin of the refined points `pts` (`w` values per point) to point `at`, adding
/// that point to `origin`. Deep in a descent towards an irregular vertex the points of a
/// level gather within `λ^k` of each other (`λ` the subdominant eigenvalue, up to about 0.65):
/// relative to the mesh's own origin their differences, which the derivatives and the next
/// levels are made of, would keep only `ε / λ^k` of their digits; around one of them they
/// keep their relative precision, and the position gets the origin back at the end.
pub(crate) fn recenter(pts: &mut [f64], w: usize, at: usize, origin: &mut [f64]) {
    let c: Vec<f64> = pts[at * w..(at + 1) * w].to_vec();
    for row in pts.chunks_exact_mut(w) {
        for (x, o) in row.iter_mut().zip(&c) {
            *x -= o;
        }
    }
    for (o, x) in origin.iter_mut().zip(&c) {
        *o += x;
    }
}

/// `sample` with `origin` added to its position (see [`recenter`]). A zero component adds
/// nothing, so a position never moved keeps its bits (`-0.0 + 0.0` would be `+0.0`): the
/// compatible mode, whose origin stays at zero, returns the patch's own numbers.
pub(crate) fn shifted(mut sample: LimitSample, origin: &[f64]) -> LimitSample {
    for (p, &o) in sample.p.iter_mut().zip(origin) {
        if o != 0.0 {
            *p += o;
        }
    }
    sample
}

/// A mesh with its vertex data, evaluated exactly on its limit surface.
#[derive(Debug)]
pub struct ExactSurface {
    base: Refiner,
    desc_options: Options,
    width: usize,
    points: Vec<f64>,
}

/// The uniform cubic B-spline basis and its first two derivatives at `t`.
pub(crate) fn basis(t: f64) -> [[f64; 4]; 3] {
    let s = 1.0 - t;
    [
        [
            s * s * s / 6.0,
            (3.0 * t * t * t - 6.0 * t * t + 4.0) / 6.0,
            (-3.0 * t * t * t + 3.0 * t * t + 3.0 * t + 1.0) / 6.0,
            t * t * t / 6.0,
        ],
        [
            -s * s / 2.0,
            (3.0 * t * t - 4.0 * t) / 2.0,
            (-3.0 * t * t + 2.0 * t + 1.0) / 2.0,
            t * t / 2.0,
        ],
        [s, 3.0 * t - 2.0, 1.0 - 3.0 * t, t],
    ]
}

/// The other face on edge `a`-`b` than `f`, with its vertices next to `a` and to `b`
/// (away from the edge).
pub(crate) fn across(level: &Level, f: usize, a: Index, b: Index) -> Option<(usize, Index, Index)> {
    let e = level.find_edge(a, b)?;
    let faces = level.edge_faces.get(e);
    if faces.len() != 2 {
        return None;
    }
    let g = if faces[0] as usize == f {
        faces[1]
    } else {
        faces[0]
    } as usize;
    let gv = level.face(g);
    let n = gv.len();
    let ia = gv.iter().position(|&x| x == a)?;
    let ib = gv.iter().position(|&x| x == b)?;
    let other = |i: usize, not: Index| {
        let (p, q) = (gv[(i + n - 1) % n], gv[(i + 1) % n]);
        if p == not {
            q
        } else {
            p
        }
    };
    Some((g, other(ia, b), other(ib, a)))
}

/// How a quad's four edges are sharp, for the patch kinds handled directly.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Patch {
    /// No sharp edge.
    Interior,
    /// One infinitely sharp edge, the first (corners 0-1) after rotating by `rot`.
    Boundary,
    /// Two infinitely sharp edges meeting at corner 0 (edges 3-0 and 0-1).
    Corner,
}

impl ExactSurface {
    /// The limit surface of `desc` under `options` with vertex data `points` (`width` per
    /// vertex). Catmull–Clark only, as yet.
    pub fn try_new(
        desc: &TopologyDescriptor,
        scheme: Scheme,
        options: Options,
        width: usize,
        points: &[f64],
    ) -> Result<ExactSurface> {
        if scheme != Scheme::Catmark {
            return Err(Error::Unsupported(format!(
                "exact limit evaluation supports catmark only, not {}",
                scheme.name()
            )));
        }
        let base = Refiner::try_new(desc, scheme, options, 0)?;
        base.check_values(0, width, points)?;
        Ok(ExactSurface {
            base,
            desc_options: options,
            width,
            points: points.to_vec(),
        })
    }

    /// Whether base face `face` has a limit surface (it is not a hole).
    pub fn has_limit(&self, face: usize) -> Result<bool> {
        self.parameterization(face)?;
        Ok(!self.base.level(0)?.face_holes[face])
    }

    /// The `(u, v)` layout of base face `face` (Bfr's, as the compatible mode).
    pub fn parameterization(&self, face: usize) -> Result<Parameterization> {
        face_parameterization(self.base.level(0)?, Scheme::Catmark, face)
    }

    /// The sample at `(u, v)` of base face `face` (not a hole), in Bfr's parameterization
    /// ([`Parameterization`]; an n-gon through its quad sub-faces).
    pub fn evaluate(&self, face: usize, u: f64, v: f64) -> Result<LimitSample> {
        if !self.has_limit(face)? {
            return Err(Error::NoLimitSurface {
                face,
                reason: "a hole (or at a smooth boundary with boundary interpolation none)",
            });
        }
        let level0 = self.base.level(0)?;
        let size = level0.face_vertices.count(face);
        let (sub, s0, t0) = self.parameterization(face)?.locate(u, v)?;
        let w = self.width;
        // The current level is either the base level (depth 0) or a locally refined one; an
        // n-gon starts at its quad sub-face (Bfr's parameterization, derivatives per unit of
        // the face's (u, v)).
        let mut owned: Option<(Refiner, Vec<f64>)> = None;
        let (mut f, mut s, mut t, mut scale) = (face, s0, t0, 1.0f64);
        if size != 4 {
            let (r, p1, first) = refine_locally(
                level0,
                &self.points,
                w,
                face,
                2,
                Scheme::Catmark,
                self.desc_options,
            )?;
            owned = Some((r, p1));
            f = first + sub;
            scale = 2.0;
        }
        let mut dart = DartLimits::default();
        let mut origin = vec![0.0; w];
        for _depth in 0..=MAX_DEPTH {
            let (level, pts): (&Level, &[f64]) = match &owned {
                None => (level0, &self.points),
                Some((r, p)) => (r.level(1)?, p),
            };
            if let Some(sample) = self.regular_patch(level, pts, f, s, t, scale) {
                return Ok(shifted(sample, &origin));
            }
            // Exactly at a corner: the vertex's limit position.
            let corner = match (s, t) {
                (0.0, 0.0) => Some(0),
                (1.0, 0.0) => Some(1),
                (1.0, 1.0) => Some(2),
                (0.0, 1.0) => Some(3),
                _ => None,
            };
            if let Some(c) = corner {
                let vtx = level.face(f)[c] as usize;
                let ordinary = is_ordinary(level, vtx);
                let rules = &self.base.rules;
                let at = (vtx, 4, ordinary);
                if let Some(sample) = corner_limit(rules, level, pts, w, at, &origin, &mut dart)? {
                    return Ok(sample);
                }
            }
            // Refine the two-ring of f once and step into the quadrant holding (s, t).
            let (r, mut p1, first) =
                refine_locally(level, pts, w, f, 2, Scheme::Catmark, self.desc_options)?;
            let (qu, qv) = (s >= 0.5, t >= 0.5);
            let j = match (qu, qv) {
                (false, false) => 0,
                (true, false) => 1,
                (true, true) => 2,
                (false, true) => 3,
            };
            // Child j of a quad keeps corner j; its own corner 0 sits at the quadrant's
            // lower-left corner (OpenSubdiv's child numbering, see refine.rs).
            f = first + j;
            recenter(&mut p1, w, r.level(1)?.face(f)[0] as usize, &mut origin);
            s = 2.0 * s - qu as u8 as f64;
            t = 2.0 * t - qv as u8 as f64;
            scale *= 2.0;
            owned = Some((r, p1));
        }
        Err(Error::NotConverged {
            what: format!("no regular patch within {MAX_DEPTH} local refinements"),
        })
    }

    /// Evaluates face `f` of `level` directly if it is a regular interior, boundary or
    /// corner patch.
    fn regular_patch(
        &self,
        level: &Level,
        pts: &[f64],
        f: usize,
        s: f64,
        t: f64,
        scale: f64,
    ) -> Option<LimitSample> {
        let fv = level.face(f);
        if fv.len() != 4 || level.face_holes[f] {
            return None;
        }
        let fe = level.face_edges(f);
        let sharp: Vec<bool> = fe
            .iter()
            .map(|&e| crease::is_infinite(level.edge_sharpness[e as usize]))
            .collect();
        // Rotate so the sharp edges are edge 0 (boundary) or edges 3 and 0 (corner).
        let count = sharp.iter().filter(|&&x| x).count();
        let (kind, rot) = match count {
            0 => (Patch::Interior, 0),
            1 => (Patch::Boundary, sharp.iter().position(|&x| x)?),
            2 => {
                let r = (0..4).find(|&r| sharp[r] && sharp[(r + 3) % 4])?;
                (Patch::Corner, r)
            }
            _ => return None,
        };
        let c: Vec<Index> = (0..4).map(|k| fv[(k + rot) % 4]).collect();
        // Every corner: no vertex sharpness beyond what the kind implies, every incident
        // edge smooth except the patch's own sharp edges, quads all around, no holes.
        for (k, &vtx) in c.iter().enumerate() {
            let vtx = vtx as usize;
            let tag = level.vertex_tags[vtx];
            if tag.non_manifold {
                return None;
            }
            let faces = level.vertex_faces.get(vtx);
            if faces.iter().any(|&g| {
                level.face_vertices.count(g as usize) != 4 || level.face_holes[g as usize]
            }) {
                return None;
            }
            let edges = level.vertex_edges.get(vtx);
            let sharp_edges: Vec<usize> = edges
                .iter()
                .map(|&e| e as usize)
                .filter(|&e| crease::is_sharp(level.edge_sharpness[e]))
                .collect();
            let on_sharp = match kind {
                Patch::Interior => false,
                Patch::Boundary => k <= 1,
                Patch::Corner => k != 2,
            };
            if !on_sharp {
                if tag.rule != Rule::Smooth
                    || level.vertex_sharpness[vtx] != 0.0
                    || faces.len() != 4
                    || edges.len() != 4
                    || !sharp_edges.is_empty()
                {
                    return None;
                }
                continue;
            }
            let corner_vertex = kind == Patch::Corner && k == 0;
            if corner_vertex {
                // A boundary corner: one face, its two sharp edges, and a corner for good (a
                // semi-sharp one decays into a crease: refine until it has).
                if faces.len() != 1 || tag.rule != Rule::Corner || tag.semi_sharp {
                    return None;
                }
                continue;
            }
            // A regular crease vertex: two infinitely sharp edges, straight through (a
            // boundary vertex with two faces, or an interior one with the sharp edges
            // opposite among four).
            if tag.rule != Rule::Crease
                || level.vertex_sharpness[vtx] != 0.0
                || sharp_edges.len() != 2
            {
                return None;
            }
            if sharp_edges
                .iter()
                .any(|&e| !crease::is_infinite(level.edge_sharpness[e]))
            {
                return None;
            }
            let ok = match (faces.len(), edges.len()) {
                (2, 3) => true,
                (4, 4) => {
                    let i0 = edges.iter().position(|&e| e as usize == sharp_edges[0])?;
                    let i1 = edges.iter().position(|&e| e as usize == sharp_edges[1])?;
                    (i0 + 2) % 4 == i1 || (i1 + 2) % 4 == i0
                }
                _ => false,
            };
            if !ok {
                return None;
            }
        }
        // The patch in the face's own frame, the sharp edges taking the B-spline end
        // condition (the same evaluation as the compatible mode's regular patches).
        let mask = match kind {
            Patch::Interior => 0,
            Patch::Boundary => 1 << rot,
            Patch::Corner => (1 << rot) | (1 << ((rot + 3) % 4)),
        };
        let w = self.width;
        let mut row = vec![0.0; 6 * w];
        bspline_eval_into(
            &bspline_points(level, pts, w, f, mask).ok()?,
            w,
            s,
            t,
            &mut row,
        );
        scale_derivatives(&mut row, w, scale, scale);
        Some(LimitSample::from_row(&row, w))
    }
}

/// The limit position of vertex `vtx` of `level`, with NaN derivatives.
fn vertex_limit(rules: &Rules, level: &Level, pts: &[f64], vtx: usize, w: usize) -> LimitSample {
    // The refiner's limit masks, applied at this vertex of the current level.
    let mut p = vec![0.0; w];
    let mut work = Work::default();
    let row = |x: usize| &pts[x * w..(x + 1) * w];
    let complete = limit_terms(
        rules,
        level,
        vtx,
        LimitKind::Position,
        &mut work,
        |x, wt| {
            for (d, s) in p.iter_mut().zip(row(x)) {
                *d += wt * s;
            }
        },
    );
    if !complete {
        p.copy_from_slice(row(vtx));
    }
    let nan = vec![f64::NAN; w];
    LimitSample {
        p,
        du: nan.clone(),
        dv: nan.clone(),
        duu: nan.clone(),
        duv: nan.clone(),
        dvv: nan,
    }
}

/// The limit of a smooth interior vertex of valence 2 among quads, where OpenSubdiv's limit
/// mask (and so `Refiner::limit`, which reproduces it) keeps the vertex where it is although
/// refinement moves it: Catmull–Clark's general limit mask (n² v + 4 Σ e + Σ f) / (n (n + 5))
/// with n = 2 (Halstead, Kass & DeRose 1993), which the refined positions converge to. `None`
/// for other vertices.
fn valence_two_limit(level: &Level, pts: &[f64], w: usize, vtx: usize) -> Option<LimitSample> {
    let faces = level.vertex_faces.get(vtx);
    let edges = level.vertex_edges.get(vtx);
    if faces.len() != 2 || edges.len() != 2 {
        return None;
    }
    let row = |x: usize| &pts[x * w..(x + 1) * w];
    let mut p: Vec<f64> = row(vtx).iter().map(|x| 4.0 * x).collect();
    for &e in edges {
        let o = level.other_end(e as usize, vtx as Index) as usize;
        for (d, x) in p.iter_mut().zip(row(o)) {
            *d += 4.0 * x;
        }
    }
    for (&g, &local) in faces.iter().zip(level.vertex_face_locals(vtx)) {
        let fv = level.face(g as usize);
        if fv.len() != 4 {
            return None;
        }
        let o = fv[(local as usize + 2) % 4] as usize;
        for (d, x) in p.iter_mut().zip(row(o)) {
            *d += x;
        }
    }
    for d in p.iter_mut() {
        *d /= 14.0;
    }
    let nan = vec![f64::NAN; w];
    Some(LimitSample {
        p,
        du: nan.clone(),
        dv: nan.clone(),
        duu: nan.clone(),
        duv: nan.clone(),
        dvv: nan,
    })
}

/// The exact surface at vertex `vtx` of `level`, hit exactly by the evaluation: its limit
/// position (NaN derivatives, which the parameterization does not define there) once that
/// is final, else `None` to keep refining. It is not final while semi-sharp features at the
/// vertex still decay, next to faces of irregular size (`reg`: the scheme's face size),
/// at an `ordinary` vertex (regular patches a level or two down give the derivatives too),
/// and at a dart until the limit stops moving: a dart's smooth limit mask is not its true
/// limit (the sharp edge changes the subdivision matrix), so it is applied at ever finer
/// levels (`dart` holds the estimates so far, see [`DartLimits`]). `at` is `(vtx, reg,
/// ordinary)`; the position is returned with `origin` added (the points' origin, see
/// [`recenter`]).
pub(crate) fn corner_limit(
    rules: &Rules,
    level: &Level,
    pts: &[f64],
    w: usize,
    (vtx, reg, ordinary): (usize, usize, bool),
    origin: &[f64],
    dart: &mut DartLimits,
) -> Result<Option<LimitSample>> {
    let tag = level.vertex_tags[vtx];
    let regular_faces = level
        .vertex_faces
        .get(vtx)
        .iter()
        .all(|&g| level.face_vertices.count(g as usize) == reg);
    if !regular_faces || tag.semi_sharp || tag.semi_sharp_edges || ordinary {
        return Ok(None);
    }
    if reg == 4 && tag.rule == Rule::Smooth && !tag.boundary && !tag.non_manifold {
        if let Some(sample) = valence_two_limit(level, pts, w, vtx) {
            return Ok(Some(shifted(sample, origin)));
        }
    }
    let mut sample = shifted(vertex_limit(rules, level, pts, vtx, w), origin);
    if tag.rule != Rule::Dart {
        return Ok(Some(sample));
    }
    Ok(dart.settled(&sample.p).map(|p| {
        sample.p = p;
        sample
    }))
}

/// A dart's limit estimates at successive levels (its smooth limit mask applied there). They
/// approach the limit geometrically, at a rate that can be slow: 0.55 a level at a dart of
/// valence 6 among triangles, 46 levels from 1e-3 to 1e-15. Aitken's Δ² extrapolation of the
/// last three estimates (componentwise) removes that rate, so two successive extrapolations
/// agree long before the estimates themselves stop moving.
#[derive(Debug, Clone, Default)]
pub(crate) struct DartLimits {
    estimates: Vec<Vec<f64>>,
    extrapolated: Option<Vec<f64>>,
}

impl DartLimits {
    /// Takes the estimate `p` of the next level; the limit once the estimates, or their
    /// extrapolations, agree to 1e-15 relative.
    fn settled(&mut self, p: &[f64]) -> Option<Vec<f64>> {
        let tol = 1e-15 * p.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let apart = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        };
        if self.estimates.last().is_some_and(|q| apart(p, q) <= tol) {
            return Some(p.to_vec());
        }
        if self.estimates.len() == 3 {
            self.estimates.remove(0);
        }
        self.estimates.push(p.to_vec());
        let [a, b, c] = self.estimates.as_slice() else {
            return None;
        };
        let ext: Vec<f64> = (0..c.len())
            .map(|k| {
                let (d1, d2) = (b[k] - a[k], c[k] - b[k]);
                let den = d2 - d1;
                let x = c[k] - d2 * d2 / den;
                if den != 0.0 && x.is_finite() {
                    x
                } else {
                    c[k]
                }
            })
            .collect();
        if self
            .extrapolated
            .as_ref()
            .is_some_and(|q| apart(&ext, q) <= tol)
        {
            return Some(ext);
        }
        self.extrapolated = Some(ext);
        None
    }
}

/// A vertex that regular patches surround: smooth of valence 4 among quads, or on a straight
/// infinitely sharp crease or boundary (two faces and three edges, or four faces with the
/// two sharp edges opposite).
fn is_ordinary(level: &Level, v: usize) -> bool {
    let tag = level.vertex_tags[v];
    let faces = level.vertex_faces.get(v);
    let edges = level.vertex_edges.get(v);
    if tag.non_manifold
        || level.vertex_sharpness[v] != 0.0
        || faces
            .iter()
            .any(|&f| level.face_vertices.count(f as usize) != 4 || level.face_holes[f as usize])
    {
        return false;
    }
    let sharp: Vec<usize> = (0..edges.len())
        .filter(|&i| crease::is_sharp(level.edge_sharpness[edges[i] as usize]))
        .collect();
    if sharp
        .iter()
        .any(|&i| !crease::is_infinite(level.edge_sharpness[edges[i] as usize]))
    {
        return false;
    }
    match (tag.rule, faces.len(), edges.len(), sharp.len()) {
        (Rule::Smooth, 4, 4, 0) => true,
        (Rule::Crease, 2, 3, 2) => true,
        (Rule::Crease, 4, 4, 2) => (sharp[0] + 2) % 4 == sharp[1],
        _ => false,
    }
}

/// The order of the faces of a [`neighbourhood`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FaceOrder {
    /// The faces it was built around first, in their order, so that after one refinement
    /// their children are the first child faces, then the rings as found.
    SeedsFirst,
    /// The level's own order, which keeps every vertex's fan in the rotation the level gives
    /// it wherever the neighbourhood holds all its faces: Chaikin's rule averages sharpness
    /// (in `f32`) around the fan, so another rotation rounds the child sharpness
    /// differently, and the points with it.
    Level,
}

/// Collects the faces around the vertices of `first`, `rings` rings deep, into a small level
/// of their own (with its tags, see [`sub_level`]), with its vertex data and the faces in
/// the order it holds them (`order`).
fn neighbourhood(
    level: &Level,
    pts: &[f64],
    w: usize,
    first: &[usize],
    rings: usize,
    order: FaceOrder,
    (scheme, options): (Scheme, Options),
) -> (Level, Vec<f64>, Vec<usize>) {
    let seed: Vec<Index> = first.iter().flat_map(|&f| level.face(f)).copied().collect();
    // Sets sized by the neighbourhood, not by the level: the exact modes call this on the
    // whole base mesh for every query.
    let mut in_verts: HashSet<Index> = HashSet::with_capacity(seed.len());
    let mut verts: Vec<Index> = Vec::with_capacity(seed.len());
    for &v in &seed {
        if in_verts.insert(v) {
            verts.push(v);
        }
    }
    let mut in_faces: HashSet<usize> = first.iter().copied().collect();
    let mut faces: Vec<usize> = first.to_vec();
    for ring in 0..rings {
        let mut next = Vec::new();
        for &v in &verts {
            for &g in level.vertex_faces.get(v as usize) {
                if in_faces.insert(g as usize) {
                    faces.push(g as usize);
                    next.extend_from_slice(level.face(g as usize));
                }
            }
        }
        if ring + 1 < rings {
            for x in next {
                if in_verts.insert(x) {
                    verts.push(x);
                }
            }
        }
    }
    if order == FaceOrder::Level {
        faces.sort_unstable();
    }
    // Local vertex ids in order of first use.
    let (sub, used) = sub_level(level, &faces, scheme, options);
    let mut out_pts = Vec::with_capacity(used.len() * w);
    for &x in &used {
        out_pts.extend_from_slice(&pts[x as usize * w..(x as usize + 1) * w]);
    }
    (sub, out_pts, faces)
}

/// Refines the neighbourhood of face `f` of `level` once, `rings` rings of faces deep, in
/// `level`'s order ([`FaceOrder::Level`]): a refiner, the vertex data of its level 1, and
/// the index there of `f`'s first child (child `j`, at corner `j`, is that plus `j`). One
/// ring (the faces at `f`'s corners) is all the limit surface over `f` depends on, and is
/// what OpenSubdiv's Bfr refines; two rings also keep the neighbours' own tags right.
pub(crate) fn refine_locally(
    level: &Level,
    pts: &[f64],
    w: usize,
    f: usize,
    rings: usize,
    scheme: Scheme,
    options: Options,
) -> Result<(Refiner, Vec<f64>, usize)> {
    let (r, sub_points, faces) = refine_around(
        level,
        pts,
        w,
        &[f],
        rings,
        FaceOrder::Level,
        (scheme, options),
    )?;
    let at = faces.binary_search(&f).map_err(|_| Error::NotConverged {
        what: "a face outside its own neighbourhood".into(),
    })?;
    let first_child = r.maps[0].face_child_face(r.level(0)?, at, 0);
    let p1 = r.interpolate(1, w, &sub_points)?;
    Ok((r, p1, first_child))
}

/// The faces around the vertices of `faces` of `level`, `rings` rings deep, refined once as a
/// level of their own (its faces in `order`, which are returned), and the neighbourhood's
/// vertex data, not yet interpolated (so the refined level's tags can still be set).
pub(crate) fn refine_around(
    level: &Level,
    pts: &[f64],
    w: usize,
    faces: &[usize],
    rings: usize,
    order: FaceOrder,
    (scheme, options): (Scheme, Options),
) -> Result<(Refiner, Vec<f64>, Vec<usize>)> {
    let (sub, sub_points, in_order) =
        neighbourhood(level, pts, w, faces, rings, order, (scheme, options));
    Ok((
        Refiner::from_level(sub, scheme, options, 1)?,
        sub_points,
        in_order,
    ))
}

impl ExactSurface {
    /// Values per query of [`ExactSurface::evaluate_many`] for a derivative order.
    pub fn stride(&self, derivatives: usize) -> usize {
        stride(self.width, derivatives)
    }

    /// Evaluates many queries `(faces[i], u[i], v[i])` at once (in parallel), writing per
    /// query the position, then with `derivatives >= 1` dS/du and dS/dv, then with
    /// `derivatives == 2` d²S/du², d²S/du dv and d²S/dv² (`width` values each).
    pub fn evaluate_many(
        &self,
        faces: &[usize],
        u: &[f64],
        v: &[f64],
        derivatives: usize,
    ) -> Result<Vec<f64>> {
        evaluate_many_with(self.width, faces, u, v, derivatives, |f, s, t| {
            self.evaluate(f, s, t)
        })
    }
}

/// Values per query of a batch evaluation of `width`-wide data up to a derivative order.
pub(crate) fn stride(width: usize, derivatives: usize) -> usize {
    width * [1, 3, 6][derivatives.min(2)]
}

/// Runs `eval` on every query `(faces[i], u[i], v[i])` (in parallel) and packs the samples
/// as [`ExactSurface::evaluate_many`] describes; the first error wins and nothing is returned.
pub(crate) fn evaluate_many_with(
    width: usize,
    faces: &[usize],
    u: &[f64],
    v: &[f64],
    derivatives: usize,
    eval: impl Fn(usize, f64, f64) -> Result<LimitSample> + Sync,
) -> Result<Vec<f64>> {
    evaluate_grouped_rows(width, faces, u, v, derivatives, false, |f, params, rows| {
        let stride = rows.len() / params.len().max(1);
        for (&(s, t), row) in params.iter().zip(rows.chunks_exact_mut(stride)) {
            eval(f, s, t)?.pack(row, width);
        }
        Ok(())
    })
}

/// As [`evaluate_many_with`], with `eval` taking all the queries of one face at once when
/// `by_face` (so it can share work among them), else one query at a time, and writing their
/// packed rows itself (one row of [`stride`] values per query, in order).
pub(crate) fn evaluate_grouped_rows(
    width: usize,
    faces: &[usize],
    u: &[f64],
    v: &[f64],
    derivatives: usize,
    by_face: bool,
    eval: impl Fn(usize, &[(f64, f64)], &mut [f64]) -> Result<()> + Sync,
) -> Result<Vec<f64>> {
    if derivatives > 2 {
        return Err(Error::InvalidArgument(format!(
            "derivatives {derivatives}: 0, 1 or 2 supported"
        )));
    }
    if u.len() != faces.len() || v.len() != faces.len() {
        return Err(Error::CountMismatch {
            what: "parameters",
            expected: faces.len(),
            found: u.len().min(v.len()),
        });
    }
    let stride = stride(width, derivatives);
    let n = crate::limits::checked_len(faces.len(), stride, "limit samples")?;
    let mut out = crate::limits::try_zeroed(n)?;
    // Groups of query indices: one per face, or one per query.
    let groups: Vec<Vec<usize>> = if by_face {
        let mut order: Vec<usize> = (0..faces.len()).collect();
        order.sort_by_key(|&i| faces[i]);
        order
            .chunk_by(|&a, &b| faces[a] == faces[b])
            .map(|c| c.to_vec())
            .collect()
    } else {
        (0..faces.len()).map(|i| vec![i]).collect()
    };
    let run = |g: &Vec<usize>| -> Result<Vec<f64>> {
        let params: Vec<(f64, f64)> = g.iter().map(|&i| (u[i], v[i])).collect();
        let mut rows = vec![0.0; g.len() * stride];
        eval(faces[g[0]], &params, &mut rows)?;
        Ok(rows)
    };
    #[cfg(feature = "parallel")]
    let rows: Vec<Vec<f64>> = {
        use rayon::prelude::*;
        groups.par_iter().map(run).collect::<Result<_>>()?
    };
    #[cfg(not(feature = "parallel"))]
    let rows: Vec<Vec<f64>> = groups.iter().map(run).collect::<Result<_>>()?;
    for (g, group) in groups.iter().zip(rows) {
        for (&i, row) in g.iter().zip(group.chunks_exact(stride)) {
            out[i * stride..(i + 1) * stride].copy_from_slice(row);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A zero origin leaves a position's bits alone (a `-0.0` stays negative, as the
    /// compatible mode's patches give it); a moved origin is added back.
    #[test]
    fn shifting_by_a_zero_origin_keeps_signed_zeros() {
        let sample = |p: Vec<f64>| LimitSample {
            p,
            du: vec![],
            dv: vec![],
            duu: vec![],
            duv: vec![],
            dvv: vec![],
        };
        let s = shifted(sample(vec![-0.0, 1.5, -2.0]), &[0.0, 0.0, 0.0]);
        assert_eq!(s.p[0].to_bits(), (-0.0f64).to_bits());
        assert_eq!(s.p[1..], [1.5, -2.0]);
        let s = shifted(sample(vec![-0.0, 1.5, -2.0]), &[0.25, 0.0, 2.0]);
        assert_eq!(s.p, vec![0.25, 1.5, 0.0]);
    }
}
