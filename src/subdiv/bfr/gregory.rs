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

use std::f64::consts::PI;

use crate::error::Result;
use crate::subdiv::bfr::source_patch::{
    face_points, irregular_patch_rows, FacePoints, SourcePatch,
};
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
    face: FacePoints,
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
    let regular = cs.each_ref().map(|c| c.regular);
    let boundary = cs.each_ref().map(|c| c.boundary);
    let in_ring = cs.each_ref().map(|c| c.face_in_ring);
    let faces = cs.each_ref().map(|c| c.num_faces);
    for (corner, f) in cs
        .iter_mut()
        .zip(face_points(&regular, &boundary, &in_ring, &faces))
    {
        corner.face = f;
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
        let i_boundary = if corner.face.ep_on_boundary { 0 } else { 4 };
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
        if corner.face.ep_on_boundary {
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
        let eprow = if corner.face.ep_on_boundary {
            vec![(c, ep[0]), (p1, ep[1])]
        } else {
            full(&ep)
        };
        let emrow = if corner.face.em_on_boundary {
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
        if corner.face.fp_regular {
            rows[5 * c + 3] = regular();
        }
        if corner.face.fm_regular {
            rows[5 * c + 4] = regular();
        }
        if !corner.face.fp_regular && !corner.face.fp_copied {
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
        if !corner.face.fm_regular && !corner.face.fm_copied {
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
        if corner.face.fp_copied {
            rows[5 * c + 3] = rows[5 * c + 4].clone();
        }
        if corner.face.fm_copied {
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
pub(crate) fn gregory_patch(
    level: &Level,
    face: usize,
    tags: &[FarTag],
) -> Result<Vec<Vec<(Index, f64)>>> {
    irregular_patch_rows(level, face, tags, gregory_conversion)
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

#[cfg(test)]
mod tests {
    use super::meshes::*;
    use super::*;
    use crate::subdiv::bfr::tags::face_tags;
    use crate::subdiv::{Options, TopologyDescriptor, VtxBoundaryInterpolation};

    type V3 = [f64; 3];

    fn sub(a: V3, b: V3) -> V3 {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    fn cross(a: V3, b: V3) -> V3 {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    }
    fn norm(a: V3) -> f64 {
        (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
    }
    fn at(pos: &[f64], v: usize) -> V3 {
        [pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]]
    }

    /// The 20 Gregory points of `face` of `level` from the level's points.
    fn patch_points(level: &Level, face: usize, pos: &[f64]) -> Vec<V3> {
        let tags = face_tags(level, face, 4, false);
        let rows = gregory_patch(level, face, &tags).unwrap();
        assert_eq!(rows.len(), 20);
        rows.iter()
            .map(|row| {
                let mut p = [0.0; 3];
                for &(v, w) in row {
                    let x = at(pos, v as usize);
                    for k in 0..3 {
                        p[k] += w * x[k];
                    }
                }
                p
            })
            .collect()
    }

    /// Position and the five derivatives of the Gregory patch at (s, t).
    fn eval_gregory(pts: &[V3], s: f64, t: f64) -> [V3; 6] {
        let w = gregory_basis(s, t);
        let mut out = [[0.0; 3]; 6];
        for (d, wd) in w.iter().enumerate() {
            for (p, &x) in pts.iter().zip(wd) {
                for k in 0..3 {
                    out[d][k] += x * p[k];
                }
            }
        }
        out
    }

    /// The uniform cubic B-spline basis at `t` and its first two derivatives.
    fn bspline_curve(t: f64) -> [[f64; 4]; 3] {
        let (t2, t3) = (t * t, t * t * t);
        let u = 1.0 - t;
        [
            [
                u * u * u / 6.0,
                (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
                (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
                t3 / 6.0,
            ],
            [
                -u * u / 2.0,
                (9.0 * t2 - 12.0 * t) / 6.0,
                (-9.0 * t2 + 6.0 * t + 3.0) / 6.0,
                t2 / 2.0,
            ],
            [u, 3.0 * t - 2.0, -3.0 * t + 1.0, t],
        ]
    }

    /// The bicubic B-spline patch of control points `c[j][i]` (i along s) and its
    /// derivatives, in the order of [`gregory_basis`].
    fn eval_bspline(c: &[[V3; 4]; 4], s: f64, t: f64) -> [V3; 6] {
        let bs = bspline_curve(s);
        let bt = bspline_curve(t);
        let pairs = [(0, 0), (1, 0), (0, 1), (2, 0), (1, 1), (0, 2)];
        let mut out = [[0.0; 3]; 6];
        for (d, &(ds, dt)) in pairs.iter().enumerate() {
            for j in 0..4 {
                for i in 0..4 {
                    let w = bs[ds][i] * bt[dt][j];
                    for k in 0..3 {
                        out[d][k] += w * c[j][i][k];
                    }
                }
            }
        }
        out
    }

    /// Grid point (x, y) of an `n` grid, extended past the boundary by the cubic B-spline
    /// end condition (phantom point 2 P0 - P1).
    fn grid_point(pos: &[f64], n: usize, x: isize, y: isize) -> V3 {
        let n = n as isize;
        let reflect = |p: V3, q: V3| [2.0 * p[0] - q[0], 2.0 * p[1] - q[1], 2.0 * p[2] - q[2]];
        if x < 0 {
            return reflect(
                grid_point(pos, n as usize, 0, y),
                grid_point(pos, n as usize, 1, y),
            );
        }
        if x > n {
            let a = grid_point(pos, n as usize, n, y);
            return reflect(a, grid_point(pos, n as usize, n - 1, y));
        }
        if y < 0 {
            return reflect(
                grid_point(pos, n as usize, x, 0),
                grid_point(pos, n as usize, x, 1),
            );
        }
        if y > n {
            let a = grid_point(pos, n as usize, x, n);
            return reflect(a, grid_point(pos, n as usize, x, n - 1));
        }
        at(pos, (y * (n + 1) + x) as usize)
    }

    const SAMPLES: [f64; 6] = [0.0, 0.13, 0.5, 0.61, 0.9, 1.0];

    /// The largest difference between the Gregory patch of each selected face of an `n`
    /// grid and the face's B-spline patch (with phantom points past the boundary), over
    /// position and derivatives.
    fn grid_vs_bspline(
        n: usize,
        options: Options,
        select: impl Fn(usize, usize) -> bool,
    ) -> (f64, usize) {
        let (desc, pos) = grid(n);
        let r = crate::subdiv::Refiner::try_new(&desc, crate::subdiv::Scheme::Catmark, options, 1)
            .unwrap();
        let level = r.level(0).unwrap();
        let (mut worst, mut faces) = (0.0f64, 0);
        for j in 0..n {
            for i in 0..n {
                if !select(i, j) {
                    continue;
                }
                let f = j * n + i;
                let pts = patch_points(level, f, &pos);
                let mut c = [[[0.0; 3]; 4]; 4];
                for (b, row) in c.iter_mut().enumerate() {
                    for (a, p) in row.iter_mut().enumerate() {
                        *p = grid_point(&pos, n, (i + a) as isize - 1, (j + b) as isize - 1);
                    }
                }
                for &s in &SAMPLES {
                    for &t in &SAMPLES {
                        let g = eval_gregory(&pts, s, t);
                        let b = eval_bspline(&c, s, t);
                        for d in 0..6 {
                            worst = worst.max(norm(sub(g[d], b[d])));
                        }
                    }
                }
                faces += 1;
            }
        }
        (worst, faces)
    }

    #[test]
    fn regular_interior_faces_are_their_bspline_patches() {
        let (worst, faces) = grid_vs_bspline(5, Options::default(), |i, j| {
            (1..4).contains(&i) && (1..4).contains(&j)
        });
        eprintln!("interior: {faces} faces, max |Gregory - B-spline| {worst:.2e}");
        assert_eq!(faces, 9);
        assert!(worst <= 1e-13, "{worst:e}");
    }

    #[test]
    fn regular_boundary_and_corner_faces_are_bspline_patches_with_phantom_points() {
        // Boundary edges only: every face but the four corner faces (whose corner vertex is
        // a smooth corner, not a B-spline end).
        let corner = |i: usize, j: usize| (i == 0 || i == 4) && (j == 0 || j == 4);
        let (worst, faces) = grid_vs_bspline(5, Options::default(), |i, j| !corner(i, j));
        eprintln!("edge-only boundary: {faces} faces, max diff {worst:.2e}");
        assert_eq!(faces, 21);
        assert!(worst <= 1e-13, "{worst:e}");
        // Sharp corners: the corner faces too.
        let options = Options {
            vtx_boundary: VtxBoundaryInterpolation::EdgeAndCorner,
            ..Options::default()
        };
        let (worst, faces) = grid_vs_bspline(5, options, |_, _| true);
        eprintln!("edge-and-corner: {faces} faces, max diff {worst:.2e}");
        assert_eq!(faces, 25);
        assert!(worst <= 1e-13, "{worst:e}");
    }

    /// Largest corner error and tangent-plane sine of [`corner_vs_limit`].
    struct CornerCheck {
        position: f64,
        sine: f64,
        faces: usize,
    }

    /// For every face at `levels` around the vertices picked by `pick`, the Gregory
    /// patch's corner at the vertex against the vertex's limit position (`Refiner::limit`)
    /// and the plane of the patch's (s, t) derivatives there against that of the limit
    /// tangents (the sine between the normals). `first_face_only` restricts to the
    /// vertex's first face, whose edges are the vertex's first two edges (those of the
    /// corner tangents).
    fn corner_vs_limit(
        (desc, pos): &(TopologyDescriptor, Vec<f64>),
        levels: usize,
        pick: impl Fn(&Level, usize) -> bool,
        first_face_only: bool,
    ) -> CornerCheck {
        let (r, pts) = refine(desc, pos, Options::default(), levels);
        let level = r.level(levels).unwrap();
        let lim = r.limit(3, &pts).unwrap();
        let vs: Vec<usize> = (0..level.vertex_count)
            .filter(|&v| pick(level, v))
            .collect();
        assert!(!vs.is_empty());
        let params = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let mut out = CornerCheck {
            position: 0.0,
            sine: 0.0,
            faces: 0,
        };
        for &v in &vs {
            let faces = level.vertex_faces.get(v);
            let faces = if first_face_only { &faces[..1] } else { faces };
            let limit = at(&lim.positions, v);
            let normal = cross(at(&lim.tangent1, v), at(&lim.tangent2, v));
            for (&f, &k) in faces.iter().zip(level.vertex_face_locals(v)) {
                let (s, t) = params[k as usize];
                let g = eval_gregory(&patch_points(level, f as usize, &pts), s, t);
                out.position = out.position.max(norm(sub(g[0], limit)));
                let gn = cross(g[1], g[2]);
                out.sine = out
                    .sine
                    .max(norm(cross(gn, normal)) / (norm(gn) * norm(normal)));
                out.faces += 1;
            }
        }
        out
    }

    fn faces_of(level: &Level, v: usize) -> usize {
        level.vertex_faces.count(v)
    }

    fn interior(n: usize) -> impl Fn(&Level, usize) -> bool {
        move |l: &Level, v: usize| faces_of(l, v) == n && !l.vertex_tags[v].boundary
    }

    fn on_boundary(n: usize) -> impl Fn(&Level, usize) -> bool {
        move |l: &Level, v: usize| faces_of(l, v) == n && l.vertex_tags[v].boundary
    }

    fn inf_sharp(l: &Level, v: usize) -> bool {
        l.vertex_sharpness[v] >= 10.0
    }

    #[test]
    fn boundary_sharp_and_crease_corners_sit_on_the_limit_surface_in_its_tangent_plane() {
        let mut cases = vec![
            (
                "boundary, 3 faces",
                corner_vs_limit(&disk(3, true), 2, on_boundary(3), false),
            ),
            (
                "boundary, 5 faces",
                corner_vs_limit(&disk(5, true), 2, on_boundary(5), false),
            ),
        ];
        let mut m = disk(5, false);
        sharpen_vertex(&mut m.0, 0);
        cases.push((
            "inf-sharp interior corner, valence 5",
            corner_vs_limit(&m, 2, inf_sharp, true),
        ));
        let mut m = disk(2, true);
        sharpen_vertex(&mut m.0, 0);
        cases.push((
            "inf-sharp boundary corner, 2 faces",
            corner_vs_limit(&m, 2, inf_sharp, true),
        ));
        for (name, c) in &cases {
            eprintln!(
                "{name}: {} faces, |P - limit| {:.2e}, sin(normals) {:.2e}",
                c.faces, c.position, c.sine
            );
            assert!(c.position <= 1e-13, "{name}: position {:e}", c.position);
            assert!(c.sine <= 1e-12, "{name}: tangent plane {:e}", c.sine);
        }
        // Inf-sharp creases, bent and straight, seen from both sides (positions only: the
        // tangent plane differs across a crease).
        for spokes in [&[1usize, 2][..], &[1, 4]] {
            let mut m = disk(6, false);
            sharpen_spokes(&mut m.0, spokes);
            let c = corner_vs_limit(&m, 2, interior(6), false);
            eprintln!(
                "inf-sharp crease {spokes:?}: {} faces, |P - limit| {:.2e}",
                c.faces, c.position
            );
            assert!(c.position <= 1e-13, "crease: {:e}", c.position);
        }
    }

    #[test]
    fn smooth_extraordinary_corners_sit_on_the_limit_surface_near_its_tangent_plane() {
        // Far's Gregory edge points use tangents whose direction differs slightly from the
        // limit tangents at an interior vertex of valence other than 4 (the edge and face
        // terms are weighted 4 (1 + cos(2 pi / n)) : 1 rather than the eigenvector's
        // 4 (4 lambda - 1) : 1), so the planes agree only in the limit of refinement; the
        // gap shrinks by the ratio of the two eigenvalues of that frequency each level.
        let mut dart = disk(6, false);
        sharpen_spokes(&mut dart.0, &[1]);
        let cases = [
            ("interior valence 3 (cube)", cube(), 3, 3.0),
            ("interior valence 5", disk(5, false), 5, 3.0),
            ("interior valence 7", disk(7, false), 7, 3.0),
            // Refinement near a dart is not that of a smooth vertex (the crease rule acts
            // along its sharp edge), so the smooth formula's gap closes more slowly.
            ("dart, valence 6", dart, 6, 1.5),
        ];
        for (name, mesh, n, shrink) in &cases {
            let c2 = corner_vs_limit(mesh, 2, interior(*n), false);
            let c4 = corner_vs_limit(mesh, 4, interior(*n), false);
            eprintln!(
                "{name}: {} faces, |P - limit| {:.2e} / {:.2e}, sin(normals) level 2 {:.2e}, level 4 {:.2e}",
                c2.faces, c2.position, c4.position, c2.sine, c4.sine
            );
            assert!(c2.position <= 1e-13 && c4.position <= 1e-13, "{name}");
            assert!(c2.sine <= 1e-3, "{name}: {:e}", c2.sine);
            assert!(
                c4.sine <= c2.sine / shrink,
                "{name}: {:e} {:e}",
                c2.sine,
                c4.sine
            );
        }
    }

    #[test]
    fn valence_two_corners_use_the_general_limit_mask_and_no_tangents() {
        // Sdc (and so `Refiner::limit`) leaves a valence-2 interior vertex where it is;
        // Far's Gregory patch instead uses the general interior mask n/(n+5), 4/(n(n+5)),
        // 1/(n(n+5)) at n = 2 and, its tangent scale being 0 there, puts both edge points
        // on the corner point.
        let (d, p) = pillow();
        let (r, pts) = refine(&d, &p, Options::default(), 2);
        let level = r.level(2).unwrap();
        let params = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)];
        let (mut pos_err, mut tan, mut n) = (0.0f64, 0.0f64, 0);
        for v in (0..level.vertex_count).filter(|&v| interior(2)(level, v)) {
            let mut expected = at(&pts, v).map(|x| x * 2.0 / 7.0);
            for &e in level.vertex_edges.get(v) {
                let x = at(&pts, level.other_end(e as usize, v as Index) as usize);
                (0..3).for_each(|k| expected[k] += x[k] * 4.0 / 14.0);
            }
            let faces = level.vertex_faces.get(v);
            let locals = level.vertex_face_locals(v);
            for (&f, &k) in faces.iter().zip(locals) {
                let x = at(&pts, level.face(f as usize)[(k as usize + 2) % 4] as usize);
                (0..3).for_each(|c| expected[c] += x[c] / 14.0);
            }
            for (&f, &k) in faces.iter().zip(locals) {
                let (s, t) = params[k as usize];
                let g = eval_gregory(&patch_points(level, f as usize, &pts), s, t);
                pos_err = pos_err.max(norm(sub(g[0], expected)));
                tan = tan.max(norm(g[1])).max(norm(g[2]));
                n += 1;
            }
        }
        eprintln!("valence 2: {n} faces, |P - mask| {pos_err:.2e}, |derivatives| {tan:.2e}");
        assert_eq!(n, 8);
        assert!(pos_err <= 1e-14 && tan <= 1e-13, "{pos_err:e} {tan:e}");
    }

    #[test]
    fn basis_sums_to_one_and_its_derivatives_match_finite_differences() {
        // Boundary points, and interior pairs (the blend is held fixed in Far's
        // derivatives, so only each pair's sum is the derivative of a function).
        let pairs = [(3, 4), (8, 9), (13, 14), (18, 19)];
        let boundary = [0usize, 1, 7, 5, 2, 6, 16, 12, 15, 17, 11, 10];
        let sums = |w: &[f64; 20]| -> Vec<f64> {
            boundary
                .iter()
                .map(|&k| w[k])
                .chain(pairs.iter().map(|&(a, b)| w[a] + w[b]))
                .collect()
        };
        let h = 1e-5;
        let (mut unity, mut zero, mut fd1, mut fd2) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let params = [0.05, 0.2, 0.37, 0.5, 0.64, 0.8, 0.95];
        for &s in &params {
            for &t in &params {
                let w = gregory_basis(s, t);
                unity = unity.max((w[0].iter().sum::<f64>() - 1.0).abs());
                for wd in &w[1..] {
                    zero = zero.max(wd.iter().sum::<f64>().abs());
                }
                let (sp, sm) = (gregory_basis(s + h, t), gregory_basis(s - h, t));
                let (tp, tm) = (gregory_basis(s, t + h), gregory_basis(s, t - h));
                let d = |a: &[f64; 20], b: &[f64; 20]| -> Vec<f64> {
                    sums(a)
                        .iter()
                        .zip(sums(b))
                        .map(|(x, y)| (x - y) / (2.0 * h))
                        .collect()
                };
                let cmp = |fd: Vec<f64>, exact: &[f64; 20]| -> f64 {
                    fd.iter()
                        .zip(sums(exact))
                        .map(|(a, b)| (a - b).abs())
                        .fold(0.0, f64::max)
                };
                fd1 = fd1.max(cmp(d(&sp[0], &sm[0]), &w[1]));
                fd1 = fd1.max(cmp(d(&tp[0], &tm[0]), &w[2]));
                fd2 = fd2.max(cmp(d(&sp[1], &sm[1]), &w[3]));
                fd2 = fd2.max(cmp(d(&tp[1], &tm[1]), &w[4]));
                fd2 = fd2.max(cmp(d(&sp[2], &sm[2]), &w[4]));
                fd2 = fd2.max(cmp(d(&tp[2], &tm[2]), &w[5]));
            }
        }
        // The corners and edges too: the blends' 0/0 limits there.
        for &(s, t) in &[
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (0.5, 0.0),
            (0.0, 0.3),
        ] {
            let w = gregory_basis(s, t);
            unity = unity.max((w[0].iter().sum::<f64>() - 1.0).abs());
            for wd in &w[1..] {
                zero = zero.max(wd.iter().sum::<f64>().abs());
            }
            assert!(w[0].iter().all(|x| x.is_finite() && *x >= -1e-15));
        }
        eprintln!(
            "basis: |sum - 1| {unity:.2e}, |sum of derivative weights| {zero:.2e}, \
             finite differences: first {fd1:.2e}, second {fd2:.2e}"
        );
        assert!(unity <= 1e-14 && zero <= 1e-12, "{unity:e} {zero:e}");
        assert!(fd1 <= 1e-8 && fd2 <= 1e-7, "{fd1:e} {fd2:e}");
    }
}
