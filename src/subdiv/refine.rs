//! Uniform refinement of one level into the next (OpenSubdiv's `Vtr::Refinement` with its
//! quad and triangle splits): child topology with every incidence, tags propagated from the
//! parents, sharpness decayed and the rules of vertices reclassified.
//!
//! Child components are numbered as OpenSubdiv numbers them with its default options, so the
//! results can be compared index for index: child vertices of vertices first, then of faces
//! (quad split only), then of edges; child edges of faces, then of edges; child faces in
//! parent-face order, one per corner (quad split) or four per triangle.

use crate::subdiv::rows::{self, for_rows, for_rows2};
use crate::subdiv::sdc::crease::{self, is_sharp, vertex_rule, Crease, Rule};
use crate::subdiv::sdc::options::Options;
use crate::subdiv::topo::{wrap, EdgeTag, Index, Level, LocalIndex, Relation, VertexTag};

/// How faces split.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Split {
    /// Every n-gon into n quads (Catmull–Clark, bilinear).
    Quads,
    /// Every triangle into four (Loop).
    Triangles,
}

/// The parent-to-child numbering of one refinement step.
#[derive(Debug, Clone, Copy)]
pub struct ChildMap {
    /// The split.
    pub split: Split,
    /// Parent vertex count (= first child vertex of faces).
    pub parent_vertices: usize,
    /// Parent face count.
    pub parent_faces: usize,
    /// Parent edge count.
    pub parent_edges: usize,
    /// Parent face corners.
    pub parent_corners: usize,
}

impl ChildMap {
    /// The child vertex of parent vertex `v`.
    #[inline]
    pub fn vertex_child(&self, v: usize) -> usize {
        v
    }

    /// The child vertex of parent face `f` (quad split only).
    #[inline]
    pub fn face_child_vertex(&self, f: usize) -> usize {
        self.parent_vertices + f
    }

    /// The first child vertex of edges.
    #[inline]
    pub fn first_edge_vertex(&self) -> usize {
        match self.split {
            Split::Quads => self.parent_vertices + self.parent_faces,
            Split::Triangles => self.parent_vertices,
        }
    }

    /// The child vertex of parent edge `e`.
    #[inline]
    pub fn edge_child_vertex(&self, e: usize) -> usize {
        self.first_edge_vertex() + e
    }

    /// Number of child vertices.
    pub fn child_vertices(&self) -> usize {
        self.first_edge_vertex() + self.parent_edges
    }

    /// The child face at `corner` of parent face `f`.
    #[inline]
    pub fn face_child_face(&self, p: &Level, f: usize, corner: usize) -> usize {
        match self.split {
            Split::Quads => p.face_vertices.offsets[f] as usize + corner,
            Split::Triangles => 4 * f + corner,
        }
    }

    /// Number of child edges.
    pub fn child_edges(&self) -> usize {
        self.first_edge_edge() + 2 * self.parent_edges
    }

    /// The first child edge of parent edges.
    #[inline]
    pub(crate) fn first_edge_edge(&self) -> usize {
        match self.split {
            Split::Quads => self.parent_corners,
            Split::Triangles => 3 * self.parent_faces,
        }
    }

    /// Child edge `k` (0 at the edge's first vertex) of parent edge `e`.
    #[inline]
    pub fn edge_child_edge(&self, e: usize, k: usize) -> usize {
        self.first_edge_edge() + 2 * e + k
    }
}

/// Refines `parent` once, returning the child level and the numbering. Without `full` the
/// child holds only its faces and holes — all that interpolating data into it needs
/// (OpenSubdiv likewise skips the full topology of the last level by default); its edges are
/// only counted, and its vertex tags are derived from the parent where needed.
pub fn refine_level(
    parent: &Level,
    split: Split,
    options: Options,
    full: bool,
) -> (Level, ChildMap) {
    let map = ChildMap {
        split,
        parent_vertices: parent.vertex_count,
        parent_faces: parent.face_count(),
        parent_edges: parent.edge_count(),
        parent_corners: parent.face_vertex_total(),
    };
    let mut child = match split {
        Split::Quads => quad_topology(parent, &map, full),
        Split::Triangles => tri_topology(parent, &map, full),
    };
    let creasing = Crease::new(options.creasing);
    let holes = parent.face_holes.contains(&true);
    child_face_holes(parent, &mut child, &map, holes);
    if full && !holes && is_plain(parent) {
        plain_child_tags(&mut child, &map);
    } else if full {
        child_edge_tags(parent, &mut child, &map, creasing);
        child_vertex_tags(parent, &mut child, &map, creasing);
    } else {
        // Interpolation derives the few child tags it reads from the parent
        // (`child_vertex_tag`), so a level of faces only stores none.
        child.unbuilt_edges = map.child_edges();
    }
    (child, map)
}

/// The start of each parent edge's child-edge incidences: the `2 * count` entries of its two
/// halves, after `before` entries of edges inside faces.
#[inline]
fn half_edge_faces_start(p: &Level, before: usize, e: usize) -> usize {
    before + 2 * p.edge_faces.offsets[e] as usize
}

/// The child topology of the quad split.
fn quad_topology(p: &Level, m: &ChildMap, full: bool) -> Level {
    let nf = p.face_count();
    let ne = p.edge_count();
    let nv = p.vertex_count;
    let nv_c = m.child_vertices();
    let corners = m.parent_corners;
    let off = &p.face_vertices.offsets;
    let first = |f: usize| off[f] as usize;

    // Faces and their edges: the children of face f are faces first(f)..first(f + 1).
    let mut face_vertices = Relation::uniform(4, corners);
    let mut face_edges = if full {
        vec![0 as Index; 4 * corners]
    } else {
        Vec::new()
    };
    for_rows2(
        0..nf,
        |f| 4 * first(f),
        &mut face_vertices.members,
        &mut face_edges,
        |f, fv_out, fe_out| {
            let fv = p.face(f);
            let fe = p.face_edges(f);
            let n = fv.len();
            let cv_face = m.face_child_vertex(f) as Index;
            for j in 0..n {
                let jp = if j > 0 { j - 1 } else { n - 1 };
                let verts = [
                    m.vertex_child(fv[j] as usize) as Index,
                    m.edge_child_vertex(fe[j] as usize) as Index,
                    cv_face,
                    m.edge_child_vertex(fe[jp] as usize) as Index,
                ];
                // A quad's children are rotated so child j keeps the parent vertex at
                // corner j.
                let rot = if n == 4 { j } else { 0 };
                for k in 0..4 {
                    fv_out[4 * j + (rot + k) % 4] = verts[k];
                }
                if fe_out.is_empty() {
                    continue;
                }
                // Which child of each parent edge touches corner j (a degenerate edge's
                // first child precedes the corner's second).
                let prev = p.edge_vertices[fe[jp] as usize];
                let next = p.edge_vertices[fe[j] as usize];
                let in_prev = if prev[0] != prev[1] {
                    (prev[0] != fv[j]) as usize
                } else {
                    1
                };
                let in_next = if next[0] != next[1] {
                    (next[0] != fv[j]) as usize
                } else {
                    0
                };
                let c0 = first(f);
                let edges = [
                    m.edge_child_edge(fe[j] as usize, in_next) as Index,
                    (c0 + j) as Index,
                    (c0 + jp) as Index,
                    m.edge_child_edge(fe[jp] as usize, in_prev) as Index,
                ];
                for k in 0..4 {
                    fe_out[4 * j + (rot + k) % 4] = edges[k];
                }
            }
        },
    );
    if !full {
        return Level {
            vertex_count: nv_c,
            face_vertices,
            ..Level::default()
        };
    }

    // Edges: those inside faces (face centre to edge midpoint, numbered like the child
    // faces), then the two halves of every parent edge.
    let ne_c = m.child_edges();
    let mut edge_vertices = vec![[0 as Index; 2]; ne_c];
    {
        let (inner, halves) = edge_vertices.split_at_mut(corners);
        for_rows(0..nf, first, inner, |f, out| {
            let cf = m.face_child_vertex(f) as Index;
            for (o, &e) in out.iter_mut().zip(p.face_edges(f)) {
                *o = [cf, m.edge_child_vertex(e as usize) as Index];
            }
        });
        half_edge_vertices(p, m, halves);
    }
    // Edge-faces: two for an inner edge, the parent's count for a half.
    let mut edge_faces = child_edge_faces(p, corners, ne_c);
    let total = edge_faces.members.len();
    let mut ef_local = vec![0 as LocalIndex; total];
    {
        let (inner, halves) = edge_faces.members.split_at_mut(2 * corners);
        let (inner_l, halves_l) = ef_local.split_at_mut(2 * corners);
        for_rows2(
            0..nf,
            |f| 2 * first(f),
            inner,
            inner_l,
            |f, out, loc| {
                let n = p.face_vertices.count(f);
                let c0 = first(f);
                for j in 0..n {
                    let jn = wrap(j + 1, n);
                    out[2 * j] = (c0 + j) as Index;
                    out[2 * j + 1] = (c0 + jn) as Index;
                    loc[2 * j] = if n == 4 { jn as LocalIndex } else { 1 };
                    loc[2 * j + 1] = if n == 4 {
                        ((jn + 2) & 3) as LocalIndex
                    } else {
                        2
                    };
                }
            },
        );
        fill_half_edge_faces(p, m, halves, halves_l);
    }

    // Vertex incidences, in three blocks: children of vertices, of faces, of edges.
    let (pvf, pve) = (&p.vertex_faces.offsets, &p.vertex_edges.offsets);
    let (vf_base, ve_base) = (pvf[nv] as usize, pve[nv] as usize);
    let vf_start = |cv: usize| -> usize {
        if cv <= nv {
            pvf[cv] as usize
        } else if cv <= nv + nf {
            vf_base + first(cv - nv)
        } else {
            half_edge_faces_start(p, vf_base + corners, cv - nv - nf)
        }
    };
    let ve_start = |cv: usize| -> usize {
        if cv <= nv {
            pve[cv] as usize
        } else if cv <= nv + nf {
            ve_base + first(cv - nv)
        } else {
            let e = cv - nv - nf;
            ve_base + corners + 2 * e + p.edge_faces.offsets[e] as usize
        }
    };
    let mut vertex_faces = Relation {
        offsets: rows::collect(nv_c + 1, |cv| vf_start(cv) as Index),
        members: Vec::new(),
    };
    let mut vertex_edges = Relation {
        offsets: rows::collect(nv_c + 1, |cv| ve_start(cv) as Index),
        members: Vec::new(),
    };
    let (nvf, nve) = (vf_start(nv_c), ve_start(nv_c));
    vertex_faces.members = vec![0; nvf];
    vertex_edges.members = vec![0; nve];
    // Local indices are set with the incidences (as OpenSubdiv's refinement sets them)
    // rather than searched for afterwards.
    let mut vf_local = vec![0 as LocalIndex; nvf];
    let mut ve_local = vec![0u8; nve];
    let (vf_v, vf_rest) = vertex_faces.members.split_at_mut(vf_base);
    let (vf_f, vf_e) = vf_rest.split_at_mut(corners);
    let (vfl_v, vfl_rest) = vf_local.split_at_mut(vf_base);
    let (vfl_f, vfl_e) = vfl_rest.split_at_mut(corners);
    for_rows2(
        0..nv,
        |v| pvf[v] as usize,
        vf_v,
        vfl_v,
        |v, out, loc| {
            let faces = p.vertex_faces.get(v);
            for (i, (&pf, &vin)) in faces.iter().zip(p.vertex_face_locals(v)).enumerate() {
                let (pf, vin) = (pf as usize, vin as usize);
                out[i] = (first(pf) + vin) as Index;
                loc[i] = if p.face_vertices.count(pf) == 4 {
                    vin as LocalIndex
                } else {
                    0
                };
            }
        },
    );
    for_rows2(0..nf, first, vf_f, vfl_f, |f, out, loc| {
        let n = out.len();
        for j in 0..n {
            out[j] = (first(f) + j) as Index;
            loc[j] = if n == 4 {
                ((j + 2) & 3) as LocalIndex
            } else {
                2
            };
        }
    });
    for_rows2(
        0..ne,
        |e| 2 * p.edge_faces.offsets[e] as usize,
        vf_e,
        vfl_e,
        |e, out, loc| {
            for (i, (pf, ein)) in p.edge_faces_at(e).enumerate() {
                let n = p.face_vertices.count(pf);
                let next = wrap(ein + 1, n);
                out[2 * i] = (first(pf) + next) as Index;
                loc[2 * i] = if n == 4 { ein as LocalIndex } else { 3 };
                out[2 * i + 1] = (first(pf) + ein) as Index;
                loc[2 * i + 1] = if n == 4 { next as LocalIndex } else { 1 };
            }
        },
    );
    let (ve_v, ve_rest) = vertex_edges.members.split_at_mut(ve_base);
    let (ve_f, ve_e) = ve_rest.split_at_mut(corners);
    let (vel_v, vel_rest) = ve_local.split_at_mut(ve_base);
    let (vel_f, vel_e) = vel_rest.split_at_mut(corners);
    vertex_child_edges(p, m, ve_v);
    // Each such child edge is the half at the parent vertex: its end 1.
    vel_v.fill(1);
    for_rows(0..nf, first, ve_f, |f, out| {
        let n = out.len();
        for (j, o) in out.iter_mut().enumerate() {
            let lead = if j > 0 { j - 1 } else { n - 1 };
            *o = (first(f) + lead) as Index;
        }
    });
    vel_f.fill(0);
    for_rows2(
        0..ne,
        |e| 2 * e + p.edge_faces.offsets[e] as usize,
        ve_e,
        vel_e,
        |e, dst, loc| {
            let ev = p.edge_vertices[e];
            dst[0] = m.edge_child_edge(e, 0) as Index;
            dst[1] = m.edge_child_edge(e, 1) as Index;
            for (i, (pf, ein)) in p.edge_faces_at(e).enumerate() {
                dst[2 + i] = (first(pf) + ein) as Index;
                loc[2 + i] = 1;
                if i == 0 {
                    // Order the first three as a fan: the half leaving in the first face,
                    // the edge into it, the other half.
                    if ev[0] != ev[1] && p.face(pf)[ein] == ev[0] {
                        dst.swap(0, 1);
                        loc.swap(0, 1);
                    }
                    dst.swap(1, 2);
                    loc.swap(1, 2);
                }
            }
        },
    );

    Level {
        vertex_count: nv_c,
        face_vertices,
        face_edges,
        edge_vertices,
        edge_faces,
        vertex_faces,
        vertex_edges,
        vertex_face_local: vf_local,
        vertex_edge_local: ve_local,
        edge_face_local: ef_local,
        ..Level::default()
    }
}

fn tri_topology(p: &Level, m: &ChildMap, full: bool) -> Level {
    let nf = p.face_count();
    let ne = p.edge_count();
    let nv = p.vertex_count;
    let nv_c = m.child_vertices();
    let ev_of = |e: Index| m.edge_child_vertex(e as usize) as Index;
    let fce = |f: usize, j: usize| (3 * f + j) as Index;

    let mut face_vertices = Relation::uniform(3, 4 * nf);
    let mut face_edges = if full {
        vec![0 as Index; 12 * nf]
    } else {
        Vec::new()
    };
    for_rows2(
        0..nf,
        |f| 12 * f,
        &mut face_vertices.members,
        &mut face_edges,
        |f, fv_out, fe_out| {
            let fv = p.face(f);
            let fe = p.face_edges(f);
            let e = [ev_of(fe[0]), ev_of(fe[1]), ev_of(fe[2])];
            let v = [fv[0], fv[1], fv[2]];
            let tris = [
                [v[0], e[0], e[2]],
                [e[0], v[1], e[1]],
                [e[2], e[1], v[2]],
                [e[1], e[2], e[0]],
            ];
            for c in 0..4 {
                fv_out[3 * c..3 * c + 3].copy_from_slice(&tris[c]);
            }
            if fe_out.is_empty() {
                return;
            }
            // Each parent edge's halves in the face's direction of travel.
            let mut halves = [[0 as Index; 2]; 3];
            for i in 0..3 {
                let pev = p.edge_vertices[fe[i] as usize];
                let rev = (pev[0] != pev[1] && fv[i] != pev[0]) as usize;
                halves[i] = [
                    m.edge_child_edge(fe[i] as usize, rev) as Index,
                    m.edge_child_edge(fe[i] as usize, 1 - rev) as Index,
                ];
            }
            let edges = [
                [halves[0][0], fce(f, 0), halves[2][1]],
                [halves[0][1], halves[1][0], fce(f, 1)],
                [fce(f, 2), halves[1][1], halves[2][0]],
                [fce(f, 2), fce(f, 0), fce(f, 1)],
            ];
            for c in 0..4 {
                fe_out[3 * c..3 * c + 3].copy_from_slice(&edges[c]);
            }
        },
    );
    if !full {
        return Level {
            vertex_count: nv_c,
            face_vertices,
            ..Level::default()
        };
    }
    let ne_c = m.child_edges();
    let mut edge_vertices = vec![[0 as Index; 2]; ne_c];
    {
        let (inner, halves) = edge_vertices.split_at_mut(3 * nf);
        for_rows(
            0..nf,
            |f| 3 * f,
            inner,
            |f, out| {
                let fe = p.face_edges(f);
                let e = [ev_of(fe[0]), ev_of(fe[1]), ev_of(fe[2])];
                out.copy_from_slice(&[[e[0], e[2]], [e[1], e[0]], [e[2], e[1]]]);
            },
        );
        half_edge_vertices(p, m, halves);
    }
    let inner = 3 * nf;
    let mut edge_faces = child_edge_faces(p, inner, ne_c);
    // Local indices are set with the incidences, as for the quad split (the places in the
    // child faces laid out above).
    let mut ef_local = vec![0 as LocalIndex; edge_faces.members.len()];
    {
        let (inner_m, halves) = edge_faces.members.split_at_mut(2 * inner);
        let (inner_l, halves_l) = ef_local.split_at_mut(2 * inner);
        for_rows2(
            0..nf,
            |f| 6 * f,
            inner_m,
            inner_l,
            |f, out, loc| {
                // Inner edge j is edge (j + 1) % 3 of corner child j and of the middle child.
                for j in 0..3 {
                    out[2 * j] = (4 * f + j) as Index;
                    out[2 * j + 1] = (4 * f + 3) as Index;
                    loc[2 * j] = ((j + 1) % 3) as LocalIndex;
                    loc[2 * j + 1] = ((j + 1) % 3) as LocalIndex;
                }
            },
        );
        fill_half_edge_faces(p, m, halves, halves_l);
    }
    let (pvf, pve) = (&p.vertex_faces.offsets, &p.vertex_edges.offsets);
    let (vf_base, ve_base) = (pvf[nv] as usize, pve[nv] as usize);
    let vf_start = |cv: usize| -> usize {
        if cv <= nv {
            pvf[cv] as usize
        } else {
            vf_base + 3 * p.edge_faces.offsets[cv - nv] as usize
        }
    };
    let ve_start = |cv: usize| -> usize {
        if cv <= nv {
            pve[cv] as usize
        } else {
            let e = cv - nv;
            ve_base + 2 * e + 2 * p.edge_faces.offsets[e] as usize
        }
    };
    let mut vertex_faces = Relation {
        offsets: rows::collect(nv_c + 1, |cv| vf_start(cv) as Index),
        members: vec![0; vf_start(nv_c)],
    };
    let mut vertex_edges = Relation {
        offsets: rows::collect(nv_c + 1, |cv| ve_start(cv) as Index),
        members: vec![0; ve_start(nv_c)],
    };
    let mut vf_local = vec![0 as LocalIndex; vertex_faces.members.len()];
    let (vf_v, vf_e) = vertex_faces.members.split_at_mut(vf_base);
    let (vfl_v, vfl_e) = vf_local.split_at_mut(vf_base);
    // A parent vertex keeps its place in the corner child at it.
    for_rows2(
        0..nv,
        |v| pvf[v] as usize,
        vf_v,
        vfl_v,
        |v, out, loc| {
            for (i, (&pf, &vin)) in p
                .vertex_faces
                .get(v)
                .iter()
                .zip(p.vertex_face_locals(v))
                .enumerate()
            {
                out[i] = (4 * pf as usize + vin as usize) as Index;
                loc[i] = vin;
            }
        },
    );
    // The child of edge `ein` of a face: place `ein` of the corner child at the edge's end,
    // `ein + 2` of the middle child, `ein + 1` of the corner child at its start (mod 3).
    for_rows2(
        0..ne,
        |e| 3 * p.edge_faces.offsets[e] as usize,
        vf_e,
        vfl_e,
        |e, out, loc| {
            for (i, (pf, ein)) in p.edge_faces_at(e).enumerate() {
                out[3 * i] = (4 * pf + (ein + 1) % 3) as Index;
                out[3 * i + 1] = (4 * pf + 3) as Index;
                out[3 * i + 2] = (4 * pf + ein) as Index;
                loc[3 * i] = ein as LocalIndex;
                loc[3 * i + 1] = ((ein + 2) % 3) as LocalIndex;
                loc[3 * i + 2] = ((ein + 1) % 3) as LocalIndex;
            }
        },
    );
    let (ve_v, ve_e) = vertex_edges.members.split_at_mut(ve_base);
    vertex_child_edges(p, m, ve_v);
    for_rows(
        0..ne,
        |e| 2 * e + 2 * p.edge_faces.offsets[e] as usize,
        ve_e,
        |e, edst| {
            let ev = p.edge_vertices[e];
            let mut k = 0;
            let mut half1 = 0;
            for (i, (pf, ein)) in p.edge_faces_at(e).enumerate() {
                if i == 0 {
                    let rev = (ev[0] != ev[1] && p.face(pf)[ein] != ev[0]) as usize;
                    edst[k] = m.edge_child_edge(e, 1 - rev) as Index;
                    k += 1;
                    half1 = m.edge_child_edge(e, rev) as Index;
                }
                edst[k] = fce(pf, (ein + 1) % 3);
                edst[k + 1] = fce(pf, ein);
                k += 2;
                if i == 0 {
                    edst[k] = half1;
                    k += 1;
                }
            }
        },
    );
    let mut child = Level {
        vertex_count: nv_c,
        face_vertices,
        face_edges,
        edge_vertices,
        edge_faces,
        vertex_faces,
        vertex_edges,
        vertex_face_local: vf_local,
        edge_face_local: ef_local,
        ..Level::default()
    };
    child.vertex_edge_local = child.vertex_edge_ends();
    child
}

/// The edge-faces relation of the child edges, members zero: two faces for each of the
/// `inner` edges inside parent faces, then the parent edge's count for each half.
fn child_edge_faces(p: &Level, inner: usize, child_edges: usize) -> Relation {
    let offsets = rows::collect(child_edges + 1, |ce| {
        if ce <= inner {
            return (2 * ce) as Index;
        }
        let (e, k) = ((ce - inner) / 2, (ce - inner) % 2);
        let start = half_edge_faces_start(p, 2 * inner, e);
        (if k == 0 {
            start
        } else {
            start + p.edge_faces.count(e)
        }) as Index
    });
    let total = offsets[child_edges] as usize;
    Relation {
        offsets,
        members: vec![0; total],
    }
}

/// The vertices of the halves of every parent edge: the edge's child vertex and each end.
fn half_edge_vertices(p: &Level, m: &ChildMap, halves: &mut [[Index; 2]]) {
    for_rows(
        0..p.edge_count(),
        |e| 2 * e,
        halves,
        |e, out| {
            let cv = m.edge_child_vertex(e) as Index;
            let ev = p.edge_vertices[e];
            out[0] = [cv, ev[0]];
            out[1] = [cv, ev[1]];
        },
    );
}

/// The edges at the children of parent vertices: the half of each incident parent edge at
/// the vertex, in the parent's order.
fn vertex_child_edges(p: &Level, m: &ChildMap, members: &mut [Index]) {
    let offsets = &p.vertex_edges.offsets;
    for_rows(
        0..p.vertex_count,
        |v| offsets[v] as usize,
        members,
        |v, out| {
            for ((d, &pe), &k) in out
                .iter_mut()
                .zip(p.vertex_edges.get(v))
                .zip(p.vertex_edge_locals(v))
            {
                *d = m.edge_child_edge(pe as usize, k as usize) as Index;
            }
        },
    );
}

/// The faces of each half of each parent edge: in every parent face of the edge, the child
/// face at the corner the half touches. `members` (and `locals`, when not empty: the half's
/// place in that child face) hold the halves' incidences, parent edge after parent edge.
fn fill_half_edge_faces(p: &Level, m: &ChildMap, members: &mut [Index], locals: &mut [LocalIndex]) {
    for_rows2(
        0..p.edge_count(),
        |e| 2 * p.edge_faces.offsets[e] as usize,
        members,
        locals,
        |e, out, loc| {
            let ev = p.edge_vertices[e];
            let count = p.edge_faces.count(e);
            for k in 0..2 {
                for (i, (pf, ein)) in p.edge_faces_at(e).enumerate() {
                    let n = p.face_vertices.count(pf);
                    // A degenerate edge's halves follow the edge's own order.
                    let child_of_edge = if ev[0] == ev[1] {
                        k
                    } else {
                        (p.face(pf)[ein] != ev[k]) as usize
                    };
                    let a = k * count + i;
                    out[a] = m.face_child_face(p, pf, wrap(ein + child_of_edge, n)) as Index;
                    if !loc.is_empty() {
                        // A half is edge `ein` of its child in a quad's split and in a
                        // triangle's four-way split; the first or last edge of a quad child
                        // of another face.
                        loc[a] = if n == 4 || m.split == Split::Triangles {
                            ein as LocalIndex
                        } else if child_of_edge == 1 {
                            3
                        } else {
                            0
                        };
                    }
                }
            }
        },
    );
}

/// Whether `p` (which has no holes) has no sharpness and nothing but default tags: a closed
/// smooth manifold mesh, the most common input, whose children are all smooth too.
fn is_plain(p: &Level) -> bool {
    let default_vertex = VertexTag::default();
    p.edge_tags.iter().all(|&t| t == EdgeTag::default())
        && p.vertex_tags.iter().all(|&t| t == default_vertex)
        && p.edge_sharpness.iter().all(|&s| s == crease::SMOOTH)
        && p.vertex_sharpness.iter().all(|&s| s == crease::SMOOTH)
}

/// The tags and sharpness [`child_edge_tags`] and [`child_vertex_tags`] give the children
/// of a plain level (see [`is_plain`]): every one the default, every sharpness zero. Set as
/// whole arrays, which fresh (zeroed) memory provides without writing a page.
fn plain_child_tags(c: &mut Level, m: &ChildMap) {
    let (ne, nv) = (m.child_edges(), c.vertex_count);
    c.edge_sharpness = vec![crease::SMOOTH; ne];
    c.edge_tags = vec![EdgeTag::default(); ne];
    c.vertex_tags = vec![VertexTag::default(); nv];
    c.vertex_sharpness = vec![crease::SMOOTH; nv];
}

/// Holes are inherited by the child faces (OpenSubdiv's `propagateComponentTags`); `holes`
/// says whether `p` has any.
fn child_face_holes(p: &Level, c: &mut Level, m: &ChildMap, holes: bool) {
    if !holes {
        c.face_holes = vec![false; c.face_count()];
        return;
    }
    c.face_holes = match m.split {
        Split::Quads => {
            let off = &p.face_vertices.offsets;
            let mut holes = vec![false; m.parent_corners];
            for_rows(
                0..p.face_count(),
                |f| off[f] as usize,
                &mut holes,
                |f, out| out.fill(p.face_holes[f]),
            );
            holes
        }
        Split::Triangles => rows::collect(4 * p.face_count(), |cf| p.face_holes[cf / 4]),
    };
}

/// The sharpness of half `k` (at the edge's end `k`) of parent edge `e`: decayed by the
/// creasing method (OpenSubdiv's `subdivideSharpnessValues`).
fn half_edge_sharpness(p: &Level, e: usize, k: usize, creasing: Crease) -> f32 {
    let tag = p.edge_tags[e];
    if tag.inf_sharp {
        return crease::INFINITE;
    }
    if !tag.semi_sharp {
        return crease::SMOOTH;
    }
    let ps = p.edge_sharpness[e];
    if creasing.is_uniform() {
        return crease::decrement(ps);
    }
    let pv = p.edge_vertices[e][k] as usize;
    let around: Vec<f32> = p
        .vertex_edges
        .get(pv)
        .iter()
        .map(|&x| p.edge_sharpness[x as usize])
        .collect();
    creasing.subdivide_edge_at_vertex(ps, &around)
}

/// The tag of half `k` of parent edge `e`: the parent's, no longer semi-sharp once its
/// sharpness has decayed.
#[inline]
fn half_edge_tag(p: &Level, e: usize, k: usize, creasing: Crease) -> EdgeTag {
    decayed(p.edge_tags[e], half_edge_sharpness(p, e, k, creasing))
}

/// A parent edge's tag on a half of sharpness `s`: no longer semi-sharp once it decayed.
#[inline]
fn decayed(mut tag: EdgeTag, s: f32) -> EdgeTag {
    if tag.semi_sharp && !tag.inf_sharp && !is_sharp(s) {
        tag.semi_sharp = false;
    }
    tag
}

/// Tags and sharpness of the child edges: inner edges are smooth, halves inherit from their
/// parent (OpenSubdiv's `propagateComponentTags` and `subdivideSharpnessValues`).
fn child_edge_tags(p: &Level, c: &mut Level, m: &ChildMap, creasing: Crease) {
    let inner = m.child_edges() - 2 * p.edge_count();
    let half = |ce: usize| ((ce - inner) / 2, (ce - inner) % 2);
    c.edge_sharpness = rows::collect(m.child_edges(), |ce| {
        if ce < inner {
            crease::SMOOTH
        } else {
            let (e, k) = half(ce);
            half_edge_sharpness(p, e, k, creasing)
        }
    });
    // The tags from the sharpness just decayed (not decayed again per tag).
    let sharpness = &c.edge_sharpness;
    c.edge_tags = rows::collect(m.child_edges(), |ce| {
        if ce < inner {
            EdgeTag::default()
        } else {
            decayed(p.edge_tags[half(ce).0], sharpness[ce])
        }
    });
}

/// The tag of child vertex `cv`: inherited from its parent vertex (sharpness decayed) or
/// edge, smooth for face children, with the rule reclassified where incident features
/// decayed.
pub(crate) fn child_vertex_tag(p: &Level, m: &ChildMap, creasing: Crease, cv: usize) -> VertexTag {
    let nv = p.vertex_count;
    let first_edge = m.first_edge_vertex();
    if cv < nv {
        let pt = p.vertex_tags[cv];
        let mut tag = pt;
        if tag.semi_sharp && !tag.inf_sharp && !is_sharp(child_vertex_sharpness(p, cv)) {
            tag.semi_sharp = false;
        }
        let decayed = pt.semi_sharp && !tag.semi_sharp;
        if pt.semi_sharp_edges || decayed {
            let (mut inf, mut semi) = (0, 0);
            // The child edges at the vertex's child: each parent edge's half at its end.
            for (&e, &k) in p.vertex_edges.get(cv).iter().zip(p.vertex_edge_locals(cv)) {
                let t = half_edge_tag(p, e as usize, k as usize, creasing);
                inf += t.inf_sharp as usize;
                semi += t.semi_sharp as usize;
            }
            tag.semi_sharp_edges = semi > 0;
            if !tag.semi_sharp && !tag.inf_sharp {
                tag.rule = vertex_rule(0.0, inf + semi);
            }
        }
        tag
    } else if cv < first_edge {
        VertexTag::default()
    } else {
        let e = cv - first_edge;
        let t = p.edge_tags[e];
        let mut tag = VertexTag {
            rule: if t.semi_sharp || t.inf_sharp {
                Rule::Crease
            } else {
                Rule::Smooth
            },
            boundary: t.boundary,
            non_manifold: t.non_manifold,
            semi_sharp: false,
            inf_sharp: false,
            semi_sharp_edges: t.semi_sharp,
            inf_sharp_edges: t.inf_sharp,
        };
        if t.semi_sharp {
            let count = (0..2)
                .filter(|&k| half_edge_tag(p, e, k, creasing).semi_sharp)
                .count();
            tag.semi_sharp_edges = count > 0;
            tag.rule = vertex_rule(0.0, count);
        }
        tag
    }
}

/// The sharpness of child vertex `cv`: a parent vertex's decayed by one, else smooth.
#[inline]
pub(crate) fn child_vertex_sharpness(p: &Level, cv: usize) -> f32 {
    if cv >= p.vertex_count {
        return crease::SMOOTH;
    }
    let tag = p.vertex_tags[cv];
    if tag.inf_sharp {
        crease::INFINITE
    } else if tag.semi_sharp {
        crease::decrement(p.vertex_sharpness[cv])
    } else {
        crease::SMOOTH
    }
}

/// Tags and sharpness of all child vertices.
fn child_vertex_tags(p: &Level, c: &mut Level, m: &ChildMap, creasing: Crease) {
    let n = c.vertex_count;
    c.vertex_tags = rows::collect(n, |cv| child_vertex_tag(p, m, creasing, cv));
    c.vertex_sharpness = rows::collect(n, |cv| child_vertex_sharpness(p, cv));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::refiner::split_of;
    use crate::subdiv::sdc::options::Scheme;
    use crate::subdiv::topo::build::base_level;
    use crate::subdiv::topo::descriptor::{EdgeCrease, TopologyDescriptor, VertexCorner};

    /// The local indices the quad split sets directly equal those found by searching the
    /// incidences, on a mesh with quads, a triangle, a pentagon, a boundary and a
    /// non-manifold edge.
    #[test]
    fn direct_local_indices_equal_searched_ones() {
        let faces: Vec<Vec<usize>> = vec![
            vec![0, 1, 5, 4],
            vec![1, 2, 6, 5],
            vec![2, 3, 7, 6],
            vec![4, 5, 9, 8],
            vec![5, 6, 10],
            vec![6, 7, 11, 10, 12],
            vec![5, 6, 13, 14],
            vec![0, 15, 15, 1],
        ];
        check_direct_local_indices(16, &faces, Scheme::Catmark);
    }

    /// Refines the mesh of `faces` (which has a non-manifold edge) three times under
    /// `scheme`, each level complete, and compares every level's local indices with the
    /// searched ones.
    fn check_direct_local_indices(vertex_count: usize, faces: &[Vec<usize>], scheme: Scheme) {
        let desc = TopologyDescriptor::from_faces(vertex_count, faces);
        let mut level = base_level(&desc, scheme, Options::default()).unwrap();
        assert!(level.edge_tags.iter().any(|t| t.non_manifold));
        for _ in 0..3 {
            let (child, _) = refine_level(&level, split_of(scheme), Options::default(), true);
            child.assert_local_indices_searched("child level");
            level = child;
        }
    }

    /// A plain level's children get the tags and sharpness the per-component rules give
    /// them, at every level of a closed smooth torus under both splits; a level with a
    /// boundary, a crease, a corner or a hole is not plain.
    #[test]
    fn plain_levels_get_the_tags_the_rules_give() {
        let (nu, nv) = (6, 5);
        let at = |i: usize, j: usize| (i % nu) * nv + j % nv;
        let mut quads = Vec::new();
        let mut triangles = Vec::new();
        for i in 0..nu {
            for j in 0..nv {
                let q = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
                quads.push(q.to_vec());
                triangles.push(vec![q[0], q[1], q[2]]);
                triangles.push(vec![q[0], q[2], q[3]]);
            }
        }
        let creasing = Crease::new(Options::default().creasing);
        for (faces, scheme) in [(quads, Scheme::Catmark), (triangles, Scheme::Loop)] {
            let desc = TopologyDescriptor::from_faces(nu * nv, &faces);
            let mut level = base_level(&desc, scheme, Options::default()).unwrap();
            let plain = |l: &Level| !l.face_holes.contains(&true) && is_plain(l);
            for _ in 0..3 {
                assert!(plain(&level));
                let (child, map) = refine_level(&level, split_of(scheme), Options::default(), true);
                let mut by_rules = child.clone();
                child_edge_tags(&level, &mut by_rules, &map, creasing);
                child_vertex_tags(&level, &mut by_rules, &map, creasing);
                assert_eq!(child.edge_tags, by_rules.edge_tags);
                assert_eq!(child.edge_sharpness, by_rules.edge_sharpness);
                assert_eq!(child.vertex_tags, by_rules.vertex_tags);
                assert_eq!(child.vertex_sharpness, by_rules.vertex_sharpness);
                assert_eq!(child.face_holes, vec![false; child.face_count()]);
                level = child;
            }
            let open = TopologyDescriptor::from_faces(nu * nv, &faces[1..]);
            let open = base_level(&open, scheme, Options::default()).unwrap();
            assert!(!plain(&open), "a boundary");
            for change in 0..3 {
                let mut d = desc.clone();
                match change {
                    0 => d.creases.push(EdgeCrease {
                        v0: at(0, 0),
                        v1: at(1, 0),
                        sharpness: 0.5,
                    }),
                    1 => d.corners.push(VertexCorner {
                        vertex: at(2, 2),
                        sharpness: 1.0,
                    }),
                    _ => d.holes.push(3),
                }
                let l = base_level(&d, scheme, Options::default()).unwrap();
                assert!(!plain(&l), "change {change}");
            }
        }
    }

    /// The same for the triangle split: triangles around a boundary, a fin on an edge (three
    /// faces: a non-manifold edge), a triangle with a degenerate edge and two faces joined
    /// only at a vertex.
    #[test]
    fn direct_triangle_local_indices_equal_searched_ones() {
        let faces: Vec<Vec<usize>> = vec![
            vec![0, 1, 4],
            vec![1, 5, 4],
            vec![1, 2, 5],
            vec![2, 6, 5],
            vec![2, 3, 6],
            vec![3, 7, 6],
            vec![1, 5, 8],
            vec![4, 5, 9],
            vec![0, 0, 10],
            vec![7, 11, 12],
        ];
        check_direct_local_indices(13, &faces, Scheme::Loop);
    }
}
