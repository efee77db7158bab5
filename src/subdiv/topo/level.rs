//! One level of a refinement hierarchy in flat arrays, in the manner of OpenSubdiv's
//! `Vtr::Level`: face-vertices and face-edges, edge-vertices and edge-faces, vertex-faces and
//! vertex-edges (each with offsets), sharpness and tags. Around a manifold vertex the incident
//! faces and edges are ordered as OpenSubdiv orders them (edge `i` leaves the vertex in face
//! `i`; the next edge is the one entering it), so tangent masks start from the same edge.

use std::cell::RefCell;
use std::collections::{HashMap, HashSet};
use std::sync::atomic::{AtomicBool, Ordering};

use crate::subdiv::rows;
use crate::subdiv::sdc::crease::Rule;
use crate::subdiv::topo::descriptor::{EdgeCrease, TopologyDescriptor, VertexCorner};

/// A face around a vertex with the vertex's place in it.
type FanFace = (Index, LocalIndex);

thread_local! {
    /// Per-thread buffers of the fan being walked around a vertex.
    static FAN: RefCell<(Vec<FanFace>, Vec<Index>)> = const { RefCell::new((Vec::new(), Vec::new())) };
}

/// For each component `x` with faces `rel.get(x)`: where `x` is in each face's `list`, the
/// k-th occurrence for the k-th repeat of the same face (OpenSubdiv's
/// `populateLocalIndices`), by parallel tasks.
fn places<'a>(rel: &Relation, list: impl Fn(usize) -> &'a [Index] + Sync) -> Vec<LocalIndex> {
    let mut out = vec![0 as LocalIndex; rel.members.len()];
    rows::for_rows(
        0..rel.len(),
        |x| rel.offsets[x] as usize,
        &mut out,
        |x, out| places_of(x, rel.get(x), &list, out),
    );
    out
}

/// [`places`] for one component `x` with faces `faces`.
fn places_of<'a>(
    x: usize,
    faces: &[Index],
    list: impl Fn(usize) -> &'a [Index],
    out: &mut [LocalIndex],
) {
    for i in 0..faces.len() {
        let again = i > 0 && faces[i - 1] == faces[i];
        let from = if again { out[i - 1] as usize + 1 } else { 0 };
        let l = list(faces[i] as usize);
        let at = l[from..].iter().position(|&y| y as usize == x);
        out[i] = at.map_or(0, |p| p + from) as LocalIndex;
    }
}

/// Every corner of the faces of `fv`: the face, the corner's place in `fv.members`, its
/// vertex and the next one around the face.
fn face_corners(fv: &Relation) -> impl Iterator<Item = (usize, usize, Index, Index)> + '_ {
    (0..fv.len()).flat_map(move |f| {
        let start = fv.offsets[f] as usize;
        let verts = fv.get(f);
        let n = verts.len();
        (0..n).map(move |j| (f, start + j, verts[j], verts[wrap(j + 1, n)]))
    })
}

/// What walking the faces' corners finds before the incidences are laid out: vertex-face
/// offsets (a counting sort of the corners), each vertex's edges in the order met, the
/// faces per edge and the last face seen on it, and the non-manifold edges.
struct Discovery {
    vf_offsets: Vec<Index>,
    /// Each corner at a vertex brings at most two edges to it, so a vertex's edges fit in
    /// twice its face count of slots while they are being found.
    ve_slots: Vec<Index>,
    ve_len: Vec<Index>,
    edge_face_count: Vec<Index>,
    edge_last_face: Vec<Index>,
    non_manifold_edges: Vec<usize>,
}

impl Discovery {
    fn new(level: &Level) -> Discovery {
        let (nv, nc) = (level.vertex_count, level.face_vertex_total());
        Discovery {
            vf_offsets: level.corner_offsets(),
            ve_slots: vec![0; 2 * nc],
            ve_len: vec![0; nv],
            edge_face_count: Vec::with_capacity(nc),
            edge_last_face: Vec::with_capacity(nc),
            non_manifold_edges: Vec::new(),
        }
    }

    fn add_vertex_edge(&mut self, v: Index, e: Index) {
        let slot = 2 * self.vf_offsets[v as usize] as usize + self.ve_len[v as usize] as usize;
        self.ve_slots[slot] = e;
        self.ve_len[v as usize] += 1;
    }
}

/// Index type of all topology arrays.
pub type Index = u32;

/// Position of a component within a face (as OpenSubdiv's `LocalIndex`, 16 bits): faces have
/// at most [`MAX_FACE_SIZE`] vertices.
pub type LocalIndex = u16;

/// The most vertices a face may have (OpenSubdiv's `VALENCE_LIMIT`).
pub const MAX_FACE_SIZE: usize = LocalIndex::MAX as usize;

/// `i % n` for `i < 2 n`: a corner index stepped around a face. One compare instead of a
/// division, which costs tens of cycles in the loops over every corner of a level.
#[inline(always)]
pub(crate) fn wrap(i: usize, n: usize) -> usize {
    debug_assert!(i < 2 * n);
    if i >= n {
        i - n
    } else {
        i
    }
}

/// Tags of an edge.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EdgeTag {
    /// Fewer than two incident faces.
    pub boundary: bool,
    /// More than two incident faces, or faces that disagree on its orientation.
    pub non_manifold: bool,
    /// Sharpness in (0, 10).
    pub semi_sharp: bool,
    /// Sharpness ≥ 10.
    pub inf_sharp: bool,
}

/// Tags of a vertex.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct VertexTag {
    /// The refinement rule.
    pub rule: Rule,
    /// On a boundary edge.
    pub boundary: bool,
    /// Its incident faces do not form one fan.
    pub non_manifold: bool,
    /// Semi-sharp vertex sharpness.
    pub semi_sharp: bool,
    /// Infinite vertex sharpness.
    pub inf_sharp: bool,
    /// Some incident edge is semi-sharp.
    pub semi_sharp_edges: bool,
    /// Some incident edge is infinitely sharp.
    pub inf_sharp_edges: bool,
}

impl Default for VertexTag {
    fn default() -> Self {
        VertexTag {
            rule: Rule::Smooth,
            boundary: false,
            non_manifold: false,
            semi_sharp: false,
            inf_sharp: false,
            semi_sharp_edges: false,
            inf_sharp_edges: false,
        }
    }
}

/// A compressed one-to-many relation: members of component `i` are
/// `members[offsets[i]..offsets[i + 1]]`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Relation {
    /// `len + 1` offsets.
    pub offsets: Vec<Index>,
    /// The members, component after component.
    pub members: Vec<Index>,
}

impl Relation {
    /// The members of component `i`.
    #[inline]
    pub fn get(&self, i: usize) -> &[Index] {
        &self.members[self.offsets[i] as usize..self.offsets[i + 1] as usize]
    }

    /// The members of component `i`, mutable.
    #[inline]
    pub fn get_mut(&mut self, i: usize) -> &mut [Index] {
        let (a, b) = (self.offsets[i] as usize, self.offsets[i + 1] as usize);
        &mut self.members[a..b]
    }

    /// The number of members of component `i`.
    #[inline]
    pub fn count(&self, i: usize) -> usize {
        (self.offsets[i + 1] - self.offsets[i]) as usize
    }

    /// The number of components.
    #[inline]
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Whether there are no components.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A relation of `len` components of `size` members each, members zero.
    pub fn uniform(size: usize, len: usize) -> Self {
        Relation {
            offsets: crate::subdiv::rows::collect(len + 1, |i| (size * i) as Index),
            members: vec![0; size * len],
        }
    }

    /// A relation with the given member counts, members zero.
    pub fn with_counts(counts: impl IntoIterator<Item = usize>) -> Self {
        let mut offsets = vec![0 as Index];
        let mut total = 0usize;
        for c in counts {
            total += c;
            offsets.push(total as Index);
        }
        Relation {
            offsets,
            members: vec![0; total],
        }
    }
}

/// One level of topology.
#[derive(Debug, Clone, Default)]
pub struct Level {
    /// Number of vertices.
    pub vertex_count: usize,
    /// Face → vertices, in winding order.
    pub face_vertices: Relation,
    /// Face → edges, parallel to `face_vertices` (edge `j` joins corners `j` and `j + 1`).
    pub face_edges: Vec<Index>,
    /// Edge → its two vertices.
    pub edge_vertices: Vec<[Index; 2]>,
    /// Edge → incident faces.
    pub edge_faces: Relation,
    /// Vertex → incident faces (ordered around manifold vertices).
    pub vertex_faces: Relation,
    /// Vertex → incident edges (ordered around manifold vertices).
    pub vertex_edges: Relation,
    /// Position of each vertex-face's vertex in that face (parallel to `vertex_faces`).
    pub vertex_face_local: Vec<LocalIndex>,
    /// 0 or 1: which end of each vertex-edge the vertex is (parallel to `vertex_edges`).
    pub vertex_edge_local: Vec<u8>,
    /// Position of each edge-face's edge in that face (parallel to `edge_faces`).
    pub edge_face_local: Vec<LocalIndex>,
    /// Edge sharpness.
    pub edge_sharpness: Vec<f32>,
    /// Vertex sharpness.
    pub vertex_sharpness: Vec<f32>,
    /// Edge tags.
    pub edge_tags: Vec<EdgeTag>,
    /// Vertex tags.
    pub vertex_tags: Vec<VertexTag>,
    /// Faces that are holes.
    pub face_holes: Vec<bool>,
    /// The number of edges of a level whose edges were counted but not built (the last
    /// level of a refinement, which holds only faces and vertex tags).
    pub unbuilt_edges: usize,
}

impl Level {
    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.face_vertices.len()
    }

    /// Number of edges (also of a level holding only faces and tags).
    pub fn edge_count(&self) -> usize {
        if !self.edge_vertices.is_empty() {
            self.edge_vertices.len()
        } else if !self.edge_tags.is_empty() {
            self.edge_tags.len()
        } else {
            self.unbuilt_edges
        }
    }

    /// The vertices of face `f`.
    #[inline]
    pub fn face(&self, f: usize) -> &[Index] {
        self.face_vertices.get(f)
    }

    /// The edges of face `f`.
    #[inline]
    pub fn face_edges(&self, f: usize) -> &[Index] {
        let (a, b) = (
            self.face_vertices.offsets[f] as usize,
            self.face_vertices.offsets[f + 1] as usize,
        );
        &self.face_edges[a..b]
    }

    /// The vertex at the other end of edge `e` from `v`.
    #[inline]
    pub fn other_end(&self, e: usize, v: Index) -> Index {
        let [a, b] = self.edge_vertices[e];
        if a == v {
            b
        } else {
            a
        }
    }

    /// The positions of vertex `v` in its incident faces.
    #[inline]
    pub fn vertex_face_locals(&self, v: usize) -> &[LocalIndex] {
        let (a, b) = (
            self.vertex_faces.offsets[v] as usize,
            self.vertex_faces.offsets[v + 1] as usize,
        );
        &self.vertex_face_local[a..b]
    }

    /// Which end (0 or 1) vertex `v` is of each of its incident edges.
    #[inline]
    pub fn vertex_edge_locals(&self, v: usize) -> &[u8] {
        let (a, b) = (
            self.vertex_edges.offsets[v] as usize,
            self.vertex_edges.offsets[v + 1] as usize,
        );
        &self.vertex_edge_local[a..b]
    }

    /// The positions of edge `e` in its incident faces.
    #[inline]
    pub fn edge_face_locals(&self, e: usize) -> &[LocalIndex] {
        let (a, b) = (
            self.edge_faces.offsets[e] as usize,
            self.edge_faces.offsets[e + 1] as usize,
        );
        &self.edge_face_local[a..b]
    }

    /// The faces of edge `e` with the edge's position in each, as indices.
    #[inline]
    pub fn edge_faces_at(&self, e: usize) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.edge_faces
            .get(e)
            .iter()
            .zip(self.edge_face_locals(e))
            .map(|(&f, &l)| (f as usize, l as usize))
    }

    /// Whether edge `e` joins a vertex to itself (a face repeating a vertex consecutively).
    #[inline]
    pub fn is_degenerate_edge(&self, e: usize) -> bool {
        let [a, b] = self.edge_vertices[e];
        a == b
    }

    /// The first position of `v` in face `f` (for manifold ordering, where it is unique).
    #[inline]
    fn first_in_face(&self, f: usize, v: Index) -> usize {
        self.face(f).iter().position(|&x| x == v).unwrap_or(0)
    }

    /// The first position of `e` in face `f`'s edges.
    #[inline]
    fn first_edge_in_face(&self, f: usize, e: Index) -> usize {
        self.face_edges(f).iter().position(|&x| x == e).unwrap_or(0)
    }

    /// Fills the three local-index arrays from the incidences. A face that visits a vertex
    /// twice lists it twice, and the occurrences are matched in order (OpenSubdiv's
    /// `populateLocalIndices`).
    pub fn populate_local_indices(&mut self) {
        let level: &Level = self;
        let vfl = places(&level.vertex_faces, |f| level.face(f));
        let efl = places(&level.edge_faces, |f| level.face_edges(f));
        self.vertex_face_local = vfl;
        self.vertex_edge_local = self.vertex_edge_ends();
        self.edge_face_local = efl;
    }

    /// Panics unless the local indices equal those [`Level::populate_local_indices`] searches
    /// for (`what` names the level in the message).
    #[cfg(test)]
    pub(crate) fn assert_local_indices_searched(&self, what: &str) {
        let mut searched = self.clone();
        searched.populate_local_indices();
        assert_eq!(self.vertex_face_local, searched.vertex_face_local, "{what}");
        assert_eq!(self.vertex_edge_local, searched.vertex_edge_local, "{what}");
        assert_eq!(self.edge_face_local, searched.edge_face_local, "{what}");
    }

    /// Which end of each of its edges every vertex is (a degenerate edge, listed twice at
    /// its vertex, is end 0 and then end 1).
    pub(crate) fn vertex_edge_ends(&self) -> Vec<u8> {
        let mut vel = vec![0u8; self.vertex_edges.members.len()];
        rows::for_rows(
            0..self.vertex_count,
            |v| self.vertex_edges.offsets[v] as usize,
            &mut vel,
            |v, out| {
                let edges = self.vertex_edges.get(v);
                for (i, &e) in edges.iter().enumerate() {
                    let [e0, e1] = self.edge_vertices[e as usize];
                    out[i] = if e0 != e1 {
                        (v as Index == e1) as u8
                    } else {
                        (i > 0 && edges[i - 1] == e) as u8
                    };
                }
            },
        );
        vel
    }

    /// The faces `faces` of this level as a mesh of their own: local vertices numbered by
    /// first appearance (returned, as this level's vertices), the holes among the faces, and
    /// the sharpness of their vertices and of their edges (boundary edges need none: they
    /// are sharp in any mesh).
    pub(crate) fn sub_descriptor(&self, faces: &[usize]) -> (TopologyDescriptor, Vec<Index>) {
        let mut id_of: HashMap<Index, usize> = HashMap::new();
        let mut used: Vec<Index> = Vec::new();
        let mut desc = TopologyDescriptor::default();
        for &g in faces {
            let fv = self.face(g);
            desc.face_counts.push(fv.len());
            for &x in fv {
                let id = *id_of.entry(x).or_insert_with(|| {
                    used.push(x);
                    used.len() - 1
                });
                desc.face_vertices.push(id);
            }
            if self.face_holes[g] {
                desc.holes.push(desc.face_counts.len() - 1);
            }
        }
        desc.vertex_count = used.len();
        // The faces were accepted once already, folded ones included.
        desc.allow_repeated_vertices = true;
        let mut seen_edges: HashSet<usize> = HashSet::new();
        for &g in faces {
            for &e in self.face_edges(g) {
                let e = e as usize;
                let s = self.edge_sharpness[e];
                if s > 0.0 && seen_edges.insert(e) && self.edge_faces.count(e) >= 2 {
                    let [a, b] = self.edge_vertices[e];
                    desc.creases.push(EdgeCrease {
                        v0: id_of[&a],
                        v1: id_of[&b],
                        sharpness: s as f64,
                    });
                }
            }
        }
        for (id, &x) in used.iter().enumerate() {
            let s = self.vertex_sharpness[x as usize];
            if s > 0.0 {
                desc.corners.push(VertexCorner {
                    vertex: id,
                    sharpness: s as f64,
                });
            }
        }
        (desc, used)
    }

    /// The edge joining `v0` and `v1`, if any.
    pub fn find_edge(&self, v0: Index, v1: Index) -> Option<usize> {
        self.vertex_edges
            .get(v0 as usize)
            .iter()
            .map(|&e| e as usize)
            .find(|&e| {
                let [a, b] = self.edge_vertices[e];
                (a == v0 && b == v1) || (a == v1 && b == v0)
            })
    }

    /// Where each vertex's corners start when the corners are sorted by vertex (a counting
    /// sort): the offsets of the vertex-faces relation, `vertex_count + 1` of them.
    pub(super) fn corner_offsets(&self) -> Vec<Index> {
        let nv = self.vertex_count;
        let mut offsets = vec![0 as Index; nv + 1];
        for &v in &self.face_vertices.members {
            offsets[v as usize + 1] += 1;
        }
        for v in 0..nv {
            offsets[v + 1] += offsets[v];
        }
        offsets
    }

    /// Number of face corners (sum of face sizes).
    pub fn face_vertex_total(&self) -> usize {
        self.face_vertices.members.len()
    }

    /// Builds edges and all incidences from the face-vertices, and orders the incidences
    /// around manifold vertices (OpenSubdiv's `completeTopologyFromFaceVertices`). Edges are
    /// numbered in order of first appearance; an edge met a third time, or met twice in the
    /// same direction, is non-manifold. A second edge is created only when one face would use
    /// an edge twice, and every degenerate (vertex-to-itself) edge is its own edge. Manifold
    /// meshes get the same level from their vertices' fans, in parallel (`topo/fans.rs`).
    pub fn complete_from_face_vertices(&mut self) {
        if !super::fans::complete_manifold(self) {
            self.complete_any_from_face_vertices();
        }
    }

    /// [`Level::complete_from_face_vertices`] for any mesh, non-manifold ones included (the
    /// general construction, which meets the corners one by one in face order).
    pub(crate) fn complete_any_from_face_vertices(&mut self) {
        let nv = self.vertex_count;
        let nc = self.face_vertex_total();
        self.face_edges = vec![0; nc];
        self.edge_vertices = Vec::with_capacity(nc);
        let mut d = Discovery::new(self);
        for (f, corner, v0, v1) in face_corners(&self.face_vertices) {
            // A repeated vertex gives a degenerate edge of its own, always non-manifold.
            let found = if v0 == v1 {
                d.non_manifold_edges.push(self.edge_vertices.len());
                None
            } else {
                let s0 = 2 * d.vf_offsets[v0 as usize] as usize;
                d.ve_slots[s0..s0 + d.ve_len[v0 as usize] as usize]
                    .iter()
                    .copied()
                    .find(|&e| {
                        let [a, b] = self.edge_vertices[e as usize];
                        (a == v0 && b == v1) || (a == v1 && b == v0)
                    })
            };
            // A face using an edge twice (possible next to a degenerate edge) gets a
            // second edge; both are non-manifold.
            let found = match found {
                Some(e) if d.edge_last_face[e as usize] == f as Index => {
                    d.non_manifold_edges.push(e as usize);
                    d.non_manifold_edges.push(self.edge_vertices.len());
                    None
                }
                other => other,
            };
            let e = match found {
                Some(e) => {
                    if d.edge_face_count[e as usize] > 1 || self.edge_vertices[e as usize][0] == v0
                    {
                        d.non_manifold_edges.push(e as usize);
                    }
                    e
                }
                None => {
                    let e = self.edge_vertices.len() as Index;
                    self.edge_vertices.push([v0, v1]);
                    d.edge_face_count.push(0);
                    d.edge_last_face.push(Index::MAX);
                    d.add_vertex_edge(v0, e);
                    d.add_vertex_edge(v1, e);
                    e
                }
            };
            d.edge_face_count[e as usize] += 1;
            d.edge_last_face[e as usize] = f as Index;
            self.face_edges[corner] = e;
        }
        debug_assert_eq!(d.ve_len.len(), nv);
        self.complete_incidences(d);
    }

    /// As [`Level::complete_from_face_vertices`] with the edges given: `face_edges` and
    /// `edge_vertices` are set, and two edges may join the same two vertices. That happens
    /// in refined Loop levels, where two triangles sharing two edges (around an interior
    /// vertex of valence 2) each split off their own edge between the same two edge points,
    /// so a piece of such a level keeps OpenSubdiv's topology only with its edges as they
    /// are. An edge is non-manifold under the same conditions as there.
    pub fn complete_from_face_edges(&mut self) {
        let ne = self.edge_vertices.len();
        let mut d = Discovery::new(self);
        d.edge_face_count = vec![0; ne];
        d.edge_last_face = vec![Index::MAX; ne];
        for (f, corner, v0, _) in face_corners(&self.face_vertices) {
            let e = self.face_edges[corner];
            let [a, b] = self.edge_vertices[e as usize];
            if d.edge_face_count[e as usize] == 0 {
                d.add_vertex_edge(a, e);
                d.add_vertex_edge(b, e);
                if a == b {
                    d.non_manifold_edges.push(e as usize);
                }
            } else if d.edge_last_face[e as usize] == f as Index
                || d.edge_face_count[e as usize] > 1
                || a == v0
            {
                d.non_manifold_edges.push(e as usize);
            }
            d.edge_face_count[e as usize] += 1;
            d.edge_last_face[e as usize] = f as Index;
        }
        self.complete_incidences(d);
    }

    /// Lays out the incidences found by walking the faces (edge-faces and vertex-faces in the
    /// order met, vertex-edges as found), tags the non-manifold edges and their vertices,
    /// orders the fans and fills the local indices.
    fn complete_incidences(&mut self, d: Discovery) {
        let Discovery {
            vf_offsets,
            ve_slots,
            ve_len,
            edge_face_count,
            non_manifold_edges,
            ..
        } = d;
        let nv = self.vertex_count;
        let nf = self.face_count();
        let nc = self.face_vertex_total();
        let fvm = &self.face_vertices.members;
        // The incidences, in the order they were met (faces in order, corners in order).
        let ne = self.edge_vertices.len();
        let mut ef_offsets = vec![0 as Index; ne + 1];
        for e in 0..ne {
            ef_offsets[e + 1] = ef_offsets[e] + edge_face_count[e];
        }
        // Each incidence's local index is the corner it was met at. A face met twice at the
        // same component is met there in corner order, so its k-th listing gets its k-th
        // place, as `populate_local_indices` would find.
        let mut ef_members = vec![0 as Index; ef_offsets[ne] as usize];
        let mut ef_local = vec![0 as LocalIndex; ef_offsets[ne] as usize];
        let mut vf_pairs = vec![(0 as Index, 0 as LocalIndex); nc];
        let mut ef_cursor: Vec<Index> = ef_offsets[..ne].to_vec();
        let mut vf_cursor: Vec<Index> = vf_offsets[..nv].to_vec();
        // Vertices some face visits twice: a fan walk may list that face apart, where
        // OpenSubdiv's search (`populateLocalIndices`, as `populate_local_indices`) finds the
        // first place twice; theirs are searched for as it does.
        let mut revisited = Vec::new();
        for f in 0..nf {
            let (a, b) = (
                self.face_vertices.offsets[f] as usize,
                self.face_vertices.offsets[f + 1] as usize,
            );
            for (j, (&e, &v)) in self.face_edges[a..b].iter().zip(&fvm[a..b]).enumerate() {
                let (e, v) = (e as usize, v as usize);
                let at = ef_cursor[e] as usize;
                ef_members[at] = f as Index;
                ef_local[at] = j as LocalIndex;
                ef_cursor[e] += 1;
                let at = vf_cursor[v] as usize;
                if at > vf_offsets[v] as usize && vf_pairs[at - 1].0 == f as Index {
                    revisited.push(v);
                }
                vf_pairs[at] = (f as Index, j as LocalIndex);
                vf_cursor[v] += 1;
            }
        }
        let mut ve_offsets = vec![0 as Index; nv + 1];
        for v in 0..nv {
            ve_offsets[v + 1] = ve_offsets[v] + ve_len[v];
        }
        let mut ve_members = Vec::with_capacity(ve_offsets[nv] as usize);
        for v in 0..nv {
            let s0 = 2 * vf_offsets[v] as usize;
            ve_members.extend_from_slice(&ve_slots[s0..s0 + ve_len[v] as usize]);
        }
        self.edge_faces = Relation {
            offsets: ef_offsets,
            members: ef_members,
        };
        self.edge_face_local = ef_local;
        self.vertex_faces = Relation {
            offsets: vf_offsets,
            members: Vec::new(),
        };
        self.vertex_edges = Relation {
            offsets: ve_offsets,
            members: ve_members,
        };
        let ne = self.edge_count();
        self.edge_tags = vec![EdgeTag::default(); ne];
        self.vertex_tags = vec![VertexTag::default(); nv];
        for e in non_manifold_edges {
            self.edge_tags[e].non_manifold = true;
            let [a, b] = self.edge_vertices[e];
            self.vertex_tags[a as usize].non_manifold = true;
            self.vertex_tags[b as usize].non_manifold = true;
        }
        self.order_incidences(&mut vf_pairs);
        (self.vertex_faces.members, self.vertex_face_local) = vf_pairs.into_iter().unzip();
        for v in revisited {
            let (a, b) = (
                self.vertex_faces.offsets[v] as usize,
                self.vertex_faces.offsets[v + 1] as usize,
            );
            let faces = &self.vertex_faces.members[a..b];
            let fv = &self.face_vertices;
            places_of(v, faces, |f| fv.get(f), &mut self.vertex_face_local[a..b]);
        }
        self.vertex_edge_local = self.vertex_edge_ends();
        self.size_sharpness_and_holes();
    }

    /// Sharpness (zero) and hole marks (false) for every edge, vertex and face, unless
    /// they were given already.
    pub(super) fn size_sharpness_and_holes(&mut self) {
        let (ne, nv, nf) = (self.edge_count(), self.vertex_count, self.face_count());
        if self.edge_sharpness.len() != ne {
            self.edge_sharpness = vec![0.0; ne];
        }
        if self.vertex_sharpness.len() != nv {
            self.vertex_sharpness = vec![0.0; nv];
        }
        if self.face_holes.len() != nf {
            self.face_holes = vec![false; nf];
        }
    }

    /// Orders the faces (with the vertex's place in each, `faces`) and edges around every
    /// vertex not already known to be non-manifold as one fan, by parallel tasks; a vertex
    /// whose incidences form no fan is non-manifold and keeps them unordered.
    fn order_incidences(&mut self, faces: &mut [FanFace]) {
        let mut edges = std::mem::take(&mut self.vertex_edges.members);
        let fan: Vec<AtomicBool> = (0..self.vertex_count)
            .map(|v| AtomicBool::new(!self.vertex_tags[v].non_manifold))
            .collect();
        let level: &Level = self;
        rows::for_row_pairs(
            0..level.vertex_count,
            |v| level.vertex_faces.offsets[v] as usize,
            |v| level.vertex_edges.offsets[v] as usize,
            faces,
            &mut edges,
            |v, faces, edges| {
                if fan[v].load(Ordering::Relaxed) && !level.order_fan(v, faces, edges) {
                    fan[v].store(false, Ordering::Relaxed);
                }
            },
        );
        self.vertex_edges.members = edges;
        for (tag, fan) in self.vertex_tags.iter_mut().zip(fan) {
            tag.non_manifold |= !fan.into_inner();
        }
    }

    /// Orders `faces` and `edges`, the incidences of vertex `v`, as one fan; false when they
    /// don't form one (then they are left as they are). Reads only the faces' and edges'
    /// relations of the level.
    fn order_fan(&self, v: usize, faces: &mut [FanFace], edges: &mut [Index]) -> bool {
        let (fc, ec) = (faces.len(), edges.len());
        if fc == 0 || ec < 2 || ec > fc + 1 {
            return false;
        }
        let vi = v as Index;
        let (mut f_start, mut e_start, mut fv_start);
        if ec == fc {
            f_start = faces[0].0 as usize;
            fv_start = faces[0].1 as usize;
            e_start = self.face_edges(f_start)[fv_start];
        } else {
            // Start from the boundary edge that leaves the vertex in its face.
            f_start = 0;
            e_start = 0;
            fv_start = 0;
            for &e in edges.iter() {
                let ef = self.edge_faces.get(e as usize);
                if ef.len() == 1 {
                    e_start = e;
                    f_start = ef[0] as usize;
                    fv_start = self.first_in_face(f_start, vi);
                    if e_start == self.face_edges(f_start)[fv_start] {
                        break;
                    }
                }
            }
        }
        FAN.with_borrow_mut(|(of, oe)| {
            of.clear();
            oe.clear();
            self.walk_fan((f_start, e_start, fv_start), fc, ec, of, oe) && {
                faces.copy_from_slice(of);
                edges.copy_from_slice(oe);
                true
            }
        })
    }

    /// A vertex's fan from its first face, edge and the vertex's place in that face: `fc`
    /// faces (with the vertex's place in each) into `of` and `ec` edges into `oe`; false
    /// when the incidences are not one fan.
    fn walk_fan(
        &self,
        (mut f_start, mut e_start, mut fv_start): (usize, Index, usize),
        fc: usize,
        ec: usize,
        of: &mut Vec<FanFace>,
        oe: &mut Vec<Index>,
    ) -> bool {
        of.push((f_start as Index, fv_start as LocalIndex));
        oe.push(e_start);
        let e_first = e_start;
        while oe.len() < ec {
            let fe = self.face_edges(f_start);
            let prev = if fv_start > 0 {
                fv_start - 1
            } else {
                fe.len() - 1
            };
            let e_next = fe[prev];
            if e_next == e_start || e_next == e_first {
                return false;
            }
            oe.push(e_next);
            if of.len() < fc {
                let ef = self.edge_faces.get(e_next as usize);
                if ef.is_empty() || (ef.len() == 1 && ef[0] as usize == f_start) {
                    return false;
                }
                f_start = if ef[0] as usize == f_start {
                    ef[1] as usize
                } else {
                    ef[0] as usize
                };
                // The edge leaves the vertex in its next face: the vertex is at its corner.
                fv_start = self.first_edge_in_face(f_start, e_next);
                of.push((f_start as Index, fv_start as LocalIndex));
            }
            e_start = e_next;
        }
        of.len() == fc
    }
}
