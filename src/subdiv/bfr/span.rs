//! The span of faces around each corner of an irregular patch that contributes to the patch
//! (`Vtr::Level::VSpan` as `Far::PatchBuilder::GetIrregularPatchCornerSpans` assigns it):
//! the whole ring when the corner's neighbourhood is continuous, otherwise the faces between
//! the nearest singular edges (boundary, non-manifold or infinitely sharp) on either side of
//! the patch face.

use crate::subdiv::bfr::tags::FarTag;
use crate::subdiv::sdc::crease::Rule;
use crate::subdiv::topo::{Index, Level};

/// The faces around one corner of a patch face that the patch depends on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct CornerSpan {
    /// Faces in the span; 0 leaves the span unassigned, meaning the whole ring.
    pub num_faces: usize,
    /// Index (among the vertex's incident faces) of the first face of the span.
    pub start_face: usize,
    /// Position of the patch face within the span.
    pub corner_in_span: usize,
    /// The span closes around the vertex (no singular edge bounds it).
    pub periodic: bool,
    /// The corner is to be treated as an infinitely sharp corner.
    pub sharp: bool,
}

impl CornerSpan {
    /// Whether the span was identified (`VSpan::isAssigned`), rather than being the ring.
    pub fn is_assigned(&self) -> bool {
        self.num_faces > 0
    }
}

/// Whether an edge delimits a span: `getSingularEdgeMask(true)` selects boundary,
/// non-manifold and infinitely sharp edges (Bfr builds patches with
/// `approxInfSharpWithSmooth` off, so inf-sharp edges always cut the ring).
fn is_singular(level: &Level, e: Index) -> bool {
    let t = level.edge_tags[e as usize];
    t.boundary || t.non_manifold || t.inf_sharp
}

/// `identifyManifoldCornerSpan`: walks the ordered vertex-edges of a manifold corner from
/// the patch face's leading edge backwards (clockwise) and from its trailing edge forwards
/// until singular edges are met.
fn manifold_corner_span(level: &Level, face: usize, corner: usize) -> CornerSpan {
    let f_verts = level.face(face);
    let f_edges = level.face_edges(face);
    let v_edges = level.vertex_edges.get(f_verts[corner] as usize);
    let n = v_edges.len();
    let lead_start = v_edges
        .iter()
        .position(|&e| e == f_edges[corner])
        .unwrap_or(0);
    let trail_start = (lead_start + 1) % n;

    let mut span = CornerSpan {
        num_faces: 1,
        ..CornerSpan::default()
    };
    let mut lead = lead_start;
    while !is_singular(level, v_edges[lead]) {
        span.num_faces += 1;
        span.corner_in_span += 1;
        lead = (lead + n - 1) % n;
        if lead == trail_start {
            break;
        }
    }
    let mut trail = trail_start;
    if trail != lead {
        while !is_singular(level, v_edges[trail]) {
            span.num_faces += 1;
            trail = (trail + 1) % n;
            if trail == lead_start {
                break;
            }
        }
    }
    // The vertex-edge at index i is the leading edge of vertex-face i, so the leading edge
    // found names the first face of the span.
    span.start_face = lead;
    span
}

/// The face across edge `e` from `f` (the edge has exactly two faces where this is used).
fn opposite_face(level: &Level, e: Index, f: Index) -> Index {
    let faces = level.edge_faces.get(e as usize);
    if faces[0] == f {
        faces[1]
    } else {
        faces[0]
    }
}

/// `identifyNonManifoldCornerSpan`: the vertex-faces of a non-manifold vertex are not
/// ordered, so the span is found by crossing edges face to face from the patch face until
/// singular edges are met, then located among the vertex-faces by its first face and the
/// vertex's position in it.
fn non_manifold_corner_span(level: &Level, face: usize, corner: usize) -> CornerSpan {
    let f_edges = level.face_edges(face);
    let n0 = f_edges.len();
    let lead_start = f_edges[corner];
    let trail_start = f_edges[(corner + n0 - 1) % n0];

    let mut span = CornerSpan {
        num_faces: 1,
        ..CornerSpan::default()
    };
    let mut start_face = face as Index;
    let mut start_corner = corner;

    let mut f_lead = face as Index;
    let mut e_lead = lead_start;
    while !is_singular(level, e_lead) {
        span.num_faces += 1;
        span.corner_in_span += 1;
        f_lead = opposite_face(level, e_lead, f_lead);
        let edges = level.face_edges(f_lead as usize);
        let at = edges.iter().position(|&e| e == e_lead).unwrap_or(0);
        start_face = f_lead;
        start_corner = (at + 1) % edges.len();
        e_lead = edges[start_corner];
        if e_lead == trail_start {
            span.periodic = !is_singular(level, e_lead);
            break;
        }
    }

    let mut f_trail = face as Index;
    let mut e_trail = trail_start;
    if e_trail != e_lead {
        while !is_singular(level, e_trail) {
            span.num_faces += 1;
            f_trail = opposite_face(level, e_trail, f_trail);
            let edges = level.face_edges(f_trail as usize);
            let at = edges.iter().position(|&e| e == e_trail).unwrap_or(0);
            e_trail = edges[(at + edges.len() - 1) % edges.len()];
            if e_trail == lead_start {
                span.periodic = !is_singular(level, e_trail);
                break;
            }
        }
    }

    let v = level.face(face)[corner] as usize;
    let v_faces = level.vertex_faces.get(v);
    let v_in_faces = level.vertex_face_locals(v);
    span.start_face = (0..v_faces.len())
        .find(|&i| v_faces[i] == start_face && v_in_faces[i] as usize == start_corner)
        .unwrap_or(v_faces.len());
    // (Not found, the span is past the vertex's faces: the source patch reports it.)
    span
}

/// The number of faces in the span of `corner` of `face` at a manifold vertex
/// (`countManifoldCornerSpan` with `getSingularEdgeMask(true)`).
pub(crate) fn count_manifold_corner_span(level: &Level, face: usize, corner: usize) -> usize {
    manifold_corner_span(level, face, corner).num_faces
}

/// The number of faces in the span of `corner` of `face` at a non-manifold vertex
/// (`countNonManifoldCornerSpan` with `getSingularEdgeMask(true)`).
pub(crate) fn count_non_manifold_corner_span(level: &Level, face: usize, corner: usize) -> usize {
    non_manifold_corner_span(level, face, corner).num_faces
}

/// The spans of the corners of `face` (`PatchBuilder::GetIrregularPatchCornerSpans` with
/// Bfr's options: inf-sharp features honoured, smooth corners left smooth, no face-varying
/// channel). `tags` are the corners' vertex tags.
pub(crate) fn irregular_corner_spans(
    level: &Level,
    face: usize,
    tags: &[FarTag],
) -> Vec<CornerSpan> {
    (0..level.face(face).len())
        .map(|i| {
            let t = tags[i];
            // A dart's single inf-sharp edge does not cut its ring.
            let cut_by_inf_sharp = t.inf_sharp_edges && t.rule != Rule::Dart as u8;
            let mut span = if cut_by_inf_sharp || t.non_manifold {
                if t.non_manifold {
                    non_manifold_corner_span(level, face, i)
                } else {
                    manifold_corner_span(level, face, i)
                }
            } else {
                CornerSpan::default()
            };
            span.sharp = if t.corner {
                true
            } else if t.non_manifold {
                t.inf_sharp
            } else if cut_by_inf_sharp {
                // Inf-sharp edges make the span smooth only when they form a crease.
                !t.inf_sharp_crease
            } else {
                t.inf_sharp
            };
            span
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::bfr::gregory::meshes::*;
    use crate::subdiv::bfr::tags::face_tags;
    use crate::subdiv::{Options, TopologyDescriptor};

    fn base(desc: &TopologyDescriptor) -> crate::subdiv::Refiner {
        crate::subdiv::Refiner::try_new(desc, crate::subdiv::Scheme::Catmark, Options::default(), 1)
            .unwrap()
    }

    #[test]
    fn spans_stop_at_boundary_and_inf_sharp_edges() {
        // Six faces around vertex 0 (corner 0 of every face), inf-sharp spokes 1 and 3:
        // faces 0-1 lie between them, faces 2-5 on the other side.
        let (mut d, _) = disk(6, false);
        sharpen_spokes(&mut d, &[1, 3]);
        let r = base(&d);
        let level = r.level(0).unwrap();
        for (f, n, at) in [(0, 2, 0), (1, 2, 1), (2, 4, 0), (4, 4, 2), (5, 4, 3)] {
            assert_eq!(count_manifold_corner_span(level, f, 0), n, "face {f}");
            assert_eq!(count_non_manifold_corner_span(level, f, 0), n, "face {f}");
            let spans = irregular_corner_spans(level, f, &face_tags(level, f, 4, true));
            let s = spans[0];
            assert_eq!(
                (s.num_faces, s.corner_in_span, s.periodic, s.sharp),
                (n, at, false, false)
            );
            let faces = level.vertex_faces.get(0);
            assert_eq!(faces[(s.start_face + at) % faces.len()] as usize, f);
        }
        // Without sharp edges the ring is whole and left unassigned.
        let (d, _) = disk(6, false);
        let r = base(&d);
        let level = r.level(0).unwrap();
        let spans = irregular_corner_spans(level, 2, &face_tags(level, 2, 4, true));
        assert!(!spans[0].is_assigned() && !spans[0].sharp);
        assert_eq!(count_manifold_corner_span(level, 2, 0), 6);
    }

    #[test]
    fn non_manifold_spans_cross_faces_to_the_boundary() {
        // Two half-disks of 3 and 2 faces sharing only vertex 0 (a bow-tie).
        let (a, _) = disk(3, true);
        let (b, _) = disk(2, true);
        let shift = a.vertex_count - 1;
        let mut d = a.clone();
        d.vertex_count += b.vertex_count - 1;
        d.face_counts.extend(&b.face_counts);
        d.face_vertices.extend(
            b.face_vertices
                .iter()
                .map(|&v| if v == 0 { 0 } else { v + shift }),
        );
        let r = base(&d);
        let level = r.level(0).unwrap();
        assert!(level.vertex_tags[0].non_manifold);
        for (f, n) in [(0, 3), (1, 3), (2, 3), (3, 2), (4, 2)] {
            assert_eq!(count_non_manifold_corner_span(level, f, 0), n, "face {f}");
            let spans = irregular_corner_spans(level, f, &face_tags(level, f, 4, true));
            assert_eq!(spans[0].num_faces, n);
            assert!(!spans[0].periodic);
            // The span starts at the face whose leading edge is a boundary spoke.
            let first = level.vertex_faces.get(0)[spans[0].start_face] as usize;
            assert_eq!(first, if f < 3 { 0 } else { 3 });
        }
    }
}
