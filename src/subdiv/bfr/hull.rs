//! The control hull Bfr builds for an irregular face (`Bfr::IrregularPatchBuilder`), as a
//! small mesh of its own whose face 0 is the face. Adaptive refinement then runs on this
//! hull, not on the whole mesh, so where the hull sees less than the mesh (sharpness of edges
//! away from the corners, which Chaikin creasing would average in, or the faces of a
//! non-manifold vertex beyond the manifold piece the face lies in) the surface is Bfr's.
//!
//! Bfr describes each corner of the face by a `FaceVertex` (the faces around the corner's
//! vertex, connected across their shared edges) and keeps of it a `FaceVertexSubset`: all
//! faces for a manifold vertex, else only the faces reachable from the face across manifold
//! edges (`FaceVertex::GetVertexSubset`). The hull is the union of these subsets, its
//! vertices numbered along its perimeter corner after corner (`GatherControlVertexIndices`),
//! so a mesh vertex met twice on the perimeter (the two corners of a degenerate edge, say)
//! becomes two hull vertices.

use crate::subdiv::sdc::crease::{is_infinite, is_semi_sharp, is_sharp, INFINITE};
use crate::subdiv::sdc::options::VtxBoundaryInterpolation;
use crate::subdiv::topo::descriptor::{EdgeCrease, TopologyDescriptor, VertexCorner};
use crate::subdiv::topo::{Index, Level};

/// Bfr's `VertexTag` bits (for a whole corner, a subset of it, or several OR-ed together).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct CornerTag {
    pub boundary: bool,
    pub inf_sharp: bool,
    pub inf_sharp_edges: bool,
    pub inf_sharp_darts: bool,
    pub semi_sharp: bool,
    pub semi_sharp_edges: bool,
    pub uncommon_face_sizes: bool,
    pub irregular_face_sizes: bool,
    pub unordered: bool,
    pub non_manifold: bool,
    pub boundary_non_sharp: bool,
}

impl CornerTag {
    fn combine(&mut self, o: &CornerTag) {
        self.boundary |= o.boundary;
        self.inf_sharp |= o.inf_sharp;
        self.inf_sharp_edges |= o.inf_sharp_edges;
        self.inf_sharp_darts |= o.inf_sharp_darts;
        self.semi_sharp |= o.semi_sharp;
        self.semi_sharp_edges |= o.semi_sharp_edges;
        self.uncommon_face_sizes |= o.uncommon_face_sizes;
        self.irregular_face_sizes |= o.irregular_face_sizes;
        self.unordered |= o.unordered;
        self.non_manifold |= o.non_manifold;
        self.boundary_non_sharp |= o.boundary_non_sharp;
    }

    fn sharp_edges(&self) -> bool {
        self.inf_sharp_edges || self.semi_sharp_edges
    }
}

/// One corner of the base face as Bfr's `FaceVertex` sees it: the faces at its vertex (each
/// with its vertices rotated to start at the corner), the sharpness of each face's leading
/// edge (corner to the next vertex) and trailing edge (previous vertex to the corner), and
/// the face across each: `next` across the trailing edge, `prev` across the leading one.
#[derive(Debug, Clone)]
pub(crate) struct Corner {
    pub faces: Vec<Vec<Index>>,
    pub edge_sharpness: Vec<[f32; 2]>,
    next: Vec<Option<usize>>,
    prev: Vec<Option<usize>>,
    /// The base face's place among `faces`.
    pub face: usize,
    pub vertex_sharpness: f32,
    pub tag: CornerTag,
    reg_face_size: usize,
    exp_inf: bool,
    imp_inf: bool,
    imp_semi: bool,
}

/// The faces of a corner that contribute to the surface (`FaceVertexSubset`): `before` faces
/// reached from the base face through `prev`, `after` through `next`, `total` with the base
/// face, and its own tag (boundary and sharpness of the corner within the subset).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Subset {
    pub tag: CornerTag,
    pub before: usize,
    pub after: usize,
    pub total: usize,
    pub local_sharpness: f32,
}

impl Subset {
    fn new(tag: CornerTag) -> Subset {
        Subset {
            tag,
            before: 0,
            after: 0,
            total: 1,
            local_sharpness: 0.0,
        }
    }
}

/// An edge at a corner as `FaceVertex::ConnectUnOrderedFaces` builds them: one per distinct
/// far end vertex (a degenerate face-edge gets its own, non-manifold), with its state as
/// faces are added and the faces on either side (`prev_face` has it as trailing edge).
#[derive(Debug, Clone, Copy, Default)]
struct RingEdge {
    end: Index,
    boundary: bool,
    interior: bool,
    non_manifold: bool,
    trailing: bool,
    degenerate: bool,
    duplicate: bool,
    inf_sharp: bool,
    semi_sharp: bool,
    prev_face: usize,
    next_face: usize,
}

impl RingEdge {
    fn set_non_manifold(&mut self) {
        self.boundary = false;
        self.interior = false;
        self.non_manifold = true;
    }

    fn set_face(&mut self, f: usize, trailing: bool) {
        self.trailing = trailing;
        if trailing {
            self.prev_face = f;
        } else {
            self.next_face = f;
        }
    }

    /// `Edge::AddFace`: a second face using the edge the other way round makes it interior;
    /// the same direction twice, the same face twice, or a third face make it non-manifold.
    fn add_face(&mut self, f: usize, trailing: bool) {
        if self.boundary {
            let other = if self.trailing {
                self.prev_face
            } else {
                self.next_face
            };
            if trailing == self.trailing || f == other {
                self.set_non_manifold();
            } else {
                self.boundary = false;
                self.interior = true;
                self.set_face(f, trailing);
            }
        } else if self.interior {
            self.set_non_manifold();
        }
    }
}

impl Corner {
    /// The corner `corner` of `face` (`RefinerSurfaceFactory::populateFaceVertexDescriptor`
    /// then `FaceVertex::Finalize`, and `ConnectUnOrderedFaces` for a vertex Far tags
    /// non-manifold, whose faces Far leaves unordered).
    fn new(level: &Level, face: usize, corner: usize, reg_face_size: usize) -> Corner {
        let v = level.face(face)[corner] as usize;
        let vfaces = level.vertex_faces.get(v);
        let locals = level.vertex_face_locals(v);
        let mut faces = Vec::with_capacity(vfaces.len());
        let mut edge_sharpness = Vec::with_capacity(vfaces.len());
        for (&g, &k) in vfaces.iter().zip(locals) {
            let (fv, fe) = (level.face(g as usize), level.face_edges(g as usize));
            let (n, k) = (fv.len(), k as usize);
            faces.push((0..n).map(|i| fv[(k + i) % n]).collect::<Vec<_>>());
            edge_sharpness.push([
                level.edge_sharpness[fe[k] as usize],
                level.edge_sharpness[fe[(k + n - 1) % n] as usize],
            ]);
        }
        // The face's instance at this corner (a face may meet a vertex more than once).
        let at = vfaces
            .iter()
            .zip(locals)
            .position(|(&g, &k)| g as usize == face && k as usize == corner)
            .unwrap_or(0);
        let vtag = &level.vertex_tags[v];
        let vertex_sharpness = level.vertex_sharpness[v];
        let sizes_differ = faces.iter().any(|f| f.len() != faces[0].len());
        // Bfr's common face size is the base face's when all incident faces share a size.
        let common = if sizes_differ {
            0
        } else {
            level.face(face).len()
        };
        let nf = faces.len();
        let manifold = !vtag.non_manifold;
        let mut c = Corner {
            next: vec![None; nf],
            prev: vec![None; nf],
            faces,
            edge_sharpness,
            face: at,
            vertex_sharpness,
            tag: CornerTag {
                uncommon_face_sizes: sizes_differ,
                irregular_face_sizes: common != reg_face_size,
                inf_sharp: is_infinite(vertex_sharpness),
                semi_sharp: is_semi_sharp(vertex_sharpness),
                unordered: !manifold,
                ..CornerTag::default()
            },
            reg_face_size,
            exp_inf: is_infinite(vertex_sharpness),
            imp_inf: false,
            imp_semi: false,
        };
        if manifold {
            c.finalize_ordered(vtag.boundary);
        } else {
            c.connect_unordered();
        }
        c
    }

    fn size(&self, f: usize) -> usize {
        self.faces[f].len()
    }

    fn next(&self, f: usize) -> Option<usize> {
        self.next[f]
    }

    fn prev(&self, f: usize) -> Option<usize> {
        self.prev[f]
    }

    fn face_after(&self, step: usize) -> usize {
        (0..step).fold(self.face, |f, _| self.next[f].unwrap_or(f))
    }

    fn face_before(&self, step: usize) -> usize {
        (0..step).fold(self.face, |f, _| self.prev[f].unwrap_or(f))
    }

    /// The first face of a subset (`GetFaceFirst`).
    fn first(&self, s: &Subset) -> usize {
        self.face_before(s.before)
    }

    fn trailing_end(&self, f: usize) -> Index {
        *self.faces[f].last().unwrap_or(&0)
    }

    /// `finalizeOrderedTags`: Far's faces are in order around a manifold vertex; sharp
    /// interior edges, and boundaries counted as two inf-sharp edges, make it implicitly
    /// sharp when more than two meet.
    fn finalize_ordered(&mut self, boundary: bool) {
        let n = self.faces.len();
        for i in 0..n {
            self.next[i] = if i + 1 < n {
                Some(i + 1)
            } else if boundary {
                None
            } else {
                Some(0)
            };
            self.prev[i] = if i > 0 {
                Some(i - 1)
            } else if boundary {
                None
            } else {
                Some(n - 1)
            };
        }
        self.tag.boundary = boundary;
        self.tag.boundary_non_sharp = boundary;
        if boundary {
            self.tag.boundary_non_sharp = !is_infinite(self.edge_sharpness[0][0])
                || !is_infinite(self.edge_sharpness[n - 1][1]);
        }
        let (mut inf, mut semi) = (0, 0);
        for i in usize::from(boundary)..n {
            let s = self.edge_sharpness[i][0];
            if is_infinite(s) {
                inf += 1;
            } else if is_sharp(s) {
                semi += 1;
            }
        }
        self.tag.inf_sharp_edges = inf > 0;
        self.tag.semi_sharp_edges = semi > 0;
        self.tag.inf_sharp_darts = inf == 1 && !boundary;
        let inf_total = inf + 2 * usize::from(boundary);
        if inf_total > 2 {
            self.imp_inf = true;
        } else if inf_total + semi > 2 {
            self.imp_semi = true;
        }
        if !self.exp_inf && self.imp_inf {
            self.tag.inf_sharp = true;
            self.tag.semi_sharp = false;
        }
    }

    /// `ConnectUnOrderedFaces`: pairs the faces across the edges they share
    /// (`createUnOrderedEdges`, `markDuplicateEdges`, `assignUnOrderedFaceNeighbors`) and
    /// tags the corner from the edges found (`finalizeUnOrderedTags`).
    fn connect_unordered(&mut self) {
        let nf = self.faces.len();
        let corner = self.faces[self.face][0];
        let mut edges: Vec<RingEdge> = Vec::new();
        let mut fe_edge = vec![0usize; 2 * nf];
        for (fe, slot) in fe_edge.iter_mut().enumerate() {
            let (f, trailing) = (fe / 2, fe % 2 == 1);
            let end = if trailing {
                self.trailing_end(f)
            } else {
                self.faces[f][1]
            };
            let found = if end != corner {
                edges.iter().position(|e| !e.degenerate && e.end == end)
            } else {
                None
            };
            *slot = match found {
                Some(e) => {
                    edges[e].add_face(f, trailing);
                    e
                }
                None if end != corner => {
                    let mut e = RingEdge {
                        end,
                        boundary: true,
                        ..RingEdge::default()
                    };
                    e.set_face(f, trailing);
                    let s = self.edge_sharpness[f][usize::from(trailing)];
                    e.inf_sharp = is_infinite(s);
                    e.semi_sharp = is_semi_sharp(s);
                    edges.push(e);
                    edges.len() - 1
                }
                None => {
                    let mut e = RingEdge {
                        end,
                        degenerate: true,
                        ..RingEdge::default()
                    };
                    e.set_non_manifold();
                    edges.push(e);
                    edges.len() - 1
                }
            };
        }
        // An edge repeated within one face (the corner met again inside it, next to the same
        // neighbour) is not detected above from every corner (`markDuplicateEdges`).
        if self.faces.iter().any(|f| f.len() != 3) {
            for (f, fv) in self.faces.iter().enumerate() {
                let s = fv.len();
                let mut dup = [false; 2];
                if s == 4 {
                    if fv[2] == corner {
                        dup = [true, true];
                    }
                } else {
                    for j in 2..s.saturating_sub(2) {
                        if fv[j] == corner {
                            dup[0] |= fv[j - 1] == fv[1];
                            dup[1] |= fv[j + 1] == fv[s - 1];
                        }
                    }
                }
                for (t, &d) in dup.iter().enumerate() {
                    if d {
                        let e = &mut edges[fe_edge[2 * f + t]];
                        e.set_non_manifold();
                        e.duplicate = true;
                    }
                }
            }
        }
        for fe in 0..2 * nf {
            let e = &edges[fe_edge[fe]];
            let link = if e.non_manifold || e.boundary {
                None
            } else if fe % 2 == 1 {
                Some(e.next_face)
            } else {
                Some(e.prev_face)
            };
            if fe % 2 == 1 {
                self.next[fe / 2] = link;
            } else {
                self.prev[fe / 2] = link;
            }
        }
        let (mut non_manifold_edges, mut inf, mut semi, mut singular) = (0, 0, 0, 0);
        let (mut has_boundary, mut boundary_not_sharp) = (false, false);
        let (mut degenerate, mut duplicate) = (false, false);
        for e in &edges {
            if e.interior {
                inf += usize::from(e.inf_sharp);
                semi += usize::from(e.semi_sharp);
            } else if e.boundary {
                has_boundary = true;
                boundary_not_sharp |= !e.inf_sharp;
            } else {
                non_manifold_edges += 1;
                degenerate |= e.degenerate;
                duplicate |= e.duplicate;
            }
            singular += usize::from(e.non_manifold || e.boundary || e.inf_sharp);
        }
        // Two interior non-manifold edges with fins between them: a crease, not a corner.
        let non_manifold_crease = non_manifold_edges == 2
            && !degenerate
            && !duplicate
            && !has_boundary
            && nf > edges.len();
        // Without non-manifold edges: more edges than a disk or fan of the faces has, or
        // faces not all connected (two cones sharing their apex).
        let non_manifold = non_manifold_edges > 0
            || edges.len() as isize - nf as isize != isize::from(has_boundary)
            || self.connected_subset().total < nf;
        self.tag.non_manifold = non_manifold;
        self.tag.boundary = has_boundary;
        self.tag.boundary_non_sharp = boundary_not_sharp;
        self.tag.inf_sharp_edges = inf > 0;
        self.tag.semi_sharp_edges = semi > 0;
        self.tag.inf_sharp_darts = inf == 1 && !has_boundary;
        if singular > 2 || (non_manifold && !non_manifold_crease) {
            self.imp_inf = true;
        } else if singular + semi > 2 {
            self.imp_semi = true;
        }
        if !self.exp_inf && self.imp_inf {
            self.tag.inf_sharp = true;
            self.tag.semi_sharp = false;
        }
    }

    /// `findConnectedSubsetExtent`: the faces reached from the base face across manifold
    /// edges, a boundary unless they close around the vertex.
    fn connected_subset(&self) -> Subset {
        let mut s = Subset::new(self.tag);
        s.tag.non_manifold = false;
        let start = self.face;
        let mut f = self.next(start);
        while let Some(g) = f {
            if g == start {
                s.tag.boundary = false;
                return s;
            }
            s.after += 1;
            s.total += 1;
            f = self.next(g);
        }
        let mut f = self.prev(start);
        while let Some(g) = f {
            s.before += 1;
            s.total += 1;
            f = self.prev(g);
        }
        s.tag.boundary = true;
        s
    }

    /// `initCompleteSubset`: every face of a manifold vertex.
    fn complete_subset(&self) -> Subset {
        let n = self.faces.len();
        let mut s = Subset::new(self.tag);
        s.total = n;
        if !self.tag.boundary {
            s.after = n - 1;
        } else if !self.tag.unordered {
            s.before = self.face;
            s.after = n - 1 - self.face;
        } else {
            let mut f = self.next(self.face);
            while let Some(g) = f {
                s.after += 1;
                f = self.next(g);
            }
            s.before = n - 1 - s.after;
        }
        s
    }

    /// `SharpenSubset` with a sharpness: raises the subset's own vertex sharpness.
    fn sharpen_to(&self, s: &mut Subset, sharpness: f32) {
        if sharpness > s.local_sharpness {
            s.local_sharpness = sharpness;
            s.tag.inf_sharp = is_infinite(sharpness);
            s.tag.semi_sharp = is_semi_sharp(sharpness);
        }
    }

    /// `GetImplicitVertexSharpness`: infinite, or for a non-manifold crease the largest of
    /// the vertex's and its interior edges' sharpness.
    fn implicit_sharpness(&self) -> f32 {
        if self.imp_inf {
            return INFINITE;
        }
        (0..self.faces.len())
            .filter(|&i| self.prev(i).is_some())
            .fold(self.vertex_sharpness, |m, i| {
                m.max(self.edge_sharpness[i][0])
            })
    }

    /// `adjustSubsetTags`: a proper subset keeps only the irregular faces and sharp edges
    /// it holds; inf-sharp edges inside a boundary subset make its corner sharp.
    fn adjust_subset_tags(&self, s: &mut Subset) {
        if s.tag.boundary {
            s.tag.inf_sharp_darts = false;
        }
        if s.tag.inf_sharp {
            s.tag.semi_sharp = false;
        }
        if s.total < self.faces.len() || s.tag.boundary != self.tag.boundary {
            let subset_faces: Vec<usize> = {
                let mut f = self.first(s);
                let mut out = vec![f];
                for _ in 1..s.total {
                    f = self.next(f).unwrap_or(f);
                    out.push(f);
                }
                out
            };
            if s.tag.irregular_face_sizes {
                s.tag.irregular_face_sizes = !self.tag.uncommon_face_sizes
                    || subset_faces
                        .iter()
                        .any(|&f| self.size(f) != self.reg_face_size);
            }
            // The trailing edges inside the subset (all but the last face's on a boundary).
            let inner = &subset_faces[..s.total - usize::from(s.tag.boundary)];
            let inner = if s.total > 1 { inner } else { &[] };
            if s.tag.inf_sharp_edges {
                s.tag.inf_sharp_edges = inner
                    .iter()
                    .any(|&f| is_infinite(self.edge_sharpness[f][1]));
                if s.tag.inf_sharp_edges && s.tag.boundary {
                    s.tag.inf_sharp = true;
                    s.tag.semi_sharp = false;
                }
            }
            if s.tag.semi_sharp_edges {
                s.tag.semi_sharp_edges = inner
                    .iter()
                    .any(|&f| is_semi_sharp(self.edge_sharpness[f][1]));
            }
        }
    }

    /// `GetVertexSubset`.
    fn subset(&self) -> Subset {
        if !self.tag.non_manifold {
            return self.complete_subset();
        }
        let mut s = self.connected_subset();
        self.adjust_subset_tags(&mut s);
        if !s.tag.inf_sharp && (self.imp_inf || self.imp_semi) {
            self.sharpen_to(&mut s, self.implicit_sharpness());
        }
        s
    }
}

/// A face's corners and their subsets as `Bfr::FaceSurface::Initialize` leaves them, the
/// tags of all subsets combined.
#[derive(Debug, Clone)]
pub(crate) struct FaceSurface {
    pub corners: Vec<Corner>,
    pub subsets: Vec<Subset>,
    pub tag: CornerTag,
}

impl FaceSurface {
    /// `FaceSurface::isRegular`: no sharp edges, semi-sharp corners or irregular faces, and
    /// each corner of regular valence (one face where sharp, half the interior valence on a
    /// boundary). The evaluation does not need it: Far's tags on the hull find such a face a
    /// regular patch too (its sharp corners are explicit, its subsets' ends boundaries).
    #[cfg(test)]
    pub(crate) fn is_regular(&self, reg_face_size: usize) -> bool {
        let tag = &self.tag;
        if tag.sharp_edges() || tag.semi_sharp || tag.irregular_face_sizes {
            return false;
        }
        if !tag.boundary && tag.inf_sharp {
            return false;
        }
        let interior = if reg_face_size == 4 { 4 } else { 6 };
        self.subsets.iter().all(|s| {
            let want = if s.tag.inf_sharp {
                1
            } else if s.tag.boundary {
                interior / 2
            } else {
                interior
            };
            s.total == want
        })
    }
}

/// The `FaceSurface` of `face` of `level` under a scheme whose regular faces have
/// `reg_face_size` sides, with the mesh's vertex boundary interpolation `vtx_boundary`
/// (edge-and-corner sharpens a subset's corner where the whole vertex has one face).
pub(crate) fn face_surface(
    level: &Level,
    face: usize,
    reg_face_size: usize,
    vtx_boundary: VtxBoundaryInterpolation,
) -> FaceSurface {
    let n = level.face(face).len();
    let mut corners = Vec::with_capacity(n);
    let mut subsets = Vec::with_capacity(n);
    let mut tag = CornerTag::default();
    for k in 0..n {
        let c = Corner::new(level, face, k, reg_face_size);
        let mut s = c.subset();
        if s.tag.boundary
            && !s.tag.inf_sharp
            && vtx_boundary == VtxBoundaryInterpolation::EdgeAndCorner
            && c.faces.len() == 1
        {
            s.tag.inf_sharp = true;
            s.tag.semi_sharp = false;
        }
        tag.combine(&s.tag);
        corners.push(c);
        subsets.push(s);
    }
    FaceSurface {
        corners,
        subsets,
        tag,
    }
}

/// How much of the hull a corner contributes (`IrregularPatchBuilder::CornerHull`).
#[derive(Debug, Clone, Copy, Default)]
struct CornerHull {
    faces: usize,
    verts: isize,
    next_vert: usize,
    single_shared_vert: bool,
    single_shared_face: bool,
}

/// The hull of `face` of `level`, with the mesh vertex whose value each hull vertex takes, as
/// `IrregularPatchBuilder::Build` assembles it: face 0 is `face` (hull vertices 0..n its
/// corners), then each corner's subset faces other than the base face and the face across
/// the corner's trailing edge (the previous corner's), the corners' sharpness
/// (`gatherControlVertexSharpness`), the base face's edges and the interior edges of each
/// subset that are sharp (`gatherControlEdgeSharpness`). Where an interior corner of valence
/// two makes faces overlap, vertices are merged by mesh index, repeated faces dropped and the
/// base face's boundary edges made inf-sharp. `reg_face_size` and `vtx_boundary` as for
/// [`face_surface`].
pub(crate) fn bfr_hull_vertices(
    level: &Level,
    face: usize,
    reg_face_size: usize,
    vtx_boundary: VtxBoundaryInterpolation,
) -> (TopologyDescriptor, Vec<Index>) {
    let surf = face_surface(level, face, reg_face_size, vtx_boundary);
    assemble(level.face(face), &surf)
}

/// The hull's topology and the mesh vertex of each hull vertex.
fn assemble(base: &[Index], surf: &FaceSurface) -> (TopologyDescriptor, Vec<Index>) {
    let n = base.len();
    let (corners, subsets) = (&surf.corners, &surf.subsets);
    // `initializeControlHullInventory`.
    let mut hull = vec![CornerHull::default(); n];
    let mut num_verts = n;
    let (mut val2, mut val3_tri) = (0, 0);
    for k in 0..n {
        let (c, s, h) = (&corners[k], &subsets[k], &mut hull[k]);
        if s.after > 0 {
            let mut f = c.face_after(1);
            if s.tag.boundary {
                for _ in 1..s.after {
                    f = c.next(f).unwrap_or(f);
                    h.verts += c.size(f) as isize - 2;
                }
                h.faces = s.after - 1;
                h.verts += 1;
            } else if s.total == 3 && c.size(c.face_after(2)) == 3 {
                val3_tri += 1;
                if val3_tri == n {
                    h.single_shared_vert = true;
                    h.verts = 1;
                }
                h.faces = 1;
            } else if s.total > 2 {
                for _ in 2..s.total {
                    f = c.next(f).unwrap_or(f);
                    h.verts += c.size(f) as isize - 2;
                }
                h.faces = s.total - 2;
                h.verts -= 1;
            } else {
                val2 += 1;
                if val2 == n {
                    h.single_shared_face = true;
                    h.faces = 1;
                }
            }
        }
        if s.before > 0 {
            let mut f = c.first(s);
            for _ in 0..s.before {
                h.verts += c.size(f) as isize - 2;
                f = c.next(f).unwrap_or(f);
            }
            h.faces += s.before;
            h.verts -= 1;
        }
        h.next_vert = num_verts;
        num_verts = (num_verts as isize + h.verts) as usize;
    }
    let overlap = val2 > 0;

    // The faces each corner contributes, in the order Bfr visits them: faces after the base
    // face (from the second on), then those before it.
    let contributed = |k: usize| -> Vec<usize> {
        let (c, s) = (&corners[k], &subsets[k]);
        let mut out = Vec::new();
        if hull[k].single_shared_face {
            out.push(c.face_after(1));
            return out;
        }
        if s.after > 1 {
            let mut f = c.face_after(1);
            for _ in 1..s.after {
                f = c.next(f).unwrap_or(f);
                out.push(f);
            }
        }
        if s.before > 0 {
            let mut f = c.first(s);
            for _ in 0..s.before {
                out.push(f);
                f = c.next(f).unwrap_or(f);
            }
        }
        out
    };

    // Mesh vertex of each hull vertex (`GatherControlVertexIndices`), and for overlapping
    // faces the map from mesh vertex to hull vertex (`initializeControlVertexMap`).
    let mut verts: Vec<Index> = Vec::new();
    let mut map: Vec<(Index, usize)> = Vec::new();
    let local = |map: &Vec<(Index, usize)>, x: Index| -> usize {
        map.iter().find(|(v, _)| *v == x).map_or(0, |&(_, id)| id)
    };
    if overlap {
        let add = |verts: &mut Vec<Index>, map: &mut Vec<(Index, usize)>, x: Index| {
            if !map.iter().any(|(v, _)| *v == x) {
                map.push((x, verts.len()));
                verts.push(x);
            }
        };
        for (i, &x) in base.iter().enumerate() {
            add(&mut verts, &mut map, x);
            if verts.len() == i {
                verts.push(x);
            }
        }
        for k in 0..n {
            if hull[k].faces == 0 {
                continue;
            }
            for f in contributed(k) {
                for &x in &corners[k].faces[f][1..] {
                    add(&mut verts, &mut map, x);
                }
            }
        }
        num_verts = verts.len();
    } else {
        verts.extend_from_slice(base);
        for k in 0..n {
            let (c, s, h) = (&corners[k], &subsets[k], &hull[k]);
            if h.verts == 0 {
                continue;
            }
            if h.single_shared_vert {
                verts.push(c.faces[c.face_after(2)][1]);
                continue;
            }
            if s.after > 1 {
                let mut f = c.face_after(1);
                let count = s.after - 1;
                for j in 0..count {
                    f = c.next(f).unwrap_or(f);
                    let last = usize::from(j + 1 == count && !s.tag.boundary);
                    let m = c.size(f) - 2 - last;
                    verts.extend_from_slice(&c.faces[f][1..=m]);
                }
            }
            if s.after > 0 && s.tag.boundary {
                verts.push(c.trailing_end(c.face_after(s.after)));
            }
            if s.before > 0 {
                let mut f = c.first(s);
                for j in 0..s.before {
                    let last = usize::from(j + 1 == s.before);
                    let m = c.size(f) - 2 - last;
                    verts.extend_from_slice(&c.faces[f][1..=m]);
                    f = c.next(f).unwrap_or(f);
                }
            }
        }
    }

    // Faces (`gatherControlFaces`): along the perimeter, the last vertex of a corner's last
    // face being the next corner, and the perimeter wrapping to its start (hull vertex n).
    let wrap = |x: usize| if x == num_verts { n } else { x };
    let perimeter = |k: usize, size: usize, next: usize, last_face: bool| -> Vec<usize> {
        let mut fv = vec![k];
        fv.extend((1..size - 2).map(|i| next + i - 1));
        fv.push(wrap(next + size - 3));
        fv.push(if last_face {
            (k + 1) % n
        } else {
            wrap(next + size - 2)
        });
        fv
    };
    let mut faces: Vec<Vec<usize>> = vec![(0..n).collect()];
    for k in 0..n {
        let (c, s, h) = (&corners[k], &subsets[k], &hull[k]);
        if h.faces == 0 {
            continue;
        }
        let mapped = |f: usize| -> Vec<usize> {
            std::iter::once(k)
                .chain(c.faces[f][1..].iter().map(|&x| local(&map, x)))
                .collect()
        };
        if h.single_shared_face {
            let f = c.face_after(1);
            let mut fv = mapped(f);
            fv.truncate(n);
            faces.push(fv);
            continue;
        }
        let mut next = h.next_vert;
        if s.after > 1 {
            let mut f = c.face_after(2);
            let count = s.after - 1;
            for j in 0..count {
                let size = c.size(f);
                faces.push(if overlap {
                    mapped(f)
                } else if s.tag.boundary {
                    (0..size)
                        .map(|i| if i == 0 { k } else { next + i - 1 })
                        .collect()
                } else {
                    perimeter(k, size, next, j + 1 == count)
                });
                next += size - 2;
                f = c.next(f).unwrap_or(f);
            }
        }
        if s.after > 0 && s.tag.boundary {
            next += 1;
        }
        if s.before > 0 {
            let mut f = c.first(s);
            for j in 0..s.before {
                let size = c.size(f);
                faces.push(if overlap {
                    mapped(f)
                } else {
                    perimeter(k, size, next, j + 1 == s.before)
                });
                next += size - 2;
                f = c.next(f).unwrap_or(f);
            }
        }
    }

    // Corner sharpness (`gatherControlVertexSharpness`).
    let mut vertex_creases = Vec::new();
    if surf.tag.inf_sharp || surf.tag.semi_sharp {
        for (k, s) in subsets.iter().enumerate() {
            let sharpness = if s.tag.inf_sharp {
                INFINITE
            } else if s.tag.semi_sharp {
                if s.local_sharpness > 0.0 {
                    s.local_sharpness
                } else {
                    corners[k].vertex_sharpness
                }
            } else {
                continue;
            };
            vertex_creases.push(VertexCorner {
                vertex: k,
                sharpness: f64::from(sharpness),
            });
        }
    }

    // Edge sharpness (`gatherControlEdgeSharpness`): the base face's edge leaving each
    // corner where it is interior to the corner's subset, then the sharp trailing edges
    // inside each subset, their far ends found along the perimeter as the faces were.
    let mut creases: Vec<(usize, usize, f32)> = Vec::new();
    if surf.tag.sharp_edges() {
        for k in 0..n {
            let (c, s) = (&corners[k], &subsets[k]);
            if s.tag.sharp_edges() && (!s.tag.boundary || s.before > 0) {
                let sharpness = c.edge_sharpness[c.face][0];
                if is_sharp(sharpness) {
                    creases.push((k, (k + 1) % n, sharpness));
                }
            }
        }
        for k in 0..n {
            let (c, s, h) = (&corners[k], &subsets[k], &hull[k]);
            if !s.tag.sharp_edges() || h.faces == 0 {
                continue;
            }
            let end = |f: usize, next: usize| -> usize {
                if overlap {
                    local(&map, c.trailing_end(f))
                } else if next < num_verts {
                    next
                } else {
                    n
                }
            };
            let mut next = h.next_vert;
            if s.after > 1 {
                let mut f = c.face_after(1);
                for _ in 1..s.after {
                    let sharpness = c.edge_sharpness[f][1];
                    if is_sharp(sharpness) {
                        creases.push((k, end(f, next), sharpness));
                    }
                    f = c.next(f).unwrap_or(f);
                    next += c.size(f) - 2;
                }
            }
            if s.after > 0 && s.tag.boundary {
                next += 1;
            }
            if s.before > 0 {
                let mut f = c.first(s);
                for _ in 1..s.before {
                    next += c.size(f) - 2;
                    let sharpness = c.edge_sharpness[f][1];
                    if is_sharp(sharpness) {
                        creases.push((k, end(f, next), sharpness));
                    }
                    f = c.next(f).unwrap_or(f);
                }
            }
        }
    }

    if overlap {
        // `removeDuplicateControlFaces`: a face met from two corners is kept once.
        if faces.len() > 2 {
            let mut i = faces.len() - 1;
            while i > 1 {
                if (1..i).any(|j| same_face(&faces[i], &faces[j])) {
                    faces.remove(i);
                }
                i -= 1;
            }
        }
        // `sharpenBoundaryControlEdges`: a boundary edge of the base face stays sharp even
        // where the merged faces make it look interior.
        if surf.tag.boundary {
            for (k, s) in subsets.iter().enumerate() {
                if s.tag.boundary && s.before == 0 {
                    creases.push((k, (k + 1) % n, INFINITE));
                }
            }
        }
    }

    let mut desc = TopologyDescriptor {
        vertex_count: num_verts,
        ..TopologyDescriptor::default()
    };
    for f in &faces {
        desc.face_counts.push(f.len());
        desc.face_vertices.extend_from_slice(f);
    }
    // Far skips a crease whose vertices are not joined by an edge (with a warning).
    let is_edge = |a: usize, b: usize| {
        faces.iter().any(|f| {
            (0..f.len()).any(|i| {
                let (x, y) = (f[i], f[(i + 1) % f.len()]);
                (x, y) == (a, b) || (x, y) == (b, a)
            })
        })
    };
    for (v0, v1, sharpness) in creases {
        if v0 != v1 && is_edge(v0, v1) {
            desc.creases.push(EdgeCrease {
                v0,
                v1,
                sharpness: f64::from(sharpness),
            });
        }
    }
    desc.corners = vertex_creases;
    (desc, verts)
}

/// `doFacesMatch`: `b` is `a` turned (aligned at the first place `b` holds `a[0]`).
fn same_face(a: &[usize], b: &[usize]) -> bool {
    if a.len() != b.len() || a.is_empty() {
        return false;
    }
    match b.iter().position(|&x| x == a[0]) {
        Some(start) => (0..a.len()).all(|i| a[i] == b[(start + i) % a.len()]),
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::topo::build::base_level;
    use crate::subdiv::{EdgeCrease, Options, Scheme};

    fn mesh(vertex_count: usize, faces: &[&[usize]]) -> TopologyDescriptor {
        TopologyDescriptor {
            vertex_count,
            face_counts: faces.iter().map(|f| f.len()).collect(),
            face_vertices: faces.iter().flat_map(|f| f.iter().copied()).collect(),
            ..TopologyDescriptor::default()
        }
    }

    fn options(vtx_boundary: VtxBoundaryInterpolation) -> Options {
        Options {
            vtx_boundary,
            ..Options::default()
        }
    }

    fn hull_of(desc: &TopologyDescriptor, face: usize) -> (TopologyDescriptor, Vec<Index>) {
        let opts = options(VtxBoundaryInterpolation::EdgeOnly);
        let level = base_level(desc, Scheme::Catmark, opts).unwrap();
        bfr_hull_vertices(&level, face, 4, opts.vtx_boundary)
    }

    fn faces_of(desc: &TopologyDescriptor) -> Vec<Vec<usize>> {
        let mut at = 0;
        desc.face_counts
            .iter()
            .map(|&n| {
                at += n;
                desc.face_vertices[at - n..at].to_vec()
            })
            .collect()
    }

    /// Three fins of two quads each on a spine 0-1-2: fin i is [0, 1, 4+3i, 3+3i] and
    /// [1, 2, 5+3i, 4+3i]. Vertex 1 lies on an interior non-manifold crease (two non-manifold
    /// edges, more faces than edges, no boundary edge), vertices 0 and 2 are non-manifold with
    /// boundary edges.
    fn fins(sharp_spoke_in_fin1: Option<f64>) -> TopologyDescriptor {
        let mut faces: Vec<Vec<usize>> = Vec::new();
        for i in 0..3 {
            let (a, m, b) = (3 + 3 * i, 4 + 3 * i, 5 + 3 * i);
            faces.push(vec![0, 1, m, a]);
            faces.push(vec![1, 2, b, m]);
        }
        let refs: Vec<&[usize]> = faces.iter().map(|f| f.as_slice()).collect();
        let mut desc = mesh(12, &refs);
        if let Some(s) = sharp_spoke_in_fin1 {
            desc.creases.push(EdgeCrease {
                v0: 1,
                v1: 7,
                sharpness: s,
            });
        }
        desc
    }

    #[test]
    fn fin_hull_holds_only_its_own_fin() {
        let desc = fins(None);
        let opts = options(VtxBoundaryInterpolation::EdgeOnly);
        let level = base_level(&desc, Scheme::Catmark, opts).unwrap();
        let surf = face_surface(&level, 0, 4, opts.vtx_boundary);
        // Corner 1 (the crease vertex): the fin's two faces, bounded by the non-manifold
        // spine edges, not sharpened (Far leaves a non-manifold crease smooth, and Bfr finds
        // only two singular edges there).
        let s1 = surf.subsets[1];
        assert_eq!(
            (s1.total, s1.tag.boundary, s1.tag.inf_sharp),
            (2, true, false)
        );
        // Corner 0 (spine end): only face 0, inf-sharp (non-manifold with boundary edges).
        let s0 = surf.subsets[0];
        assert_eq!(
            (s0.total, s0.tag.boundary, s0.tag.inf_sharp),
            (1, true, true)
        );
        assert!(!surf.is_regular(4));

        let (hull, verts) = hull_of(&desc, 0);
        assert_eq!(hull.face_counts, vec![4, 4]);
        assert_eq!(hull.vertex_count, 6);
        let mut seen = verts.clone();
        seen.sort_unstable();
        assert_eq!(seen, vec![0, 1, 2, 3, 4, 5]);
        assert_eq!(&verts[..4], &[0, 1, 4, 3]);
        // Face 1 of the hull is mesh face 1, [1, 2, 5, 4].
        let f1: Vec<Index> = faces_of(&hull)[1].iter().map(|&x| verts[x]).collect();
        assert!(same_face(
            &f1.iter().map(|&x| x as usize).collect::<Vec<_>>(),
            &[1, 2, 5, 4]
        ));
        assert_eq!(hull.corners.len(), 1);
        assert_eq!(hull.corners[0].vertex, 0);
        assert!(hull.corners[0].sharpness >= f64::from(INFINITE));
        assert!(hull.creases.is_empty());
    }

    #[test]
    fn sharp_edge_of_another_fin_sharpens_the_crease_vertex() {
        // A semi-sharp spoke 1-7 in fin 1: three sharp edges meet at vertex 1, which makes it
        // implicitly semi-sharp with that sharpness (`GetImplicitVertexSharpness`), in fin 0's
        // hull too, though the spoke is not in it.
        let (hull, verts) = hull_of(&fins(Some(2.5)), 0);
        assert_eq!(hull.face_counts.len(), 2);
        assert!(!verts.contains(&7));
        let c1: Vec<_> = hull.corners.iter().filter(|c| c.vertex == 1).collect();
        assert_eq!(c1.len(), 1);
        assert!((c1[0].sharpness - 2.5).abs() < 1e-12);
        assert!(hull.creases.is_empty());
        // In fin 1 the spoke is inside the subset: its crease is kept.
        let (hull, verts) = hull_of(&fins(Some(2.5)), 2);
        let spokes: Vec<_> = hull
            .creases
            .iter()
            .filter(|c| {
                let mut e = [verts[c.v0], verts[c.v1]];
                e.sort_unstable();
                e == [1, 7]
            })
            .collect();
        assert_eq!(spokes.len(), 1);
        assert!((spokes[0].sharpness - 2.5).abs() < 1e-12);
    }

    #[test]
    fn bow_tie_hull_is_one_face_regular_only_with_sharp_corners() {
        // Two quads meeting at vertex 0 only.
        let desc = mesh(7, &[&[0, 1, 2, 3], &[0, 4, 5, 6]]);
        let (hull, verts) = hull_of(&desc, 0);
        assert_eq!(hull.face_counts, vec![4]);
        assert_eq!(verts, vec![0, 1, 2, 3]);
        assert_eq!(hull.corners.len(), 1);
        assert_eq!(hull.corners[0].vertex, 0);
        assert!(hull.corners[0].sharpness >= f64::from(INFINITE));
        for (vb, regular) in [
            (VtxBoundaryInterpolation::EdgeOnly, false),
            (VtxBoundaryInterpolation::EdgeAndCorner, true),
        ] {
            let level = base_level(&desc, Scheme::Catmark, options(vb)).unwrap();
            let surf = face_surface(&level, 0, 4, vb);
            assert_eq!(surf.subsets[0].total, 1);
            assert!(surf.subsets[0].tag.inf_sharp);
            assert_eq!(surf.is_regular(4), regular, "{vb:?}");
        }
    }

    #[test]
    fn degenerate_pole_hull_numbers_repeated_vertices_apart() {
        // Three quads [a(i+1), a(i), P, P] around a pole P = 0 (a0..a2 = 1..3), as in
        // catmark_nonman_quadpole: at each of the base face's two corners at P the subset is
        // the face and its neighbour across the one real edge there; the degenerate edges
        // bound it.
        let desc = mesh(4, &[&[2, 1, 0, 0], &[3, 2, 0, 0], &[1, 3, 0, 0]]);
        let (hull, verts) = hull_of(&desc, 0);
        // Perimeter numbering: a2 is met from both a1 and a0, P from both pole corners.
        assert_eq!(verts, vec![2, 1, 0, 0, 3, 3, 0, 0]);
        assert_eq!(hull.vertex_count, 8);
        assert_eq!(
            faces_of(&hull),
            vec![vec![0, 1, 2, 3], vec![1, 5, 6, 2], vec![3, 7, 4, 0]]
        );
        let mut sharp: Vec<usize> = hull.corners.iter().map(|c| c.vertex).collect();
        sharp.sort_unstable();
        assert_eq!(sharp, vec![2, 3]);
    }

    #[test]
    fn manifold_interior_face_hull_is_its_one_ring() {
        // 3x3 grid of quads; the centre face's hull is all nine faces on the 16 vertices.
        let mut faces = Vec::new();
        for j in 0..3 {
            for i in 0..3 {
                let v = j * 4 + i;
                faces.push(vec![v, v + 1, v + 5, v + 4]);
            }
        }
        let refs: Vec<&[usize]> = faces.iter().map(|f| f.as_slice()).collect();
        let desc = mesh(16, &refs);
        let (hull, verts) = hull_of(&desc, 4);
        assert_eq!(hull.face_counts.len(), 9);
        assert_eq!(hull.vertex_count, 16);
        let mut seen = verts.clone();
        seen.sort_unstable();
        assert_eq!(seen, (0..16).collect::<Vec<Index>>());
        // Every mesh face appears once, with its vertices in the mesh's order.
        for f in &faces {
            let n = faces_of(&hull)
                .iter()
                .filter(|h| {
                    let m: Vec<usize> = h.iter().map(|&x| verts[x] as usize).collect();
                    same_face(f, &m)
                })
                .count();
            assert_eq!(n, 1, "{f:?}");
        }
        assert!(hull.corners.is_empty() && hull.creases.is_empty());
    }
}
