//! A leaf of Bfr's patch tree: a regular B-spline or box-spline patch, or a Gregory end cap,
//! with its control points stored densely. The control points are rows of whatever values
//! the patch was built from: the vertex data themselves, or (for a cached patch tree) the
//! weights of the face's control-hull vertices, turned into values by [`Patch::applied`].

use crate::error::Result;
use crate::subdiv::bfr::gregory::{gregory_basis, gregory_patch};
use crate::subdiv::bfr::loop_patch::{
    bound_box_spline, box_spline_basis, gregory_tri_basis, gregory_tri_patch, tri_boundary_mask,
    tri_regular_patch_points,
};
use crate::subdiv::bfr::surface::{bspline_eval_into, bspline_points, quad_boundary_mask};
use crate::subdiv::bfr::tags::FarTag;
use crate::subdiv::topo::{Index, Level};

/// The kind of a patch, which fixes its basis.
#[derive(Debug, Clone, Copy)]
enum Kind {
    /// A bicubic B-spline: 16 control points (phantom points beyond the boundary mask
    /// included).
    BSpline,
    /// A quartic box spline (Loop) with its boundary mask: 12 points.
    BoxSpline(u32),
    /// A Gregory quad: 20 points.
    Gregory,
    /// A Gregory triangle: 18 points.
    GregoryTri,
}

/// A patch and its control points, each `width` values.
#[derive(Debug, Clone)]
pub(crate) struct Patch {
    kind: Kind,
    width: usize,
    cp: Vec<f64>,
}

impl Patch {
    /// The patch of face `f` of `level` (`regular`: as `PatchBuilder::IsPatchRegular` says,
    /// `tags` the corners' Far tags, `reg` the scheme's regular face size) over the level's
    /// vertex data `pts` (`w` each).
    pub(crate) fn new(
        level: &Level,
        pts: &[f64],
        w: usize,
        f: usize,
        tags: &[FarTag],
        reg: usize,
        regular: bool,
    ) -> Result<Patch> {
        let (kind, cp) = match (reg, regular) {
            (4, true) => {
                let mask = quad_boundary_mask(level, f, &FarTag::or(tags));
                (Kind::BSpline, bspline_points(level, pts, w, f, mask)?)
            }
            (4, false) => (
                Kind::Gregory,
                dense(pts, w, &gregory_patch(level, f, tags)?),
            ),
            (_, true) => {
                let mask = tri_boundary_mask(level, f, tags);
                let mut cp = Vec::with_capacity(12 * w);
                for x in tri_regular_patch_points(level, f, mask) {
                    cp.extend_from_slice(&pts[x as usize * w..(x as usize + 1) * w]);
                }
                (Kind::BoxSpline(mask), cp)
            }
            (_, false) => (
                Kind::GregoryTri,
                dense(pts, w, &gregory_tri_patch(level, f, tags)?),
            ),
        };
        Ok(Patch { kind, width: w, cp })
    }

    /// Bytes held by the patch.
    pub(crate) fn bytes(&self) -> usize {
        std::mem::size_of::<Patch>() + 8 * self.cp.len()
    }

    /// This patch, built over the weights of `values.len() / w` hull vertices (one column
    /// each), with those weights applied to the hull's `values` (`w` each): the same patch
    /// of the values themselves.
    pub(crate) fn applied(&self, values: &[f64], w: usize) -> Patch {
        let n = self.width;
        debug_assert_eq!(values.len(), n * w);
        let mut cp = vec![0.0; self.cp.len() / n * w];
        for (row, out) in self.cp.chunks_exact(n).zip(cp.chunks_exact_mut(w)) {
            for (&c, v) in row.iter().zip(values.chunks_exact(w)) {
                if c != 0.0 {
                    for (o, x) in out.iter_mut().zip(v) {
                        *o += c * x;
                    }
                }
            }
        }
        Patch {
            kind: self.kind,
            width: w,
            cp,
        }
    }

    /// The first `out.len() / width` of the position and the five derivatives in the face's
    /// own `(s, t)` (`p`, `du`, `dv`, `duu`, `duv`, `dvv`) into `out`.
    pub(crate) fn evaluate_into(&self, s: f64, t: f64, out: &mut [f64]) {
        let w = self.width;
        match self.kind {
            Kind::BSpline => bspline_eval_into(&self.cp, w, s, t, out),
            Kind::BoxSpline(mask) => {
                let mut b = box_spline_basis(s, t);
                if mask != 0 {
                    bound_box_spline(mask, &mut b);
                }
                weigh_into(&self.cp, w, &b, out)
            }
            Kind::Gregory => weigh_into(&self.cp, w, &gregory_basis(s, t), out),
            Kind::GregoryTri => weigh_into(&self.cp, w, &gregory_tri_basis(s, t), out),
        }
    }
}

/// The patch points `rows` (each a combination of level vertices) as values: row `i` is
/// `Σ_(x, c) c · pts[x]`.
fn dense(pts: &[f64], w: usize, rows: &[Vec<(Index, f64)>]) -> Vec<f64> {
    let mut cp = vec![0.0; rows.len() * w];
    for (row, out) in rows.iter().zip(cp.chunks_exact_mut(w)) {
        for &(x, c) in row {
            for (o, y) in out
                .iter_mut()
                .zip(&pts[x as usize * w..(x as usize + 1) * w])
            {
                *o += c * y;
            }
        }
    }
    cp
}

/// The sums `Σ_i basis[k][i] · cp[i]` for the first `out.len() / w` basis kinds `k` into
/// `out` (each control point read once for all of them).
pub(crate) fn weigh_into<const N: usize>(
    cp: &[f64],
    w: usize,
    basis: &[[f64; N]; 6],
    out: &mut [f64],
) {
    out.fill(0.0);
    for (i, row) in cp.chunks_exact(w).enumerate().take(N) {
        for (part, b) in out.chunks_exact_mut(w).zip(basis) {
            let bi = b[i];
            for (d, y) in part.iter_mut().zip(row) {
                *d += bi * y;
            }
        }
    }
}
