//! The vertex tags OpenSubdiv's adaptive refinement and patch building read (`Vtr::Level::
//! VTag`), derived from a level's topology and sharpness.
//!
//! OpenSubdiv computes the topological tags (`_xordinary`, `_corner`, `_infIrregular`,
//! `_infSharpCrease`) on the base level and lets child vertices inherit them from their
//! parent vertex, or set them from their parent edge or face. Those are inf-sharp and
//! topological properties that refinement does not change, so computing them afresh on any
//! level with the base-level formulas (`TopologyRefinerFactoryBase::
//! prepareComponentTagsAndSharpness`) gives the same tags; only `_incidIrregFace` is a
//! base-level tag (cleared in children), so it is computed on request.

use crate::subdiv::sdc::crease::{self, Rule};
use crate::subdiv::topo::Level;

/// The `Vtr::Level::VTag` bits of one vertex (or of several, OR-ed).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct FarTag {
    /// The `Sdc::Crease::Rule` as its bit (1 smooth, 2 dart, 4 crease, 8 corner); OR-ed
    /// tags hold several bits.
    pub rule: u8,
    /// On a boundary edge.
    pub boundary: bool,
    /// Non-manifold.
    pub non_manifold: bool,
    /// A topological corner (one face, two edges) that is infinitely sharp.
    pub corner: bool,
    /// Extraordinary valence for its kind (never for corners and non-manifold vertices).
    pub xordinary: bool,
    /// Semi-sharp vertex.
    pub semi_sharp: bool,
    /// Some incident edge semi-sharp.
    pub semi_sharp_edges: bool,
    /// Infinitely sharp vertex.
    pub inf_sharp: bool,
    /// Some incident edge infinitely sharp (boundaries included).
    pub inf_sharp_edges: bool,
    /// The inf-sharp features alone make the vertex a crease.
    pub inf_sharp_crease: bool,
    /// The inf-sharp features leave an irregular neighbourhood.
    pub inf_irregular: bool,
    /// Incident to a face of irregular size (base level only).
    pub incid_irreg_face: bool,
}

impl FarTag {
    /// Bitwise OR of tags (`VTag::BitwiseOr`), the composite tag of a face.
    pub fn or(tags: &[FarTag]) -> FarTag {
        let mut c = FarTag::default();
        for t in tags {
            c.rule |= t.rule;
            c.boundary |= t.boundary;
            c.non_manifold |= t.non_manifold;
            c.corner |= t.corner;
            c.xordinary |= t.xordinary;
            c.semi_sharp |= t.semi_sharp;
            c.semi_sharp_edges |= t.semi_sharp_edges;
            c.inf_sharp |= t.inf_sharp;
            c.inf_sharp_edges |= t.inf_sharp_edges;
            c.inf_sharp_crease |= t.inf_sharp_crease;
            c.inf_irregular |= t.inf_irregular;
            c.incid_irreg_face |= t.incid_irreg_face;
        }
        c
    }

    /// Whether the rule bits include `rule`.
    pub fn has_rule(&self, rule: Rule) -> bool {
        self.rule & rule as u8 != 0
    }
}

/// The tag of vertex `v` of `level` for a scheme whose regular face has `reg_face_size`
/// (4: Catmull–Clark, 3: Loop) vertices; `base` says whether `level` is the base level.
pub(crate) fn far_tag(level: &Level, v: usize, reg_face_size: usize, base: bool) -> FarTag {
    let vt = level.vertex_tags[v];
    let faces = level.vertex_faces.get(v);
    let edges = level.vertex_edges.get(v);
    let (reg_interior, reg_boundary) = if reg_face_size == 4 { (4, 2) } else { (6, 3) };
    let mut t = FarTag {
        rule: vt.rule as u8,
        boundary: vt.boundary,
        non_manifold: vt.non_manifold,
        semi_sharp: vt.semi_sharp,
        semi_sharp_edges: vt.semi_sharp_edges,
        inf_sharp: vt.inf_sharp,
        inf_sharp_edges: vt.inf_sharp_edges,
        ..FarTag::default()
    };
    t.corner = faces.len() == 1 && edges.len() == 2 && t.inf_sharp;
    t.xordinary = if t.non_manifold || t.corner {
        false
    } else if t.boundary {
        faces.len() != reg_boundary
    } else {
        faces.len() != reg_interior
    };
    let inf_edge = |i: usize| level.edge_tags[edges[i] as usize].inf_sharp;
    let inf_count = (0..edges.len()).filter(|&i| inf_edge(i)).count();
    t.inf_irregular = t.inf_sharp || t.inf_sharp_edges;
    if t.inf_sharp_edges {
        // The rule of the inf-sharp features alone (semi-sharp vertex sharpness ignored).
        let s = if t.inf_sharp {
            level.vertex_sharpness[v]
        } else {
            0.0
        };
        match crease::vertex_rule(s, inf_count) {
            Rule::Crease => {
                t.inf_sharp_crease = true;
                // A regular inf-crease runs along a regular manifold boundary or bisects a
                // regular interior neighbourhood.
                if !t.xordinary && !t.non_manifold {
                    t.inf_irregular = if t.boundary {
                        false
                    } else if reg_interior == 4 {
                        inf_edge(0) != inf_edge(2)
                    } else {
                        inf_edge(0) != inf_edge(3) || inf_edge(1) != inf_edge(4)
                    };
                }
            }
            // A regular set of inf-sharp corners: every edge sharp, not a smooth corner.
            Rule::Corner if inf_count == edges.len() && (edges.len() > 2 || t.inf_sharp) => {
                t.inf_irregular = false;
            }
            _ => {}
        }
    }
    if base {
        t.incid_irreg_face = faces
            .iter()
            .any(|&f| level.face_vertices.count(f as usize) != reg_face_size);
    }
    t
}

/// The tags of face `f`'s corners.
pub(crate) fn face_tags(level: &Level, f: usize, reg_face_size: usize, base: bool) -> Vec<FarTag> {
    level
        .face(f)
        .iter()
        .map(|&v| far_tag(level, v as usize, reg_face_size, base))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::subdiv::topo::build::base_level;
    use crate::subdiv::{Options, Scheme, TopologyDescriptor, VtxBoundaryInterpolation};

    fn grid(n: usize) -> TopologyDescriptor {
        let mut counts = Vec::new();
        let mut idx = Vec::new();
        for j in 0..n {
            for i in 0..n {
                let v = j * (n + 1) + i;
                counts.push(4);
                idx.extend([v, v + 1, v + 2 + n, v + 1 + n]);
            }
        }
        TopologyDescriptor {
            vertex_count: (n + 1) * (n + 1),
            face_counts: counts,
            face_vertices: idx,
            ..Default::default()
        }
    }

    #[test]
    fn grid_tags_follow_opensubdiv_definitions() {
        let options = Options {
            vtx_boundary: VtxBoundaryInterpolation::EdgeAndCorner,
            ..Options::default()
        };
        let level = base_level(&grid(3), Scheme::Catmark, options).unwrap();
        // Interior vertex (1,1): valence 4, regular; boundary edge vertex (1,0): valence 2,
        // regular boundary crease; corner (0,0): one face, sharpened by edge-and-corner.
        let interior = far_tag(&level, 5, 4, true);
        assert!(!interior.xordinary && !interior.inf_irregular && !interior.boundary);
        assert_eq!(interior.rule, Rule::Smooth as u8);
        let edge = far_tag(&level, 1, 4, true);
        assert!(edge.boundary && edge.inf_sharp_crease && !edge.inf_irregular);
        assert!(!edge.xordinary);
        let corner = far_tag(&level, 0, 4, true);
        assert!(corner.corner && !corner.xordinary && !corner.inf_irregular);
        assert_eq!(corner.rule, Rule::Corner as u8);
        let c = FarTag::or(&[interior, edge, corner]);
        assert!(c.has_rule(Rule::Smooth) && c.has_rule(Rule::Corner) && c.boundary);
        // With edge-only boundaries the corner is a smooth corner: a crease of valence 1,
        // extraordinary for a boundary (regular boundary valence 2), not a sharp corner.
        let level = base_level(&grid(3), Scheme::Catmark, Options::default()).unwrap();
        let smooth = far_tag(&level, 0, 4, true);
        assert!(!smooth.corner && smooth.xordinary && smooth.inf_irregular);
        assert_eq!(smooth.rule, Rule::Crease as u8);
    }

    #[test]
    fn an_inf_sharp_crease_bisecting_a_regular_vertex_is_regular_and_a_bent_one_is_not() {
        let mut d = grid(2);
        // Straight crease through vertex 4 (centre): edges 3-4 and 4-5.
        d.creases = vec![
            crate::subdiv::EdgeCrease {
                v0: 3,
                v1: 4,
                sharpness: 10.0,
            },
            crate::subdiv::EdgeCrease {
                v0: 4,
                v1: 5,
                sharpness: 10.0,
            },
        ];
        let level = base_level(&d, Scheme::Catmark, Options::default()).unwrap();
        let t = far_tag(&level, 4, 4, true);
        assert!(t.inf_sharp_crease && !t.inf_irregular && !t.xordinary);
        // Bent crease: 1-4 and 4-5 meet at a right angle.
        d.creases[0].v0 = 1;
        let level = base_level(&d, Scheme::Catmark, Options::default()).unwrap();
        let t = far_tag(&level, 4, 4, true);
        assert!(t.inf_sharp_crease && t.inf_irregular);
    }
}
