//! Interpolation of vertex data through one refinement step and limit evaluation at the
//! vertices of a level (OpenSubdiv's `Far::PrimvarRefiner::Interpolate` and `Limit`). Data
//! are `width` doubles per vertex. Child points are computed in three passes — face points,
//! then edge points (which use the face points), then vertex points — each in parallel.
//!
//! The mask of each child (or limit) point is produced once, as a sequence of weighted
//! `Source`s, by the `*_terms` functions; interpolation applies the terms to vertex data
//! and the stencil tables (`stencil.rs`) compose them into weights on the base vertices.

#[cfg(feature = "parallel")]
use rayon::prelude::*;

use crate::subdiv::refine::{self, ChildMap, Split};
use crate::subdiv::sdc::crease::{Crease, Rule};
use crate::subdiv::sdc::mask::Mask;
use crate::subdiv::sdc::options::{Scheme, TriangleSubdivision};
use crate::subdiv::sdc::scheme::{EdgeHood, Rules, Scratch, VertexHood};
use crate::subdiv::topo::{wrap, Level};

/// Elements per parallel task.
#[cfg(feature = "parallel")]
pub(crate) const CHUNK: usize = 1024;

/// Per-task buffers.
#[derive(Default)]
pub(crate) struct Work {
    mask: Mask,
    mask2: Mask,
    scratch: Scratch,
    sharp: Vec<f32>,
    sizes: Vec<usize>,
}

/// What one weight of a child point's mask applies to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Source {
    /// A vertex of the parent level.
    Vertex(usize),
    /// The child point of a parent face (Catmull–Clark and bilinear face points).
    FacePoint(usize),
}

/// Which limit mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum LimitKind {
    /// The limit position.
    Position,
    /// The first tangent.
    Tangent1,
    /// The second tangent.
    Tangent2,
}

/// Runs `f(index, out_row, work)` for every row of `out` (rows of `width`), in parallel
/// chunks when the `parallel` feature is on.
fn for_rows(out: &mut [f64], width: usize, f: impl Fn(usize, &mut [f64], &mut Work) + Sync + Send) {
    if width == 0 {
        return;
    }
    #[cfg(feature = "parallel")]
    {
        out.par_chunks_mut(CHUNK * width).enumerate().for_each_init(
            Work::default,
            |work, (c, chunk)| {
                for (i, row) in chunk.chunks_exact_mut(width).enumerate() {
                    f(c * CHUNK + i, row, work);
                }
            },
        );
    }
    #[cfg(not(feature = "parallel"))]
    {
        let mut work = Work::default();
        for (i, row) in out.chunks_exact_mut(width).enumerate() {
            f(i, row, &mut work);
        }
    }
}

#[inline]
fn add(row: &mut [f64], src: &[f64], w: f64) {
    for (d, s) in row.iter_mut().zip(src) {
        *d += w * s;
    }
}

/// The rule of child vertex `cv`: stored in a complete child level, derived from the parent
/// for a level of faces only.
#[inline]
fn child_rule(rules: &Rules, parent: &Level, child: &Level, map: &ChildMap, cv: usize) -> Rule {
    match child.vertex_tags.get(cv) {
        Some(t) => t.rule,
        None => {
            let creasing = Crease::new(rules.options.creasing);
            refine::child_vertex_tag(parent, map, creasing, cv).rule
        }
    }
}

/// The sharpness of child vertex `cv`, stored or derived as in [`child_rule`].
#[inline]
fn child_sharpness(parent: &Level, child: &Level, cv: usize) -> f32 {
    match child.vertex_sharpness.get(cv) {
        Some(&s) => s,
        None => refine::child_vertex_sharpness(parent, cv),
    }
}

/// `1 / n`, the weight of each of a face's `n` vertices in its centroid. Triangles and quads
/// take the correctly rounded constant, the same double as the division, without its latency
/// (a stencil row of level 1 takes this weight for every face around its point).
#[inline]
pub(crate) fn centroid_weight(n: usize) -> f64 {
    match n {
        3 => 1.0 / 3.0,
        4 => 0.25,
        _ => 1.0 / n as f64,
    }
}

/// The mask of the child point of parent face `f`: its centroid, over parent vertices.
#[inline]
pub(crate) fn face_point_terms(parent: &Level, f: usize, mut emit: impl FnMut(usize, f64)) {
    let fv = parent.face(f);
    let w = centroid_weight(fv.len());
    for &v in fv {
        emit(v as usize, w);
    }
}

/// The mask of the child point of parent edge `e`, in application order.
#[inline]
pub(crate) fn edge_point_terms(
    rules: &Rules,
    parent: &Level,
    child: &Level,
    map: &ChildMap,
    e: usize,
    work: &mut Work,
    mut emit: impl FnMut(Source, f64),
) {
    let faces = parent.edge_faces.get(e);
    // Smooth edges between two faces take the scheme's ordinary weights directly, in the
    // order the mask path adds them (so the sums are the same).
    let plain = match rules.scheme {
        Scheme::Catmark => rules.options.triangle_subdivision == TriangleSubdivision::Catmark,
        Scheme::Loop => true,
        Scheme::Bilinear => false,
    };
    if plain && faces.len() == 2 && parent.edge_sharpness[e] <= 0.0 {
        let [a, b] = parent.edge_vertices[e];
        if rules.scheme == Scheme::Catmark {
            emit(Source::Vertex(a as usize), 0.25);
            emit(Source::Vertex(b as usize), 0.25);
            emit(Source::FacePoint(faces[0] as usize), 0.25);
            emit(Source::FacePoint(faces[1] as usize), 0.25);
        } else {
            emit(Source::Vertex(a as usize), 0.375);
            emit(Source::Vertex(b as usize), 0.375);
            // Loop's faces are all triangles (checked at the base, kept by its split), so
            // a face's corners are found without reading its offset (a second cache miss).
            let locals = parent.edge_face_locals(e);
            let corners = &parent.face_vertices.members;
            for i in 0..2 {
                let f = faces[i] as usize;
                debug_assert_eq!(parent.face_vertices.offsets[f] as usize, 3 * f);
                let opp = corners[3 * f + wrap(locals[i] as usize + 2, 3)];
                emit(Source::Vertex(opp as usize), 0.125);
            }
        }
        return;
    }
    work.sizes.clear();
    work.sizes.extend(
        faces
            .iter()
            .map(|&f| parent.face_vertices.count(f as usize)),
    );
    let sharpness = parent.edge_sharpness[e];
    let parent_rule = if sharpness > 0.0 {
        Rule::Crease
    } else {
        Rule::Smooth
    };
    let child_rule = child_rule(rules, parent, child, map, map.edge_child_vertex(e));
    let hood = EdgeHood {
        sharpness,
        face_sizes: &work.sizes,
    };
    rules.edge_vertex_mask(hood, parent_rule, child_rule, &mut work.mask);
    let mask = &work.mask;
    let [a, b] = parent.edge_vertices[e];
    emit(Source::Vertex(a as usize), mask.vertex[0]);
    emit(Source::Vertex(b as usize), mask.vertex[1]);
    let locals = parent.edge_face_locals(e);
    for (i, &f) in faces.iter().enumerate().take(mask.face.len()) {
        let f = f as usize;
        if mask.face_centers {
            emit(Source::FacePoint(f), mask.face[i]);
        } else {
            let fv = parent.face(f);
            let ein = locals[i] as usize;
            emit(
                Source::Vertex(fv[wrap(ein + 2, fv.len())] as usize),
                mask.face[i],
            );
        }
    }
}

/// The mask of the child point of parent vertex `v`, in application order.
#[inline]
pub(crate) fn vertex_point_terms(
    rules: &Rules,
    parent: &Level,
    child: &Level,
    map: &ChildMap,
    v: usize,
    work: &mut Work,
    mut emit: impl FnMut(Source, f64),
) {
    let edges = parent.vertex_edges.get(v);
    let parent_rule = parent.vertex_tags[v].rule;
    // Smooth and dart vertices take the smooth weights directly (same order as the masks).
    if rules.scheme != Scheme::Bilinear && matches!(parent_rule, Rule::Smooth | Rule::Dart) {
        let faces = parent.vertex_faces.get(v);
        let (vw, ew, fw) = rules.smooth_vertex_weights(faces.len());
        if rules.scheme == Scheme::Catmark {
            for &f in faces {
                emit(Source::FacePoint(f as usize), fw);
            }
        }
        for &e in edges.iter().take(faces.len()) {
            emit(
                Source::Vertex(parent.other_end(e as usize, v as u32) as usize),
                ew,
            );
        }
        emit(Source::Vertex(v), vw);
        return;
    }
    work.sharp.clear();
    work.sharp
        .extend(edges.iter().map(|&e| parent.edge_sharpness[e as usize]));
    let hood = VertexHood {
        face_count: parent.vertex_faces.count(v),
        sharpness: parent.vertex_sharpness[v],
        edge_sharpness: &work.sharp,
        child_sharpness: child_sharpness(parent, child, map.vertex_child(v)),
    };
    let child_rule = child_rule(rules, parent, child, map, map.vertex_child(v));
    rules.vertex_vertex_mask(
        hood,
        parent_rule,
        child_rule,
        &mut work.mask,
        &mut work.scratch,
    );
    let mask = &work.mask;
    if !mask.face.is_empty() {
        for (i, &f) in parent.vertex_faces.get(v).iter().enumerate() {
            emit(Source::FacePoint(f as usize), mask.face[i]);
        }
    }
    for (i, &e) in edges.iter().enumerate().take(mask.edge.len()) {
        emit(
            Source::Vertex(parent.other_end(e as usize, v as u32) as usize),
            mask.edge[i],
        );
    }
    emit(Source::Vertex(v), mask.vertex[0]);
}

/// The limit mask of `kind` at vertex `v` of `level`, over that level's vertices. Returns
/// false, emitting nothing, for an isolated vertex: its limit position is the vertex itself
/// and its tangents are zero.
#[inline]
pub(crate) fn limit_terms(
    rules: &Rules,
    level: &Level,
    v: usize,
    kind: LimitKind,
    work: &mut Work,
    mut emit: impl FnMut(usize, f64),
) -> bool {
    let edges = level.vertex_edges.get(v);
    if edges.is_empty() {
        return false;
    }
    work.sharp.clear();
    work.sharp
        .extend(edges.iter().map(|&e| level.edge_sharpness[e as usize]));
    let hood = VertexHood {
        face_count: level.vertex_faces.count(v),
        sharpness: level.vertex_sharpness[v],
        edge_sharpness: &work.sharp,
        child_sharpness: level.vertex_sharpness[v],
    };
    let rule = level.vertex_tags[v].rule;
    let mask = match kind {
        LimitKind::Position => {
            rules.limit_mask(hood, rule, &mut work.mask);
            &work.mask
        }
        LimitKind::Tangent1 | LimitKind::Tangent2 => {
            rules.limit_tangent_masks(hood, rule, &mut work.mask, &mut work.mask2);
            if kind == LimitKind::Tangent1 {
                &work.mask
            } else {
                &work.mask2
            }
        }
    };
    let faces = level.vertex_faces.get(v);
    let locals = level.vertex_face_locals(v);
    for (i, &f) in faces.iter().enumerate().take(mask.face.len()) {
        let fv = level.face(f as usize);
        let opp = fv[wrap(locals[i] as usize + 2, fv.len())];
        emit(opp as usize, mask.face[i]);
    }
    for (i, &e) in edges.iter().enumerate().take(mask.edge.len()) {
        emit(level.other_end(e as usize, v as u32) as usize, mask.edge[i]);
    }
    emit(v, mask.vertex[0]);
    true
}

/// Interpolates `src` (parent vertex data) to `dst` (child vertex data) across one step.
pub fn interpolate(
    rules: &Rules,
    parent: &Level,
    child: &Level,
    map: &ChildMap,
    width: usize,
    src: &[f64],
    dst: &mut [f64],
) {
    // The common widths get kernels whose row length is known at compile time.
    let step = Step {
        rules,
        parent,
        child,
        map,
    };
    match width {
        1 => step.run::<1>(width, src, dst),
        2 => step.run::<2>(width, src, dst),
        3 => step.run::<3>(width, src, dst),
        4 => step.run::<4>(width, src, dst),
        _ => step.run::<0>(width, src, dst),
    }
}

/// One refinement step of vertex data.
struct Step<'a> {
    rules: &'a Rules,
    parent: &'a Level,
    child: &'a Level,
    map: &'a ChildMap,
}

/// A weighted sum of source rows being formed for one output row. For a width `W` known at
/// compile time the sum is kept in registers and stored once, so the loads of the source
/// rows (mostly cache misses on large meshes) overlap instead of queueing behind the stores
/// of a running sum; with `W` = 0 it is summed in the output row itself.
struct Sum<'o, const W: usize> {
    out: &'o mut [f64],
    acc: [f64; W],
}

impl<'o, const W: usize> Sum<'o, W> {
    #[inline(always)]
    fn new(out: &'o mut [f64]) -> Self {
        if W == 0 {
            out.fill(0.0);
        }
        Sum { out, acc: [0.0; W] }
    }

    #[inline(always)]
    fn add(&mut self, src: &[f64], w: f64) {
        if W == 0 {
            add(self.out, src, w);
        } else {
            for (a, s) in self.acc.iter_mut().zip(&src[..W]) {
                *a += w * s;
            }
        }
    }

    #[inline(always)]
    fn finish(self) {
        if W > 0 {
            self.out[..W].copy_from_slice(&self.acc);
        }
    }
}

impl Step<'_> {
    fn run<const W: usize>(&self, width: usize, src: &[f64], dst: &mut [f64]) {
        let Step {
            rules,
            parent,
            child,
            map,
        } = *self;
        let row = |v: usize| &src[v * width..(v + 1) * width];
        let (vert_part, face_part, edge_part) = split_child(parent, map, width, dst);

        // Face points: centroids.
        for_rows(face_part, width, |f, out, _| {
            let mut sum = Sum::<W>::new(out);
            face_point_terms(parent, f, |v, w| sum.add(row(v), w));
            sum.finish();
        });
        let face_part: &[f64] = face_part;
        let source_row = |s: Source| match s {
            Source::Vertex(v) => row(v),
            Source::FacePoint(f) => &face_part[f * width..(f + 1) * width],
        };

        // Edge points.
        for_rows(edge_part, width, |e, out, work| {
            let mut sum = Sum::<W>::new(out);
            edge_point_terms(rules, parent, child, map, e, work, |s, w| {
                sum.add(source_row(s), w)
            });
            sum.finish();
        });

        // Vertex points.
        for_rows(vert_part, width, |v, out, work| {
            let mut sum = Sum::<W>::new(out);
            vertex_point_terms(rules, parent, child, map, v, work, |s, w| {
                sum.add(source_row(s), w)
            });
            sum.finish();
        });
    }
}

/// Limit positions (and, when given, the two tangents) of the vertices of `level` from its
/// vertex data `src`. Isolated vertices keep their position and get zero tangents.
pub fn limit(
    rules: &Rules,
    level: &Level,
    width: usize,
    src: &[f64],
    pos: &mut [f64],
    tangents: Option<(&mut [f64], &mut [f64])>,
) {
    let row = |v: usize| &src[v * width..(v + 1) * width];
    let eval = |v: usize, work: &mut Work, kind: LimitKind, out: &mut [f64]| {
        out.fill(0.0);
        let isolated = !limit_terms(rules, level, v, kind, work, |u, w| add(out, row(u), w));
        if isolated && kind == LimitKind::Position {
            out.copy_from_slice(row(v));
        }
    };
    for_rows(pos, width, |v, out, work| {
        eval(v, work, LimitKind::Position, out)
    });
    if let Some((t1, t2)) = tangents {
        for_rows(t1, width, |v, out, work| {
            eval(v, work, LimitKind::Tangent1, out)
        });
        for_rows(t2, width, |v, out, work| {
            eval(v, work, LimitKind::Tangent2, out)
        });
    }
}

/// The child data split by origin: children of vertices, of faces (quad split), of edges.
fn split_child<'a>(
    parent: &Level,
    map: &ChildMap,
    width: usize,
    dst: &'a mut [f64],
) -> (&'a mut [f64], &'a mut [f64], &'a mut [f64]) {
    let (vert_part, rest) = dst.split_at_mut(parent.vertex_count * width);
    let face_count = match map.split {
        Split::Quads => parent.face_count(),
        Split::Triangles => 0,
    };
    let (face_part, edge_part) = rest.split_at_mut(face_count * width);
    (vert_part, face_part, edge_part)
}

/// Interpolates varying data across one step: bilinearly, whatever the scheme (face points
/// are centroids, edge points midpoints, vertices keep their values; as
/// `PrimvarRefiner::InterpolateVarying`).
pub fn interpolate_varying(
    parent: &Level,
    map: &ChildMap,
    width: usize,
    src: &[f64],
    dst: &mut [f64],
) {
    let row = |v: usize| &src[v * width..(v + 1) * width];
    let (vert_part, face_part, edge_part) = split_child(parent, map, width, dst);
    vert_part.copy_from_slice(&src[..parent.vertex_count * width]);
    for_rows(face_part, width, |f, out, _| {
        out.fill(0.0);
        face_point_terms(parent, f, |v, w| add(out, row(v), w));
    });
    for_rows(edge_part, width, |e, out, _| {
        out.fill(0.0);
        let [a, b] = parent.edge_vertices[e];
        add(out, row(a as usize), 0.5);
        add(out, row(b as usize), 0.5);
    });
}

/// Copies per-face data to the child faces (as `PrimvarRefiner::InterpolateFaceUniform`).
pub fn interpolate_face_uniform(
    parent: &Level,
    map: &ChildMap,
    width: usize,
    src: &[f64],
    dst: &mut [f64],
) {
    for f in 0..parent.face_count() {
        let (first, count) = match map.split {
            Split::Quads => (
                parent.face_vertices.offsets[f] as usize,
                parent.face_vertices.count(f),
            ),
            Split::Triangles => (4 * f, 4),
        };
        for c in first..first + count {
            dst[c * width..(c + 1) * width].copy_from_slice(&src[f * width..(f + 1) * width]);
        }
    }
}
