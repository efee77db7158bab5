//! One step of the sparse refinement Bfr's patch trees are built with
//! (`Far::TopologyRefiner::RefineAdaptive`): some faces of a level are selected, and the
//! next level holds their children and, around their vertices, the children of the faces
//! there (`Vtr::SparseSelector::selectFace`, `Refinement::markSparseChildComponentIndices`).
//! Here the faces around the selected faces' vertices are refined as a level of their own
//! (what the selected faces' children depend on, see [`refine_around`]), and the one tag
//! OpenSubdiv sets differently in a sparse level is then set as it does.

use crate::error::Result;
use crate::subdiv::eval::{refine_around, FaceOrder};
use crate::subdiv::refiner::Refiner;
use crate::subdiv::sdc::crease::Rule;
use crate::subdiv::sdc::options::{Options, Scheme};
use crate::subdiv::topo::Level;

/// Refines the faces `faces` of `level` (vertex data `pts`, `w` per vertex) once, with the
/// faces around their vertices, as Bfr does: a refiner whose level 1 holds the children of
/// `faces` first (in order, child `j` at corner `j`), with the rules of OpenSubdiv's sparse
/// level (see [`guess_incomplete_edge_rules`]), and its data.
pub(crate) fn refine_selected(
    level: &Level,
    pts: &[f64],
    w: usize,
    faces: &[usize],
    scheme_options: (Scheme, Options),
) -> Result<(Refiner, Vec<f64>)> {
    let (mut r, sub_pts, _) = refine_around(
        level,
        pts,
        w,
        faces,
        1,
        FaceOrder::SeedsFirst,
        scheme_options,
    )?;
    guess_incomplete_edge_rules(&mut r, faces.len());
    let p1 = r.interpolate(1, w, &sub_pts)?;
    Ok((r, p1))
}

/// Sets the rules of the child vertices of edges that a sparse refinement with base faces
/// `0..selected` of `r` selected creates incomplete, as OpenSubdiv's
/// `Vtr::Refinement::reclassifySemisharpVertices` does.
///
/// A semi-sharp edge that is no selected face's edge but ends at a selected vertex gets its
/// child vertex, and only the halves at its selected ends. OpenSubdiv does not count the
/// halves there: it takes such a vertex for a crease when a half it has is still semi-sharp,
/// else for a smooth vertex. The complete vertex counts both halves, and with one of them
/// semi-sharp is a dart. The halves differ only when their sharpness decays by different
/// amounts, i.e. under Chaikin creasing. The rule matters because the child point of such an
/// edge blends the crease and smooth masks by its rule (and its neighbours' limit depends on
/// it); Bfr's numbers follow OpenSubdiv's rule.
fn guess_incomplete_edge_rules(r: &mut Refiner, selected: usize) {
    let map = r.maps[0];
    let (parents, children) = r.levels.split_at_mut(1);
    let (base, child) = (&parents[0], &mut children[0]);
    let mut vertex_selected = vec![false; base.vertex_count];
    let mut edge_selected = vec![false; base.edge_count()];
    for f in 0..selected {
        for (&v, &e) in base.face(f).iter().zip(base.face_edges(f)) {
            vertex_selected[v as usize] = true;
            edge_selected[e as usize] = true;
        }
    }
    for (e, &selected_edge) in edge_selected.iter().enumerate() {
        let ends = base.edge_vertices[e];
        let made = ends.map(|v| vertex_selected[v as usize]);
        if selected_edge || !base.edge_tags[e].semi_sharp || !(made[0] || made[1]) {
            continue;
        }
        let semi = (0..2).any(|k| made[k] && child.edge_tags[map.edge_child_edge(e, k)].semi_sharp);
        let tag = &mut child.vertex_tags[map.edge_child_vertex(e)];
        tag.semi_sharp_edges = semi;
        tag.rule = if semi { Rule::Crease } else { Rule::Smooth };
    }
}
