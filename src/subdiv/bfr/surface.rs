//! The OpenSubdiv-compatible limit surface of a mesh: `Bfr::Surface` with its default options
//! (approximation levels 2 for smooth and 6 for sharp features, Gregory end caps, double
//! precision), evaluated at `(face, u, v)` with first and second derivatives.
//!
//! Bfr hands a face's neighbourhood to `Far::TopologyRefiner::RefineAdaptive` (isolation
//! level 6, secondary level 2, inf-sharp patches on, single-crease patches off) and turns the
//! refined faces below the base face into a quadtree of patches: a face is refined further
//! while `selectFeatureAdaptiveComponents` selects it; a face that is not selected is a
//! regular B-spline patch (with its boundary mask) if `PatchBuilder::IsPatchRegular` says so,
//! else a Gregory patch. Evaluation walks the quadtree to the patch holding `(u, v)`. Here
//! the walk refines the two-ring of the current sub-face at each step (the patch of a face
//! depends on its one-ring only), so only the faces on the path are ever built.
//!
//! Parameterization (`Bfr::Parameterization`): a quad is `[0,1]²` with corner `j` at
//! `(0,0), (1,0), (1,1), (0,1)`; an n-gon is split into n quad sub-faces laid out on a grid
//! of `udim` columns (`udim` = 2 for n = 3, 3 for n = 5..9, 1 + ⌊√(n−1)⌋ from 10), sub-face
//! `k` covering `[k % udim, k % udim + ½] × [k / udim, k / udim + ½]` with its corner 0 at the
//! face's vertex `k`; derivatives are with respect to these `(u, v)`.

use crate::error::{Error, Result};
use crate::subdiv::bfr::hull::bfr_hull_vertices;
use crate::subdiv::bfr::patch::{weigh_into, Patch};
use crate::subdiv::bfr::patch_tree::{Cache, PatchTree};
use crate::subdiv::bfr::span::{count_manifold_corner_span, count_non_manifold_corner_span};
use crate::subdiv::bfr::sparse::refine_selected;
use crate::subdiv::bfr::tags::{face_tags, FarTag};
use crate::subdiv::eval::{
    across, basis, corner_limit, recenter, refine_locally, scale_derivatives, shifted, DartLimits,
    LimitSample, MAX_DEPTH,
};
use crate::subdiv::refiner::Refiner;
use crate::subdiv::sdc::crease::Rule;
use crate::subdiv::sdc::options::{Options, Scheme, VtxBoundaryInterpolation};
use crate::subdiv::topo::descriptor::TopologyDescriptor;
use crate::subdiv::topo::{Index, Level};

/// Bfr's default approximation level for sharp features (`maxPatchDepthSharp`).
pub const APPROX_LEVEL_SHARP: usize = 6;
/// Bfr's default approximation level for smooth features (`maxPatchDepthSmooth`).
pub const APPROX_LEVEL_SMOOTH: usize = 2;

/// How a face's `(u, v)` domain is laid out (`Bfr::Parameterization`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Parameterization {
    /// The unit square.
    Quad,
    /// The unit triangle `u, v ≥ 0, u + v ≤ 1`.
    Triangle,
    /// An n-gon's quad sub-faces on a grid of `udim` columns (see the module notes).
    QuadSubFaces {
        /// Number of sub-faces (the face size).
        faces: usize,
        /// Columns of the grid.
        udim: usize,
    },
}

impl Parameterization {
    /// The parameterization of a face of `size` vertices under `scheme`.
    pub fn of(scheme: Scheme, size: usize) -> Parameterization {
        let regular = if scheme == Scheme::Loop { 3 } else { 4 };
        if size == regular {
            if regular == 4 {
                Parameterization::Quad
            } else {
                Parameterization::Triangle
            }
        } else {
            let udim = if size < 10 {
                2 + usize::from(size > 4)
            } else {
                1 + ((size - 1) as f32).sqrt() as usize
            };
            Parameterization::QuadSubFaces { faces: size, udim }
        }
    }

    /// The number of parameters [`Parameterization::grid`]`(n)` holds, `None` when that
    /// overflows.
    pub fn grid_len(&self, n: usize) -> Option<usize> {
        let n = n.max(1);
        let side = n.checked_add(1)?;
        match *self {
            Parameterization::Quad => side.checked_mul(side),
            Parameterization::Triangle => side.checked_mul(side.checked_add(1)?).map(|x| x / 2),
            Parameterization::QuadSubFaces { faces, .. } => {
                side.checked_mul(side)?.checked_mul(faces)
            }
        }
    }

    /// A grid of `(n + 1)²` parameters over the face's domain, edges included: `(i/n, j/n)`
    /// on a quad, those with `i + j ≤ n` on a triangle, and each sub-face's tile of an n-gon
    /// (`tile + (i/2n, j/2n)`), sub-face after sub-face.
    pub fn grid(&self, n: usize) -> Vec<(f64, f64)> {
        let n = n.max(1);
        let at = |i: usize, scale: f64| scale * i as f64 / n as f64;
        let mut out = Vec::with_capacity(self.grid_len(n).unwrap_or(0));
        // (Plain loops: the iterator chains this was tried with leave valgrind a size hint
        // it takes for uninitialized.)
        match *self {
            Parameterization::Quad => {
                for j in 0..=n {
                    for i in 0..=n {
                        out.push((at(i, 1.0), at(j, 1.0)));
                    }
                }
            }
            Parameterization::Triangle => {
                for j in 0..=n {
                    for i in 0..=n - j {
                        out.push((at(i, 1.0), at(j, 1.0)));
                    }
                }
            }
            Parameterization::QuadSubFaces { faces, udim } => {
                for k in 0..faces {
                    let (tu, tv) = ((k % udim) as f64, (k / udim) as f64);
                    for j in 0..=n {
                        for i in 0..=n {
                            out.push((tu + at(i, 0.5), tv + at(j, 0.5)));
                        }
                    }
                }
            }
        }
        out
    }

    /// The sub-face holding `(u, v)` (0 for a quad or triangle) and the coordinates within
    /// it (`convertCoordToSubFace`, normalized), or `ParameterOutOfDomain` for NaN or a point
    /// outside the face's domain.
    pub fn locate(&self, u: f64, v: f64) -> Result<(usize, f64, f64)> {
        let end = match *self {
            Parameterization::QuadSubFaces { udim, .. } => udim as f64,
            _ => 1.0,
        };
        let bad = |t: f64| Error::ParameterOutOfDomain { t, start: 0.0, end };
        for t in [u, v] {
            if t.is_nan() {
                return Err(bad(t));
            }
        }
        // The offending parameter: the one outside the face's range (else, for a triangle,
        // their sum).
        let (k, s, t) = self
            .sub_face(u, v)
            .filter(|&(_, s, t)| (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t))
            .ok_or_else(|| bad(if (0.0..=end).contains(&u) { v } else { u }))?;
        if *self == Parameterization::Triangle {
            let sum = s + t;
            if sum > 1.0 {
                return Err(bad(u + v));
            }
            // A sum that only rounds to 1 (e.g. (1e-300, 1)) is outside by less than an ulp:
            // onto the edge `s + t = 1` (exactly, `1 - x` being exact for `x` in [1/2, 1]),
            // where the triangle's descent, which follows the exact sum, can end.
            let t_part = sum - s;
            let err = (s - (sum - t_part)) + (t - t_part);
            if sum == 1.0 && err > 0.0 {
                return Ok(if t >= s {
                    (k, 1.0 - t, t)
                } else {
                    (k, s, 1.0 - s)
                });
            }
        }
        Ok((k, s, t))
    }

    /// The sub-face holding `(u, v)` and the coordinates relative to it
    /// (`convertCoordToSubFace`, normalized; in `[0, 1]²` when inside it), or `None` beyond
    /// the grid of sub-faces.
    fn sub_face(&self, u: f64, v: f64) -> Option<(usize, f64, f64)> {
        let Parameterization::QuadSubFaces { faces, udim } = *self else {
            return Some((0, u, v));
        };
        // Bfr assigns a tile's last quarter to the next tile (with negative offsets), so
        // each sub-face owns [tile - 1/4, tile + 3/4); of that only [tile, tile + 1/2] is
        // inside the sub-face.
        let split = |x: f64| {
            let mut tile = x.floor();
            let mut frac = x - tile;
            if frac > 0.75 {
                tile += 1.0;
                frac -= 1.0;
            }
            (tile, 2.0 * frac)
        };
        let (tu, s) = split(u);
        let (tv, t) = split(v);
        if tu < 0.0 || tv < 0.0 {
            return None;
        }
        let (tu, tv) = (tu as usize, tv as usize);
        if tu >= udim {
            return None;
        }
        let k = tv * udim + tu;
        (k < faces).then_some((k, s, t))
    }
}

/// The parameterization of face `face` of `level` under `scheme`, or `IndexOutOfRange`.
pub(crate) fn face_parameterization(
    level: &Level,
    scheme: Scheme,
    face: usize,
) -> Result<Parameterization> {
    if face >= level.face_count() {
        return Err(Error::IndexOutOfRange {
            index: face,
            len: level.face_count(),
        });
    }
    Ok(Parameterization::of(
        scheme,
        level.face_vertices.count(face),
    ))
}

/// Which features adaptive refinement isolates (`Far::internal::FeatureMask`) with Bfr's
/// options: inf-sharp patches on, single-crease patches off, no face-varying channels.
#[derive(Debug, Clone, Copy)]
struct FeatureMask {
    xordinary_interior: bool,
    xordinary_boundary: bool,
    inf_sharp_irregular_dart: bool,
    inf_sharp_irregular_crease: bool,
}

impl FeatureMask {
    /// Levels up to the secondary (smooth) level isolate everything; deeper levels only
    /// semi-sharp, non-manifold and irregular inf-sharp corner features
    /// (`FeatureMask::ReduceFeatures`). Regular inf-sharp creases and corners are never
    /// selected (inf-sharp patches), semi-sharp features and irregular inf-sharp corners
    /// always are.
    fn for_child_level(child_level: usize) -> FeatureMask {
        let all = child_level <= APPROX_LEVEL_SMOOTH;
        FeatureMask {
            xordinary_interior: all,
            xordinary_boundary: all,
            inf_sharp_irregular_dart: all,
            inf_sharp_irregular_crease: all,
        }
    }

    /// `doesInfSharpVTagHaveFeatures` for a corner's or a face's composite tag.
    fn inf_sharp_tag(&self, t: &FarTag) -> bool {
        if t.inf_irregular {
            if t.has_rule(Rule::Corner) {
                true
            } else if t.has_rule(Rule::Crease) {
                if t.boundary {
                    self.xordinary_boundary
                } else {
                    self.inf_sharp_irregular_crease
                }
            } else if t.has_rule(Rule::Dart) {
                self.inf_sharp_irregular_dart
            } else {
                false
            }
        } else {
            // Regular inf-sharp features are patches (never selected), boundary corners
            // sharpened by an interior edge included.
            false
        }
    }

    /// `doesInfSharpFaceHaveFeatures`.
    fn inf_sharp_face(&self, comp: &FarTag, tags: &[FarTag]) -> bool {
        let smooth_corner = comp.has_rule(Rule::Smooth);
        if tags.len() == 4 {
            if smooth_corner {
                return self.inf_sharp_tag(comp);
            }
        } else if smooth_corner && !comp.boundary {
            return self.inf_sharp_tag(comp);
        }
        tags.iter()
            .any(|t| !t.has_rule(Rule::Smooth) && self.inf_sharp_tag(t))
    }

    /// `doesFaceHaveFeatures`: whether face `f` of a level at `depth` is refined further.
    fn selects(&self, level: &Level, f: usize, tags: &[FarTag], reg: usize, depth: usize) -> bool {
        if level.face_vertices.count(f) != reg {
            return true;
        }
        let comp = FarTag::or(tags);
        if comp.incid_irreg_face || comp.non_manifold {
            return true;
        }
        if comp.xordinary && self.xordinary_interior {
            if comp.rule == Rule::Smooth as u8 {
                return true;
            }
            if depth < 2
                && tags
                    .iter()
                    .any(|t| t.xordinary && t.rule == Rule::Smooth as u8)
            {
                return true;
            }
        }
        if comp.rule == Rule::Smooth as u8 {
            return false;
        }
        if comp.semi_sharp || comp.semi_sharp_edges {
            return true;
        }
        if comp.inf_sharp || comp.inf_sharp_edges {
            return self.inf_sharp_face(&comp, tags);
        }
        false
    }
}

/// `PatchBuilder::IsPatchRegular` (inf-sharp features tested, smooth corners not made
/// sharp) for face `f` of a level at `depth`; `irregular_faces` says whether the base
/// face's neighbourhood holds faces of irregular size (an extra level is then needed to
/// isolate extraordinary vertices).
fn is_patch_regular(
    level: &Level,
    f: usize,
    tags: &[FarTag],
    depth: usize,
    irregular_faces: bool,
) -> bool {
    let comp = FarTag::or(tags);
    if !comp.inf_sharp && !comp.inf_sharp_edges {
        return !comp.xordinary;
    }
    if !comp.non_manifold && !comp.xordinary && !comp.inf_irregular {
        return true;
    }
    let extra_level = usize::from(comp.xordinary && irregular_faces);
    if depth > extra_level {
        let inspect = comp.non_manifold || (comp.inf_irregular && comp.inf_sharp_edges);
        if !inspect {
            return !comp.inf_irregular;
        }
    }
    let boundary_faces = if tags.len() == 4 { 2 } else { 3 };
    for (i, t) in tags.iter().enumerate() {
        if !t.non_manifold && !t.xordinary && !t.inf_irregular {
            continue;
        }
        if t.non_manifold {
            let n = count_non_manifold_corner_span(level, f, i);
            if (t.inf_sharp && n != 1) || (!t.inf_sharp && n != boundary_faces) {
                return false;
            }
            continue;
        }
        if t.xordinary && !t.inf_sharp_edges {
            return false;
        }
        if t.inf_irregular {
            if !t.inf_sharp_edges || (t.inf_sharp_crease && t.boundary) {
                return false;
            }
            let n = count_manifold_corner_span(level, f, i);
            if (t.inf_sharp_crease && n != boundary_faces) || (!t.inf_sharp_crease && n != 1) {
                return false;
            }
        }
    }
    true
}

/// `PatchBuilder::GetRegularPatchBoundaryMask` for a quad: bit `k` for edge `k` when it is a
/// boundary, infinitely sharp or non-manifold.
pub(crate) fn quad_boundary_mask(level: &Level, f: usize, comp: &FarTag) -> u32 {
    if !comp.inf_sharp_edges {
        return 0;
    }
    level
        .face_edges(f)
        .iter()
        .enumerate()
        .map(|(k, &e)| {
            let t = level.edge_tags[e as usize];
            u32::from(t.boundary || t.inf_sharp || t.non_manifold) << k
        })
        .sum()
}

/// The 16 control values (`w` each) of the bicubic B-spline patch of quad `f` with boundary
/// mask `mask`: edges in the mask take the cubic B-spline end condition, i.e. phantom points
/// `2 P1 - P2` beyond them (what `boundBasisBSpline` folds into the weights).
pub(crate) fn bspline_points(
    level: &Level,
    pts: &[f64],
    w: usize,
    f: usize,
    mask: u32,
) -> Result<Vec<f64>> {
    let c = level.face(f);
    let missing = || Error::InvalidArgument(format!("regular patch of face {f}: point missing"));
    // grid[row][col]: rows along v, columns along u; the face is rows/cols 1..=2.
    let mut grid = [[usize::MAX; 4]; 4];
    grid[1][1] = c[0] as usize;
    grid[1][2] = c[1] as usize;
    grid[2][2] = c[2] as usize;
    grid[2][1] = c[3] as usize;
    // Edge k's outer cells (next to its first and second vertex).
    let sides: [[(usize, usize); 2]; 4] = [
        [(0, 1), (0, 2)],
        [(1, 3), (2, 3)],
        [(3, 2), (3, 1)],
        [(2, 0), (1, 0)],
    ];
    let mut side_face = [usize::MAX; 4];
    for k in 0..4 {
        if mask & (1 << k) != 0 {
            continue;
        }
        let (g, xa, xb) = across(level, f, c[k], c[(k + 1) % 4]).ok_or_else(missing)?;
        side_face[k] = g;
        grid[sides[k][0].0][sides[k][0].1] = xa as usize;
        grid[sides[k][1].0][sides[k][1].1] = xb as usize;
    }
    // Corner k's diagonal cell, reached through the face across edge k (or edge k-1).
    let diag = [(0, 0), (0, 3), (3, 3), (3, 0)];
    for k in 0..4 {
        let prev = (k + 3) % 4;
        if mask & (1 << k) != 0 || mask & (1 << prev) != 0 {
            continue;
        }
        // Through the face across edge k: its vertex next to corner k is the side cell.
        let nb = grid[sides[k][0].0][sides[k][0].1] as Index;
        let (_, _, x) = across(level, side_face[k], c[k], nb).ok_or_else(missing)?;
        grid[diag[k].0][diag[k].1] = x as usize;
    }
    let at = |r: usize, col: usize| (4 * r + col) * w;
    let mut cp = vec![0.0; 16 * w];
    for r in 0..4 {
        for col in 0..4 {
            let g = grid[r][col];
            if g != usize::MAX {
                cp[at(r, col)..at(r, col) + w].copy_from_slice(&pts[g * w..(g + 1) * w]);
            }
        }
    }
    // Phantom rows and columns: v-boundaries (edges 0 and 2) first, then u-boundaries
    // (edges 3 and 1) over the full height, which also fills the corners.
    let mut phantom = |dst: [usize; 2], a: [usize; 2], b: [usize; 2]| {
        for k in 0..w {
            cp[at(dst[0], dst[1]) + k] = 2.0 * cp[at(a[0], a[1]) + k] - cp[at(b[0], b[1]) + k];
        }
    };
    for col in 0..4 {
        if mask & 1 != 0 {
            phantom([0, col], [1, col], [2, col]);
        }
        if mask & 4 != 0 {
            phantom([3, col], [2, col], [1, col]);
        }
    }
    for r in 0..4 {
        if mask & 8 != 0 {
            phantom([r, 0], [r, 1], [r, 2]);
        }
        if mask & 2 != 0 {
            phantom([r, 3], [r, 2], [r, 1]);
        }
    }
    Ok(cp)
}

/// The bicubic B-spline of the 16 control values `cp` (`width` each, row after row along v;
/// from [`bspline_points`]) at `(s, t)`: the first `out.len() / w` of the position and the
/// five derivatives (packed as [`LimitSample::from_row`] reads them) into `out`.
pub(crate) fn bspline_eval_into(cp: &[f64], w: usize, s: f64, t: f64, out: &mut [f64]) {
    let (bu, bv) = (basis(s), basis(t));
    // Control point 4 r + col weighs bu[du][col] bv[dv][r] for the derivative (du, dv).
    let tensor = |du: usize, dv: usize| -> [f64; 16] {
        std::array::from_fn(|i| bu[du][i % 4] * bv[dv][i / 4])
    };
    weigh_into(
        cp,
        w,
        &[
            tensor(0, 0),
            tensor(1, 0),
            tensor(0, 1),
            tensor(2, 0),
            tensor(1, 1),
            tensor(0, 2),
        ],
        out,
    )
}

/// Bfr's quadtree search over a triangle (`transformUVToTriQuadrant`): the base face's
/// `(u, v)` reduced level by level, the median halving, and whether the current
/// sub-triangle is a rotated (centre) one.
#[derive(Debug, Clone, Copy)]
struct TriSearch {
    u: f64,
    v: f64,
    median: f64,
    rotated: bool,
}

impl TriSearch {
    fn new(u: f64, v: f64) -> TriSearch {
        TriSearch {
            u,
            v,
            median: 0.5,
            rotated: false,
        }
    }

    /// The child (0-2 at the corners, 3 the centre) the search enters next.
    fn step(&mut self) -> usize {
        let m = self.median;
        self.median *= 0.5;
        if !self.rotated {
            if self.u >= m {
                self.u -= m;
                return 1;
            }
            if self.v >= m {
                self.v -= m;
                return 2;
            }
            if self.u + self.v >= m {
                self.rotated = true;
                return 3;
            }
            0
        } else {
            if self.u < m {
                self.v -= m;
                return 1;
            }
            if self.v < m {
                self.u -= m;
                return 2;
            }
            self.u -= m;
            self.v -= m;
            if self.u + self.v < m {
                self.rotated = false;
                return 3;
            }
            0
        }
    }
}

/// One evaluation on its way down the patch tree: its position in the current face (`s`,
/// `t`), its n-gon sub-face, Bfr's triangle search state and a dart's last limit (exact).
#[derive(Debug, Clone)]
pub(crate) struct Query {
    pub(crate) index: usize,
    sub: usize,
    s: f64,
    t: f64,
    tri: TriSearch,
    dart: DartLimits,
}

impl Query {
    /// Moves this query into the child of the current face that holds it and returns the
    /// child's index: an n-gon's sub-face at the base; else the quadrant as Bfr's quadtree
    /// search picks it (upper halves from 1/2 on). OpenSubdiv keeps a quad child's corner 0
    /// at the quadrant's lower-left corner; triangle children 0-2 keep the parent's
    /// orientation at its corners, child 3 (the centre) is turned by half a turn.
    pub(crate) fn enter_child(&mut self, n_gon: bool, reg: usize) -> usize {
        if n_gon {
            self.sub
        } else if reg == 3 {
            let j = self.tri.step();
            (self.s, self.t) = match j {
                0 => (2.0 * self.s, 2.0 * self.t),
                1 => (2.0 * self.s - 1.0, 2.0 * self.t),
                2 => (2.0 * self.s, 2.0 * self.t - 1.0),
                _ => (1.0 - 2.0 * self.s, 1.0 - 2.0 * self.t),
            };
            j
        } else {
            let (qu, qv) = (self.s >= 0.5, self.t >= 0.5);
            self.s = 2.0 * self.s - f64::from(u8::from(qu));
            self.t = 2.0 * self.t - f64::from(u8::from(qv));
            match (qu, qv) {
                (false, false) => 0,
                (true, false) => 1,
                (true, true) => 2,
                (false, true) => 3,
            }
        }
    }
}

/// The first `out.len() / w` parts of the sample of query `q` on its leaf's `patch`
/// (values `w` wide, derivative scale `scale`, 2 per level; `reg` the scheme's regular face
/// size) into `out`, in [`LimitSample::from_row`]'s order.
pub(crate) fn sample_into(
    patch: &Patch,
    q: &Query,
    scale: f64,
    reg: usize,
    w: usize,
    out: &mut [f64],
) {
    patch.evaluate_into(q.s, q.t, out);
    // A rotated sub-triangle runs against the base face's directions: its first derivatives
    // change sign, its second ones do not (OpenSubdiv negates those too, see
    // `EvaluatePatchBasis`; the chain rule keeps them).
    let sign = if reg == 3 && q.tri.rotated { -1.0 } else { 1.0 };
    scale_derivatives(out, w, sign * scale, scale);
}

/// What stays fixed while descending from one base face.
pub(crate) struct Walk<'a> {
    surface: &'a CompatibleSurface,
    /// The scheme's regular face size (4 or 3).
    pub(crate) reg: usize,
    /// The options the hull is refined with.
    pub(crate) local: Options,
    irregular_faces: bool,
    max_depth: usize,
}

impl Walk<'_> {
    /// The surface's scheme.
    pub(crate) fn scheme(&self) -> Scheme {
        self.surface.scheme
    }

    /// Whether face `f` of `level` at `depth` (corner tags `tags`) is a leaf of the patch
    /// tree, and whether its patch is regular. Compatible: Bfr's isolation stops at level
    /// 6, or where its feature mask no longer selects the face. Exact: at a regular patch
    /// once no semi-sharp feature is left to decay, away from non-manifold vertices.
    pub(crate) fn leaf(
        &self,
        level: &Level,
        f: usize,
        tags: &[FarTag],
        depth: usize,
    ) -> Result<(bool, bool)> {
        if depth > self.max_depth {
            return Err(Error::NotConverged {
                what: format!("no patch within {} levels", self.max_depth),
            });
        }
        let regular = is_patch_regular(level, f, tags, depth, self.irregular_faces);
        let leaf = if self.surface.exact {
            // Far takes a face at a non-manifold vertex for regular when the vertex's
            // manifold subset looks like a boundary there; the limit of the whole mesh's
            // refinement is not that patch, so the exact surface refines on.
            let comp = FarTag::or(tags);
            regular && !comp.semi_sharp && !comp.semi_sharp_edges && !comp.non_manifold
        } else {
            depth == APPROX_LEVEL_SHARP
                || !FeatureMask::for_child_level(depth + 1).selects(level, f, tags, self.reg, depth)
        };
        Ok((leaf, regular))
    }

    /// Evaluates `queries` on face `f` of `level` at `depth` (derivative scale `scale`):
    /// those for which `f` is a patch (or, exact, which sit on an irregular vertex) are
    /// written to `out`, the others go on to the child holding them after one refinement of
    /// `f`'s neighbourhood shared by all of them. The exact mode's descent, which stops only
    /// where the queries do, and the compatible mode's for hulls too large for a
    /// [`PatchTree`] (which otherwise holds the whole descent, built once). The exact mode
    /// moves the points' origin along (`origin`, see [`recenter`]); queries that stay
    /// together are followed in a loop, since one may go a thousand levels down.
    #[allow(clippy::too_many_arguments)]
    fn descend(
        &self,
        level: &Level,
        pts: &[f64],
        f: usize,
        depth: usize,
        scale: f64,
        tags: Option<Vec<FarTag>>,
        queries: Vec<Query>,
        origin: &[f64],
        out: &mut [Option<LimitSample>],
    ) -> Result<()> {
        let sf = self.surface;
        let (w, reg) = (sf.width, self.reg);
        let (mut f, mut depth, mut scale, mut tags, mut queries) = (f, depth, scale, tags, queries);
        let mut origin = origin.to_vec();
        let mut owned: Option<(Refiner, Vec<f64>)> = None;
        loop {
            let (level, pts): (&Level, &[f64]) = match &owned {
                None => (level, pts),
                Some((r, p)) => (r.level(1)?, p),
            };
            let tags_now = tags
                .take()
                .unwrap_or_else(|| face_tags(level, f, reg, false));
            let (leaf, regular) = self.leaf(level, f, &tags_now, depth)?;
            if leaf {
                let patch = Patch::new(level, pts, w, f, &tags_now, reg, regular)?;
                let mut row = vec![0.0; 6 * w];
                for q in queries {
                    sample_into(&patch, &q, scale, reg, w, &mut row);
                    out[q.index] = Some(shifted(LimitSample::from_row(&row, w), &origin));
                }
                return Ok(());
            }
            let mut rest = Vec::with_capacity(queries.len());
            for mut q in queries {
                if sf.exact {
                    // Exactly at a triangle's corner: the vertex's limit (see `corner_limit`).
                    let corner = match (q.s, q.t) {
                        (0.0, 0.0) => Some(0),
                        (1.0, 0.0) => Some(1),
                        (0.0, 1.0) => Some(2),
                        _ => None,
                    };
                    if let Some(c) = corner {
                        let vt = tags_now[c];
                        let ordinary = !vt.xordinary && !vt.inf_irregular && !vt.non_manifold;
                        let at = (level.face(f)[c] as usize, reg, ordinary);
                        let rules = &sf.base.rules;
                        if let Some(sample) =
                            corner_limit(rules, level, pts, w, at, &origin, &mut q.dart)?
                        {
                            out[q.index] = Some(sample);
                            continue;
                        }
                    }
                }
                rest.push(q);
            }
            if rest.is_empty() {
                return Ok(());
            }
            // Bfr's surface refines the face's neighbourhood sparsely. The exact one refines
            // two rings of faces, so that the neighbours' own tags and sharpness, which the
            // children of the face's ring inherit, are those of the whole mesh.
            let (r, mut p1, first) = if sf.exact {
                refine_locally(level, pts, w, f, 2, sf.scheme, self.local)?
            } else {
                let (r, p1) = refine_selected(level, pts, w, &[f], (sf.scheme, self.local))?;
                (r, p1, 0)
            };
            let n_gon = level.face_vertices.count(f) != reg;
            let mut groups: Vec<(usize, Vec<Query>)> = Vec::new();
            for mut q in rest {
                let j = first + q.enter_child(n_gon, reg);
                match groups.iter_mut().find(|(g, _)| *g == j) {
                    Some((_, qs)) => qs.push(q),
                    None => groups.push((j, vec![q])),
                }
            }
            if sf.exact {
                recenter(
                    &mut p1,
                    w,
                    r.level(1)?.face(groups[0].0)[0] as usize,
                    &mut origin,
                );
            }
            if let [(j, _)] = groups.as_slice() {
                f = *j;
                queries = groups.pop().map(|(_, qs)| qs).unwrap_or_default();
                depth += 1;
                scale *= 2.0;
                owned = Some((r, p1));
                continue;
            }
            let child_level = r.level(1)?;
            for (j, qs) in groups {
                self.descend(
                    child_level,
                    &p1,
                    j,
                    depth + 1,
                    scale * 2.0,
                    None,
                    qs,
                    &origin,
                    out,
                )?;
            }
            return Ok(());
        }
    }
}

/// The largest control hull evaluated through a cached patch tree: the tree is built over
/// one column per hull vertex, so its first refinement holds about 4 n² values (32 MiB at
/// n = 1024).
const TREE_MAX_HULL: usize = 1024;

/// A mesh with its vertex data, evaluated on the limit surface OpenSubdiv's `Bfr` builds.
#[derive(Debug)]
pub struct CompatibleSurface {
    base: Refiner,
    scheme: Scheme,
    options: Options,
    width: usize,
    points: Vec<f64>,
    /// Refine until the patch is regular instead of stopping where Bfr stops (the exact
    /// surface; used for Loop, whose exact mode shares this descent).
    exact: bool,
    /// Compatible mode: the patch trees built so far, by hull topology.
    trees: Cache,
    /// Compatible mode: the largest control hull (in vertices) evaluated through a patch
    /// tree; larger ones (a vertex of valence in the hundreds) descend with their values.
    tree_max_hull: usize,
}

impl CompatibleSurface {
    /// The surface of `desc` under `scheme` and `options` with vertex data `points` (`width`
    /// per vertex).
    pub fn try_new(
        desc: &TopologyDescriptor,
        scheme: Scheme,
        options: Options,
        width: usize,
        points: &[f64],
    ) -> Result<CompatibleSurface> {
        Self::with_mode(desc, scheme, options, width, points, false)
    }

    /// The exact Loop limit surface: the same descent, refined until the patch holding
    /// `(u, v)` is a regular box-spline patch (or `(u, v)` is an irregular vertex).
    pub(crate) fn exact_loop(
        desc: &TopologyDescriptor,
        options: Options,
        width: usize,
        points: &[f64],
    ) -> Result<CompatibleSurface> {
        Self::with_mode(desc, Scheme::Loop, options, width, points, true)
    }

    fn with_mode(
        desc: &TopologyDescriptor,
        scheme: Scheme,
        options: Options,
        width: usize,
        points: &[f64],
        exact: bool,
    ) -> Result<CompatibleSurface> {
        let base = Refiner::try_new(desc, scheme, options, 0)?;
        base.check_values(0, width, points)?;
        Ok(CompatibleSurface {
            base,
            scheme,
            options,
            width,
            points: points.to_vec(),
            exact,
            trees: Cache::default(),
            tree_max_hull: TREE_MAX_HULL,
        })
    }

    /// Values per vertex.
    pub fn width(&self) -> usize {
        self.width
    }

    /// The `(u, v)` layout of base face `face`.
    pub fn parameterization(&self, face: usize) -> Result<Parameterization> {
        face_parameterization(self.base.level(0)?, self.scheme, face)
    }

    /// The bilinear scheme's limit surface (Bfr's linear surfaces): a quad is its bilinear
    /// patch; an n-gon's sub-face `sub` is the bilinear patch of its vertex, the midpoints of
    /// its two edges there and its centroid, with derivatives per unit of the tile
    /// (`evalMultiLinearBasis`).
    fn linear(&self, face: usize, sub: usize, s: f64, t: f64) -> Result<LimitSample> {
        let w = self.width;
        let fv = self.base.level(0)?.face(face);
        let n = fv.len();
        let at = |x: Index| &self.points[x as usize * w..(x as usize + 1) * w];
        // Corners of the bilinear patch, and the derivative scale of its parameters.
        let (corners, scale): ([Vec<f64>; 4], f64) = if n == 4 {
            ([0, 1, 2, 3].map(|k| at(fv[k]).to_vec()), 1.0)
        } else {
            let mid = |a: Index, b: Index| -> Vec<f64> {
                at(a)
                    .iter()
                    .zip(at(b))
                    .map(|(x, y)| 0.5 * (x + y))
                    .collect()
            };
            let centre: Vec<f64> = (0..w)
                .map(|c| fv.iter().map(|&x| at(x)[c]).sum::<f64>() / n as f64)
                .collect();
            let (prev, next) = (fv[(sub + n - 1) % n], fv[(sub + 1) % n]);
            (
                [
                    at(fv[sub]).to_vec(),
                    mid(fv[sub], next),
                    centre,
                    mid(prev, fv[sub]),
                ],
                2.0,
            )
        };
        let combine = |wt: [f64; 4]| -> Vec<f64> {
            (0..w)
                .map(|c| (0..4).map(|k| wt[k] * corners[k][c]).sum())
                .collect()
        };
        let (sc, tc) = (1.0 - s, 1.0 - t);
        let d1 = scale;
        let d2 = scale * scale;
        Ok(LimitSample {
            p: combine([sc * tc, s * tc, s * t, sc * t]),
            du: combine([-tc * d1, tc * d1, t * d1, -t * d1]),
            dv: combine([-sc * d1, -s * d1, s * d1, sc * d1]),
            duu: vec![0.0; w],
            duv: combine([d2, -d2, d2, -d2]),
            dvv: vec![0.0; w],
        })
    }

    /// Whether base face `face` has a limit surface (`SurfaceFactory::FaceHasLimitSurface`):
    /// not a hole (faces at a smooth boundary under boundary interpolation `None` are holes).
    pub fn has_limit(&self, face: usize) -> Result<bool> {
        self.parameterization(face)?;
        Ok(!self.base.level(0)?.face_holes[face])
    }

    /// The sample at `(u, v)` of base face `face`.
    pub fn evaluate(&self, face: usize, u: f64, v: f64) -> Result<LimitSample> {
        let mut out = self.evaluate_face(face, &[(u, v)])?;
        Ok(out.swap_remove(0))
    }

    /// The samples at `params` of base face `face`, sharing the refinement (Bfr's patch tree)
    /// among them: each node of the descent is refined once for all the queries below it.
    pub fn evaluate_face(&self, face: usize, params: &[(f64, f64)]) -> Result<Vec<LimitSample>> {
        let w = self.width;
        let mut rows = vec![0.0; params.len() * 6 * w];
        self.evaluate_face_rows(face, params, &mut rows)?;
        Ok(rows
            .chunks_exact(6 * w)
            .map(|r| LimitSample::from_row(r, w))
            .collect())
    }

    /// [`CompatibleSurface::evaluate_face`] into packed rows, one per parameter, of the first
    /// `rows.len() / params.len() / width` parts (the layout of `evaluate_many`).
    pub(crate) fn evaluate_face_rows(
        &self,
        face: usize,
        params: &[(f64, f64)],
        rows: &mut [f64],
    ) -> Result<()> {
        let param = self.parameterization(face)?;
        if !self.has_limit(face)? {
            return Err(Error::NoLimitSurface {
                face,
                reason: "a hole (or at a smooth boundary with boundary interpolation none)",
            });
        }
        let stride = rows.len() / params.len().max(1);
        let mut queries = Vec::with_capacity(params.len());
        for (index, &(u, v)) in params.iter().enumerate() {
            let (sub, s, t) = param.locate(u, v)?;
            queries.push(Query {
                index,
                sub,
                s,
                t,
                tri: TriSearch::new(u, v),
                dart: DartLimits::default(),
            });
        }
        if self.scheme == Scheme::Bilinear {
            for (q, row) in queries.iter().zip(rows.chunks_exact_mut(stride)) {
                self.linear(face, q.sub, q.s, q.t)?.pack(row, self.width);
            }
            return Ok(());
        }
        let w = self.width;
        let reg = if self.scheme == Scheme::Loop { 3 } else { 4 };
        // As Bfr: the face's control hull (its one-ring, with the sharpness Bfr gathers) with
        // boundary interpolation edge-only and the crease rules in effect
        // (`FaceSurface::reviseSdcOptionsInEffect`; true corners keep their sharpness as
        // explicit corners), refined on from there.
        let local = Options {
            vtx_boundary: VtxBoundaryInterpolation::EdgeOnly,
            ..self.options
        };
        let walk = |level0: &Level, root: usize, base_tags: &[FarTag]| Walk {
            surface: self,
            reg,
            local,
            irregular_faces: level0.face_vertices.count(root) != reg
                || base_tags.iter().any(|t| t.incid_irreg_face),
            max_depth: if self.exact {
                MAX_DEPTH
            } else {
                APPROX_LEVEL_SHARP
            },
        };
        // The query-driven descent from face `root` of `level0` with its vertex data `pts`,
        // packed into the rows.
        let descend = |level0: &Level, pts: &[f64], root: usize, queries, rows: &mut [f64]| {
            let mut out: Vec<Option<LimitSample>> = vec![None; params.len()];
            let base_tags = face_tags(level0, root, reg, true);
            walk(level0, root, &base_tags).descend(
                level0,
                pts,
                root,
                0,
                1.0,
                Some(base_tags),
                queries,
                &vec![0.0; w],
                &mut out,
            )?;
            for (x, row) in out.into_iter().zip(rows.chunks_exact_mut(stride)) {
                x.ok_or_else(|| Error::NotConverged {
                    what: "limit sample".into(),
                })?
                .pack(row, w);
            }
            Ok(())
        };
        if self.exact {
            // The exact mode refines the whole mesh's neighbourhood, as far as each query
            // needs.
            return descend(self.base.level(0)?, &self.points, face, queries, rows);
        }
        let (desc, verts) =
            bfr_hull_vertices(self.base.level(0)?, face, reg, self.options.vtx_boundary);
        let mut values = Vec::with_capacity(verts.len() * w);
        for &x in &verts {
            values.extend_from_slice(&self.points[x as usize * w..(x as usize + 1) * w]);
        }
        let hull = || Refiner::try_new(&desc, self.scheme, local, 0);
        if verts.len() > self.tree_max_hull {
            // A tree over this many hull vertices would hold rows too long to be worth
            // keeping (and its identity data alone grows as the square): the hull is refined
            // with its values instead, as far as the queries need.
            return descend(hull()?.level(0)?, &values, 0, queries, rows);
        }
        let tree = self.trees.get(&desc, || {
            let r = hull()?;
            let level0 = r.level(0)?;
            let tags = face_tags(level0, 0, reg, true);
            PatchTree::build(&walk(level0, 0, &tags), level0, tags)
        })?;
        tree.evaluate(reg, &values, w, queries, rows);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::topo::descriptor::EdgeCrease;

    #[test]
    fn grid_len_counts_the_grid_and_overflows_to_none() {
        let kinds = [
            Parameterization::Quad,
            Parameterization::Triangle,
            Parameterization::QuadSubFaces { faces: 5, udim: 3 },
        ];
        for p in kinds {
            for n in [0, 1, 2, 3, 7, 10] {
                assert_eq!(p.grid_len(n), Some(p.grid(n).len()), "{p:?} {n}");
            }
            assert_eq!(p.grid_len(usize::MAX), None, "{p:?}");
            assert_eq!(p.grid_len(1 << 32), None, "{p:?}");
        }
    }

    /// A 4 x 4 grid of quads with a semi-sharp crease across it, and a point per vertex that
    /// is not a linear function of the position.
    fn creased_grid() -> (TopologyDescriptor, Vec<f64>) {
        let n = 4;
        let id = |i: usize, j: usize| j * (n + 1) + i;
        let mut d = TopologyDescriptor {
            vertex_count: (n + 1) * (n + 1),
            ..TopologyDescriptor::default()
        };
        for j in 0..n {
            for i in 0..n {
                d.face_counts.push(4);
                d.face_vertices
                    .extend([id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)]);
            }
        }
        for i in 0..n {
            d.creases.push(EdgeCrease {
                v0: id(i, 2),
                v1: id(i + 1, 2),
                sharpness: 2.0,
            });
        }
        let p = (0..=n)
            .flat_map(|j| (0..=n).map(move |i| (i as f64, j as f64)))
            .flat_map(|(x, y)| [x, y, (x * 1.3).sin() * (y * 0.7).cos()])
            .collect();
        (d, p)
    }

    /// A fan of `n` quads around a centre vertex of valence `n` (a boundary at the rim).
    fn fan(n: usize) -> (TopologyDescriptor, Vec<f64>) {
        // Vertex 0 the centre, 1..=n the ring, n+1..=2n the rim points between ring points.
        let mut d = TopologyDescriptor {
            vertex_count: 2 * n + 1,
            ..TopologyDescriptor::default()
        };
        for i in 0..n {
            d.face_counts.push(4);
            d.face_vertices
                .extend([0, 1 + i, 1 + n + i, 1 + (i + 1) % n]);
        }
        let mut p = vec![0.0, 0.0, 1.0];
        for (r, shift) in [(1.0, 0.0), (2.2, 0.5)] {
            for i in 0..n {
                let a = std::f64::consts::TAU * (i as f64 + shift) / n as f64;
                p.extend([r * a.cos(), r * a.sin(), (3.0 * a).sin() * 0.2]);
            }
        }
        (d, p)
    }

    /// Hulls beyond `tree_max_hull` descend with their values instead of through a tree; both
    /// paths give the same surface (to rounding: the tree sums weights first).
    #[test]
    fn large_hulls_descend_with_their_values_to_the_same_samples() {
        for (d, p) in [creased_grid(), fan(7), fan(40)] {
            let tree =
                CompatibleSurface::try_new(&d, Scheme::Catmark, Options::default(), 3, &p).unwrap();
            let mut direct =
                CompatibleSurface::try_new(&d, Scheme::Catmark, Options::default(), 3, &p).unwrap();
            direct.tree_max_hull = 0;
            let grid = Parameterization::Quad.grid(4);
            for f in 0..d.face_counts.len() {
                let (a, b) = (
                    tree.evaluate_face(f, &grid).unwrap(),
                    direct.evaluate_face(f, &grid).unwrap(),
                );
                for (x, y) in a.iter().zip(&b) {
                    let parts = [
                        (&x.p, &y.p),
                        (&x.du, &y.du),
                        (&x.dv, &y.dv),
                        (&x.duu, &y.duu),
                        (&x.duv, &y.duv),
                        (&x.dvv, &y.dvv),
                    ];
                    for (k, (u, v)) in parts.iter().enumerate() {
                        for (s, t) in u.iter().zip(v.iter()) {
                            assert!(
                                (s - t).abs() <= 1e-12 * (1.0 + t.abs()),
                                "face {f} part {k}: {s} vs {t}"
                            );
                        }
                    }
                }
            }
            assert!(tree.trees.len() >= 1);
            assert_eq!(direct.trees.len(), 0);
        }
    }

    /// Past the cache's budget the trees are built, used and dropped: the samples are the
    /// same, and nothing is kept.
    #[test]
    fn trees_beyond_the_budget_are_not_kept_and_give_the_same_samples() {
        let (d, p) = creased_grid();
        let kept =
            CompatibleSurface::try_new(&d, Scheme::Catmark, Options::default(), 3, &p).unwrap();
        let mut dropped =
            CompatibleSurface::try_new(&d, Scheme::Catmark, Options::default(), 3, &p).unwrap();
        dropped.trees = Cache::with_budget(0);
        let grid = Parameterization::Quad.grid(4);
        for f in 0..d.face_counts.len() {
            assert_eq!(
                kept.evaluate_face(f, &grid).unwrap(),
                dropped.evaluate_face(f, &grid).unwrap(),
                "face {f}"
            );
        }
        assert!(kept.trees.len() > 1);
        assert_eq!(dropped.trees.len(), 0);
    }
}
