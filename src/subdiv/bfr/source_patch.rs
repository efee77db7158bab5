//! The topology of an irregular patch's corners, as `Far::SourcePatch`: for each corner the
//! number of incident faces in its span, where the patch face lies among them, and whether
//! the corner is on a boundary, sharp or a dart. Irregular (Gregory) patch points are
//! computed from the rings of source points around each corner.

use crate::error::{Error, Result};
use crate::subdiv::bfr::span::{irregular_corner_spans, CornerSpan};
use crate::subdiv::bfr::tags::FarTag;
use crate::subdiv::sdc::crease::Rule;
use crate::subdiv::topo::{Index, Level};

/// One corner of a source patch (`Far::SourcePatch::Corner`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct SourceCorner {
    /// Faces in the corner's span (its valence within the span).
    pub num_faces: usize,
    /// Position of the patch face among them.
    pub patch_face: usize,
    /// The span is bounded (a boundary or inf-sharp edges cut the ring).
    pub boundary: bool,
    /// The corner is sharp (an inf-sharp corner of the limit surface).
    pub sharp: bool,
    /// The corner is a dart.
    pub dart: bool,
    /// Bookkeeping shared with the neighbouring corners, as in OpenSubdiv.
    pub shares_with_prev: bool,
    /// See `shares_with_prev`.
    pub shares_with_next: bool,
    /// An interior corner of valence 2.
    pub val2_interior: bool,
    /// Next to an interior corner of valence 2.
    pub val2_adjacent: bool,
}

/// A source patch (`Far::SourcePatch`): 3 or 4 corners and the sizes derived from them.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub(crate) struct SourcePatch {
    /// The corners (the first `num_corners` are used).
    pub corners: [SourceCorner; 4],
    /// 3 (triangle) or 4 (quad).
    pub num_corners: usize,
    /// Total distinct source points.
    pub num_source_points: usize,
    /// Largest corner valence.
    pub max_valence: usize,
    /// Largest ring size.
    pub max_ring_size: usize,
    /// Points in each corner's ring.
    pub ring_sizes: [usize; 4],
    /// Points each corner adds to the source points.
    pub local_ring_sizes: [usize; 4],
    /// Where each corner's local points start.
    pub local_ring_offsets: [usize; 4],
}

impl SourceCorner {
    /// Whether the corner's ring continues across the patch face's leading edge (towards
    /// the next corner): always for an interior corner, for a bounded span unless the patch
    /// face is the span's first face.
    fn crosses_leading_edge(&self) -> bool {
        !self.boundary || self.patch_face != 0
    }

    /// Whether the ring continues across the trailing edge (towards the previous corner).
    fn crosses_trailing_edge(&self) -> bool {
        !self.boundary || self.patch_face + 1 != self.num_faces
    }
}

impl SourcePatch {
    /// Derives the sharing between neighbouring corners' rings, the ring sizes and the
    /// numbering of the source points from the corners' `num_faces`, `patch_face`,
    /// `boundary`, `sharp` and `dart` (`Far::SourcePatch::Finalize`). The corners' own
    /// vertices are source points 0..size; each corner then adds the points of its ring
    /// not already contributed by its neighbours. False when the corners cannot describe a
    /// source patch (a face of other than 3 or 4 corners, or neighbours sharing more points
    /// than a ring has).
    pub fn finalize(&mut self, size: usize) -> bool {
        if size != 3 && size != 4 {
            return false;
        }
        let quad = size == 4;
        let q = quad as usize;
        self.num_corners = size;
        self.max_valence = 0;
        self.max_ring_size = 0;
        self.num_source_points = size;

        for c in 0..size {
            let c_prev = (c + 2 + q) % size;
            let c_next = (c + 1) % size;
            let val2 = |k: usize| self.corners[k].num_faces == 2 && !self.corners[k].boundary;
            let prev_val2 = val2(c_prev);
            let this_val2 = val2(c);
            let next_val2 = val2(c_next);
            let (p, n) = (self.corners[c_prev], self.corners[c_next]);

            let corner = &mut self.corners[c];
            corner.val2_interior = this_val2;
            corner.val2_adjacent = prev_val2 || next_val2;

            if corner.num_faces + corner.boundary as usize > 2 {
                // Triangles never share with the previous corner: the local ring points
                // of a triangle's corners cannot be ordered symmetrically.
                if corner.boundary {
                    corner.shares_with_prev = quad && corner.patch_face + 1 != corner.num_faces;
                    corner.shares_with_next = corner.patch_face != 0;
                } else if corner.dart {
                    // A neighbour lying on the dart's inf-sharp edge keeps its own points.
                    let prev_on_dart_edge = p.boundary && p.patch_face == 0;
                    let next_on_dart_edge = n.boundary && n.patch_face + 1 == n.num_faces;
                    corner.shares_with_prev = quad && !prev_on_dart_edge;
                    corner.shares_with_next = !next_on_dart_edge;
                } else {
                    corner.shares_with_prev = quad;
                    corner.shares_with_next = true;
                }
                let ring = corner.num_faces * (1 + q) + corner.boundary as usize;
                let shared = (size - 1)
                    + corner.shares_with_prev as usize
                    + corner.shares_with_next as usize;
                // A valence-2 interior neighbour repeats a point of this ring where the ring
                // wraps into the neighbour's second face. Far applies this unconditionally;
                // but a valence-2 dart's inf-sharp edge bounds this corner's span, and then
                // the ring stops at that edge and repeats nothing (Far's ring then names a
                // point past its source points; see `corner_ring_points`).
                let repeated = (prev_val2 && corner.crosses_trailing_edge()) as usize
                    + (next_val2 && quad && corner.crosses_leading_edge()) as usize;
                let Some(local) = ring.checked_sub(shared + repeated) else {
                    return false;
                };
                self.ring_sizes[c] = ring;
                self.local_ring_sizes[c] = local;
            } else {
                corner.shares_with_prev = false;
                corner.shares_with_next = false;
                if corner.num_faces == 1 {
                    self.ring_sizes[c] = size - 1;
                    self.local_ring_sizes[c] = 0;
                } else {
                    self.ring_sizes[c] = 2 * (1 + q);
                    self.local_ring_sizes[c] = q;
                }
            }
            let corner = self.corners[c];
            self.local_ring_offsets[c] = self.num_source_points;
            self.max_valence = self
                .max_valence
                .max(corner.num_faces + corner.boundary as usize);
            self.max_ring_size = self.max_ring_size.max(self.ring_sizes[c]);
            self.num_source_points += self.local_ring_sizes[c];
        }
        true
    }

    /// The source points of the one-ring of `corner` (`Far::SourcePatch::
    /// GetCornerRingPoints`), counter-clockwise and in the order Vtr gathers a ring: starting
    /// at the end of the leading edge of the first face of the span (for a boundary span,
    /// its leading boundary edge), two points per quad and one per triangle, plus the end
    /// of the trailing edge for a bounded span.
    pub fn corner_ring_points(&self, corner: usize) -> Vec<usize> {
        let n = self.num_corners;
        let quad = n == 4;
        let q = quad as usize;
        let c_next = (corner + 1) % n;
        let c_opp = (corner + 1 + q) % n;
        let c_prev = (corner + 2 + q) % n;
        let cs = &self.corners;

        // Assembled as if the patch face were the first of the span: the other corners of
        // the face, then points shared with the previous corner, the local points, and
        // points shared with the next corner.
        let mut ring = Vec::with_capacity(self.ring_sizes[corner]);
        ring.push(c_next);
        if quad {
            ring.push(c_opp);
        }
        ring.push(c_prev);
        if cs[c_prev].val2_interior && cs[corner].crosses_trailing_edge() {
            ring.push(if quad { c_opp } else { c_next });
        }
        if cs[corner].shares_with_prev {
            // Offsets start after the corners, so this never underflows.
            ring.push(
                (self.local_ring_offsets[c_prev] + self.local_ring_sizes[c_prev]).saturating_sub(1),
            );
        }
        let off = self.local_ring_offsets[corner];
        ring.extend(off..off + self.local_ring_sizes[corner]);
        if quad {
            if cs[corner].shares_with_next {
                ring.push(self.local_ring_offsets[c_next]);
            }
            if cs[c_next].val2_interior && cs[corner].crosses_leading_edge() {
                ring.push(c_opp);
            }
        } else if cs[corner].shares_with_next {
            if cs[c_next].val2_interior {
                ring.push(c_prev);
            } else if self.local_ring_sizes[c_next] == 0 {
                ring.push(self.local_ring_offsets[c_prev]);
            } else {
                ring.push(self.local_ring_offsets[c_next]);
            }
        }

        // Rotate so the ring starts at the first face of the span.
        // (An inconsistent patch, whose ring is shorter, is left unrotated: the caller
        // rejects it by the ring's size.)
        let pf = cs[corner].patch_face;
        if let Some(by) = ring.len().checked_sub((1 + q) * pf) {
            ring.rotate_left(by);
        }
        ring
    }
}

/// The level vertices of the ring of `v` over the faces of `span` (`Far::PatchBuilder`'s
/// `gatherRegularPartialRingAroundVertex`): per quad the ends of the leading edge and the
/// opposite vertex, per triangle the end of the leading edge, and the end of the last
/// trailing edge unless the span is periodic. Non-manifold vertices are crossed face to
/// face since their incident faces are not ordered.
/// `None` when the span does not lie among the vertex's faces.
fn partial_ring(level: &Level, v: usize, span: &CornerSpan) -> Option<Vec<Index>> {
    let manifold = !level.vertex_tags[v].non_manifold;
    let v_faces = level.vertex_faces.get(v);
    let v_in = level.vertex_face_locals(v);
    if span.num_faces > v_faces.len() || span.corner_in_span >= span.num_faces {
        return None;
    }
    let mut ring = Vec::new();
    let mut next_face = *v_faces.get(span.start_face)?;
    let mut v_in_next = *v_in.get(span.start_face)? as usize;
    for i in 0..span.num_faces {
        let this_face = next_face as usize;
        let at = v_in_next;
        let pts = level.face(this_face);
        let sz = pts.len();
        ring.push(pts[(at + 1) % sz]);
        if sz == 4 {
            ring.push(pts[(at + 2) % sz]);
        }
        if i + 1 == span.num_faces {
            if !span.periodic {
                ring.push(pts[(at + sz - 1) % sz]);
            }
        } else if manifold {
            let k = (span.start_face + i + 1) % v_faces.len();
            next_face = v_faces[k];
            v_in_next = v_in[k] as usize;
        } else {
            let e = level.face_edges(this_face)[(at + sz - 1) % sz];
            // A span crosses only edges of two faces.
            next_face = match *level.edge_faces.get(e as usize) {
                [a, b] if a as usize == this_face => b,
                [a, _] => a,
                _ => return None,
            };
            v_in_next = level
                .face_edges(next_face as usize)
                .iter()
                .position(|&x| x == e)
                .unwrap_or(0);
        }
    }
    Some(ring)
}

/// The level vertices of the whole ring of a manifold vertex (`Vtr::Level::
/// gatherQuadRegularRingAroundVertex` / `gatherTriRegularRingAroundVertex`).
fn full_ring(level: &Level, v: usize) -> Vec<Index> {
    let v_faces = level.vertex_faces.get(v);
    let v_in = level.vertex_face_locals(v);
    let boundary = level.vertex_edges.count(v) > v_faces.len();
    let mut ring = Vec::new();
    for (i, &f) in v_faces.iter().enumerate() {
        let pts = level.face(f as usize);
        let sz = pts.len();
        let at = v_in[i] as usize;
        ring.push(pts[(at + 1) % sz]);
        if sz == 4 {
            ring.push(pts[(at + 2) % sz]);
        }
        if boundary && i + 1 == v_faces.len() {
            ring.push(pts[(at + sz - 1) % sz]);
        }
    }
    ring
}

/// The source patch of an irregular patch face and the level vertex behind each of its
/// source points (`Far::PatchBuilder::assembleIrregularSourcePatch` followed by
/// `gatherIrregularSourcePoints`). `spans` come from
/// [`crate::subdiv::bfr::span::irregular_corner_spans`].
///
/// Far asserts (and otherwise writes out of bounds) when the rings of the level and of the
/// source patch disagree; here any such topology — which the span and source-patch rules
/// are not known to produce — is reported as [`Error::Unsupported`], as is a face of other
/// than 3 or 4 corners.
pub(crate) fn irregular_source_patch(
    level: &Level,
    face: usize,
    spans: &[CornerSpan],
) -> Result<(SourcePatch, Vec<Index>)> {
    let f_verts = level.face(face);
    let size = f_verts.len();
    let unsupported = |what: &str| {
        Error::Unsupported(format!(
            "irregular patch of face {face} (valences {:?}): {what}",
            f_verts
                .iter()
                .map(|&v| level.vertex_faces.count(v as usize))
                .collect::<Vec<_>>()
        ))
    };
    if !(3..=4).contains(&size) || spans.len() < size {
        return Err(unsupported("not a triangle or quad with a span per corner"));
    }
    let mut patch = SourcePatch::default();
    for (c, &v) in f_verts.iter().enumerate() {
        let v = v as usize;
        let vt = level.vertex_tags[v];
        let pc = &mut patch.corners[c];
        if spans[c].is_assigned() {
            pc.num_faces = spans[c].num_faces;
            pc.patch_face = spans[c].corner_in_span;
            pc.boundary = !spans[c].periodic;
        } else {
            let v_faces = level.vertex_faces.get(v);
            pc.num_faces = v_faces.len();
            pc.patch_face = v_faces
                .iter()
                .position(|&f| f as usize == face)
                .unwrap_or(0);
            pc.boundary = vt.boundary;
        }
        pc.sharp = spans[c].sharp;
        pc.dart = vt.rule == Rule::Dart && vt.inf_sharp_edges;
    }
    if !patch.finalize(size) {
        return Err(unsupported(
            "corners share more points than their rings hold",
        ));
    }

    // Each corner's level ring and source-point ring correspond point for point; points
    // shared by two rings are simply assigned twice.
    let mut points: Vec<Option<Index>> = vec![None; patch.num_source_points];
    for (c, &v) in f_verts.iter().enumerate() {
        let v = v as usize;
        let level_ring = if spans[c].is_assigned() {
            partial_ring(level, v, &spans[c]).ok_or_else(|| unsupported("span off the ring"))?
        } else {
            full_ring(level, v)
        };
        let patch_ring = patch.corner_ring_points(c);
        if patch_ring.len() != patch.ring_sizes[c] || patch_ring.len() != level_ring.len() {
            return Err(unsupported("corner ring sizes disagree"));
        }
        for (&p, &lv) in patch_ring.iter().zip(&level_ring) {
            *points
                .get_mut(p)
                .ok_or_else(|| unsupported("ring point past the source points"))? = Some(lv);
        }
    }
    let points = points
        .into_iter()
        .collect::<Option<Vec<Index>>>()
        .ok_or_else(|| unsupported("source point in no corner's ring"))?;
    Ok((patch, points))
}

/// How a Gregory patch's corner forms its two face points and edge points, from the corners'
/// regularity and where the patch face lies in each span (`GregoryConverter::Initialize`
/// and `GregoryTriConverter::Initialize`, shared by quads and triangles).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct FacePoints {
    /// The leading edge point lies on the span's boundary.
    pub ep_on_boundary: bool,
    /// The trailing edge point lies on the span's boundary.
    pub em_on_boundary: bool,
    /// The leading face point takes the regular (B-spline) rule.
    pub fp_regular: bool,
    /// The trailing face point takes the regular rule.
    pub fm_regular: bool,
    /// The leading face point copies the trailing one (no face across the boundary).
    pub fp_copied: bool,
    /// The trailing face point copies the leading one.
    pub fm_copied: bool,
}

/// The [`FacePoints`] of each corner: `regular[c]` whether corner `c` is regular, and for
/// its span whether it is bounded, where the patch face lies in it and how many faces it has.
pub(crate) fn face_points(
    regular: &[bool],
    boundary: &[bool],
    face_in_ring: &[usize],
    num_faces: &[usize],
) -> Vec<FacePoints> {
    let n = regular.len();
    (0..n)
        .map(|c| {
            let mut f = FacePoints {
                fp_regular: regular[c] && regular[(c + 1) % n],
                fm_regular: regular[c] && regular[(c + n - 1) % n],
                ..FacePoints::default()
            };
            if boundary[c] {
                f.ep_on_boundary = face_in_ring[c] == 0;
                f.em_on_boundary = face_in_ring[c] + 1 == num_faces[c];
                if num_faces[c] > 1 {
                    // A face point beside a boundary edge has no face across it: it equals
                    // the corner's other face point (copied unless regular).
                    if f.ep_on_boundary {
                        f.fp_regular = f.fm_regular;
                        f.fp_copied = !f.fp_regular;
                    }
                    if f.em_on_boundary {
                        f.fm_regular = f.fp_regular;
                        f.fm_copied = !f.fm_regular;
                    }
                } else {
                    f.fp_regular = true;
                    f.fm_regular = true;
                }
            }
            f
        })
        .collect()
}

/// The points of the irregular patch of `face` of `level` as sparse rows over the level's
/// vertices: its corner spans (`tags`: the face's corner tags), source patch, the patch
/// points from `convert` (a Gregory converter) and the source points mapped to their level
/// vertices.
pub(crate) fn irregular_patch_rows(
    level: &Level,
    face: usize,
    tags: &[FarTag],
    convert: impl Fn(&SourcePatch) -> Vec<Vec<(usize, f64)>>,
) -> Result<Vec<Vec<(Index, f64)>>> {
    let spans = irregular_corner_spans(level, face, tags);
    let (patch, points) = irregular_source_patch(level, face, &spans)?;
    Ok(rows_over_level(convert(&patch), &points))
}

/// Patch-point rows over source points re-expressed over the level vertices `points` (one per
/// source point); a vertex met twice has its weights summed, as Bfr's stencil accumulation does.
fn rows_over_level(rows: Vec<Vec<(usize, f64)>>, points: &[Index]) -> Vec<Vec<(Index, f64)>> {
    rows.into_iter()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::bfr::gregory::meshes::*;
    use crate::subdiv::bfr::span::irregular_corner_spans;
    use crate::subdiv::bfr::tags::face_tags;
    use crate::subdiv::{Options, TopologyDescriptor, VtxBoundaryInterpolation};
    use std::collections::BTreeSet;

    /// Checks every quad of `level`: the corners are source points 0..4, every pair of
    /// rings sharing a source point agrees on its level vertex, the source points are the
    /// vertices of the faces in the corners' spans, and the ring sizes are those of the
    /// spans. With `distinct` (a level where rings of different corners cannot wrap onto
    /// each other), each vertex is one source point, unless a valence-2 interior corner
    /// repeats one.
    fn check_level(level: &Level, distinct: bool) -> usize {
        let mut checked = 0;
        for f in 0..level.face_count() {
            let fv = level.face(f);
            if fv.len() != 4 {
                continue;
            }
            let tags = face_tags(level, f, 4, false);
            let spans = irregular_corner_spans(level, f, &tags);
            let (patch, points) = irregular_source_patch(level, f, &spans).unwrap();
            assert_eq!(points.len(), patch.num_source_points);
            let mut expected = BTreeSet::new();
            for c in 0..4 {
                assert_eq!(points[c], fv[c], "face {f} corner {c}");
                let v = fv[c] as usize;
                let level_ring = if spans[c].is_assigned() {
                    partial_ring(level, v, &spans[c]).unwrap()
                } else {
                    full_ring(level, v)
                };
                let ring = patch.corner_ring_points(c);
                assert_eq!(ring.len(), level_ring.len(), "face {f} corner {c}");
                for (&p, &lv) in ring.iter().zip(&level_ring) {
                    assert_eq!(points[p], lv, "face {f} corner {c} ring point {p}");
                }
                let faces = level.vertex_faces.get(v);
                let (start, n) = if spans[c].is_assigned() {
                    (spans[c].start_face, spans[c].num_faces)
                } else {
                    (0, faces.len())
                };
                for k in 0..n {
                    let g = faces[(start + k) % faces.len()] as usize;
                    expected.extend(level.face(g).iter().copied());
                }
                // The patch face is the span's `patch_face`-th face.
                assert_eq!(
                    faces[(start + patch.corners[c].patch_face) % faces.len()] as usize,
                    f
                );
            }
            let got: BTreeSet<Index> = points.iter().copied().collect();
            assert_eq!(got, expected, "face {f}");
            if distinct && !patch.corners[..4].iter().any(|c| c.val2_interior) {
                assert_eq!(got.len(), points.len(), "face {f}: repeated source point");
            }
            checked += 1;
        }
        checked
    }

    fn run(desc: &TopologyDescriptor, pos: &[f64], options: Options) -> usize {
        let (r, _) = refine(desc, pos, options, 2);
        // Adjacent valence-2 interior corners (the pillow's base faces) never become
        // patches: Far isolates them first. The pillow is too small for its rings to be
        // disjoint even at level 2.
        let pillow = desc.vertex_count == 4;
        (pillow as usize..=2)
            .map(|l| check_level(r.level(l).unwrap(), l == 2 && !pillow))
            .sum()
    }

    /// A face's source patch and the level vertices of its source points.
    fn source_patch_of(level: &Level, f: usize) -> (SourcePatch, Vec<Index>) {
        let tags = face_tags(level, f, 4, false);
        let spans = irregular_corner_spans(level, f, &tags);
        irregular_source_patch(level, f, &spans).unwrap()
    }

    #[test]
    fn a_valence_two_dart_bounds_the_rings_of_its_crease_neighbours() {
        // The pillow with one inf-sharp edge: its ends are valence-2 darts, and from level 1
        // on each dart's faces have a crease vertex (on the sharp edge) as a neighbouring
        // corner, whose span stops at the dart's edge (catmark_ngons_creased's octagon has
        // such a corner; Far's source patch there names a point past its source points).
        let (mut d, p) = pillow();
        sharpen_spokes(&mut d, &[1]);
        let (r, _) = refine(&d, &p, Options::default(), 3);
        let (mut next_side, mut prev_side) = (0, 0);
        for l in 1..=3 {
            let level = r.level(l).unwrap();
            // (Regular faces diagonal to a dart repeat the dart's neighbours.)
            check_level(level, false);
            for f in 0..level.face_count() {
                let (patch, points) = source_patch_of(level, f);
                let cs = &patch.corners;
                for c in 0..4 {
                    let v = level.face(f)[c] as usize;
                    if !(cs[c].val2_interior && cs[c].dart) {
                        continue;
                    }
                    let (prev, next) = (&cs[(c + 3) % 4], &cs[(c + 1) % 4]);
                    // The crease neighbour's span is the two faces on the dart's side of
                    // the sharp edge; its ring is that of a boundary vertex of 2 faces.
                    let crease = if next.boundary { next } else { prev };
                    assert!(crease.boundary && crease.num_faces == 2, "{patch:?}");
                    if next.boundary {
                        assert_eq!(next.patch_face, 1);
                        next_side += 1;
                    } else {
                        assert_eq!(prev.patch_face, 0);
                        prev_side += 1;
                    }
                    // Once the rings are disjoint elsewhere (level 3), every source point
                    // is a distinct vertex: no ring repeats a point across the sharp edge.
                    if l == 3 {
                        let distinct: BTreeSet<Index> = points.iter().copied().collect();
                        assert_eq!(distinct.len(), points.len(), "level {l} face {f} dart {v}");
                    }
                }
            }
        }
        assert!(next_side > 0 && prev_side > 0, "{next_side} {prev_side}");
    }

    #[test]
    fn source_points_are_the_span_vertices_and_shared_rings_agree() {
        let corners = Options {
            vtx_boundary: VtxBoundaryInterpolation::EdgeAndCorner,
            ..Options::default()
        };
        let mut n = 0;
        for (d, p) in [
            grid(3),
            disk(5, false),
            disk(3, false),
            disk(3, true),
            cube(),
            pillow(),
        ] {
            n += run(&d, &p, Options::default());
            n += run(&d, &p, corners);
        }
        // Inf-sharp features: a crease through vertex 0, a bent one, a dart, a corner.
        for spokes in [&[1usize, 4][..], &[1, 2], &[2], &[1, 2, 3]] {
            let (mut d, p) = disk(6, false);
            sharpen_spokes(&mut d, spokes);
            n += run(&d, &p, Options::default());
        }
        let (mut d, p) = disk(5, true);
        sharpen_vertex(&mut d, 0);
        sharpen_spokes(&mut d, &[3]);
        n += run(&d, &p, Options::default());
        assert!(n > 1000, "{n} faces checked");
    }

    #[test]
    fn inconsistent_corner_topology_is_an_error_not_a_panic() {
        let (d, p) = grid(3);
        let (r, _) = refine(&d, &p, Options::default(), 1);
        let level = r.level(1).unwrap();
        let tags = face_tags(level, 0, 4, false);
        let spans = irregular_corner_spans(level, 0, &tags);
        assert!(irregular_source_patch(level, 0, &spans).is_ok());
        // Too few spans; a span starting past the vertex's faces; one longer than the ring
        // (its ring then disagrees with the source patch's).
        assert!(irregular_source_patch(level, 0, &spans[..3]).is_err());
        let mut bad = spans.clone();
        bad[1] = CornerSpan {
            num_faces: 2,
            start_face: 9,
            ..CornerSpan::default()
        };
        assert!(irregular_source_patch(level, 0, &bad).is_err());
        bad[1] = CornerSpan {
            num_faces: 7,
            start_face: 0,
            corner_in_span: 6,
            ..CornerSpan::default()
        };
        assert!(irregular_source_patch(level, 0, &bad).is_err());
        // Not a triangle or quad.
        let d = TopologyDescriptor {
            vertex_count: 5,
            face_counts: vec![5],
            face_vertices: vec![0, 1, 2, 3, 4],
            ..Default::default()
        };
        let (r, _) = refine(&d, &[0.0; 15], Options::default(), 0);
        let level = r.level(0).unwrap();
        assert!(irregular_source_patch(level, 0, &[CornerSpan::default(); 5]).is_err());
        let mut patch = SourcePatch::default();
        assert!(!patch.finalize(5));
    }
}
