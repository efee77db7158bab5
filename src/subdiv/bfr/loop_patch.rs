//! Loop (triangle) patches as OpenSubdiv builds and evaluates them: the regular quartic
//! box-spline patch of 12 points (`Far::PatchDescriptor::LOOP`, `EvalBasisBoxSplineTri`),
//! its boundary variants (`boundBasisBoxSplineTri` with the 5-bit mask of
//! `PatchBuilder::GetRegularPatchBoundaryMask`), its points (`getTriRegularPatchPoints`), and
//! the 18-point quartic Gregory triangle used at irregular corners
//! (`GREGORY_TRIANGLE`: `EvalBasisGregoryTri` and `Far`'s `GregoryTriConverter`).
//!
//! Parameterisation (Far's): corner 0 at (s,t) = (0,0), corner 1 at (1,0), corner 2 at
//! (0,1); barycentric u = s, v = t, w = 1 − s − t.

use std::f64::consts::PI;

use super::source_patch::{face_points, irregular_patch_rows, FacePoints, SourcePatch};
use super::tags::FarTag;
use crate::error::Result;
use crate::subdiv::sdc::crease::{self, Rule};
use crate::subdiv::sdc::mask::Mask;
use crate::subdiv::sdc::options::{Options, Scheme};
use crate::subdiv::sdc::scheme::{Rules, VertexHood};
use crate::subdiv::topo::level::{Index, Level};

/// The derivative orders of the six weight sets: P, Ds, Dt, Dss, Dst, Dtt.
const ORDERS: [(u32, u32); 6] = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];

/// Exponents (of s, of t) of the 15 bivariate monomials up to degree 4, in the order of
/// Far's box-spline coefficient matrix: 1, s, t, s², st, t², s³, s²t, st², t³, s⁴, s³t, s²t²,
/// st³, t⁴.
const MONOMIALS: [(u32, u32); 15] = [
    (0, 0),
    (1, 0),
    (0, 1),
    (2, 0),
    (1, 1),
    (0, 2),
    (3, 0),
    (2, 1),
    (1, 2),
    (0, 3),
    (4, 0),
    (3, 1),
    (2, 2),
    (1, 3),
    (0, 4),
];

/// Twelve times the quartic box-spline basis functions in monomial form (Stam, "Evaluation
/// of Loop subdivision surfaces", with w eliminated), one row per patch point in Far's order:
///
/// ```text
///          10----11
///         /  \  /  \
///        7----8----9
///       / \  / \  / \
///      3---4----5----6
///       \ / \  / \  /
///        0----1----2
/// ```
///
/// Points 4, 5 and 8 are the face's corners 0, 1 and 2.
const BOX_SPLINE_12: [[i8; 15]; 12] = [
    [1, -2, -4, 0, 6, 6, 2, 0, -6, -4, -1, -2, 0, 2, 1],
    [1, 2, -2, 0, -6, 0, -4, 0, 6, 2, 2, 4, 0, -2, -1],
    [0, 0, 0, 0, 0, 0, 2, 0, 0, 0, -1, -2, 0, 0, 0],
    [1, -4, -2, 6, 6, 0, -4, -6, 0, 2, 1, 2, 0, -2, -1],
    [6, 0, 0, -12, -12, -12, 8, 12, 12, 8, -1, -2, 0, -2, -1],
    [1, 4, 2, 6, 6, 0, -4, -6, -12, -4, -1, -2, 0, 4, 2],
    [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 2, 0, 0, 0],
    [1, -2, 2, 0, -6, 0, 2, 6, 0, -4, -1, -2, 0, 4, 2],
    [1, 2, 4, 0, 6, 6, -4, -12, -6, -4, 2, 4, 0, -2, -1],
    [0, 0, 0, 0, 0, 0, 2, 6, 6, 2, -1, -2, 0, -2, -1],
    [0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 0, 0, 0, -2, -1],
    [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 1],
];

/// `x^0 .. x^4`.
fn powers(x: f64) -> [f64; 5] {
    let mut p = [1.0; 5];
    for k in 1..5 {
        p[k] = p[k - 1] * x;
    }
    p
}

/// The weights of the 12 box-spline points for the position and first and second
/// derivatives at (s, t) (`EvalBasisBoxSplineTri`). The derivatives are those of the
/// polynomial basis, as Far's precomputed derivative tables are.
pub(crate) fn box_spline_basis(s: f64, t: f64) -> [[f64; 12]; 6] {
    // FALLING[n][k] = n (n - 1) … (n - k + 1), the factor of the k-th derivative of x^n.
    const FALLING: [[f64; 3]; 5] = [
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.0],
        [1.0, 2.0, 2.0],
        [1.0, 3.0, 6.0],
        [1.0, 4.0, 12.0],
    ];
    const COEFFICIENTS: [[f64; 15]; 12] = {
        let mut c = [[0.0; 15]; 12];
        let mut i = 0;
        while i < 12 {
            let mut j = 0;
            while j < 15 {
                c[i][j] = BOX_SPLINE_12[i][j] as f64;
                j += 1;
            }
            i += 1;
        }
        c
    };
    let (ps, pt) = (powers(s), powers(t));
    let mut w = [[0.0; 12]; 6];
    for (wk, &(ds, dt)) in w.iter_mut().zip(&ORDERS) {
        // d^(ds+dt) / ds^ds dt^dt of each monomial s^a t^b.
        let mut m = [0.0; 15];
        for (mi, &(a, b)) in m.iter_mut().zip(&MONOMIALS) {
            if ds <= a && dt <= b {
                *mi = FALLING[a as usize][ds as usize]
                    * FALLING[b as usize][dt as usize]
                    * ps[(a - ds) as usize]
                    * pt[(b - dt) as usize];
            }
        }
        for (wi, row) in wk.iter_mut().zip(&COEFFICIENTS) {
            let sum: f64 = row.iter().zip(&m).map(|(&c, &x)| c * x).sum();
            *wi = sum / 12.0;
        }
    }
    w
}

/// Splits the 5-bit triangle boundary mask into its boundary-edge bits and its
/// "boundary vertex" bits (vertices on a boundary whose edges in the face are not), as
/// `boundBasisBoxSplineTri` reads it: upper bits 0 give edges only, 1 vertices only, 2 one
/// edge with the opposite vertex.
fn split_tri_mask_for_basis(mask: u32) -> (u32, u32) {
    let upper = (mask >> 3) & 3;
    let lower = mask & 7;
    match upper {
        1 => (0, lower),
        // The vertex opposite edge i is vertex i + 2.
        2 => (lower, ((lower & 1) << 2) | (lower >> 1)),
        _ => (lower, 0),
    }
}

/// Moves the weight of phantom point `p` onto `a + b − c` (its reflection) and clears it.
fn reflect(w: &mut [f64; 12], p: usize, a: usize, b: usize, c: usize) {
    let x = w[p];
    w[a] += x;
    w[b] += x;
    w[c] -= x;
    w[p] = 0.0;
}

/// Boundary weights of one weight set: the points missing beyond boundary edges and
/// around boundary vertices are extrapolated linearly from the points present
/// (`boundBasisBoxSplineTri`), in Far's order of application.
fn bound_weights(e_bits: u32, v_bits: u32, w: &mut [f64; 12]) {
    // Per boundary edge i, the reflections (phantom, a, b, c) of its three phantom points:
    // the first when the previous edge (i + 2) is a boundary too, else the second; the
    // middle one; the fourth when the next edge (i + 1) is a boundary too, else the fifth.
    const EDGES: [[[usize; 4]; 5]; 3] = [
        [
            [0, 4, 4, 8],
            [0, 4, 3, 7],
            [1, 4, 5, 8],
            [2, 5, 5, 8],
            [2, 5, 6, 9],
        ],
        [
            [6, 5, 5, 4],
            [6, 5, 2, 1],
            [9, 5, 8, 4],
            [11, 8, 8, 4],
            [11, 8, 10, 7],
        ],
        [
            [10, 8, 8, 5],
            [10, 8, 11, 9],
            [7, 8, 4, 5],
            [3, 4, 4, 5],
            [3, 4, 0, 1],
        ],
    ];
    // Per boundary vertex, the reflections of its two phantom points.
    const VERTICES: [[[usize; 4]; 2]; 3] = [
        [[3, 4, 7, 8], [0, 4, 1, 5]],
        [[2, 5, 1, 4], [6, 5, 9, 8]],
        [[11, 8, 9, 5], [10, 8, 7, 4]],
    ];
    let e = |i: usize| e_bits & (1 << i) != 0;
    let mut apply = |[p, a, b, c]: [usize; 4]| reflect(w, p, a, b, c);
    for (i, r) in EDGES.iter().enumerate() {
        if e(i) {
            apply(if e((i + 2) % 3) { r[0] } else { r[1] });
            apply(r[2]);
            apply(if e((i + 1) % 3) { r[3] } else { r[4] });
        }
    }
    for (i, r) in VERTICES.iter().enumerate() {
        if v_bits & (1 << i) != 0 {
            apply(r[0]);
            apply(r[1]);
        }
    }
}

/// Applies the encoded boundary `mask` to all six weight sets (`boundBasisBoxSplineTri`).
pub(crate) fn bound_box_spline(mask: u32, w: &mut [[f64; 12]; 6]) {
    if mask == 0 {
        return;
    }
    let (e_bits, v_bits) = split_tri_mask_for_basis(mask);
    for set in w.iter_mut() {
        bound_weights(e_bits, v_bits, set);
    }
}

/// Packs boundary-edge and boundary-vertex bits into Far's 5-bit mask
/// (`encodeTriBoundaryMask`): vertex bits are only kept when no edge is a boundary, or
/// when a single boundary edge has all three vertices on boundaries.
fn encode_tri_mask(e_bits: u32, v_bits: u32) -> u32 {
    let (upper, lower) = if v_bits == 0 {
        (0, e_bits)
    } else if e_bits == 0 {
        (1, v_bits)
    } else if v_bits == 7 && matches!(e_bits, 1 | 2 | 4) {
        (2, e_bits)
    } else {
        (0, e_bits)
    };
    (upper << 3) | lower
}

/// The boundary-edge and boundary-vertex bits of a 5-bit mask (`decodeTriBoundaryMask`):
/// with edges only, the vertices at their ends are implied.
fn decode_tri_mask(mask: u32) -> (u32, u32) {
    const ENDS_OF_EDGES: [u32; 8] = [0, 3, 6, 7, 5, 7, 7, 7];
    let lower = mask & 7;
    match (mask >> 3) & 3 {
        1 => (0, lower),
        2 => (lower, 7),
        _ => (lower, ENDS_OF_EDGES[lower as usize]),
    }
}

/// The encoded boundary mask of a regular triangle (`GetRegularPatchBoundaryMask` with
/// inf-sharp features not approximated as smooth): bit i of the edges for face edge i
/// (from corner i to i+1) being a boundary, inf-sharp or non-manifold edge, and bit i of
/// the vertices for corner i having such features. `tags` are the corners' tags.
pub(crate) fn tri_boundary_mask(level: &Level, face: usize, tags: &[FarTag]) -> u32 {
    if !FarTag::or(&tags[..3]).inf_sharp_edges {
        return 0;
    }
    let edges = level.face_edges(face);
    let mut e_bits = 0;
    let mut v_bits = 0;
    for i in 0..3 {
        let et = level.edge_tags[edges[i] as usize];
        if et.boundary || et.inf_sharp || et.non_manifold {
            e_bits |= 1 << i;
        }
        let vt = &tags[i];
        if vt.boundary || vt.inf_sharp_edges || vt.non_manifold {
            v_bits |= 1 << i;
        }
    }
    if e_bits == 0 && v_bits == 0 {
        0
    } else {
        encode_tri_mask(e_bits, v_bits)
    }
}

/// The face after the one at `i` in the incident faces of `v`, and `v`'s position in it
/// (`getNextFaceInVertFaces`): by index around a manifold vertex, otherwise across the
/// face's edge entering `v`.
fn next_face(level: &Level, v: usize, i: usize, manifold: bool) -> (usize, usize) {
    let faces = level.vertex_faces.get(v);
    let locals = level.vertex_face_locals(v);
    if manifold {
        let j = (i + 1) % faces.len();
        return (faces[j] as usize, locals[j] as usize);
    }
    let f = faces[i] as usize;
    let fe = level.face_edges(f);
    let e = fe[(locals[i] as usize + fe.len() - 1) % fe.len()] as usize;
    let ef = level.edge_faces.get(e);
    let g = if ef[0] as usize == f { ef[1] } else { ef[0] } as usize;
    let pos = level.face_edges(g).iter().position(|&x| x as usize == e);
    (g, pos.unwrap_or(0))
}

/// The face before the one at `i` in the incident faces of `v`, and `v`'s position in it
/// (`getPrevFaceInVertFaces`), across the face's edge leaving `v` when non-manifold.
fn prev_face(level: &Level, v: usize, i: usize, manifold: bool) -> (usize, usize) {
    let faces = level.vertex_faces.get(v);
    let locals = level.vertex_face_locals(v);
    if manifold {
        let j = (i + faces.len() - 1) % faces.len();
        return (faces[j] as usize, locals[j] as usize);
    }
    let f = faces[i] as usize;
    let fe = level.face_edges(f);
    let e = fe[locals[i] as usize] as usize;
    let ef = level.edge_faces.get(e);
    let g = if ef[0] as usize == f { ef[1] } else { ef[0] } as usize;
    let pos = level.face_edges(g).iter().position(|&x| x as usize == e);
    (g, (pos.unwrap_or(0) + 1) % fe.len())
}

/// Position of `f` among the incident faces of `v` (the first occurrence).
fn face_in_vertex(level: &Level, v: usize, f: usize) -> usize {
    level
        .vertex_faces
        .get(v)
        .iter()
        .position(|&x| x as usize == f)
        .unwrap_or(0)
}

/// The 12 points of the regular Loop patch of triangle `face` in Far's order
/// (`getTriRegularPatchPoints` with `fillMissingBoundaryPoints`): points missing beyond
/// boundaries are filled with the face's first vertex (their weights are zero after
/// `bound_box_spline` with the same mask).
pub(crate) fn tri_regular_patch_points(level: &Level, face: usize, mask: u32) -> [Index; 12] {
    // Patch points of each corner: the corner, then the three exterior points met turning
    // from the face's third edge away from the face.
    const CORNER_POINTS: [[usize; 4]; 3] = [[4, 7, 3, 0], [5, 1, 2, 6], [8, 9, 11, 10]];
    let interior_patch = mask == 0;
    let (e_mask, v_mask) = if interior_patch {
        (0, 0)
    } else {
        decode_tri_mask(mask)
    };
    let fv = level.face(face);
    let fill = fv[0];
    let pt = |f: usize, i: usize| level.face(f)[i % 3];
    let mut points = [fill; 12];
    for (i, cp) in CORNER_POINTS.iter().enumerate() {
        let v = fv[i] as usize;
        let faces = level.vertex_faces.get(v);
        let locals = level.vertex_face_locals(v);
        let manifold = !level.vertex_tags[v].non_manifold;
        let fi = face_in_vertex(level, v, face);
        let edge = |k: usize| e_mask & (1 << (k % 3)) != 0;
        if interior_patch || v_mask & (1 << i) == 0 {
            // A regular interior corner: six faces around it.
            let (j2, j3) = ((fi + 2) % 6, (fi + 3) % 6);
            let (f2, l2) = (faces[j2] as usize, locals[j2] as usize);
            let (f3, l3) = (faces[j3] as usize, locals[j3] as usize);
            points[cp[1]] = pt(f2, l2 + 1);
            points[cp[2]] = pt(f3, l3 + 1);
            points[cp[3]] = pt(f3, l3 + 2);
        } else if edge(i) && edge(i + 2) {
            // Both of the corner's edges in the face are boundaries: nothing beyond.
        } else if edge(i) {
            // The outgoing edge is a boundary: the face is the first of three.
            let (f2, l2) = if manifold {
                let j = (fi + 2) % faces.len();
                (faces[j] as usize, locals[j] as usize)
            } else {
                let (f1, _) = next_face(level, v, fi, false);
                next_face(level, v, face_in_vertex(level, v, f1), false)
            };
            points[cp[1]] = pt(f2, l2 + 1);
            points[cp[2]] = pt(f2, l2 + 2);
        } else if edge(i + 2) {
            // The incoming edge is a boundary: the face is the last of three.
            let (f0, l0) = if manifold {
                let j = (fi + faces.len() - 2) % faces.len();
                (faces[j] as usize, locals[j] as usize)
            } else {
                let (f1, _) = prev_face(level, v, fi, false);
                prev_face(level, v, face_in_vertex(level, v, f1), false)
            };
            points[cp[3]] = pt(f0, l0 + 1);
        } else {
            // A boundary vertex whose edges in the face are interior: the middle of three.
            let (f2, l2) = next_face(level, v, fi, manifold);
            points[cp[1]] = pt(f2, l2 + 2);
        }
        points[cp[0]] = fv[i];
    }
    points
}

/// Position in Far's 15-point quartic Bézier triangle of the control point with
/// exponents `i` of u and `j` of v (rows of constant j, i increasing).
fn bezier_index(i: usize, j: usize) -> usize {
    const ROW_START: [usize; 5] = [0, 5, 9, 12, 14];
    ROW_START[j] + i
}

/// `∂^(ds+dt) (c u^i v^j w^k)` with u = s, v = t, w = 1 − s − t, from the powers `pw` of
/// u, v and w.
fn bernstein_term(c: f64, i: u32, j: u32, k: u32, ds: u32, dt: u32, pw: &[[f64; 5]; 3]) -> f64 {
    if c == 0.0 {
        return 0.0;
    }
    let dk = |kk: u32| if kk == 0 { 0.0 } else { kk as f64 };
    if ds > 0 {
        let a = if i > 0 {
            bernstein_term(c * i as f64, i - 1, j, k, ds - 1, dt, pw)
        } else {
            0.0
        };
        let b = if k > 0 {
            bernstein_term(c * dk(k), i, j, k - 1, ds - 1, dt, pw)
        } else {
            0.0
        };
        a - b
    } else if dt > 0 {
        let a = if j > 0 {
            bernstein_term(c * j as f64, i, j - 1, k, ds, dt - 1, pw)
        } else {
            0.0
        };
        let b = if k > 0 {
            bernstein_term(c * dk(k), i, j, k - 1, ds, dt - 1, pw)
        } else {
            0.0
        };
        a - b
    } else {
        c * pw[0][i as usize] * pw[1][j as usize] * pw[2][k as usize]
    }
}

/// The quartic Bernstein basis of the triangle and its derivatives in Far's point order
/// (`EvalBasisBezierTri`).
fn bezier_tri_basis(s: f64, t: f64) -> [[f64; 15]; 6] {
    const FACT: [f64; 5] = [1.0, 1.0, 2.0, 6.0, 24.0];
    let pw = [powers(s), powers(t), powers(1.0 - s - t)];
    let mut b = [[0.0; 15]; 6];
    for (n, &(ds, dt)) in ORDERS.iter().enumerate() {
        for j in 0..5usize {
            for i in 0..5 - j {
                let k = 4 - i - j;
                let c = FACT[4] / (FACT[i] * FACT[j] * FACT[k]);
                b[n][bezier_index(i, j)] =
                    bernstein_term(c, i as u32, j as u32, k as u32, ds, dt, &pw);
            }
        }
    }
    b
}

/// The weights of the 18 Gregory-triangle points at (s, t) (`EvalBasisGregoryTri`). The
/// points are grouped by corner — P, Ep, Em, Fp, Fm for corners 0, 1, 2 — followed by the
/// three quartic mid-edge points of edges 0, 1, 2. Each interior Bézier point is the
/// rational blend of a face-point pair (weights u/(u+v) and v/(u+v) at corner 0's, and
/// cyclically). As in Far (without `OPENSUBDIV_GREGORY_EVAL_TRUE_DERIVATIVES`), the
/// derivatives are those of the Bézier triangle whose interior points are the blends at
/// (s, t): the rational factors are not differentiated.
pub(crate) fn gregory_tri_basis(s: f64, t: f64) -> [[f64; 18]; 6] {
    let (u, v, w) = (s, t, 1.0 - s - t);
    let pair = |a: f64, b: f64| {
        if a + b > 0.0 {
            (a / (a + b), b / (a + b))
        } else {
            (1.0, 0.0)
        }
    };
    let g = [pair(u, v), pair(v, w), pair(w, u)];
    let bz = bezier_tri_basis(s, t);
    let mut out = [[0.0; 18]; 6];
    for (o, b) in out.iter_mut().zip(&bz) {
        // Corner 0 (u⁰v⁰w⁴), corner 1 (u⁴), corner 2 (v⁴), each with its two edge points,
        // its face-point pair and the mid-edge point of the edge leaving it.
        *o = [
            b[0],
            b[1],
            b[5],
            b[6] * g[0].0,
            b[6] * g[0].1,
            b[4],
            b[8],
            b[3],
            b[7] * g[1].0,
            b[7] * g[1].1,
            b[14],
            b[12],
            b[13],
            b[10] * g[2].0,
            b[10] * g[2].1,
            b[2],
            b[11],
            b[9],
        ];
    }
    out
}

/// What the Gregory triangle conversion reads of one corner of a source patch
/// (`Far::SourcePatch::Corner` and its ring from `GetCornerRingPoints`).
#[derive(Debug, Clone, Default)]
pub(crate) struct TriCorner {
    /// Faces in the corner's span.
    pub num_faces: usize,
    /// Position of the patch face in the span.
    pub face_in_ring: usize,
    /// The span is bounded.
    pub boundary: bool,
    /// The corner is inf-sharp.
    pub sharp: bool,
    /// The ring of source points (indices into the source points): the far end of each
    /// edge of the span, in order; the patch face lies between ring entries
    /// `face_in_ring` (corner + 1) and `face_in_ring + 1` (corner + 2).
    pub ring: Vec<usize>,
}

/// The per-corner classification `GregoryTriConverter::Initialize` derives.
#[derive(Debug, Clone, Copy, Default)]
struct CornerClass {
    valence: usize,
    regular: bool,
    cos_face_angle: f64,
    face: FacePoints,
}

fn classify(corners: &[TriCorner; 3], force_irregular: bool) -> [CornerClass; 3] {
    let mut cl = [CornerClass::default(); 3];
    for (c, k) in cl.iter_mut().zip(corners) {
        c.valence = k.num_faces + k.boundary as usize;
        c.regular = (k.num_faces << k.boundary as usize) == 6 && !k.sharp && !force_irregular;
        c.cos_face_angle = if c.regular {
            0.5
        } else {
            let full = if k.boundary { PI } else { 2.0 * PI };
            (full / k.num_faces as f64).cos()
        };
    }
    let regular = cl.map(|c| c.regular);
    let boundary = corners.each_ref().map(|k| k.boundary);
    let in_ring = corners.each_ref().map(|k| k.face_in_ring);
    let faces = corners.each_ref().map(|k| k.num_faces);
    for (c, f) in cl
        .iter_mut()
        .zip(face_points(&regular, &boundary, &in_ring, &faces))
    {
        c.face = f;
    }
    cl
}

/// Loop's limit position and two tangent masks at a vertex of `face_count` faces whose edges
/// have `sharp` sharpness, under `rule`, each flattened to [vertex, edge 0, edge 1, …].
fn limit_masks(face_count: usize, sharp: &[f32], rule: Rule) -> [Vec<f64>; 3] {
    let rules = Rules::new(Scheme::Loop, Options::default());
    let hood = VertexHood {
        face_count,
        sharpness: 0.0,
        edge_sharpness: sharp,
        child_sharpness: 0.0,
    };
    let (mut pm, mut t1, mut t2) = (Mask::default(), Mask::default(), Mask::default());
    rules.limit_mask(hood, rule, &mut pm);
    rules.limit_tangent_masks(hood, rule, &mut t1, &mut t2);
    [&pm, &t1, &t2].map(|m| {
        let mut w = vec![m.vertex[0]];
        w.extend_from_slice(&m.edge);
        w
    })
}

/// Loop limit masks of a smooth interior vertex of `valence` (`LoopLimits::
/// ComputeInteriorPointWeights`): the position, and the points one third of the way along
/// the limit tangent towards ring edges `face_in_ring` (Ep) and `face_in_ring + 1` (Em),
/// scaled by the subdominant eigenvalue as in Far. Index 0 is the vertex, 1.. the ring.
fn interior_point_weights(valence: usize, face_in_ring: usize) -> [Vec<f64>; 3] {
    let [p, t, _] = limit_masks(valence, &vec![crease::SMOOTH; valence], Rule::Smooth);
    let theta = 2.0 * PI / valence as f64;
    let scale = (3.0 + 2.0 * theta.cos()) / (6.0 * valence as f64);
    let along: Vec<f64> = p.iter().zip(&t).map(|(a, b)| a + b * scale).collect();
    // Rotate the edge weights so the tangent's first edge becomes edge `first`.
    let rotated = |first: usize| {
        let mut w = vec![along[0]; valence + 1];
        for k in 0..valence {
            w[1 + k] = along[1 + (k + valence - first) % valence];
        }
        w
    };
    let ep = rotated(face_in_ring);
    let em = rotated((face_in_ring + 1) % valence);
    [p, ep, em]
}

/// Loop limit masks of a smooth boundary (crease) vertex with `valence` edges
/// (`LoopLimits::ComputeBoundaryPointWeights`): the position, and Ep/Em — on a boundary
/// edge two thirds vertex plus one third of that edge's end, otherwise the position moved
/// along the limit tangents combined for the direction of the ring edge.
fn boundary_point_weights(valence: usize, face_in_ring: usize) -> [Vec<f64>; 3] {
    let mut sharp = vec![crease::SMOOTH; valence];
    sharp[0] = crease::INFINITE;
    sharp[valence - 1] = crease::INFINITE;
    let [p, _, t2] = limit_masks(valence - 1, &sharp, Rule::Crease);
    let face_angle = PI / (valence - 1) as f64;
    let toward = |edge: usize, on_boundary: bool, boundary_end: usize| {
        let mut w = vec![0.0; valence + 1];
        if on_boundary {
            w[0] = 2.0 / 3.0;
            w[boundary_end] = 1.0 / 3.0;
        } else {
            let a = face_angle * edge as f64;
            let (sin_a, cos_a) = a.sin_cos();
            for (x, y) in w.iter_mut().zip(&t2) {
                *x = y * sin_a / 24.0;
            }
            w[0] += p[0];
            w[1] += p[1] + cos_a / 6.0;
            w[valence] += p[valence] - cos_a / 6.0;
        }
        w
    };
    let ep = toward(face_in_ring, face_in_ring == 0, 1);
    let em = toward(
        (face_in_ring + 1) % valence,
        face_in_ring == valence - 2,
        valence,
    );
    [p, ep, em]
}

/// The 18 Gregory points as dense rows over `n` source points (`GregoryTriConverter::
/// Convert`); `force_irregular` treats regular corners with the irregular formulas (a
/// test of those against the regular ones).
fn gregory_tri_rows(corners: &[TriCorner; 3], n: usize, force_irregular: bool) -> Vec<Vec<f64>> {
    let cl = classify(corners, force_irregular);
    let mut rows = vec![vec![0.0; n]; 18];
    let combine = |a: f64, x: &[f64], b: f64, y: &[f64]| -> Vec<f64> {
        x.iter().zip(y).map(|(p, q)| a * p + b * q).collect()
    };

    // Corner points P and the cubic edge points Ep, Em.
    for c in 0..3 {
        let k = &corners[c];
        let r = &k.ring;
        let (next, prev) = ((c + 1) % 3, (c + 2) % 3);
        let mut p = vec![0.0; n];
        let mut ep = vec![0.0; n];
        let mut em = vec![0.0; n];
        if cl[c].regular && !k.boundary {
            const E: [f64; 6] = [7.0, 5.0, 1.0, -1.0, 1.0, 5.0];
            p[c] += 0.5;
            for &x in &r[..6] {
                p[x] += 1.0 / 12.0;
            }
            let (i_ep, i_em) = (k.face_in_ring, (k.face_in_ring + 1) % 6);
            ep[c] += 0.5;
            em[c] += 0.5;
            for (j, e) in E.iter().enumerate() {
                ep[r[(i_ep + j) % 6]] += e / 36.0;
                em[r[(i_em + j) % 6]] += e / 36.0;
            }
        } else if cl[c].regular {
            // Regular boundary corner (three faces, ring of four).
            p[c] += 2.0 / 3.0;
            p[r[0]] += 1.0 / 6.0;
            p[r[3]] += 1.0 / 6.0;
            if cl[c].face.ep_on_boundary {
                ep[c] += 2.0 / 3.0;
                ep[r[0]] += 1.0 / 3.0;
            } else {
                ep[c] += 0.5;
                ep[r[1]] += 1.0 / 6.0;
                ep[r[2]] += 1.0 / 6.0;
                ep[r[if cl[c].face.em_on_boundary { 3 } else { 0 }]] += 1.0 / 6.0;
            }
            if cl[c].face.em_on_boundary {
                em[c] += 2.0 / 3.0;
                em[r[3]] += 1.0 / 3.0;
            } else {
                em[c] += 0.5;
                em[r[1]] += 1.0 / 6.0;
                em[r[2]] += 1.0 / 6.0;
                em[r[if cl[c].face.ep_on_boundary { 0 } else { 3 }]] += 1.0 / 6.0;
            }
        } else if k.sharp {
            // Far approximates the tangents at sharp corners by the face's edges.
            p[c] = 1.0;
            ep[c] += 2.0 / 3.0;
            ep[next] += 1.0 / 3.0;
            em[c] += 2.0 / 3.0;
            em[prev] += 1.0 / 3.0;
        } else if !k.boundary || k.num_faces > 1 {
            let [wp, wep, wem] = if k.boundary {
                boundary_point_weights(cl[c].valence, k.face_in_ring)
            } else {
                interior_point_weights(cl[c].valence, k.face_in_ring)
            };
            for (dst, src) in [(&mut p, &wp), (&mut ep, &wep), (&mut em, &wem)] {
                dst[c] += src[0];
                for (j, &x) in r[..cl[c].valence].iter().enumerate() {
                    dst[x] += src[1 + j];
                }
            }
        } else {
            // A smooth (not sharp) corner of a single face.
            p[c] += 4.0 / 6.0;
            p[next] += 1.0 / 6.0;
            p[prev] += 1.0 / 6.0;
            ep[c] += 2.0 / 3.0;
            ep[next] += 1.0 / 3.0;
            em[c] += 2.0 / 3.0;
            em[prev] += 1.0 / 3.0;
        }
        rows[5 * c] = p;
        rows[5 * c + 1] = ep;
        rows[5 * c + 2] = em;
    }

    // Face points Fp, Fm.
    for c in 0..3 {
        let k = &corners[c];
        let r = &k.ring;
        let (next, prev) = ((c + 1) % 3, (c + 2) % 3);
        for (is_fm, regular) in [
            (false, cl[c].face.fp_regular),
            (true, cl[c].face.fm_regular),
        ] {
            if !regular {
                continue;
            }
            let mut f = vec![0.0; n];
            if k.num_faces == 1 {
                f[c] += 0.5;
                f[next] += 0.25;
                f[prev] += 0.25;
            } else if cl[c].face.ep_on_boundary {
                f[c] += 11.0 / 24.0;
                f[r[0]] += 7.0 / 24.0;
                f[r[1]] += 5.0 / 24.0;
                f[r[2]] += 1.0 / 24.0;
            } else if cl[c].face.em_on_boundary {
                f[c] += 11.0 / 24.0;
                f[r[3]] += 7.0 / 24.0;
                f[r[2]] += 5.0 / 24.0;
                f[r[1]] += 1.0 / 24.0;
            } else {
                let (e_next, e_prev) = if k.boundary {
                    (0, 3)
                } else {
                    ((k.face_in_ring + 5) % 6, (k.face_in_ring + 2) % 6)
                };
                f[c] += 10.0 / 24.0;
                f[prev] += 0.25;
                f[next] += 0.25;
                f[r[e_prev]] += 1.0 / 24.0;
                f[r[e_next]] += 1.0 / 24.0;
            }
            rows[5 * c + 3 + is_fm as usize] = f;
        }
    }
    for c in 0..3 {
        let k = &corners[c];
        let (next, prev) = ((c + 1) % 3, (c + 2) % 3);
        // Loop, Schaefer, Ni & Castaño 2009: F = (c_far P + (4 − 2 c_near − c_far) E_near
        // + 2 c_near E_far + R) / 4, R from the two ring points beside the interior edge.
        let face_point = |edge: usize, far: usize, e_near: usize, e_far: usize, sign: f64| {
            let (cn, cf) = (cl[c].cos_face_angle, cl[far].cos_face_angle);
            let mut f = vec![0.0; n];
            for (row, w) in [
                (5 * c, cf / 4.0),
                (e_near, (4.0 - 2.0 * cn - cf) / 4.0),
                (e_far, 2.0 * cn / 4.0),
            ] {
                for (x, y) in f.iter_mut().zip(&rows[row]) {
                    *x += w * y;
                }
            }
            let val = cl[c].valence;
            let r_scale = 0.25 * (7.0 / 18.0);
            f[k.ring[(edge + val - 1) % val]] -= sign * r_scale;
            f[k.ring[(edge + 1) % val]] += sign * r_scale;
            f
        };
        let fp = (!cl[c].face.fp_regular && !cl[c].face.fp_copied)
            .then(|| face_point(k.face_in_ring, next, 5 * c + 1, 5 * next + 2, 1.0));
        let fm = (!cl[c].face.fm_regular && !cl[c].face.fm_copied).then(|| {
            let edge = (k.face_in_ring + 1) % cl[c].valence;
            face_point(edge, prev, 5 * c + 2, 5 * prev + 1, -1.0)
        });
        if let Some(f) = fp {
            rows[5 * c + 3] = f;
        }
        if let Some(f) = fm {
            rows[5 * c + 4] = f;
        }
        if cl[c].face.fp_copied {
            rows[5 * c + 3] = rows[5 * c + 4].clone();
        }
        if cl[c].face.fm_copied {
            rows[5 * c + 4] = rows[5 * c + 3].clone();
        }
    }

    // Quartic mid-edge points of edges 0, 1, 2 (corner e to e + 1).
    for e in 0..3 {
        let (c0, c1) = (&cl[e], &cl[(e + 1) % 3]);
        let boundary_edge = c0.face.ep_on_boundary && c1.face.em_on_boundary;
        let dart_edge = c0.face.ep_on_boundary != c1.face.em_on_boundary;
        let mut m = vec![0.0; n];
        if boundary_edge {
            m[e] += 0.5;
            m[(e + 1) % 3] += 0.5;
        } else if c0.regular && c1.regular && !dart_edge {
            let k = &corners[e];
            let opposite = if k.boundary {
                k.face_in_ring - 1
            } else {
                (k.face_in_ring + 5) % 6
            };
            m[e] += 1.0 / 3.0;
            m[(e + 1) % 3] += 1.0 / 3.0;
            m[(e + 2) % 3] += 1.0 / 6.0;
            m[k.ring[opposite]] += 1.0 / 6.0;
        } else {
            m = combine(0.5, &rows[5 * e + 1], 0.5, &rows[5 * ((e + 1) % 3) + 2]);
        }
        rows[15 + e] = m;
    }

    // Raise the cubic edge points to quartic: E4 = P/4 + 3 E3/4 (Far's tabulated quartic
    // weights for regular and boundary edge points are this same elevation).
    for c in 0..3 {
        for j in [1, 2] {
            rows[5 * c + j] = combine(0.25, &rows[5 * c], 0.75, &rows[5 * c + j]);
        }
    }
    rows
}

fn sparse(rows: Vec<Vec<f64>>) -> Vec<Vec<(usize, f64)>> {
    rows.into_iter()
        .map(|r| {
            r.into_iter()
                .enumerate()
                .filter(|&(_, w)| w != 0.0)
                .collect()
        })
        .collect()
}

/// The 18 Gregory-triangle points of a source patch as rows over its source points
/// (`convertToGregory` for Loop), in the order of `gregory_tri_basis`.
pub(crate) fn gregory_tri_conversion(patch: &SourcePatch) -> Vec<Vec<(usize, f64)>> {
    let corners: [TriCorner; 3] = std::array::from_fn(|c| {
        let k = &patch.corners[c];
        TriCorner {
            num_faces: k.num_faces,
            face_in_ring: k.patch_face,
            boundary: k.boundary,
            sharp: k.sharp,
            ring: patch.corner_ring_points(c),
        }
    });
    sparse(gregory_tri_rows(&corners, patch.num_source_points, false))
}

/// The Gregory triangle of an irregular triangle `face` of `level` as 18 sparse rows over
/// the level's vertices: corner spans, source patch, conversion, and the source points
/// mapped to their level vertices (weights of a vertex met twice summed). `tags` are the
/// face's corner tags ([`crate::subdiv::bfr::tags::face_tags`]).
pub(crate) fn gregory_tri_patch(
    level: &Level,
    face: usize,
    tags: &[FarTag],
) -> Result<Vec<Vec<(Index, f64)>>> {
    irregular_patch_rows(level, face, tags, gregory_tri_conversion)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::bfr::tags::face_tags;
    use crate::subdiv::sdc::options::VtxBoundaryInterpolation;
    use crate::subdiv::{Refiner, TopologyDescriptor};
    use std::collections::HashMap;

    fn desc(n: usize, faces: &[[usize; 3]]) -> TopologyDescriptor {
        TopologyDescriptor {
            vertex_count: n,
            face_counts: vec![3; faces.len()],
            face_vertices: faces.iter().flatten().copied().collect(),
            ..Default::default()
        }
    }

    /// A wobbly torus of n × m quads split along one diagonal: every vertex has valence 6.
    fn torus(n: usize, m: usize) -> (TopologyDescriptor, Vec<f64>) {
        let id = |i: usize, j: usize| (j % m) * n + (i % n);
        let mut faces = Vec::new();
        for j in 0..m {
            for i in 0..n {
                let q = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
                faces.push([q[0], q[1], q[2]]);
                faces.push([q[0], q[2], q[3]]);
            }
        }
        let mut p = Vec::new();
        for j in 0..m {
            for i in 0..n {
                let (u, v) = (TAU * i as f64 / n as f64, TAU * j as f64 / m as f64);
                let r = 1.0 + 0.07 * ((3 * i + 7 * j) % 5) as f64;
                p.extend([
                    (2.0 + r * v.cos()) * u.cos(),
                    (2.0 + r * v.cos()) * u.sin() + 0.03 * ((i * j) % 3) as f64,
                    r * v.sin(),
                ]);
            }
        }
        (desc(n * m, &faces), p)
    }
    use std::f64::consts::TAU;

    /// An nx × ny grid of quads split along one diagonal, bent out of plane.
    fn grid(nx: usize, ny: usize) -> (TopologyDescriptor, Vec<f64>) {
        let id = |i: usize, j: usize| j * (nx + 1) + i;
        let mut faces = Vec::new();
        for j in 0..ny {
            for i in 0..nx {
                let q = [id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)];
                faces.push([q[0], q[1], q[2]]);
                faces.push([q[0], q[2], q[3]]);
            }
        }
        let mut p = Vec::new();
        for j in 0..=ny {
            for i in 0..=nx {
                let (x, y) = (i as f64 + 0.1 * ((i * 7 + j * 3) % 4) as f64, j as f64);
                p.extend([x, y, 0.3 * (x * 0.7).sin() * (y * 0.9).cos() + 0.05 * x * y]);
            }
        }
        (desc((nx + 1) * (ny + 1), &faces), p)
    }

    fn opts(corner: bool) -> Options {
        Options {
            vtx_boundary: if corner {
                VtxBoundaryInterpolation::EdgeAndCorner
            } else {
                VtxBoundaryInterpolation::EdgeOnly
            },
            ..Options::default()
        }
    }

    fn combine3(rows: &[(usize, f64)], pos: &[f64]) -> [f64; 3] {
        let mut out = [0.0; 3];
        for &(i, w) in rows {
            for k in 0..3 {
                out[k] += w * pos[3 * i + k];
            }
        }
        out
    }

    fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
        (0..3).map(|k| (a[k] - b[k]).powi(2)).sum::<f64>().sqrt()
    }

    fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }

    fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
        (0..3).map(|k| a[k] * b[k]).sum()
    }

    fn norm(a: [f64; 3]) -> f64 {
        dot(a, a).sqrt()
    }

    /// The box-spline patch of `face` (with its boundary mask) at (s, t): position and
    /// the five derivatives.
    fn box_patch(level: &Level, face: usize, pos: &[f64], s: f64, t: f64) -> [[f64; 3]; 6] {
        let tags = face_tags(level, face, 3, false);
        let mask = tri_boundary_mask(level, face, &tags);
        let pts = tri_regular_patch_points(level, face, mask);
        let mut w = box_spline_basis(s, t);
        bound_box_spline(mask, &mut w);
        std::array::from_fn(|k| {
            let rows: Vec<(usize, f64)> = (0..12).map(|i| (pts[i] as usize, w[k][i])).collect();
            combine3(&rows, pos)
        })
    }

    /// The level-2 vertices of refiner `r` inside base face `f` with their (s, t) in the
    /// face: corners keep theirs, each edge's child sits at the midpoint of its ends.
    fn dyadic_vertices(r: &Refiner, f: usize) -> Vec<(usize, (f64, f64))> {
        dyadic_vertices_at(r, 0, f)
    }

    /// As `dyadic_vertices` for face `f` of level `l` and the vertices of level `l + 2`.
    fn dyadic_vertices_at(r: &Refiner, l: usize, f: usize) -> Vec<(usize, (f64, f64))> {
        let l0 = r.level(l).unwrap();
        let l1 = r.level(l + 1).unwrap();
        let maps = &r.maps[l..];
        let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)];
        let mid = |a: (f64, f64), b: (f64, f64)| (0.5 * (a.0 + b.0), 0.5 * (a.1 + b.1));
        let mut st1: HashMap<usize, (f64, f64)> = HashMap::new();
        let fv = l0.face(f);
        for k in 0..3 {
            st1.insert(maps[0].vertex_child(fv[k] as usize), corners[k]);
        }
        for (k, &e) in l0.face_edges(f).iter().enumerate() {
            let c = maps[0].edge_child_vertex(e as usize);
            st1.insert(c, mid(corners[k], corners[(k + 1) % 3]));
        }
        let mut st2: HashMap<usize, (f64, f64)> = HashMap::new();
        for c in 0..4 {
            let g = maps[0].face_child_face(l0, f, c);
            for &v in l1.face(g) {
                st2.insert(maps[1].vertex_child(v as usize), st1[&(v as usize)]);
            }
            for &e in l1.face_edges(g) {
                let [a, b] = l1.edge_vertices[e as usize];
                let x = mid(st1[&(a as usize)], st1[&(b as usize)]);
                st2.insert(maps[1].edge_child_vertex(e as usize), x);
            }
        }
        let mut out: Vec<_> = st2.into_iter().collect();
        out.sort_by_key(|x| x.0);
        out
    }

    /// Largest distance between the box-spline patches of the regular faces of `desc`
    /// and the Loop limit positions: of the face corners (level 0) and of the 15 level-2
    /// vertices inside each face. Returns the error and the masks met.
    fn box_spline_vs_limit(d: &TopologyDescriptor, pos: &[f64], o: Options) -> (f64, Vec<u32>) {
        let r0 = Refiner::try_new(d, Scheme::Loop, o, 0).unwrap();
        let lim0 = r0.limit(3, pos).unwrap();
        let r2 = Refiner::try_new(d, Scheme::Loop, o, 2).unwrap();
        let p2 = r2.interpolate(2, 3, pos).unwrap();
        let lim2 = r2.limit(3, &p2).unwrap();
        let level = r0.level(0).unwrap();
        let (mut err, mut masks) = (0.0f64, Vec::new());
        let mut faces = 0;
        for f in 0..level.face_count() {
            let tags = face_tags(level, f, 3, true);
            if tags
                .iter()
                .any(|t| t.xordinary || t.inf_irregular || t.non_manifold)
            {
                continue;
            }
            faces += 1;
            masks.push(tri_boundary_mask(level, f, &tags));
            let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)];
            for (k, &(s, t)) in corners.iter().enumerate() {
                let v = level.face(f)[k] as usize;
                let want = [0, 1, 2].map(|i| lim0.positions[3 * v + i]);
                err = err.max(dist(box_patch(level, f, pos, s, t)[0], want));
            }
            let dy = dyadic_vertices(&r2, f);
            assert_eq!(dy.len(), 15);
            for (v, (s, t)) in dy {
                let want = [0, 1, 2].map(|i| lim2.positions[3 * v + i]);
                err = err.max(dist(box_patch(level, f, pos, s, t)[0], want));
            }
        }
        assert!(faces > 0);
        masks.sort();
        masks.dedup();
        (err, masks)
    }

    #[test]
    fn regular_box_spline_patches_are_the_loop_limit_surface() {
        let (d, p) = torus(8, 6);
        let (err, masks) = box_spline_vs_limit(&d, &p, Options::default());
        assert_eq!(masks, vec![0]);
        eprintln!("torus: {err:e}");
        assert!(err < 1e-13, "torus: {err:e}");
        // The corner tangents span the limit tangent plane.
        let r0 = Refiner::try_new(&d, Scheme::Loop, Options::default(), 0).unwrap();
        let lim = r0.limit(3, &p).unwrap();
        let level = r0.level(0).unwrap();
        let mut worst = 0.0f64;
        for f in 0..level.face_count() {
            let v = level.face(f)[0] as usize;
            let t1 = [0, 1, 2].map(|i| lim.tangent1[3 * v + i]);
            let t2 = [0, 1, 2].map(|i| lim.tangent2[3 * v + i]);
            let n = cross(t1, t2);
            let n = n.map(|x| x / norm(n));
            let b = box_patch(level, f, &p, 0.0, 0.0);
            worst = worst.max((dot(b[1], n) / norm(b[1])).abs());
            worst = worst.max((dot(b[2], n) / norm(b[2])).abs());
        }
        eprintln!("torus tangent off plane {worst:e}");
        assert!(worst < 1e-13, "tangent off plane {worst:e}");
    }

    #[test]
    fn boundary_box_spline_patches_are_the_loop_limit_surface() {
        // A grid (boundary edges, boundary vertices, corners of one face with
        // edge-and-corner interpolation) and a one-row strip (a boundary edge with the
        // opposite vertex on the other boundary).
        let mut all = Vec::new();
        for (nx, ny, corner) in [(6, 4, false), (6, 4, true), (7, 1, true), (7, 1, false)] {
            let (d, p) = grid(nx, ny);
            let (err, masks) = box_spline_vs_limit(&d, &p, opts(corner));
            eprintln!("grid {nx}x{ny} corner {corner}: {err:e} masks {masks:?}");
            assert!(
                err < 1e-13,
                "grid {nx}x{ny} corner {corner}: {err:e} {masks:?}"
            );
            all.extend(masks);
        }
        all.sort();
        all.dedup();
        // Edges only (one edge 1/2/4, two edges at a corner 3), vertices only (upper bits 1),
        // an edge with the opposite vertex (upper bits 2).
        for m in [0, 1, 2, 4, 8 | 1, 8 | 2, 8 | 4, 16 | 1, 16 | 2] {
            assert!(all.contains(&m), "mask {m} not exercised: {all:?}");
        }
        assert!(all.iter().any(|&m| m == 3 || m == 5 || m == 6), "{all:?}");
    }

    #[test]
    fn tri_mask_encoding_round_trips_and_bounding_keeps_sums() {
        for e in 0..8u32 {
            for v in 0..8u32 {
                let m = encode_tri_mask(e, v);
                let (de, dv) = decode_tri_mask(m);
                assert_eq!(de, e);
                // Vertex bits survive when alone or with a single edge and all vertices;
                // otherwise those at the ends of the edges are implied.
                let ends = [0, 3, 6, 7, 5, 7, 7, 7][e as usize];
                let kept = (e == 0 && v != 0) || (v == 7 && matches!(e, 1 | 2 | 4));
                assert_eq!(dv, if kept { v } else { ends }, "e {e} v {v}");
            }
        }
        for mask in (0..8).chain(8..16).chain([16 | 1, 16 | 2, 16 | 4]) {
            let mut w = box_spline_basis(0.3, 0.2);
            bound_box_spline(mask, &mut w);
            let sums: Vec<f64> = w.iter().map(|r| r.iter().sum()).collect();
            assert!((sums[0] - 1.0).abs() < 1e-14);
            assert!(sums[1..].iter().all(|x| x.abs() < 1e-13), "{sums:?}");
        }
    }

    /// Finite-difference check of the derivative sets of a basis (6 sets of `n` weights).
    fn fd_error<const N: usize>(f: impl Fn(f64, f64) -> [[f64; N]; 6], s: f64, t: f64) -> f64 {
        let h = 1e-5;
        let w = f(s, t);
        let (ps, ms, pt, mt) = (f(s + h, t), f(s - h, t), f(s, t + h), f(s, t - h));
        let mut err = 0.0f64;
        for i in 0..N {
            let fd = [
                (ps[0][i] - ms[0][i]) / (2.0 * h),
                (pt[0][i] - mt[0][i]) / (2.0 * h),
                (ps[1][i] - ms[1][i]) / (2.0 * h),
                (pt[1][i] - mt[1][i]) / (2.0 * h),
                (ps[2][i] - ms[2][i]) / (2.0 * h),
            ];
            let exact = [w[1][i], w[2][i], w[3][i], w[4][i], w[4][i]];
            let alt = (pt[1][i] - mt[1][i]) / (2.0 * h);
            err = err.max((alt - w[4][i]).abs());
            for k in 0..5 {
                err = err.max((fd[k] - exact[k]).abs());
            }
            err = err.max(((pt[2][i] - mt[2][i]) / (2.0 * h) - w[5][i]).abs());
        }
        err
    }

    #[test]
    fn bases_sum_to_one_and_derivatives_match_finite_differences() {
        let params = [(0.2, 0.3), (0.05, 0.9), (0.6, 0.1), (1.0 / 3.0, 1.0 / 3.0)];
        let (mut box_fd, mut greg_fd) = (0.0f64, 0.0f64);
        for &(s, t) in &params {
            let w = box_spline_basis(s, t);
            assert!((w[0].iter().sum::<f64>() - 1.0).abs() < 1e-14);
            assert!(w[1..].iter().all(|r| r.iter().sum::<f64>().abs() < 1e-13));
            box_fd = box_fd.max(fd_error(box_spline_basis, s, t));
            for mask in [1, 3, 7, 8 | 5, 16 | 2] {
                let bounded = |s, t| {
                    let mut w = box_spline_basis(s, t);
                    bound_box_spline(mask, &mut w);
                    w
                };
                box_fd = box_fd.max(fd_error(bounded, s, t));
            }
            let g = gregory_tri_basis(s, t);
            assert!((g[0].iter().sum::<f64>() - 1.0).abs() < 1e-14);
            assert!(g[1..].iter().all(|r| r.iter().sum::<f64>().abs() < 1e-12));
            // Far's Gregory derivatives are those of the Bézier triangle with the blended
            // interior points: exact when each face-point pair coincides, which summing
            // the pair's weights expresses.
            let merged = |s, t| {
                let g = gregory_tri_basis(s, t);
                g.map(|r| {
                    let mut m = [0.0; 15];
                    let mut k = 0;
                    for (i, &x) in r.iter().enumerate() {
                        if matches!(i, 4 | 9 | 14) {
                            m[k - 1] += x;
                        } else {
                            m[k] = x;
                            k += 1;
                        }
                    }
                    m
                })
            };
            greg_fd = greg_fd.max(fd_error(merged, s, t));
        }
        eprintln!("fd: box {box_fd:e} gregory {greg_fd:e}");
        assert!(box_fd < 1e-8, "box spline fd {box_fd:e}");
        assert!(greg_fd < 1e-8, "gregory fd {greg_fd:e}");
        // The Gregory basis reproduces the Bézier basis when pairs coincide, and at the
        // corners it interpolates the corner points.
        for (c, (s, t)) in [(0, (0.0, 0.0)), (1, (1.0, 0.0)), (2, (0.0, 1.0))] {
            let g = gregory_tri_basis(s, t);
            assert!((g[0][5 * c] - 1.0).abs() < 1e-15);
        }
    }

    /// An n-sided bipyramid: apexes 0 and 1 of valence n, ring vertices of valence 4.
    fn bipyramid(n: usize) -> (TopologyDescriptor, Vec<f64>) {
        let r = |i: usize| 2 + i % n;
        let mut faces = Vec::new();
        for i in 0..n {
            faces.push([0, r(i), r(i + 1)]);
            faces.push([1, r(i + 1), r(i)]);
        }
        let mut p = vec![0.1, 0.0, 1.2, -0.05, 0.1, -0.9];
        for i in 0..n {
            let a = TAU * i as f64 / n as f64;
            let rad = 1.0 + 0.1 * (i % 3) as f64;
            p.extend([rad * a.cos(), rad * a.sin(), 0.1 * (i % 2) as f64]);
        }
        (desc(n + 2, &faces), p)
    }

    /// A fan of m triangles around vertex 0 on the boundary (m + 1 edges).
    fn half_disk(m: usize) -> (TopologyDescriptor, Vec<f64>) {
        let faces: Vec<[usize; 3]> = (0..m).map(|i| [0, i + 1, i + 2]).collect();
        let mut p = vec![0.0, 0.0, 0.2];
        for i in 0..=m {
            let a = std::f64::consts::PI * i as f64 / m as f64;
            p.extend([a.cos(), a.sin(), 0.15 * (i % 2) as f64 - 0.1 * a]);
        }
        (desc(m + 2, &faces), p)
    }

    /// Corners of the Gregory conversion gathered straight from the level (full rings, as
    /// Far's `gatherTriRegularRingAroundVertex`), with source points numbered by first
    /// appearance after the face's corners: an independent check of the source patch.
    fn level_tri_corners(level: &Level, face: usize) -> ([TriCorner; 3], Vec<Index>) {
        let mut points: Vec<Index> = level.face(face).to_vec();
        fn index(v: Index, points: &mut Vec<Index>) -> usize {
            match points.iter().position(|&x| x == v) {
                Some(i) => i,
                None => {
                    points.push(v);
                    points.len() - 1
                }
            }
        }
        let corners = std::array::from_fn(|c| {
            let v = level.face(face)[c] as usize;
            let faces = level.vertex_faces.get(v);
            let locals = level.vertex_face_locals(v);
            let boundary = level.vertex_edges.count(v) > faces.len();
            let mut ring = Vec::new();
            for (i, (&f, &l)) in faces.iter().zip(locals).enumerate() {
                let fv = level.face(f as usize);
                ring.push(index(fv[(l as usize + 1) % 3], &mut points));
                if boundary && i + 1 == faces.len() {
                    ring.push(index(fv[(l as usize + 2) % 3], &mut points));
                }
            }
            TriCorner {
                num_faces: faces.len(),
                face_in_ring: face_in_vertex(level, v, face),
                boundary,
                sharp: false,
                ring,
            }
        });
        (corners, points)
    }

    /// Dense rows over level vertices.
    fn dense(rows: &[Vec<(Index, f64)>], n: usize) -> Vec<Vec<f64>> {
        rows.iter()
            .map(|r| {
                let mut d = vec![0.0; n];
                for &(v, w) in r {
                    d[v as usize] += w;
                }
                d
            })
            .collect()
    }

    fn gregory_eval(rows: &[Vec<(Index, f64)>], pos: &[f64], s: f64, t: f64) -> [[f64; 3]; 6] {
        let b = gregory_tri_basis(s, t);
        let pts: Vec<[f64; 3]> = rows
            .iter()
            .map(|r| {
                let r: Vec<(usize, f64)> = r.iter().map(|&(v, w)| (v as usize, w)).collect();
                combine3(&r, pos)
            })
            .collect();
        std::array::from_fn(|k| {
            let mut o = [0.0; 3];
            for i in 0..18 {
                for x in 0..3 {
                    o[x] += b[k][i] * pts[i][x];
                }
            }
            o
        })
    }

    fn irregular(tags: &[FarTag]) -> bool {
        tags.iter().any(|t| t.xordinary || t.inf_irregular)
    }

    /// The surface of `face` at (s, t): its Gregory triangle when a corner is irregular,
    /// its box-spline patch otherwise.
    fn surface(level: &Level, face: usize, pos: &[f64], s: f64, t: f64) -> [[f64; 3]; 6] {
        let tags = face_tags(level, face, 3, false);
        if irregular(&tags) {
            gregory_eval(&gregory_tri_patch(level, face, &tags).unwrap(), pos, s, t)
        } else {
            box_patch(level, face, pos, s, t)
        }
    }

    /// (s, t) of the point a fraction `x` along the edge of `face` from `a` to `b`.
    fn on_edge(level: &Level, face: usize, a: Index, b: Index, x: f64) -> (f64, f64) {
        let corners = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)];
        let fv = level.face(face);
        for k in 0..3 {
            let (p, q) = (corners[k], corners[(k + 1) % 3]);
            let lerp = |x: f64| (p.0 + x * (q.0 - p.0), p.1 + x * (q.1 - p.1));
            if fv[k] == a && fv[(k + 1) % 3] == b {
                return lerp(x);
            }
            if fv[k] == b && fv[(k + 1) % 3] == a {
                return lerp(1.0 - x);
            }
        }
        panic!("edge not in face");
    }

    #[test]
    fn source_patch_rings_agree_with_rings_gathered_from_the_level() {
        let meshes = [
            torus(6, 5),
            bipyramid(5),
            bipyramid(7),
            half_disk(2),
            half_disk(4),
        ];
        let mut faces = 0;
        for (d, _) in &meshes {
            for levels in [0, 2] {
                let r = Refiner::try_new(d, Scheme::Loop, Options::default(), levels + 1).unwrap();
                let level = r.level(levels).unwrap();
                for f in 0..level.face_count() {
                    let tags = face_tags(level, f, 3, levels == 0);
                    let ours = dense(
                        &gregory_tri_patch(level, f, &tags).unwrap(),
                        level.vertex_count,
                    );
                    let (corners, points) = level_tri_corners(level, f);
                    let rows = gregory_tri_rows(&corners, points.len(), false);
                    let mut theirs = vec![vec![0.0; level.vertex_count]; 18];
                    for (t, r) in theirs.iter_mut().zip(&rows) {
                        for (i, &w) in r.iter().enumerate() {
                            t[points[i] as usize] += w;
                        }
                    }
                    for (a, b) in ours.iter().zip(&theirs) {
                        for (x, y) in a.iter().zip(b) {
                            assert!((x - y).abs() < 1e-14, "face {f}: {x} vs {y}");
                        }
                    }
                    faces += 1;
                }
            }
        }
        assert!(faces > 100);
    }

    #[test]
    fn gregory_triangle_of_a_regular_face_is_its_box_spline_patch() {
        let (d, p) = torus(6, 5);
        let r = Refiner::try_new(&d, Scheme::Loop, Options::default(), 0).unwrap();
        let level = r.level(0).unwrap();
        let (mut pos_err, mut d_err, mut forced) = (0.0f64, 0.0f64, 0.0f64);
        for f in 0..level.face_count() {
            let tags = face_tags(level, f, 3, true);
            let rows = gregory_tri_patch(level, f, &tags).unwrap();
            for i in 0..=8 {
                for j in 0..=8 - i {
                    let (s, t) = (i as f64 / 8.0, j as f64 / 8.0);
                    let g = gregory_eval(&rows, &p, s, t);
                    let b = box_patch(level, f, &p, s, t);
                    pos_err = pos_err.max(dist(g[0], b[0]));
                    for k in 1..6 {
                        d_err = d_err.max(dist(g[k], b[k]));
                    }
                }
            }
            // The irregular formulas at valence 6 give the regular points.
            let (corners, points) = level_tri_corners(level, f);
            let a = gregory_tri_rows(&corners, points.len(), false);
            let b = gregory_tri_rows(&corners, points.len(), true);
            // (Only P, Ep, Em: Far's irregular face and mid-edge points are built for
            // cubic boundary curves and differ from the regular quartic ones.)
            for i in (0..15).filter(|i| i % 5 < 3) {
                let d = a[i].iter().zip(&b[i]).map(|(x, y)| (x - y).abs());
                forced = forced.max(d.fold(0.0, f64::max));
            }
        }
        eprintln!("regular gregory vs box spline: pos {pos_err:e}, derivs {d_err:e}; forced irregular {forced:e}");
        assert!(pos_err < 1e-13 && d_err < 1e-12, "{pos_err:e} {d_err:e}");
        assert!(forced < 1e-15, "{forced:e}");
    }

    #[test]
    fn gregory_triangles_at_extraordinary_vertices() {
        let cases = [
            ("valence 5", bipyramid(5), 5usize, false),
            ("valence 7", bipyramid(7), 7, false),
            ("boundary, 2 faces", half_disk(2), 2, true),
            ("boundary, 4 faces", half_disk(4), 4, true),
            ("boundary, 5 faces", half_disk(5), 5, true),
        ];
        for (name, (d, p), faces_at_center, boundary) in cases {
            let r4 = Refiner::try_new(&d, Scheme::Loop, Options::default(), 4).unwrap();
            let lim4 = r4.limit(3, &r4.interpolate(4, 3, &p).unwrap()).unwrap();
            let r3 = Refiner::try_new(&d, Scheme::Loop, Options::default(), 3).unwrap();
            let r2 = Refiner::try_new(&d, Scheme::Loop, Options::default(), 2).unwrap();
            let level = r3.level(2).unwrap();
            let pos = r2.interpolate(2, 3, &p).unwrap();
            let lim = r2.limit(3, &pos).unwrap();
            let v0 = 0usize; // the extraordinary vertex keeps its index
            assert_eq!(level.vertex_faces.count(v0), faces_at_center);
            assert_eq!(level.vertex_tags[v0].boundary, boundary);
            let (mut p_err, mut plane, mut gg, mut gb) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            let (mut n_gg, mut n_gb) = (0, 0);
            let (mut kink_gg, mut kink_gb) = (0.0f64, 0.0f64);
            let (mut aligned, mut approx) = (1.0f64, 0.0f64);
            for &f in level.vertex_faces.get(v0) {
                let f = f as usize;
                let tags = face_tags(level, f, 3, false);
                assert!(irregular(&tags));
                let rows = gregory_tri_patch(level, f, &tags).unwrap();
                let fv = level.face(f);
                for (k, st) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)].into_iter().enumerate() {
                    let v = fv[k] as usize;
                    let g = gregory_eval(&rows, &pos, st.0, st.1);
                    let at = |x: &[f64]| [0, 1, 2].map(|i| x[3 * v + i]);
                    p_err = p_err.max(dist(g[0], at(&lim.positions)));
                    let n = cross(at(&lim.tangent1), at(&lim.tangent2));
                    let n = n.map(|x| x / norm(n));
                    for dv in [g[1], g[2]] {
                        plane = plane.max((dot(dv, n) / norm(dv)).abs());
                    }
                }
                // The corner derivatives along the face's edges point along them: the
                // tangent rows are rotated to the right edges of the ring.
                let corner_pos = |k: usize| {
                    let v = fv[k] as usize;
                    [0, 1, 2].map(|i| lim.positions[3 * v + i])
                };
                let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
                let neg = |a: [f64; 3]| a.map(|x| -x);
                for (k, st) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)].into_iter().enumerate() {
                    let g = gregory_eval(&rows, &pos, st.0, st.1);
                    let (ds, dt) = (g[1], g[2]);
                    let along = match k {
                        0 => [(ds, 1), (dt, 2)],
                        1 => [(sub(dt, ds), 2), (neg(ds), 0)],
                        _ => [(neg(dt), 0), (sub(ds, dt), 1)],
                    };
                    for (dv, to) in along {
                        let e = sub(corner_pos(to), corner_pos(k));
                        aligned = aligned.min(dot(dv, e) / (norm(dv) * norm(e)));
                    }
                }
                // Distance to the limit surface at the level-4 vertices inside the face,
                // relative to the face's size.
                let size = norm(sub(corner_pos(1), corner_pos(0)));
                for (v, (s, t)) in dyadic_vertices_at(&r4, 2, f) {
                    let want = [0, 1, 2].map(|i| lim4.positions[3 * v + i]);
                    let got = gregory_eval(&rows, &pos, s, t)[0];
                    approx = approx.max(dist(got, want) / size);
                }
                // Each edge's curve agrees with the neighbouring patch's.
                for &e in level.face_edges(f) {
                    let e = e as usize;
                    let [a, b] = level.edge_vertices[e];
                    let Some(&g) = level.edge_faces.get(e).iter().find(|&&g| g as usize != f)
                    else {
                        continue;
                    };
                    let g = g as usize;
                    let g_irregular = irregular(&face_tags(level, g, 3, false));
                    for i in 0..=8 {
                        let x = i as f64 / 8.0;
                        let (s, t) = on_edge(level, f, a, b, x);
                        let (s2, t2) = on_edge(level, g, a, b, x);
                        let here = gregory_eval(&rows, &pos, s, t);
                        let there = surface(level, g, &pos, s2, t2);
                        if g_irregular {
                            gg = gg.max(dist(here[0], there[0]));
                        } else {
                            gb = gb.max(dist(here[0], there[0]));
                        }
                        if i > 0 && i < 8 {
                            let n1 = cross(here[1], here[2]);
                            let n2 = cross(there[1], there[2]);
                            let c = norm(cross(n1, n2)) / (norm(n1) * norm(n2));
                            if g_irregular {
                                kink_gg = kink_gg.max(c);
                            } else {
                                kink_gb = kink_gb.max(c);
                            }
                        }
                    }
                    if g_irregular {
                        n_gg += 1;
                    } else {
                        n_gb += 1;
                    }
                }
            }
            eprintln!(
                "{name}: corner positions {p_err:e}, derivatives off tangent plane {plane:e}, \
                 edge gaps gregory-gregory {gg:e} ({n_gg}), gregory-box {gb:e} ({n_gb}); \
                 sine of normal kink gregory-gregory {kink_gg:e}, gregory-box {kink_gb:e}; \
                 min cosine of corner derivatives to edges {aligned:.3}; \
                 relative distance to the limit surface {approx:e}"
            );
            assert!(p_err < 1e-13, "{name}: {p_err:e}");
            assert!(plane < 1e-12, "{name}: {plane:e}");
            assert!(gg < 1e-13 && gb < 1e-13, "{name}: {gg:e} {gb:e}");
            assert!(
                kink_gg < 1e-12 && kink_gb < 1e-12,
                "{name}: {kink_gg:e} {kink_gb:e}"
            );
            assert!(
                aligned > 0.9,
                "{name}: corner derivatives off their edges {aligned}"
            );
            assert!(n_gb > 0);
        }
    }
}
