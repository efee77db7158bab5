//! Stencil tables assembled from templates that faces with the same neighbourhood share.
//!
//! The refined points of any level that lie on a closed base face `f` (inside it, on its
//! edges, at its corners) depend only on the faces around `f`'s corners — the hull Bfr
//! also works from. Every mask of those points, and of the points they are made of, reads
//! the faces and edges around the corners only, and the sharpness their edges inherit
//! (Chaikin's rule included) comes from the edges at the corners. So that small mesh,
//! refined on its own, gives the stencils of `f`'s points over its vertices. A mesh whose
//! faces mostly share a few such neighbourhoods (a regular grid has one, up to the order
//! of its face indices) needs only those few small refinements; the table is then a copy
//! of template rows with their indices mapped through each face's hull.
//!
//! The small mesh keeps its faces in the order of their global indices and each face's
//! vertices in their order, so the incidences around `f`'s corners are ordered as in the
//! whole mesh (vertex faces start at the lowest face, edges are met in face order). Each
//! stencil then comes out with the entries, order and rounding of the level-by-level build
//! in [`super::stencil`], which are OpenSubdiv's: the tests compare the two bit for bit.
//!
//! Each point is written by one face: an interior point by its face, a point on an edge by
//! the edge's first face, a point at a base vertex by the vertex's first face.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

#[cfg(feature = "parallel")]
use rayon::prelude::*;

use crate::error::{Error, Result};
use crate::subdiv::marks::Marks;
use crate::subdiv::primvar::LimitKind;
use crate::subdiv::refine::Split;
use crate::subdiv::refiner::Refiner;
use crate::subdiv::stencil::{level_groups, limit_groups, Groups, LimitStencilTable, StencilTable};
use crate::subdiv::topo::{Index, Level};

/// Faces per task while keys are gathered and owners assigned.
const FACES: usize = 2048;

/// Templates are used when at least this many faces share each on average (weighed by
/// their hulls' sizes, as a template's cost grows with its hull). A template
/// costs a small refinement of its own, which on a regular hull takes what the
/// level-by-level build spends on about 8 faces at levels 2 and 3 (measured: 41 and 164 µs
/// against 5.2 and 21 µs a face), so at this share the templates cost at most half the
/// level-by-level build.
const MIN_SHARE: usize = 16;

/// Keys to their numbers. The standard hasher, whose resistance to chosen collisions keeps
/// a crafted mesh from turning the lookups quadratic; most faces never hash, as their key
/// is one of the last few met.
type KeyMap<V> = HashMap<Vec<u32>, V>;

/// Per-task scratch for gathering hulls: each base vertex's local number ([`Marks::NONE`] when
/// not in the hull being gathered) and the hull's faces.
struct Scratch {
    local: Marks,
    faces: Vec<Index>,
    /// Whether any edge, any vertex of the base level is sharp: keys leave out the
    /// sharpness of a mesh that has none.
    sharp_edges: bool,
    sharp_vertices: bool,
}

impl Scratch {
    fn new(base: &Level, (sharp_edges, sharp_vertices): (bool, bool)) -> Scratch {
        Scratch {
            local: Marks::take(base.vertex_count),
            faces: Vec::new(),
            sharp_edges,
            sharp_vertices,
        }
    }

    /// Gathers the hull of face `f`: appends its vertices (local numbers by first appearance,
    /// faces in global order) to `hull`, and writes into `key` everything the small mesh is
    /// made of (faces, their local vertices, edge and vertex sharpness), so that equal keys
    /// give equal templates. Leaves `self.faces` holding the hull's faces.
    fn gather(&mut self, base: &Level, f: usize, hull: &mut Vec<u32>, key: &mut Vec<u32>) {
        corner_faces(base, f, &mut self.faces);
        key.clear();
        key.push(self.faces.len() as u32);
        key.push(self.faces.partition_point(|&h| (h as usize) < f) as u32);
        let start = hull.len();
        for &h in &self.faces {
            let verts = base.face(h as usize);
            key.push(verts.len() as u32);
            for &v in verts {
                let l = &mut self.local[v as usize];
                if *l == Marks::NONE {
                    *l = (hull.len() - start) as u32;
                    hull.push(v);
                }
                key.push(*l);
            }
        }
        if self.sharp_edges {
            for &h in &self.faces {
                for &e in base.face_edges(h as usize) {
                    key.push(base.edge_sharpness[e as usize].to_bits());
                }
            }
        }
        for &v in &hull[start..] {
            if self.sharp_vertices {
                key.push(base.vertex_sharpness[v as usize].to_bits());
            }
            self.local[v as usize] = Marks::NONE;
        }
    }
}

/// The faces around the corners of face `f` (the faces of its hull), in the order of their
/// global indices, into `out`.
fn corner_faces(base: &Level, f: usize, out: &mut Vec<Index>) {
    out.clear();
    for &v in base.face(f) {
        out.extend_from_slice(base.vertex_faces.get(v as usize));
    }
    out.sort_unstable();
    out.dedup();
}

/// Where a point of a template lies on its face.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Class {
    Corner(usize),
    Edge(usize),
    Interior,
}

/// Rows over a hull's vertices.
#[derive(Default)]
struct RowSet {
    offsets: Vec<u32>,
    indices: Vec<u32>,
    weights: Vec<f64>,
}

/// The stencils of one neighbourhood's face: for each distinct point of the closed face at
/// the table's level, where it lies, the path to it through the face's descendants (child
/// face at each level, then the corner), and its rows over the hull's vertices, one set per
/// table (the points, or the limit positions and two tangents).
struct Template {
    class: Vec<Class>,
    paths: Vec<u16>,
    sets: Vec<RowSet>,
}

impl Template {
    fn len(&self) -> usize {
        self.class.len()
    }

    #[inline]
    fn row(&self, set: usize, u: usize) -> (&[u32], &[f64]) {
        let s = &self.sets[set];
        let (a, b) = (s.offsets[u] as usize, s.offsets[u + 1] as usize);
        (&s.indices[a..b], &s.weights[a..b])
    }
}

/// The vertex of `level` at the end of `path` below face `f` of the base level.
#[inline]
fn locate(refiner: &Refiner, level: usize, f: usize, path: &[u16]) -> usize {
    let mut x = f;
    for (l, &c) in path[..level].iter().enumerate() {
        x = refiner.maps[l].face_child_face(&refiner.levels[l], x, c as usize);
    }
    refiner.levels[level].face(x)[path[level] as usize] as usize
}

/// The base face a face of `level` descends from.
fn base_face(refiner: &Refiner, level: usize, mut x: usize) -> usize {
    for l in (0..level).rev() {
        x = match refiner.maps[l].split {
            Split::Quads => {
                let offsets = &refiner.levels[l].face_vertices.offsets;
                offsets.partition_point(|&o| o as usize <= x) - 1
            }
            Split::Triangles => x / 4,
        };
    }
    x
}

/// The base component a refined vertex descends from.
enum Origin {
    Vertex(usize),
    /// Any point on the edge.
    Edge(usize),
    /// Any point inside the face.
    Face(usize),
}

/// Where vertex `i` of `level` comes from in the base level.
fn origin(refiner: &Refiner, level: usize, i: usize) -> Origin {
    let (mut l, i) = (level, i);
    while l > 0 {
        let m = &refiner.maps[l - 1];
        if i < m.parent_vertices {
            l -= 1;
            continue;
        }
        if m.split == Split::Quads && i < m.first_edge_vertex() {
            return Origin::Face(base_face(refiner, l - 1, i - m.parent_vertices));
        }
        // An edge point: follow the edge down until it is a base edge or inside a face.
        let mut e = i - m.first_edge_vertex();
        let mut l = l - 1;
        while l > 0 {
            let m = &refiner.maps[l - 1];
            let first = m.first_edge_edge();
            if e >= first {
                e = (e - first) / 2;
                l -= 1;
                continue;
            }
            let face = match m.split {
                Split::Quads => {
                    let offsets = &refiner.levels[l - 1].face_vertices.offsets;
                    offsets.partition_point(|&o| o as usize <= e) - 1
                }
                Split::Triangles => e / 3,
            };
            return Origin::Face(base_face(refiner, l - 1, face));
        }
        return Origin::Edge(e);
    }
    Origin::Vertex(i)
}

/// Builds the template of face `f` (any face with its key) by refining its hull alone.
/// `None` when the small mesh does not reproduce the face (it always should).
fn build_template(
    refiner: &Refiner,
    level: usize,
    limit: bool,
    f: usize,
    hull: &[u32],
) -> Option<Template> {
    let base = &refiner.levels[0];
    let mut faces = Vec::new();
    corner_faces(base, f, &mut faces);
    let faces: Vec<usize> = faces.iter().map(|&h| h as usize).collect();
    let (desc, used) = base.sub_descriptor(&faces);
    // The rows are mapped through the hull of the key: the numbering must be the same.
    if used != hull {
        return None;
    }
    let local = Refiner::try_new(&desc, refiner.scheme(), refiner.options(), level).ok()?;
    let lf = faces.partition_point(|&h| h < f);
    let points = level_groups(&local, level);
    let groups = if limit {
        let kinds = [
            LimitKind::Position,
            LimitKind::Tangent1,
            LimitKind::Tangent2,
        ];
        let sets: Result<Vec<Groups>> = kinds
            .into_iter()
            .map(|kind| limit_groups(&local, &points, kind))
            .collect();
        sets.ok()?
    } else {
        vec![points]
    };
    let lbase = &local.levels[0];
    // Walk the local face's descendants depth first, keeping each point once.
    let mut seen = vec![false; local.levels[level].vertex_count];
    let mut t = Template {
        class: Vec::new(),
        paths: Vec::new(),
        sets: (0..groups.len())
            .map(|_| RowSet {
                offsets: vec![0],
                ..RowSet::default()
            })
            .collect(),
    };
    let mut stack = vec![(0usize, lf, Vec::<u16>::new())];
    while let Some((l, x, path)) = stack.pop() {
        if l == level {
            for (j, &v) in local.levels[level].face(x).iter().enumerate() {
                let v = v as usize;
                if std::mem::replace(&mut seen[v], true) {
                    continue;
                }
                let class = match origin(&local, level, v) {
                    Origin::Vertex(c) => {
                        Class::Corner(lbase.face(lf).iter().position(|&u| u as usize == c)?)
                    }
                    Origin::Edge(e) => {
                        Class::Edge(lbase.face_edges(lf).iter().position(|&u| u as usize == e)?)
                    }
                    Origin::Face(g) if g == lf => Class::Interior,
                    Origin::Face(_) => return None,
                };
                t.class.push(class);
                t.paths.extend_from_slice(&path);
                t.paths.push(j as u16);
                for (set, rows) in t.sets.iter_mut().zip(&groups) {
                    let (idx, ws) = rows.row(v);
                    set.indices.extend_from_slice(idx);
                    set.weights.extend_from_slice(ws);
                    set.offsets.push(set.indices.len() as u32);
                }
            }
            continue;
        }
        let children = match local.maps[l].split {
            Split::Quads => local.levels[l].face(x).len(),
            Split::Triangles => 4,
        };
        for c in (0..children).rev() {
            let mut p = path.clone();
            p.push(c as u16);
            stack.push((
                l + 1,
                local.maps[l].face_child_face(&local.levels[l], x, c),
                p,
            ));
        }
    }
    Some(t)
}

/// The hulls and keys of a run of faces: each face's hull vertices (`hull[start[i]..
/// start[i + 1]]`) and its key, as an index into this run's distinct `keys`.
struct KeyedFaces {
    hull: Vec<u32>,
    start: Vec<u32>,
    key: Vec<u32>,
    keys: Vec<Vec<u32>>,
}

/// Hull vertices a run of faces may gather on average per face before the templates are
/// given up: around a vertex of valence n every face's hull has about 2n vertices, and
/// copying rows over such hulls costs more than building them level by level.
const MAX_MEAN_HULL: usize = 64;

/// The hulls and keys of `faces`; `None` when the hulls are too large on average (unless
/// `force`).
fn key_faces(
    base: &Level,
    scratch: &mut Scratch,
    faces: std::ops::Range<usize>,
    force: bool,
) -> Option<KeyedFaces> {
    let bound = match force {
        true => usize::MAX,
        false => MAX_MEAN_HULL * faces.len(),
    };
    let mut out = KeyedFaces {
        hull: Vec::with_capacity(faces.len() * 16),
        start: Vec::with_capacity(faces.len() + 1),
        key: Vec::with_capacity(faces.len()),
        keys: Vec::new(),
    };
    let mut ids: KeyMap<u32> = KeyMap::default();
    let mut key = Vec::new();
    out.start.push(0);
    for f in faces {
        scratch.gather(base, f, &mut out.hull, &mut key);
        if out.hull.len() > bound {
            return None;
        }
        out.start.push(out.hull.len() as u32);
        // Neighbouring faces often share their key (or alternate between two, as the
        // triangles of a strip do): compare with the last few before hashing.
        let recent = out.key.iter().rev().take(4);
        let id = match recent.copied().find(|&id| out.keys[id as usize] == key) {
            Some(id) => id,
            None => match ids.get(&key) {
                Some(&id) => id,
                None => {
                    let id = out.keys.len() as u32;
                    ids.insert(key.clone(), id);
                    out.keys.push(key.clone());
                    id
                }
            },
        };
        out.key.push(id);
    }
    Some(out)
}

/// Rows per task of the running sums.
const SUMS: usize = 1 << 16;

/// Row offsets from row sizes (running sums, by parallel chunks), the entry count, and
/// whether every row has an entry; an error when the entries exceed 32-bit offsets.
fn row_offsets(
    rows: usize,
    size: impl Fn(usize) -> usize + Sync + Send,
) -> Result<(Vec<u32>, usize, bool)> {
    let chunk = |c: usize| c * SUMS..((c + 1) * SUMS).min(rows);
    let sums = crate::subdiv::rows::collect(rows.div_ceil(SUMS), |c| {
        chunk(c).fold((0usize, true), |(sum, all), r| {
            let n = size(r);
            (sum + n, all && n > 0)
        })
    });
    let mut bases = Vec::with_capacity(sums.len());
    let mut total = 0usize;
    for &(sum, _) in &sums {
        bases.push(total);
        total += sum;
    }
    if total > u32::MAX as usize {
        return Err(Error::SizeOverflow {
            what: "stencil table",
        });
    }
    let mut offsets = vec![0u32; rows + 1];
    crate::subdiv::rows::for_rows(
        0..sums.len(),
        |c| (c * SUMS).min(rows),
        &mut offsets[1..],
        |c, out| {
            let mut at = bases[c];
            for (o, r) in out.iter_mut().zip(chunk(c)) {
                at += size(r);
                *o = at as u32;
            }
        },
    );
    Ok((offsets, total, sums.iter().all(|&(_, all)| all)))
}

/// The stencils of `level` (at least 1) from templates, or `None` when they do not apply:
/// isolated vertices, or too few faces sharing each template (unless `force`).
pub(crate) fn from_templates(
    refiner: &Refiner,
    level: usize,
    force: bool,
) -> Option<Result<StencilTable>> {
    let tables = assemble(refiner, level, false, force)?;
    Some(tables.map(|mut t| t.remove(0)))
}

/// [`Refiner::limit_stencils`] from templates, as [`from_templates`].
pub(crate) fn limit_from_templates(
    refiner: &Refiner,
    force: bool,
) -> Option<Result<LimitStencilTable>> {
    let tables = assemble(refiner, refiner.max_level(), true, force)?;
    Some(tables.map(|t| {
        let mut t = t.into_iter();
        let mut next = || t.next().expect("three limit tables");
        LimitStencilTable {
            positions: next(),
            tangent1: next(),
            tangent2: next(),
        }
    }))
}

/// The tables of `level` from templates: its points, or (`limit`) the limit positions and
/// two tangents of its points.
fn assemble(
    refiner: &Refiner,
    level: usize,
    limit: bool,
    force: bool,
) -> Option<Result<Vec<StencilTable>>> {
    let base = &refiner.levels[0];
    let (nv, nf) = (base.vertex_count, base.face_count());
    if level == 0 || nf == 0 || (0..nv).any(|v| base.vertex_faces.count(v) == 0) {
        return None;
    }
    // Keys, run by run of faces, then interned into one numbering.
    let chunks = nf.div_ceil(FACES);
    let sharp = (
        base.edge_sharpness.iter().any(|&s| s > 0.0),
        base.vertex_sharpness.iter().any(|&s| s > 0.0),
    );
    let run =
        |s: &mut Scratch, c: usize| key_faces(base, s, c * FACES..((c + 1) * FACES).min(nf), force);
    #[cfg(feature = "parallel")]
    let runs: Option<Vec<KeyedFaces>> = (0..chunks)
        .into_par_iter()
        .map_init(|| Scratch::new(base, sharp), run)
        .collect();
    #[cfg(not(feature = "parallel"))]
    let runs: Option<Vec<KeyedFaces>> = {
        let mut s = Scratch::new(base, sharp);
        (0..chunks).map(|c| run(&mut s, c)).collect()
    };
    let mut runs = runs?;
    let mut ids: KeyMap<u32> = KeyMap::default();
    let mut first_face = Vec::new();
    for (c, r) in runs.iter_mut().enumerate() {
        let global: Vec<u32> = std::mem::take(&mut r.keys)
            .into_iter()
            .enumerate()
            .map(|(i, k)| {
                let n = ids.len() as u32;
                *ids.entry(k).or_insert_with(|| {
                    let at = r.key.iter().position(|&id| id as usize == i).expect("used");
                    first_face.push(c * FACES + at);
                    n
                })
            })
            .collect();
        for id in &mut r.key {
            *id = global[*id as usize];
        }
    }
    drop(ids);
    // A template's cost grows with its hull: weigh the distinct hulls against all of them.
    let hull_len = |f: usize| {
        let r = &runs[f / FACES];
        (r.start[f % FACES + 1] - r.start[f % FACES]) as usize
    };
    let distinct: usize = first_face.iter().map(|&f| hull_len(f)).sum();
    let all: usize = runs.iter().map(|r| r.hull.len()).sum();
    if !force && distinct.saturating_mul(MIN_SHARE) > all {
        return None;
    }
    let build = |&f: &usize| {
        let r = &runs[f / FACES];
        let i = f % FACES;
        let hull = &r.hull[r.start[i] as usize..r.start[i + 1] as usize];
        build_template(refiner, level, limit, f, hull)
    };
    #[cfg(feature = "parallel")]
    let templates: Option<Vec<Template>> = first_face.par_iter().map(build).collect();
    #[cfg(not(feature = "parallel"))]
    let templates: Option<Vec<Template>> = first_face.iter().map(build).collect();
    let templates = templates?;

    // Every point's writer: (face << 32) | the point's place in the face's template, and
    // the size of its first row.
    let rows = refiner.levels[level].vertex_count;
    let bytes = rows.saturating_mul(12);
    if bytes > crate::limits::memory_budget(isize::MAX as usize) {
        return Some(Err(Error::AllocationFailed { bytes }));
    }
    let owner: Vec<AtomicU64> = (0..rows).map(|_| AtomicU64::new(u64::MAX)).collect();
    let sizes: Vec<AtomicU32> = (0..rows).map(|_| AtomicU32::new(0)).collect();
    let claim = |c: usize| {
        let r = &runs[c];
        let (mut own_corner, mut own_edge) = (Vec::new(), Vec::new());
        for (i, &id) in r.key.iter().enumerate() {
            let f = c * FACES + i;
            let t = &templates[id as usize];
            own_corner.clear();
            own_corner.extend(
                base.face(f)
                    .iter()
                    .map(|&v| base.vertex_faces.get(v as usize)[0] as usize == f),
            );
            own_edge.clear();
            own_edge.extend(
                base.face_edges(f)
                    .iter()
                    .map(|&e| base.edge_faces.get(e as usize)[0] as usize == f),
            );
            let step = level + 1;
            for u in 0..t.len() {
                let mine = match t.class[u] {
                    Class::Interior => true,
                    Class::Corner(j) => own_corner[j],
                    Class::Edge(j) => own_edge[j],
                };
                if mine {
                    let g = locate(refiner, level, f, &t.paths[u * step..(u + 1) * step]);
                    owner[g].store(((f as u64) << 32) | u as u64, Ordering::Relaxed);
                    let s = &t.sets[0];
                    sizes[g].store(s.offsets[u + 1] - s.offsets[u], Ordering::Relaxed);
                }
            }
        }
    };
    #[cfg(feature = "parallel")]
    (0..chunks).into_par_iter().for_each(claim);
    #[cfg(not(feature = "parallel"))]
    (0..chunks).for_each(claim);
    let face_row = |r: usize, set: usize| {
        let o = owner[r].load(Ordering::Relaxed);
        let (f, u) = ((o >> 32) as usize, (o & u32::MAX as u64) as usize);
        let run = &runs[f / FACES];
        let i = f % FACES;
        let hull = &run.hull[run.start[i] as usize..run.start[i + 1] as usize];
        (hull, templates[run.key[i] as usize].row(set, u))
    };
    let mut tables = Vec::new();
    for set in 0..templates[0].sets.len() {
        // The first set (points or limit positions) has an entry in every row: a row
        // without one was claimed by no face.
        let sized = match set {
            0 => row_offsets(rows, |r| sizes[r].load(Ordering::Relaxed) as usize),
            _ => row_offsets(rows, |r| face_row(r, set).1 .0.len()),
        };
        let (offsets, total, covered) = match sized {
            Ok(o) => o,
            Err(e) => return Some(Err(e)),
        };
        if set == 0 && !covered {
            return None;
        }
        let bytes = (rows + 1)
            .saturating_mul(4)
            .saturating_add(total.saturating_mul(12));
        if bytes > crate::limits::memory_budget(isize::MAX as usize) {
            return Some(Err(Error::AllocationFailed { bytes }));
        }
        let mut indices = vec![0u32; total];
        let mut weights = vec![0.0f64; total];
        crate::subdiv::rows::for_rows2(
            0..rows,
            |r| offsets[r] as usize,
            &mut indices,
            &mut weights,
            |r, idx, ws| {
                let (hull, (li, lw)) = face_row(r, set);
                for (d, &l) in idx.iter_mut().zip(li) {
                    *d = hull[l as usize];
                }
                ws.copy_from_slice(lw);
            },
        );
        tables.push(StencilTable::contiguous(nv, offsets, indices, weights));
    }
    Some(Ok(tables))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::obj::{scheme_from_file_name, ObjMesh};
    use crate::mesh::test_shapes::{corpus_shapes, own_shapes};
    use crate::subdiv::{CreasingMethod, Options, Scheme, TriangleSubdivision};
    use crate::subdiv::{TopologyDescriptor, VtxBoundaryInterpolation};

    /// The template tables (points and limit) must be the level-by-level tables, bit for bit
    /// (entries, order, weights); `false` when templates do not apply (isolated vertices
    /// only).
    fn same_table(desc: &TopologyDescriptor, scheme: Scheme, o: Options, level: usize) -> bool {
        let r = Refiner::try_new(desc, scheme, o, level).unwrap();
        let Some(t) = from_templates(&r, level, true) else {
            let base = &r.levels[0];
            assert!(
                (0..base.vertex_count).any(|v| base.vertex_faces.count(v) == 0),
                "templates refused a mesh without isolated vertices"
            );
            return false;
        };
        same_rows(
            &t.unwrap(),
            &r.stencils_by_levels(level).unwrap(),
            "points",
            level,
        );
        let limit = limit_from_templates(&r, true)
            .expect("as the points")
            .unwrap();
        let expected = r.limit_stencils_by_levels().unwrap();
        same_rows(
            &limit.positions,
            &expected.positions,
            "limit positions",
            level,
        );
        same_rows(&limit.tangent1, &expected.tangent1, "first tangents", level);
        same_rows(
            &limit.tangent2,
            &expected.tangent2,
            "second tangents",
            level,
        );
        true
    }

    fn same_rows(t: &StencilTable, expected: &StencilTable, what: &str, level: usize) {
        assert_eq!(
            t.offsets(),
            expected.offsets(),
            "{what}: row sizes, level {level}"
        );
        assert_eq!(
            t.indices(),
            expected.indices(),
            "{what}: indices, level {level}"
        );
        let bits = |w: &[f64]| w.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(
            bits(t.weights()),
            bits(expected.weights()),
            "{what}: weights, level {level}"
        );
    }

    fn options_all() -> Vec<Options> {
        let mut all = Vec::new();
        for vtx_boundary in [
            VtxBoundaryInterpolation::None,
            VtxBoundaryInterpolation::EdgeOnly,
            VtxBoundaryInterpolation::EdgeAndCorner,
        ] {
            for creasing in [CreasingMethod::Uniform, CreasingMethod::Chaikin] {
                for triangle_subdivision in
                    [TriangleSubdivision::Catmark, TriangleSubdivision::Smooth]
                {
                    all.push(Options {
                        vtx_boundary,
                        creasing,
                        triangle_subdivision,
                        ..Options::default()
                    });
                }
            }
        }
        all
    }

    /// Every shape of the suite's own set (every feature class: creases of both methods,
    /// corners, holes, open boundaries in the three modes, n-gons, non-manifold edges and
    /// vertices, valence 2, poles, isolated vertices), levels 1 to 3 with its tags, and level
    /// 2 under every boundary, creasing and triangle option.
    #[test]
    fn templates_give_the_level_by_level_tables_on_the_own_shapes() {
        let files = own_shapes();
        assert!(files.len() >= 30, "{} own shapes", files.len());
        let mut used = 0;
        for path in &files {
            let m = ObjMesh::read(path).unwrap();
            let scheme = scheme_from_file_name(path).unwrap();
            let desc = m.descriptor();
            for level in 1..=3 {
                used += same_table(&desc, scheme, m.options(), level) as usize;
            }
            for o in options_all() {
                same_table(&desc, scheme, o, 2);
            }
        }
        assert!(used >= 3 * (files.len() - 1), "templates used {used} times");
    }

    /// The same over OpenSubdiv's regression shapes, when they are there (levels 1 and 2).
    #[test]
    fn templates_give_the_level_by_level_tables_on_the_corpus() {
        for path in &corpus_shapes() {
            let m = ObjMesh::read(path).unwrap();
            let scheme = scheme_from_file_name(path).unwrap();
            // Around a pole of valence 360 every face has its own template, a refinement of
            // most of the mesh: level 1 only there (the build itself would not use them).
            let desc = m.descriptor();
            let mut valence = vec![0usize; desc.vertex_count];
            desc.face_vertices.iter().for_each(|&v| valence[v] += 1);
            let top = if valence.iter().any(|&n| n > 100) {
                1
            } else {
                2
            };
            for level in 1..=top {
                same_table(&desc, scheme, m.options(), level);
            }
        }
    }

    /// A torus grid of `nu` × `nv` quads, or (`poles`) a tube of `nv` rings of `nu` vertices
    /// closed by two poles of valence `nu`.
    fn torus(nu: usize, nv: usize, poles: bool) -> TopologyDescriptor {
        let at = |a: usize, b: usize| (a % nu) * nv + b % nv;
        let mut faces: Vec<Vec<usize>> = Vec::new();
        for i in 0..nu {
            for j in 0..nv - poles as usize {
                faces.push(vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
            if poles {
                faces.push(vec![nu * nv, at(i + 1, 0), at(i, 0)]);
                faces.push(vec![at(i, nv - 1), at(i + 1, nv - 1), nu * nv + 1]);
            }
        }
        TopologyDescriptor::from_faces(nu * nv + if poles { 2 } else { 0 }, &faces)
    }

    /// Without `force`, templates are taken for a regular grid and left for the
    /// level-by-level build when the hulls around a pole are too large or too distinct;
    /// `stencils` gives the same tables either way.
    #[test]
    fn templates_are_taken_where_they_pay() {
        let o = Options::default();
        let grid = Refiner::try_new(&torus(24, 20, false), Scheme::Catmark, o, 2).unwrap();
        assert!(from_templates(&grid, 2, false).is_some());
        assert!(limit_from_templates(&grid, false).is_some());
        assert_eq!(
            grid.stencils(2).unwrap(),
            grid.stencils_by_levels(2).unwrap()
        );
        // A level below the refiner's last (whose topology is complete).
        let deeper = Refiner::try_new(&torus(24, 20, false), Scheme::Catmark, o, 3).unwrap();
        assert!(from_templates(&deeper, 2, false).is_some());
        assert_eq!(
            deeper.stencils(2).unwrap(),
            grid.stencils_by_levels(2).unwrap()
        );
        // Two poles of valence 200: 400 faces whose hulls hold about 400 vertices each.
        let poles = Refiner::try_new(&torus(200, 6, true), Scheme::Catmark, o, 2).unwrap();
        assert!(from_templates(&poles, 2, false).is_none());
        assert!(from_templates(&poles, 2, true).is_some());
        assert_eq!(
            poles.stencils(2).unwrap(),
            poles.stencils_by_levels(2).unwrap()
        );
    }

    /// A torus grid, in order and with its faces shuffled and rotated, with random creases (semi-sharp and
    /// infinite) and corners: many distinct neighbourhoods, each template still exact.
    #[test]
    fn templates_are_exact_on_shuffled_creased_grids() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move |n: usize| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % n as u64) as usize
        };
        let (nu, nv) = (7, 5);
        let mut faces: Vec<Vec<usize>> = Vec::new();
        for i in 0..nu {
            for j in 0..nv {
                let at = |a: usize, b: usize| (a % nu) * nv + b % nv;
                faces.push(vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
            }
        }
        // Rounds 0 and 1 keep the grid's order, so that faces of equal topology but other
        // sharpness meet; later rounds shuffle and rotate the faces.
        for round in 0..6 {
            if round >= 2 {
                for k in (1..faces.len()).rev() {
                    faces.swap(k, next(k + 1));
                }
                for f in &mut faces {
                    let r = next(4);
                    f.rotate_left(r);
                }
            }
            let mut desc = TopologyDescriptor::from_faces(nu * nv, &faces);
            for f in faces.iter().step_by(3) {
                let s = [0.5, 1.0, 2.25, 10.0][next(4)];
                desc.creases.push(crate::subdiv::EdgeCrease {
                    v0: f[0],
                    v1: f[1],
                    sharpness: s,
                });
            }
            desc.corners.push(crate::subdiv::VertexCorner {
                vertex: next(nu * nv),
                sharpness: 1.5,
            });
            let mut o = Options::default();
            if round % 2 == 1 {
                o.creasing = CreasingMethod::Chaikin;
            }
            for scheme in [Scheme::Catmark, Scheme::Bilinear] {
                for level in 1..=3 {
                    assert!(same_table(&desc, scheme, o, level));
                }
            }
        }
    }
}
