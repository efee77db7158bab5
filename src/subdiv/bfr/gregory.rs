//! Gregory end-cap patches of Catmull–Clark surfaces as `Far::PatchBuilder` builds them for
//! irregular patches (`irregBasisType = GREGORY`): the 20 points of a cubic Gregory patch
//! as combinations of the source points of the face's `SourcePatch` (`Far::
//! GregoryConverter` in `catmarkPatchBuilder.cpp`), and the Gregory basis with its first
//! and second derivatives (`Far::internal::EvalBasisGregory`).
//!
//! Points are grouped by corner, five per corner `c` at `5c..5c+5`: the corner point P, the
//! edge points Ep (towards corner `c+1`) and Em (towards corner `c-1`), and the face points
//! Fp and Fm next to Ep and Em (the naming of Loop, Schaefer, Ni & Castaño, "Approximating
//! subdivision surfaces with Gregory patches for hardware tessellation", 2009). P, Ep and Em
//! come from the limit position and (scaled) limit tangents at the corner; the face points
//! from the edge points and the corners' face angles.

// Used by the patch tree built in surface.rs (not wired yet).
#![cfg_attr(not(test), allow(dead_code))]

use std::f64::consts::PI;

use crate::subdiv::bfr::source_patch::{irregular_source_patch, SourcePatch};
use crate::subdiv::bfr::span::irregular_corner_spans;
use crate::subdiv::bfr::tags::FarTag;
use crate::subdiv::topo::{Index, Level};

/// A sparse row: (column, weight) pairs in the order Far assigns them.
type Row = Vec<(usize, f64)>;

/// The tangent scale of a smooth interior vertex of valence `n` (the factor from the
/// subdivision matrix's eigenvalues that `CatmarkLimits::computeCoefficient` applies).
/// OpenSubdiv tabulates this expression for valences below 30 (its values agree to the
/// last bit) with 0 below valence 3, which leaves the edge points of a valence-2 corner
/// on its limit point.
fn tangent_coefficient(n: usize) -> f64 {
    if n < 3 {
        return 0.0;
    }
    let inv = 1.0 / n as f64;
    let cos_t = (2.0 * PI * inv).cos();
    let divisor = (cos_t + 5.0) + ((cos_t + 9.0) * (cos_t + 1.0)).sqrt();
    16.0 * inv / divisor
}

/// Weights over the corner and its ring (corner first, then the ring: edge end, face
/// opposite, per face) of the limit point P and the edge points Ep, Em of a smooth interior
/// vertex of valence `n` whose patch face is `face_in_ring` (`CatmarkLimits::
/// ComputeInteriorPointWeights`). Each edge point is P plus the limit tangent along the
/// patch face's leading or trailing edge, a sum of three cosine terms per ring point.
fn interior_point_weights(n: usize, face_in_ring: usize) -> [Vec<f64>; 3] {
    let fv = n as f64;
    let inv_n = 1.0 / fv;
    let inv_n5 = 1.0 / (fv + 5.0);
    let p_coeff = inv_n * inv_n5;
    let tan_coeff = tangent_coefficient(n) * 0.5 * inv_n5;
    let face_angle = 2.0 * PI * inv_n;

    let width = 1 + 2 * n;
    let mut p = vec![0.0; width];
    let mut tan = vec![0.0; width];
    p[0] = fv * inv_n5;
    for i in 0..n {
        p[1 + 2 * i] = p_coeff * 4.0;
        p[2 + 2 * i] = p_coeff;
        let prev = (i + n - 1) % n;
        let next = (i + 1) % n;
        let c = tan_coeff * (face_angle * i as f64).cos();
        tan[1 + 2 * prev] += c * 2.0;
        tan[2 + 2 * prev] += c;
        tan[1 + 2 * i] += c * 4.0;
        tan[2 + 2 * i] += c;
        tan[1 + 2 * next] += c * 2.0;
    }
    // The tangent along edge k is the one along edge 0 rotated by k faces.
    let ep_off = 2 * ((n - face_in_ring) % n);
    let em_off = 2 * ((2 * n - face_in_ring - 1) % n);
    let mut ep = vec![0.0; width];
    let mut em = vec![0.0; width];
    ep[0] = p[0];
    em[0] = p[0];
    let wrap = |k: usize| if k >= width { k - (width - 1) } else { k };
    for i in 1..width {
        ep[i] = p[i] + tan[wrap(i + ep_off)];
        em[i] = p[i] + tan[wrap(i + em_off)];
    }
    [p, ep, em]
}

/// As [`interior_point_weights`] for a smooth boundary vertex of `valence` edges (ring:
/// `2 * valence - 1` points from the leading boundary edge's end to the trailing one's;
/// `CatmarkLimits::ComputeBoundaryPointWeights`). P is the boundary curve's limit; an edge
/// point on a boundary edge is the boundary curve's Bézier point, one on an interior edge
/// combines the boundary tangent and the interior tangent of Biermann, Levin & Zorin by
/// the edge's angle.
fn boundary_point_weights(valence: usize, face_in_ring: usize) -> [Vec<f64>; 3] {
    let num_faces = valence - 1;
    let theta = PI / num_faces as f64;
    let width = 2 * valence;
    let last = width - 1;

    let mut p = vec![0.0; width];
    p[0] = 4.0 / 6.0;
    p[1] = 1.0 / 6.0;
    p[last] = 1.0 / 6.0;

    let t_boundary_1 = 1.0 / 6.0;
    let t_boundary_n = -1.0 / 6.0;
    let mut tan = vec![0.0; width];
    {
        let k = num_faces as f64;
        let (s, c) = theta.sin_cos();
        let div3 = 1.0 / 3.0;
        let div3kc = 1.0 / (3.0 * k + c);
        let gamma = -4.0 * s * div3kc;
        let alpha_0k = -((1.0 + 2.0 * c) * (1.0 + c).sqrt()) * div3kc / (1.0 - c).sqrt();
        let beta_0 = s * div3kc;
        tan[0] = gamma * div3;
        tan[1] = alpha_0k * div3;
        tan[2] = beta_0 * div3;
        tan[last] = alpha_0k * div3;
        for i in 1..valence - 1 {
            let s_i = (theta * i as f64).sin();
            let s_i1 = (theta * (i + 1) as f64).sin();
            tan[1 + 2 * i] = 4.0 * s_i * div3kc * div3;
            tan[2 + 2 * i] = (s_i + s_i1) * div3kc * div3;
        }
    }

    // An edge point along interior edge `edge` of the span.
    let interior_edge = |edge: usize| {
        let (s, c) = (theta * edge as f64).sin_cos();
        let mut w: Vec<f64> = tan.iter().map(|&t| t * s).collect();
        w[0] += p[0];
        w[1] += p[1] + t_boundary_1 * c;
        w[last] += p[last] + t_boundary_n * c;
        w
    };
    let ep = if face_in_ring == 0 {
        let mut w = vec![0.0; width];
        w[0] = 2.0 / 3.0;
        w[1] = 1.0 / 3.0;
        w
    } else {
        interior_edge(face_in_ring)
    };
    let em = if face_in_ring == num_faces - 1 {
        let mut w = vec![0.0; width];
        w[0] = 2.0 / 3.0;
        w[last] = 1.0 / 3.0;
        w
    } else {
        interior_edge((face_in_ring + 1) % valence)
    };
    [p, ep, em]
}

/// What the Gregory converter knows of one corner (`GregoryConverter::CornerTopology`).
#[derive(Debug, Clone, Default)]
struct Corner {
    boundary: bool,
    sharp: bool,
    regular: bool,
    val2_interior: bool,
    ep_on_boundary: bool,
    em_on_boundary: bool,
    fp_regular: bool,
    fm_regular: bool,
    fp_copied: bool,
    fm_copied: bool,
    valence: usize,
    num_faces: usize,
    face_in_ring: usize,
    cos_face_angle: f64,
    ring: Vec<usize>,
}

fn corners_of(patch: &SourcePatch) -> [Corner; 4] {
    let mut cs: [Corner; 4] = Default::default();
    for (c, corner) in cs.iter_mut().enumerate() {
        let src = patch.corners[c];
        corner.boundary = src.boundary;
        corner.sharp = src.sharp;
        corner.num_faces = src.num_faces;
        corner.face_in_ring = src.patch_face;
        corner.val2_interior = src.val2_interior;
        corner.valence = src.num_faces + src.boundary as usize;
        corner.regular = (src.num_faces << src.boundary as usize) == 4 && !src.sharp;
        // A regular corner's angle is exactly a right angle (cosine 0, not cos(pi/2)).
        corner.cos_face_angle = if corner.regular {
            0.0
        } else {
            let full = if src.boundary { PI } else { 2.0 * PI };
            (full / src.num_faces as f64).cos()
        };
        corner.ring = patch.corner_ring_points(c);
    }
    for c in 0..4 {
        let next_regular = cs[(c + 1) & 3].regular;
        let prev_regular = cs[(c + 3) & 3].regular;
        let corner = &mut cs[c];
        corner.fp_regular = corner.regular && next_regular;
        corner.fm_regular = corner.regular && prev_regular;
        if corner.boundary {
            corner.ep_on_boundary = corner.face_in_ring == 0;
            corner.em_on_boundary = corner.face_in_ring + 1 == corner.num_faces;
            if corner.num_faces > 1 {
                // A face point beside a boundary edge has no face across it: it equals
                // the other face point of the corner.
                if corner.ep_on_boundary {
                    corner.fp_regular = corner.fm_regular;
                    corner.fp_copied = !corner.fp_regular;
                }
                if corner.em_on_boundary {
                    corner.fm_regular = corner.fp_regular;
                    corner.fm_copied = !corner.fm_regular;
                }
            } else {
                corner.fp_regular = true;
                corner.fm_regular = true;
            }
        }
    }
    cs
}

/// P, Ep and Em of a regular corner: the Bézier points of the B-spline patch at that
/// corner (`GregoryConverter::assignRegularEdgePoints`).
fn regular_edge_points(c: usize, corner: &Corner) -> [Row; 3] {
    let r = &corner.ring;
    if !corner.boundary {
        let p = vec![
            (c, 4.0 / 9.0),
            (r[0], 1.0 / 9.0),
            (r[2], 1.0 / 9.0),
            (r[4], 1.0 / 9.0),
            (r[6], 1.0 / 9.0),
            (r[1], 1.0 / 36.0),
            (r[3], 1.0 / 36.0),
            (r[5], 1.0 / 36.0),
            (r[7], 1.0 / 36.0),
        ];
        let f = corner.face_in_ring;
        let e_p = 2 * f;
        let e_m = 2 * ((f + 1) & 3);
        let o_p = 2 * ((f + 2) & 3);
        let o_m = 2 * ((f + 3) & 3);
        let ep = vec![
            (c, 4.0 / 9.0),
            (r[e_p], 2.0 / 9.0),
            (r[e_m], 1.0 / 9.0),
            (r[o_m], 1.0 / 9.0),
            (r[e_p + 1], 1.0 / 18.0),
            (r[o_m + 1], 1.0 / 18.0),
        ];
        let em = vec![
            (c, 4.0 / 9.0),
            (r[e_m], 2.0 / 9.0),
            (r[e_p], 1.0 / 9.0),
            (r[o_p], 1.0 / 9.0),
            (r[e_p + 1], 1.0 / 18.0),
            (r[e_m + 1], 1.0 / 18.0),
        ];
        [p, ep, em]
    } else {
        let i_boundary = if corner.ep_on_boundary { 0 } else { 4 };
        let p = vec![(c, 2.0 / 3.0), (r[0], 1.0 / 6.0), (r[4], 1.0 / 6.0)];
        let on_boundary = vec![(c, 2.0 / 3.0), (r[i_boundary], 1.0 / 3.0)];
        let inside = vec![
            (c, 4.0 / 9.0),
            (r[2], 2.0 / 9.0),
            (r[0], 1.0 / 9.0),
            (r[4], 1.0 / 9.0),
            (r[1], 1.0 / 18.0),
            (r[3], 1.0 / 18.0),
        ];
        if corner.ep_on_boundary {
            [p, on_boundary, inside]
        } else {
            [p, inside, on_boundary]
        }
    }
}

/// P, Ep and Em of an irregular corner (`GregoryConverter::computeIrregularEdgePoints`).
fn irregular_edge_points(c: usize, corner: &Corner) -> [Row; 3] {
    let next = (c + 1) & 3;
    let prev = (c + 3) & 3;
    let along_edges = |pw: Row| {
        [
            pw,
            vec![(c, 2.0 / 3.0), (next, 1.0 / 3.0)],
            vec![(c, 2.0 / 3.0), (prev, 1.0 / 3.0)],
        ]
    };
    if corner.sharp {
        // Far approximates a sharp corner's tangents by the patch face's edges.
        along_edges(vec![(c, 1.0)])
    } else if !corner.boundary {
        let [p, ep, em] = interior_point_weights(corner.valence, corner.face_in_ring);
        let full = |w: &[f64]| -> Row {
            std::iter::once((c, w[0]))
                .chain(corner.ring.iter().zip(&w[1..]).map(|(&i, &x)| (i, x)))
                .collect()
        };
        [full(&p), full(&ep), full(&em)]
    } else if corner.num_faces > 1 {
        let [p, ep, em] = boundary_point_weights(corner.valence, corner.face_in_ring);
        let last = p.len() - 1;
        let r = &corner.ring;
        let p1 = r[0];
        let pn = r[2 * (corner.valence - 1)];
        let full = |w: &[f64]| -> Row {
            std::iter::once((c, w[0]))
                .chain(r.iter().zip(&w[1..]).map(|(&i, &x)| (i, x)))
                .collect()
        };
        let prow = vec![(c, p[0]), (p1, p[1]), (pn, p[last])];
        let eprow = if corner.ep_on_boundary {
            vec![(c, ep[0]), (p1, ep[1])]
        } else {
            full(&ep)
        };
        let emrow = if corner.em_on_boundary {
            vec![(c, em[0]), (pn, em[last])]
        } else {
            full(&em)
        };
        [prow, eprow, emrow]
    } else {
        // A smooth (not sharpened) corner of a single face.
        along_edges(vec![(c, 4.0 / 6.0), (next, 1.0 / 6.0), (prev, 1.0 / 6.0)])
    }
}

/// An irregular face point (`GregoryConverter::computeIrregularFacePoint`): a combination
/// of the corner point and the edge points of both ends of the edge, set by the cosines
/// of the two corners' face angles, plus a twist term from the four ring points beside the
/// edge `edge` of the near corner's ring. Only points already used by the combination
/// receive the twist term (Far's column mask), and the row is ordered by column.
#[allow(clippy::too_many_arguments)]
fn irregular_face_point(
    width: usize,
    near: &Corner,
    far: &Corner,
    edge: usize,
    p: &Row,
    e_near: &Row,
    e_far: &Row,
    sign: f64,
) -> Row {
    let (cos_near, cos_far) = (near.cos_face_angle, far.cos_face_angle);
    let p_coeff = cos_far / 3.0;
    let e_near_coeff = (3.0 - 2.0 * cos_near - cos_far) / 3.0;
    let e_far_coeff = 2.0 * cos_near / 3.0;

    let mut row = vec![0.0; width];
    let mut used = vec![false; width];
    for (pt, s) in [(p, p_coeff), (e_near, e_near_coeff), (e_far, e_far_coeff)] {
        for &(i, w) in pt {
            row[i] += s * w;
            used[i] = true;
        }
    }
    let n = near.valence;
    let prev = (edge + n - 1) % n;
    let next = (edge + 1) % n;
    let r = &near.ring;
    row[r[2 * prev]] += -sign / 9.0;
    row[r[2 * prev + 1]] += -sign / 18.0;
    row[r[2 * edge + 1]] += sign / 18.0;
    row[r[2 * next]] += sign / 9.0;
    (0..width)
        .filter(|&i| used[i])
        .map(|i| (i, row[i]))
        .collect()
}

/// Sums repeated columns into their first occurrence (Far's `_removeValence2Duplicates`:
/// an interior corner of valence 2 appears twice in its neighbours' rings).
fn merge_duplicates(row: &mut Row) {
    let mut out: Row = Vec::with_capacity(row.len());
    for &(i, w) in row.iter() {
        match out.iter_mut().find(|(j, _)| *j == i) {
            Some(e) => e.1 += w,
            None => out.push((i, w)),
        }
    }
    *row = out;
}

/// The 20 Gregory points of a quad source patch as rows over its source points
/// (`Far::GregoryConverter::Convert`), in Far's Gregory-basis order.
pub(crate) fn gregory_conversion(patch: &SourcePatch) -> Vec<Vec<(usize, f64)>> {
    debug_assert_eq!(patch.num_corners, 4);
    let cs = corners_of(patch);
    let width = patch.num_source_points;
    let mut rows: Vec<Row> = vec![Vec::new(); 20];
    for (c, corner) in cs.iter().enumerate() {
        let [p, ep, em] = if corner.regular {
            regular_edge_points(c, corner)
        } else {
            irregular_edge_points(c, corner)
        };
        rows[5 * c] = p;
        rows[5 * c + 1] = ep;
        rows[5 * c + 2] = em;
    }
    // Face points depend on the edge points of neighbouring corners, so they follow.
    for (c, corner) in cs.iter().enumerate() {
        let (next, opp, prev) = ((c + 1) & 3, (c + 2) & 3, (c + 3) & 3);
        let regular = || {
            vec![
                (c, 4.0 / 9.0),
                (prev, 2.0 / 9.0),
                (next, 2.0 / 9.0),
                (opp, 1.0 / 9.0),
            ]
        };
        if corner.fp_regular {
            rows[5 * c + 3] = regular();
        }
        if corner.fm_regular {
            rows[5 * c + 4] = regular();
        }
        if !corner.fp_regular && !corner.fp_copied {
            rows[5 * c + 3] = irregular_face_point(
                width,
                corner,
                &cs[next],
                corner.face_in_ring,
                &rows[5 * c],
                &rows[5 * c + 1],
                &rows[5 * next + 2],
                1.0,
            );
        }
        if !corner.fm_regular && !corner.fm_copied {
            rows[5 * c + 4] = irregular_face_point(
                width,
                corner,
                &cs[prev],
                (corner.face_in_ring + 1) % corner.valence,
                &rows[5 * c],
                &rows[5 * c + 2],
                &rows[5 * prev + 1],
                -1.0,
            );
        }
        if corner.fp_copied {
            rows[5 * c + 3] = rows[5 * c + 4].clone();
        }
        if corner.fm_copied {
            rows[5 * c + 4] = rows[5 * c + 3].clone();
        }
    }
    if cs.iter().any(|c| c.val2_interior) {
        rows.iter_mut().for_each(merge_duplicates);
    }
    rows
}

/// The cubic Bernstein polynomials at `t` and their first and second derivatives.
fn bezier_curve(t: f64) -> [[f64; 4]; 3] {
    let t2 = t * t;
    let tc = 1.0 - t;
    let tc2 = tc * tc;
    [
        [tc2 * tc, tc2 * t * 3.0, t2 * tc * 3.0, t2 * t],
        [
            -3.0 * tc2,
            9.0 * t2 - 12.0 * t + 3.0,
            -9.0 * t2 + 6.0 * t,
            3.0 * t2,
        ],
        [6.0 * tc, 18.0 * t - 12.0, -18.0 * t + 6.0, 6.0 * t],
    ]
}

/// The weights of the 20 Gregory points for the position and the derivatives d/ds, d/dt,
/// d²/ds², d²/dsdt, d²/dt² at (s, t) (`Far::internal::EvalBasisGregory`). The 12 boundary
/// points are bicubic Bézier points; each interior Bézier point is the rational blend
/// of a pair of face points. Derivatives hold the blend fixed (differentiating the Bézier
/// patch of the blended points at (s, t)), as OpenSubdiv does unless built with
/// `OPENSUBDIV_GREGORY_EVAL_TRUE_DERIVATIVES`.
pub(crate) fn gregory_basis(s: f64, t: f64) -> [[f64; 20]; 6] {
    // (Gregory point, Bézier column in s, Bézier row in t).
    const BOUNDARY: [(usize, usize, usize); 12] = [
        (0, 0, 0),
        (1, 1, 0),
        (7, 2, 0),
        (5, 3, 0),
        (2, 0, 1),
        (6, 3, 1),
        (16, 0, 2),
        (12, 3, 2),
        (15, 0, 3),
        (17, 1, 3),
        (11, 2, 3),
        (10, 3, 3),
    ];
    const INTERIOR: [(usize, usize, usize); 8] = [
        (3, 1, 1),
        (4, 1, 1),
        (8, 2, 1),
        (9, 2, 1),
        (13, 2, 2),
        (14, 2, 2),
        (18, 1, 2),
        (19, 1, 2),
    ];
    let [bs, bds, bdss] = bezier_curve(s);
    let [bt, bdt, bdtt] = bezier_curve(t);

    let (sc, tc) = (1.0 - s, 1.0 - t);
    let inv = |d: f64| if d <= 0.0 { 1.0 } else { 1.0 / d };
    let (d0, d1, d2, d3) = (inv(s + t), inv(sc + t), inv(sc + tc), inv(s + tc));
    // Each pair's blend weights sum to exactly 1.
    let g = [
        s * d0,
        1.0 - s * d0,
        t * d1,
        1.0 - t * d1,
        sc * d2,
        1.0 - sc * d2,
        tc * d3,
        1.0 - tc * d3,
    ];

    let mut w = [[0.0; 20]; 6];
    for &(k, i, j) in &BOUNDARY {
        w[0][k] = bs[i] * bt[j];
        w[1][k] = bds[i] * bt[j];
        w[2][k] = bdt[j] * bs[i];
        w[3][k] = bdss[i] * bt[j];
        w[4][k] = bds[i] * bdt[j];
        w[5][k] = bs[i] * bdtt[j];
    }
    for (&(k, i, j), &gk) in INTERIOR.iter().zip(&g) {
        w[0][k] = bs[i] * bt[j] * gk;
        w[1][k] = bds[i] * bt[j] * gk;
        w[2][k] = bdt[j] * bs[i] * gk;
        w[3][k] = bdss[i] * bt[j] * gk;
        w[4][k] = bds[i] * bdt[j] * gk;
        w[5][k] = bs[i] * bdtt[j] * gk;
    }
    w
}

/// The Gregory patch of an irregular quad `face` of `level` as 20 sparse rows over the
/// level's vertices: corner spans, source patch, conversion, and the source points mapped
/// to their level vertices (weights of a vertex met twice are summed, as Bfr's stencil
/// accumulation does). `tags` are the face's corner tags
/// ([`crate::subdiv::bfr::tags::face_tags`]).
pub(crate) fn gregory_patch(level: &Level, face: usize, tags: &[FarTag]) -> Vec<Vec<(Index, f64)>> {
    let spans = irregular_corner_spans(level, face, tags);
    let (patch, points) = irregular_source_patch(level, face, &spans);
    gregory_conversion(&patch)
        .into_iter()
        .map(|row| {
            let mut out: Vec<(Index, f64)> = Vec::with_capacity(row.len());
            for (i, w) in row {
                let v = points[i];
                match out.iter_mut().find(|(u, _)| *u == v) {
                    Some(e) => e.1 += w,
                    None => out.push((v, w)),
                }
            }
            out
        })
        .collect()
}

/// Small meshes with positions for the tests of this module and its neighbours.
#[cfg(test)]
pub(crate) mod meshes {
    use crate::subdiv::{EdgeCrease, Options, Refiner, Scheme, TopologyDescriptor, VertexCorner};

    /// A smooth, non-planar height for test points.
    fn bump(x: f64, y: f64) -> f64 {
        0.3 * (1.3 * x + 0.4).sin() * (0.9 * y - 0.2).cos() + 0.05 * x * y
    }

    /// An `n` x `n` grid of quads, vertex (i, j) at index `j * (n + 1) + i`.
    pub fn grid(n: usize) -> (TopologyDescriptor, Vec<f64>) {
        let mut face_vertices = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let v = j * (n + 1) + i;
                face_vertices.extend([v, v + 1, v + n + 2, v + n + 1]);
            }
        }
        let mut pos = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                let (x, y) = (i as f64, j as f64);
                pos.extend([
                    x + 0.07 * (2.1 * y).sin(),
                    y + 0.05 * (1.7 * x).cos(),
                    bump(x, y),
                ]);
            }
        }
        let desc = TopologyDescriptor {
            vertex_count: (n + 1) * (n + 1),
            face_counts: vec![4; n * n],
            face_vertices,
            ..Default::default()
        };
        (desc, pos)
    }

    /// `k` quads around vertex 0: spokes `1..` and rim vertices after them. Closed
    /// (interior vertex of valence `k`) unless `open`, where the first and last spokes
    /// are boundary edges (a boundary vertex of `k` faces).
    pub fn disk(k: usize, open: bool) -> (TopologyDescriptor, Vec<f64>) {
        let spokes = if open { k + 1 } else { k };
        let span = if open {
            std::f64::consts::PI
        } else {
            2.0 * std::f64::consts::PI
        };
        let angle = |a: f64| span * a / k as f64;
        let mut pos = vec![0.02, -0.03, 0.15];
        for i in 0..spokes {
            let (s, c) = angle(i as f64).sin_cos();
            let r = 1.0 + 0.1 * (i as f64 * 1.9).sin();
            pos.extend([r * c, r * s, bump(r * c, r * s)]);
        }
        for i in 0..k {
            let (s, c) = angle(i as f64 + 0.5).sin_cos();
            let r = 1.5 + 0.1 * (i as f64 * 2.3).cos();
            pos.extend([r * c, r * s, bump(r * c, r * s)]);
        }
        let mut face_vertices = Vec::new();
        for i in 0..k {
            face_vertices.extend([0, 1 + i, 1 + spokes + i, 1 + (i + 1) % spokes]);
        }
        let desc = TopologyDescriptor {
            vertex_count: 1 + spokes + k,
            face_counts: vec![4; k],
            face_vertices,
            ..Default::default()
        };
        (desc, pos)
    }

    /// A cube (all vertices of valence 3).
    pub fn cube() -> (TopologyDescriptor, Vec<f64>) {
        let mut pos = Vec::new();
        for v in 0..8 {
            let (x, y, z) = ((v & 1) as f64, ((v >> 1) & 1) as f64, ((v >> 2) & 1) as f64);
            pos.extend([x + 0.1 * y, y - 0.05 * z, z + 0.08 * x * y]);
        }
        let desc = TopologyDescriptor {
            vertex_count: 8,
            face_counts: vec![4; 6],
            face_vertices: vec![
                0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5,
            ],
            ..Default::default()
        };
        (desc, pos)
    }

    /// Two quads glued along all four edges (every vertex interior of valence 2).
    pub fn pillow() -> (TopologyDescriptor, Vec<f64>) {
        let pos = vec![0.0, 0.0, 0.0, 1.0, 0.1, 0.2, 1.1, 1.0, -0.1, -0.1, 0.9, 0.1];
        let desc = TopologyDescriptor {
            vertex_count: 4,
            face_counts: vec![4, 4],
            face_vertices: vec![0, 1, 2, 3, 0, 3, 2, 1],
            ..Default::default()
        };
        (desc, pos)
    }

    /// Infinitely sharp edges from vertex 0 to the given spokes of a disk.
    pub fn sharpen_spokes(desc: &mut TopologyDescriptor, spokes: &[usize]) {
        for &s in spokes {
            desc.creases.push(EdgeCrease {
                v0: 0,
                v1: s,
                sharpness: 10.0,
            });
        }
    }

    /// Vertex 0 infinitely sharp.
    pub fn sharpen_vertex(desc: &mut TopologyDescriptor, v: usize) {
        desc.corners.push(VertexCorner {
            vertex: v,
            sharpness: 10.0,
        });
    }

    /// The refiner to `levels` and the points of its last level.
    pub fn refine(
        desc: &TopologyDescriptor,
        pos: &[f64],
        options: Options,
        levels: usize,
    ) -> (Refiner, Vec<f64>) {
        let r = Refiner::try_new(desc, Scheme::Catmark, options, levels).unwrap();
        let p = r.interpolate(levels, 3, pos).unwrap();
        (r, p)
    }
}
