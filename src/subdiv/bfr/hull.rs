//! The control hull Bfr builds for an irregular face (`Bfr::IrregularPatchBuilder`): the
//! faces at the face's corners (its one-ring), with the sharpness Bfr gathers for them, as a
//! small mesh of its own whose face 0 is the face. Adaptive refinement then runs on this
//! hull, not on the whole mesh, so where the hull sees less than the mesh (sharpness of edges
//! away from the corners, which Chaikin creasing would average in) the surface is Bfr's.

use crate::subdiv::topo::descriptor::{EdgeCrease, TopologyDescriptor, VertexCorner};
use crate::subdiv::topo::{Index, Level};

/// The hull of `face` of `level` and its vertex data (`width` values per vertex): every face
/// incident to a corner of `face` (face 0 being `face`), the sharpness of `face`'s edges and
/// of the other edges at its corners (`gatherControlEdgeSharpness`), and the sharpness of its
/// corners (`gatherControlVertexSharpness`). The hull's outer edges are its boundary.
pub(crate) fn bfr_hull(
    level: &Level,
    pts: &[f64],
    width: usize,
    face: usize,
) -> (TopologyDescriptor, Vec<f64>) {
    let corners = level.face(face);
    let mut faces = vec![face];
    for &c in corners {
        for &g in level.vertex_faces.get(c as usize) {
            if !faces.contains(&(g as usize)) {
                faces.push(g as usize);
            }
        }
    }
    let mut map: Vec<(Index, usize)> = Vec::new();
    let mut desc = TopologyDescriptor::default();
    let mut out = Vec::new();
    let mut local = |x: Index, out: &mut Vec<f64>| -> usize {
        if let Some(&(_, id)) = map.iter().find(|(v, _)| *v == x) {
            return id;
        }
        let id = map.len();
        map.push((x, id));
        out.extend_from_slice(&pts[x as usize * width..(x as usize + 1) * width]);
        id
    };
    for &g in &faces {
        let fv = level.face(g);
        desc.face_counts.push(fv.len());
        for &x in fv {
            let id = local(x, &mut out);
            desc.face_vertices.push(id);
        }
    }
    desc.vertex_count = out.len() / width.max(1);
    let id_of = |x: Index| map.iter().find(|(v, _)| *v == x).map(|&(_, id)| id);
    let mut seen = Vec::new();
    for &c in corners {
        for &e in level.vertex_edges.get(c as usize) {
            let e = e as usize;
            let s = level.edge_sharpness[e];
            if s > 0.0 && !seen.contains(&e) && level.edge_faces.count(e) >= 2 {
                seen.push(e);
                let [a, b] = level.edge_vertices[e];
                if let (Some(v0), Some(v1)) = (id_of(a), id_of(b)) {
                    desc.creases.push(EdgeCrease {
                        v0,
                        v1,
                        sharpness: f64::from(s),
                    });
                }
            }
        }
        let s = level.vertex_sharpness[c as usize];
        if s > 0.0 {
            if let Some(vertex) = id_of(c) {
                if !desc.corners.iter().any(|k| k.vertex == vertex) {
                    desc.corners.push(VertexCorner {
                        vertex,
                        sharpness: f64::from(s),
                    });
                }
            }
        }
    }
    (desc, out)
}
