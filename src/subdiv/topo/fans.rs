//! The edges and incidences of a manifold mesh from each vertex's own corners: the same
//! level as [`Level::complete_from_face_vertices`] builds (OpenSubdiv's
//! `completeTopologyFromFaceVertices`, with its edge numbering and fan orders), found by
//! work local to each vertex, so that most of it runs in parallel and reads little else.
//!
//! Around a vertex `v` every face corner at `v` has a next vertex `w` (its edge `v → w`
//! leaves `v`) and a previous one `u` (edge `u → v` enters it). On a manifold mesh the
//! faces around `v` form one fan in which each face's entering edge is the next face's
//! leaving edge, so the fan is the chain of corners linked by `u` of one = `w` of the next,
//! started from the lowest face (interior vertex) or from the one corner whose leaving edge
//! no other face enters (boundary vertex). The other corner of an edge follows from the fan
//! too, and edges are numbered, as there, at the first corner (in face order) that uses
//! them. Anything else — a vertex with no single fan, an edge used twice the same way or by
//! more than two faces, a face through a vertex twice or along a degenerate edge — leaves
//! the level to the general construction. An isolated vertex has no fan and is tagged
//! non-manifold, as there.

use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};

use super::level::{EdgeTag, Index, Level, LocalIndex, Relation, VertexTag};
use crate::subdiv::rows;

/// No other corner: the edge at this corner is a boundary edge.
const NONE: Index = Index::MAX;

/// A corner at a vertex: its face and the vertex's place in it.
type Corner = (Index, LocalIndex);

/// Builds the edges and incidences of `level` (faces set, nothing else) when its mesh is
/// manifold as described in the module notes; returns false, with `level` unchanged,
/// otherwise.
pub(super) fn complete_manifold(level: &mut Level) -> bool {
    let nv = level.vertex_count;
    let nc = level.face_vertex_total();
    let fv = &level.face_vertices;
    // The corners at each vertex, in face order (a counting sort of the corners).
    let vf_offsets = level.corner_offsets();
    let mut corners: Vec<Corner> = vec![(0, 0); nc];
    {
        let mut cursor: Vec<Index> = vf_offsets[..nv].to_vec();
        for f in 0..fv.len() {
            for (j, &v) in fv.get(f).iter().enumerate() {
                let at = &mut cursor[v as usize];
                corners[*at as usize] = (f as Index, j as LocalIndex);
                *at += 1;
            }
        }
    }
    // Each vertex orders its corners as a fan and names, for each corner at it, the corner
    // of the same edge in the neighbouring face; it writes only its own corners' entries.
    let partner: Vec<AtomicU32> = (0..nc).map(|_| AtomicU32::new(NONE)).collect();
    let failed = AtomicBool::new(false);
    let mut edge_counts = vec![0 as Index; nv];
    rows::for_row_pairs(
        0..nv,
        |v| vf_offsets[v] as usize,
        |v| v,
        &mut corners,
        &mut edge_counts,
        |v, fan, count| {
            if failed.load(Ordering::Relaxed) {
                return;
            }
            match order_fan(fv, v as Index, fan, &partner) {
                Some(edges) => count[0] = edges as Index,
                None => failed.store(true, Ordering::Relaxed),
            }
        },
    );
    if failed.into_inner() {
        return false;
    }
    let partner = |c: usize| partner[c].load(Ordering::Relaxed);

    // Edges in order of first use, with their faces in the order met.
    let mut face_edges = vec![0 as Index; nc];
    let mut edge_vertices: Vec<[Index; 2]> = Vec::with_capacity(nc / 2 + 1);
    let mut ef_offsets: Vec<Index> = Vec::with_capacity(nc / 2 + 2);
    ef_offsets.push(0);
    let mut ef_members: Vec<Index> = Vec::with_capacity(nc);
    let mut ef_local: Vec<LocalIndex> = Vec::with_capacity(nc);
    for f in 0..fv.len() {
        let (a, b) = (fv.offsets[f] as usize, fv.offsets[f + 1] as usize);
        for c in a..b {
            let p = partner(c);
            if p == NONE || p as usize > c {
                let e = edge_vertices.len() as Index;
                let next = if c + 1 < b { c + 1 } else { a };
                edge_vertices.push([fv.members[c], fv.members[next]]);
                ef_members.push(f as Index);
                ef_local.push((c - a) as LocalIndex);
                if p != NONE {
                    // The second face, filled in at its corner.
                    ef_members.push(0);
                    ef_local.push(0);
                }
                ef_offsets.push(ef_members.len() as Index);
                face_edges[c] = e;
            } else {
                // The corners name each other: the one face leaving `v` towards `w` (no
                // other can, at `v`) is the one before this face in `w`'s fan.
                debug_assert_eq!(partner(p as usize), c as Index);
                let e = face_edges[p as usize];
                let second = ef_offsets[e as usize] as usize + 1;
                ef_members[second] = f as Index;
                ef_local[second] = (c - a) as LocalIndex;
                face_edges[c] = e;
            }
        }
    }

    // The edges around each vertex, in fan order: each face's leaving edge, then at a
    // boundary the last face's entering edge.
    let mut ve_offsets = vec![0 as Index; nv + 1];
    for v in 0..nv {
        ve_offsets[v + 1] = ve_offsets[v] + edge_counts[v];
    }
    let mut ve_members = vec![0 as Index; ve_offsets[nv] as usize];
    rows::for_row_pairs(
        0..nv,
        |v| vf_offsets[v] as usize,
        |v| ve_offsets[v] as usize,
        &mut corners,
        &mut ve_members,
        |_, fan, edges| {
            for (e, &(f, j)) in edges.iter_mut().zip(fan.iter()) {
                *e = face_edges[fv.offsets[f as usize] as usize + j as usize];
            }
            if edges.len() > fan.len() {
                let (f, j) = fan[fan.len() - 1];
                edges[fan.len()] = face_edges[entering_corner(fv, f, j)];
            }
        },
    );

    let ne = edge_vertices.len();
    // A vertex without faces has no fan: non-manifold, as the general construction says.
    level.vertex_tags = rows::collect(nv, |v| VertexTag {
        non_manifold: vf_offsets[v] == vf_offsets[v + 1],
        ..VertexTag::default()
    });
    (level.vertex_faces.members, level.vertex_face_local) = corners.into_iter().unzip();
    level.vertex_faces.offsets = vf_offsets;
    level.vertex_edges = Relation {
        offsets: ve_offsets,
        members: ve_members,
    };
    level.face_edges = face_edges;
    level.edge_vertices = edge_vertices;
    level.edge_faces = Relation {
        offsets: ef_offsets,
        members: ef_members,
    };
    level.edge_face_local = ef_local;
    level.vertex_edge_local = level.vertex_edge_ends();
    level.edge_tags = vec![EdgeTag::default(); ne];
    level.size_sharpness_and_holes();
    true
}

/// The corner (index into the face-vertices) where the edge entering corner `j` of face
/// `f` starts: the previous corner.
#[inline]
fn entering_corner(fv: &Relation, f: Index, j: LocalIndex) -> usize {
    let (a, b) = (
        fv.offsets[f as usize] as usize,
        fv.offsets[f as usize + 1] as usize,
    );
    let j = j as usize;
    a + if j > 0 { j - 1 } else { b - a - 1 }
}

/// Fans of up to this many faces are ordered with stack arrays and linear searches;
/// larger ones with sorted copies in per-thread buffers.
const SMALL: usize = 8;

/// Per-thread buffers of [`order_fan`] for large fans: each corner's leaving and entering
/// neighbour, the leaving ones sorted with the corner's position, each corner's successor,
/// marks, the fan order and the reordered corners.
#[derive(Default)]
struct FanBuffers {
    w: Vec<Index>,
    u: Vec<Index>,
    w_sorted: Vec<(Index, Index)>,
    next: Vec<Index>,
    seen: Vec<bool>,
    order: Vec<Index>,
    corners: Vec<Corner>,
}

thread_local! {
    static BUFFERS: RefCell<FanBuffers> = RefCell::new(FanBuffers::default());
}

/// Orders `fan`, the corners at vertex `v` in face order, as its fan, and stores for each of
/// them the corner of the same edge in the neighbouring face (`partner`, `NONE` at a
/// boundary). Returns the number of edges at `v`, or `None` when `v` is not manifold in the
/// sense of the module notes. A vertex of any valence `k` costs `k log k`.
fn order_fan(fv: &Relation, v: Index, fan: &mut [Corner], partner: &[AtomicU32]) -> Option<usize> {
    let k = fan.len();
    if k == 0 {
        return Some(0);
    }
    if k <= SMALL {
        let (mut w, mut u) = ([0 as Index; SMALL], [0 as Index; SMALL]);
        let (w, u) = (&mut w[..k], &mut u[..k]);
        neighbours(fv, v, fan, w, u)?;
        // Two faces leaving along the same edge: non-manifold.
        if (1..k).any(|i| w[..i].contains(&w[i])) {
            return None;
        }
        let mut next = [NONE; SMALL];
        for (n, &x) in next.iter_mut().zip(u.iter()) {
            *n = w.iter().position(|&y| y == x).map_or(NONE, |i| i as Index);
        }
        let (mut order, mut seen) = ([0 as Index; SMALL], [false; SMALL]);
        let boundary = chain(&next[..k], &mut seen[..k], &mut order[..k])?;
        let mut tmp = [(0, 0); SMALL];
        Some(finish(
            fv,
            fan,
            &order[..k],
            boundary,
            &mut tmp[..k],
            partner,
        ))
    } else {
        BUFFERS.with_borrow_mut(|b| {
            let FanBuffers {
                w,
                u,
                w_sorted,
                next,
                seen,
                order,
                corners,
            } = b;
            w.resize(k, 0);
            u.resize(k, 0);
            neighbours(fv, v, fan, w, u)?;
            w_sorted.clear();
            w_sorted.extend(w.iter().enumerate().map(|(i, &x)| (x, i as Index)));
            w_sorted.sort_unstable();
            if w_sorted.windows(2).any(|p| p[0].0 == p[1].0) {
                return None;
            }
            next.clear();
            next.extend(u.iter().map(|&x| {
                let i = w_sorted.partition_point(|&(y, _)| y < x);
                match w_sorted.get(i) {
                    Some(&(y, at)) if y == x => at,
                    _ => NONE,
                }
            }));
            seen.clear();
            seen.resize(k, false);
            order.resize(k, 0);
            let boundary = chain(next, seen, order)?;
            corners.resize(k, (0, 0));
            Some(finish(fv, fan, order, boundary, corners, partner))
        })
    }
}

/// Each corner's leaving (`w`) and entering (`u`) neighbour; `None` for a face through `v`
/// twice or along a degenerate edge at `v`.
#[inline]
fn neighbours(
    fv: &Relation,
    v: Index,
    fan: &[Corner],
    w: &mut [Index],
    u: &mut [Index],
) -> Option<()> {
    for (i, &(f, j)) in fan.iter().enumerate() {
        if i > 0 && fan[i - 1].0 == f {
            return None;
        }
        let face = fv.get(f as usize);
        let (j, last) = (j as usize, face.len() - 1);
        w[i] = face[if j < last { j + 1 } else { 0 }];
        u[i] = face[if j > 0 { j - 1 } else { last }];
        if w[i] == v || u[i] == v {
            return None;
        }
    }
    Some(())
}

/// The fan order of the corners into `order`, from `next` (for each corner, the corner
/// leaving along the edge it enters by, `NONE` at a boundary; `seen` is scratch, all false);
/// returns whether the fan is open (a boundary), `None` when the corners are not one fan.
#[inline]
fn chain(next: &[Index], seen: &mut [bool], order: &mut [Index]) -> Option<bool> {
    let k = next.len();
    // Each corner follows at most one other, and at most one (a boundary's last) has none;
    // the first of an open fan is then the one corner no other leads to.
    let mut ends = 0;
    for &n in next {
        if n == NONE {
            ends += 1;
        } else if std::mem::replace(&mut seen[n as usize], true) {
            return None;
        }
    }
    let boundary = match ends {
        0 => false,
        1 => true,
        _ => return None,
    };
    let start = if boundary {
        seen.iter().position(|&s| !s)?
    } else {
        0
    };
    order[0] = start as Index;
    for t in 1..k {
        let n = next[order[t - 1] as usize];
        // Running out, or back at the start, before every face: more than one fan.
        if n == NONE || n as usize == start {
            return None;
        }
        order[t] = n;
    }
    Some(boundary)
}

/// Puts `fan` in `order` (through `tmp`), stores each corner's partner and returns the
/// number of edges at the vertex.
#[inline]
fn finish(
    fv: &Relation,
    fan: &mut [Corner],
    order: &[Index],
    boundary: bool,
    tmp: &mut [Corner],
    partner: &[AtomicU32],
) -> usize {
    let k = fan.len();
    for (t, &i) in tmp.iter_mut().zip(order) {
        *t = fan[i as usize];
    }
    fan.copy_from_slice(tmp);
    for t in 0..k {
        let (f, j) = fan[t];
        let corner = fv.offsets[f as usize] as usize + j as usize;
        let other = if t > 0 {
            Some(fan[t - 1])
        } else if boundary {
            None
        } else {
            Some(fan[k - 1])
        };
        let p = other.map_or(NONE, |(g, i)| entering_corner(fv, g, i) as Index);
        partner[corner].store(p, Ordering::Relaxed);
    }
    k + boundary as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::obj::ObjMesh;
    use crate::mesh::test_shapes::{corpus_shapes, own_shapes};

    /// Faces (vertex lists) as a level holding only its faces.
    fn faces_only(vertex_count: usize, faces: &[Vec<usize>]) -> Level {
        let mut level = Level {
            vertex_count,
            face_vertices: Relation::with_counts(faces.iter().map(Vec::len)),
            ..Level::default()
        };
        for (f, face) in faces.iter().enumerate() {
            for (d, &v) in level.face_vertices.get_mut(f).iter_mut().zip(face) {
                *d = v as Index;
            }
        }
        level
    }

    /// Builds `faces` both ways and asserts the levels are equal field by field; returns
    /// whether the fans took the mesh.
    fn check(what: &str, vertex_count: usize, faces: &[Vec<usize>]) -> bool {
        let mut general = faces_only(vertex_count, faces);
        general.complete_any_from_face_vertices();
        let mut fast = faces_only(vertex_count, faces);
        let unchanged = fast.clone();
        if !complete_manifold(&mut fast) {
            assert_eq!(fast.face_edges, unchanged.face_edges, "{what}");
            assert!(fast.edge_vertices.is_empty(), "{what}: changed on failure");
            return false;
        }
        assert_eq!(fast.face_vertices, general.face_vertices, "{what}");
        assert_eq!(fast.face_edges, general.face_edges, "{what}");
        assert_eq!(fast.edge_vertices, general.edge_vertices, "{what}");
        assert_eq!(fast.edge_faces, general.edge_faces, "{what}");
        assert_eq!(fast.edge_face_local, general.edge_face_local, "{what}");
        assert_eq!(fast.vertex_faces, general.vertex_faces, "{what}");
        assert_eq!(fast.vertex_face_local, general.vertex_face_local, "{what}");
        assert_eq!(fast.vertex_edges, general.vertex_edges, "{what}");
        assert_eq!(fast.vertex_edge_local, general.vertex_edge_local, "{what}");
        assert_eq!(fast.edge_tags, general.edge_tags, "{what}");
        assert_eq!(fast.vertex_tags, general.vertex_tags, "{what}");
        assert_eq!(fast.edge_sharpness, general.edge_sharpness, "{what}");
        assert_eq!(fast.vertex_sharpness, general.vertex_sharpness, "{what}");
        assert_eq!(fast.face_holes, general.face_holes, "{what}");
        true
    }

    /// [`check`], asserting that a mesh the general construction finds manifold is taken,
    /// and counting the meshes taken and left.
    fn count(
        what: &str,
        vertex_count: usize,
        faces: &[Vec<usize>],
        taken: &mut usize,
        left: &mut usize,
    ) {
        let fast = check(what, vertex_count, faces);
        let mut general = faces_only(vertex_count, faces);
        general.complete_any_from_face_vertices();
        if general.vertex_tags.iter().all(|t| !t.non_manifold) {
            assert!(
                fast,
                "{what}: manifold but left to the general construction"
            );
        }
        *if fast { taken } else { left } += 1;
    }

    fn obj_faces(m: &ObjMesh) -> (usize, Vec<Vec<usize>>) {
        let d = m.descriptor();
        let mut faces = Vec::new();
        let mut at = 0;
        for &n in &d.face_counts {
            faces.push(d.face_vertices[at..at + n].to_vec());
            at += n;
        }
        (d.vertex_count, faces)
    }

    /// On every own shape (and corpus shape when present) the fans give the general
    /// construction's level exactly, or leave the mesh to it; they take every closed or open
    /// manifold shape, and none of the non-manifold ones.
    #[test]
    fn fans_equal_the_general_construction_on_the_shapes() {
        let (mut taken, mut left) = (0, 0);
        for path in own_shapes().into_iter().chain(corpus_shapes()) {
            let m = ObjMesh::read(&path).unwrap();
            let (nv, faces) = obj_faces(&m);
            count(
                &path.display().to_string(),
                nv,
                &faces,
                &mut taken,
                &mut left,
            );
        }
        assert!(taken > 20 && left > 3, "taken {taken}, left {left}");
    }

    /// A tiny deterministic generator (no dependency for tests).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self, n: usize) -> usize {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 33) as usize) % n
        }
    }

    /// Random edits of grids and tori — faces removed (boundaries, bowties), flipped
    /// (inconsistent orientation), split into triangles, merged into pentagons' worth of
    /// corners, shuffled, vertices renumbered and left isolated — are built the same way
    /// by both constructions whenever the fans take them.
    #[test]
    fn fans_equal_the_general_construction_on_random_meshes() {
        let mut rng = Lcg(0x5eed);
        let (mut taken, mut left) = (0, 0);
        for case in 0..400 {
            let (nu, nv) = (2 + rng.next(7), 2 + rng.next(7));
            let closed = rng.next(2) == 0 && nu > 2 && nv > 2;
            let (cu, cv) = if closed { (nu, nv) } else { (nu + 1, nv + 1) };
            let at = |i: usize, j: usize| (i % cu) * cv + j % cv;
            let mut faces: Vec<Vec<usize>> = Vec::new();
            for i in 0..nu {
                for j in 0..nv {
                    let q = vec![at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                    match rng.next(6) {
                        0 => {
                            faces.push(vec![q[0], q[1], q[2]]);
                            faces.push(vec![q[0], q[2], q[3]]);
                        }
                        _ => faces.push(q),
                    }
                }
            }
            let mut vertex_count = cu * cv;
            let edits = rng.next(9);
            for _ in 0..edits {
                match rng.next(4) {
                    0 if faces.len() > 2 => {
                        let f = rng.next(faces.len());
                        faces.remove(f);
                    }
                    1 => {
                        let f = rng.next(faces.len());
                        faces[f].reverse();
                    }
                    2 => vertex_count += 1 + rng.next(3),
                    _ => {
                        let f = rng.next(faces.len());
                        let g = rng.next(faces.len());
                        faces.swap(f, g);
                    }
                }
            }
            // Renumber the vertices.
            let mut perm: Vec<usize> = (0..vertex_count).collect();
            for i in (1..vertex_count).rev() {
                perm.swap(i, rng.next(i + 1));
            }
            for face in &mut faces {
                for v in face.iter_mut() {
                    *v = perm[*v];
                }
                let r = rng.next(face.len());
                face.rotate_left(r);
            }
            let what = format!("random {case}");
            count(&what, vertex_count, &faces, &mut taken, &mut left);
        }
        assert!(taken > 100 && left > 20, "taken {taken}, left {left}");
    }

    /// A face through a vertex twice, a degenerate edge, an edge of three faces, two fans
    /// at one vertex (two cones touching at their tips) all go to the general construction.
    #[test]
    fn non_manifold_meshes_are_left_to_the_general_construction() {
        let cone = |tip: usize, first: usize, n: usize| -> Vec<Vec<usize>> {
            (0..n)
                .map(|i| vec![tip, first + i, first + (i + 1) % n])
                .collect()
        };
        // A closed fan of any size is taken.
        assert!(check("valence 300", 301, &cone(0, 1, 300)));
        let mut two_cones = cone(0, 1, 5);
        two_cones.extend(cone(0, 6, 4));
        let fin = vec![vec![0, 1, 2], vec![1, 0, 3], vec![0, 1, 4]];
        let cases: Vec<(&str, usize, Vec<Vec<usize>>)> = vec![
            ("revisit", 5, vec![vec![0, 1, 2, 0, 3, 4]]),
            ("degenerate", 4, vec![vec![0, 1, 2, 2], vec![0, 3, 1]]),
            ("fin", 5, fin),
            ("two cones", 10, two_cones),
        ];
        for (name, nv, faces) in cases {
            assert!(!check(name, nv, &faces), "{name} taken");
        }
    }
}
