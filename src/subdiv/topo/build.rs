//! Validation of a [`TopologyDescriptor`] and construction of the base level with its tags
//! (OpenSubdiv's `TopologyRefinerFactory`): user creases and corners, holes, and the implicit
//! sharpening of boundary and non-manifold features.

use std::collections::HashMap;

use super::descriptor::TopologyDescriptor;
use super::level::{Index, Level, Relation, MAX_FACE_SIZE};
use crate::error::{Error, Result};
use crate::subdiv::rows;
use crate::subdiv::sdc::crease::{self, is_infinite, is_semi_sharp, is_sharp};
use crate::subdiv::sdc::options::{Options, Scheme, VtxBoundaryInterpolation};

/// The largest vertex, face or corner count a level may have (indices are 32-bit).
pub const MAX_ELEMENTS: usize = (u32::MAX - 1) as usize;

/// Rounds a user sharpness to `f32` as OpenSubdiv stores it, rejecting NaN and negatives.
fn sharpness(what: &'static str, index: usize, value: f64) -> Result<f32> {
    if value.is_nan() || value < 0.0 {
        return Err(Error::InvalidSharpness { what, index, value });
    }
    Ok(value as f32)
}

/// Copies one face's indices, reversing clockwise faces as OpenSubdiv reads them
/// (`v0, vn-1, ..., v1`); applied twice it restores the input order.
pub fn wind(src: &[usize], left_handed: bool, dst: &mut [Index]) {
    let n = src.len();
    dst[0] = src[0] as Index;
    for j in 1..n {
        dst[j] = src[if left_handed { n - j } else { j }] as Index;
    }
}

/// Validates `desc` and builds the tagged base level.
pub fn base_level(desc: &TopologyDescriptor, scheme: Scheme, options: Options) -> Result<Level> {
    let nv = desc.vertex_count;
    let nf = desc.face_counts.len();
    if nv > MAX_ELEMENTS || nf > MAX_ELEMENTS {
        return Err(Error::SizeOverflow { what: "mesh" });
    }
    let mut total = 0usize;
    for (f, &n) in desc.face_counts.iter().enumerate() {
        if n < 3 {
            return Err(Error::FaceTooSmall { face: f, size: n });
        }
        // Positions within a face are 16-bit, as in OpenSubdiv.
        if n > MAX_FACE_SIZE {
            return Err(Error::SizeOverflow {
                what: "a face of more than 65535 vertices",
            });
        }
        if scheme == Scheme::Loop && n != 3 {
            return Err(Error::NonTriangleFace {
                scheme: "loop",
                face: f,
                size: n,
            });
        }
        total = total
            .checked_add(n)
            .filter(|&t| t <= MAX_ELEMENTS)
            .ok_or(Error::SizeOverflow {
                what: "face vertices",
            })?;
    }
    if desc.face_vertices.len() != total {
        return Err(Error::CountMismatch {
            what: "face vertex indices",
            expected: total,
            found: desc.face_vertices.len(),
        });
    }
    let mut level = Level {
        vertex_count: nv,
        face_vertices: Relation::with_counts(desc.face_counts.iter().copied()),
        ..Level::default()
    };
    // Vertex range and repeats, face by face; a per-vertex stamp keeps this linear.
    let mut stamp = vec![u32::MAX; nv];
    let mut start = 0usize;
    for (f, &n) in desc.face_counts.iter().enumerate() {
        let src = &desc.face_vertices[start..start + n];
        let (mut distinct, mut repeated) = (0usize, None);
        for (corner, &v) in src.iter().enumerate() {
            if v >= nv {
                return Err(Error::FaceVertexOutOfRange {
                    face: f,
                    corner,
                    vertex: v,
                    vertex_count: nv,
                });
            }
            if stamp[v] == f as u32 {
                repeated.get_or_insert(v);
            } else {
                stamp[v] = f as u32;
                distinct += 1;
            }
        }
        // Unless allowed, a vertex may repeat only next to itself (a degenerate edge, which
        // OpenSubdiv refines as non-manifold): then the runs of equal vertices are the
        // distinct ones.
        if let Some(v) = repeated {
            let runs = (0..n).filter(|&j| src[j] != src[(j + n - 1) % n]).count();
            if runs != distinct && distinct > 1 && !desc.allow_repeated_vertices {
                return Err(Error::RepeatedFaceVertex { face: f, vertex: v });
            }
        }
        wind(src, desc.left_handed, level.face_vertices.get_mut(f));
        start += n;
    }
    for (i, &h) in desc.holes.iter().enumerate() {
        if h >= nf {
            return Err(Error::HoleOutOfRange {
                index: i,
                face: h,
                face_count: nf,
            });
        }
    }
    for (i, c) in desc.corners.iter().enumerate() {
        if c.vertex >= nv {
            return Err(Error::IndexOutOfRange {
                index: c.vertex,
                len: nv,
            });
        }
        sharpness("corner", i, c.sharpness)?;
    }
    for (i, c) in desc.creases.iter().enumerate() {
        sharpness("crease", i, c.sharpness)?;
        if c.v0 >= nv || c.v1 >= nv {
            return Err(Error::CreaseNotAnEdge {
                crease: i,
                v0: c.v0,
                v1: c.v1,
            });
        }
    }
    super::fvar_check::check_channels(desc, total)?;

    level.complete_from_face_vertices();
    for (i, c) in desc.creases.iter().enumerate() {
        let e = level
            .find_edge(c.v0 as Index, c.v1 as Index)
            .ok_or(Error::CreaseNotAnEdge {
                crease: i,
                v0: c.v0,
                v1: c.v1,
            })?;
        level.edge_sharpness[e] = c.sharpness as f32;
    }
    for c in &desc.corners {
        level.vertex_sharpness[c.vertex] = c.sharpness as f32;
    }
    for &h in &desc.holes {
        level.face_holes[h] = true;
    }
    apply_boundary_tags(&mut level, scheme, options);
    Ok(level)
}

/// The faces `faces` of `parent` as a base level of their own, for refining a piece of a
/// level on its own: vertices numbered by first use (returned, as `parent`'s vertices) and
/// each of `parent`'s edges kept as it is, even where two join the same vertices (a
/// refined Loop level has such pairs; rebuilding the piece from its face-vertices would
/// merge them into one non-manifold edge). Holes and the sharpness of vertices and of
/// edges with two or more faces in `parent` are kept; the edges the piece cuts off become
/// its boundary, tagged as a base level's.
pub(crate) fn sub_level(
    parent: &Level,
    faces: &[usize],
    scheme: Scheme,
    options: Options,
) -> (Level, Vec<Index>) {
    let mut vertex_id: HashMap<Index, Index> = HashMap::new();
    let mut edge_id: HashMap<Index, Index> = HashMap::new();
    let (mut vertices, mut edges) = (Vec::new(), Vec::new());
    let mut level = Level {
        face_vertices: Relation::with_counts(faces.iter().map(|&g| parent.face(g).len())),
        ..Level::default()
    };
    let mut face_edges = Vec::with_capacity(level.face_vertex_total());
    // Each edge is oriented as the first face of the piece using it runs, as the rebuilt
    // piece's would be.
    let mut edge_vertices = Vec::new();
    for (k, &g) in faces.iter().enumerate() {
        let fv = level.face_vertices.get_mut(k);
        for (d, &x) in fv.iter_mut().zip(parent.face(g)) {
            *d = *vertex_id.entry(x).or_insert_with(|| {
                vertices.push(x);
                (vertices.len() - 1) as Index
            });
        }
        let n = fv.len();
        for (j, &e) in parent.face_edges(g).iter().enumerate() {
            face_edges.push(*edge_id.entry(e).or_insert_with(|| {
                edges.push(e);
                edge_vertices.push([fv[j], fv[(j + 1) % n]]);
                (edges.len() - 1) as Index
            }));
        }
    }
    level.vertex_count = vertices.len();
    level.face_edges = face_edges;
    level.edge_vertices = edge_vertices;
    level.complete_from_face_edges();
    for (k, &e) in edges.iter().enumerate() {
        if parent.edge_faces.count(e as usize) >= 2 {
            level.edge_sharpness[k] = parent.edge_sharpness[e as usize];
        }
    }
    for (k, &x) in vertices.iter().enumerate() {
        level.vertex_sharpness[k] = parent.vertex_sharpness[x as usize];
    }
    for (k, &g) in faces.iter().enumerate() {
        level.face_holes[k] = parent.face_holes[g];
    }
    apply_boundary_tags(&mut level, scheme, options);
    (level, vertices)
}

/// Sharpens boundary and non-manifold features and derives the base tags and rules
/// (OpenSubdiv's `prepareComponentTagsAndSharpness`).
fn apply_boundary_tags(level: &mut Level, scheme: Scheme, options: Options) {
    // With no boundary interpolation the faces at a smooth boundary leave the surface; the
    // bilinear scheme has no neighbourhood, so it keeps them.
    if options.vtx_boundary == VtxBoundaryInterpolation::None && scheme != Scheme::Bilinear {
        for v in 0..level.vertex_count {
            let edges = level.vertex_edges.get(v);
            if edges.len() == level.vertex_faces.count(v) && !level.vertex_tags[v].non_manifold {
                continue;
            }
            let exclude = edges.iter().any(|&e| {
                level.edge_faces.count(e as usize) == 1
                    && !is_infinite(level.edge_sharpness[e as usize])
            });
            if exclude {
                for i in 0..level.vertex_faces.count(v) {
                    let f = level.vertex_faces.get(v)[i] as usize;
                    level.face_holes[f] = true;
                }
            }
        }
    }
    // Edges, then vertices (which read the edges' tags), by parallel tasks; each array is
    // taken out of the level while the level is read.
    let mut edge_tags = std::mem::take(&mut level.edge_tags);
    let mut edge_sharpness = std::mem::take(&mut level.edge_sharpness);
    let lv: &Level = level;
    rows::for_each2(&mut edge_tags, &mut edge_sharpness, |e, tag, s| {
        tag.boundary = lv.edge_faces.count(e) < 2;
        if tag.boundary || tag.non_manifold {
            *s = crease::INFINITE;
        }
        tag.inf_sharp = is_infinite(*s);
        tag.semi_sharp = is_sharp(*s) && !tag.inf_sharp;
    });
    (level.edge_tags, level.edge_sharpness) = (edge_tags, edge_sharpness);
    let sharpen_corners = options.vtx_boundary == VtxBoundaryInterpolation::EdgeAndCorner;
    let mut vertex_tags = std::mem::take(&mut level.vertex_tags);
    let mut vertex_sharpness = std::mem::take(&mut level.vertex_sharpness);
    let lv: &Level = level;
    rows::for_each2(&mut vertex_tags, &mut vertex_sharpness, |v, tag, s| {
        let edges = lv.vertex_edges.get(v);
        let face_count = lv.vertex_faces.count(v);
        let (mut boundary, mut inf, mut semi, mut non_manifold) = (0, 0, 0, 0);
        for &e in edges {
            let t = lv.edge_tags[e as usize];
            boundary += t.boundary as usize;
            inf += t.inf_sharp as usize;
            semi += t.semi_sharp as usize;
            non_manifold += t.non_manifold as usize;
        }
        let topological_corner = face_count == 1 && edges.len() == 2;
        if topological_corner && sharpen_corners {
            *s = crease::INFINITE;
        } else if tag.non_manifold {
            // A non-manifold vertex is a corner unless it lies on one non-manifold
            // crease through more faces than edges (e.g. two sheets touching along a
            // line).
            if !(non_manifold == 2 && boundary == 0 && face_count > edges.len()) {
                *s = crease::INFINITE;
            }
        }
        tag.inf_sharp = is_infinite(*s);
        tag.semi_sharp = is_semi_sharp(*s);
        tag.semi_sharp_edges = semi > 0;
        tag.inf_sharp_edges = inf > 0;
        tag.rule = crease::vertex_rule(*s, inf + semi);
        tag.boundary = boundary > 0;
    });
    (level.vertex_tags, level.vertex_sharpness) = (vertex_tags, vertex_sharpness);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::obj::ObjMesh;
    use crate::mesh::test_shapes::{corpus_shapes, own_shapes};

    /// The local indices the base level sets as it lays out and orders its incidences equal
    /// those `populate_local_indices` searches for, on every own shape (and the corpus when
    /// it is there) and on faces that visit a vertex twice, next to itself or apart.
    #[test]
    fn base_level_local_indices_are_the_searched_ones() {
        let mut cases = Vec::new();
        for path in own_shapes().into_iter().chain(corpus_shapes()) {
            let m = ObjMesh::read(&path).unwrap();
            let scheme = crate::mesh::obj::scheme_from_file_name(&path).unwrap();
            cases.push((path.display().to_string(), m.descriptor(), scheme));
        }
        // A hexagon through vertex 0 twice, closed around it by two triangles into one fan
        // that lists the hexagon apart (hexagon, triangle, hexagon, triangle), and a quad
        // through vertex 5 twice in a row.
        let faces: Vec<Vec<usize>> = vec![
            vec![0, 1, 2, 0, 3, 4],
            vec![1, 0, 2],
            vec![3, 0, 4],
            vec![1, 2, 5, 5],
        ];
        let revisiting = TopologyDescriptor {
            allow_repeated_vertices: true,
            ..TopologyDescriptor::from_faces(6, &faces)
        };
        cases.push(("revisiting".into(), revisiting, Scheme::Catmark));
        assert!(cases.len() > 30);
        for (name, desc, scheme) in cases {
            let level = base_level(&desc, scheme, Options::default()).unwrap();
            level.assert_local_indices_searched(&name);
        }
    }

    /// On a base level (where no two edges join the same vertices) a piece built with its
    /// edges as they are is the piece rebuilt from its face-vertices.
    #[test]
    fn sub_level_of_a_base_level_is_the_rebuilt_piece() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/shapes");
        for name in [
            "catmark_torus_noisy",
            "catmark_creases_chaikin",
            "loop_creases_corners",
            "catmark_nonman_edge3",
            "catmark_holes_grid",
        ] {
            let m = ObjMesh::read(&dir.join(format!("{name}.obj"))).unwrap();
            let scheme = crate::mesh::obj::scheme_from_file_name(format!("{name}.obj")).unwrap();
            let o = m.options();
            let base = base_level(&m.descriptor(), scheme, o).unwrap();
            for f in 0..base.face_count() {
                let mut faces = vec![f];
                for &v in base.face(f) {
                    for &g in base.vertex_faces.get(v as usize) {
                        if !faces.contains(&(g as usize)) {
                            faces.push(g as usize);
                        }
                    }
                }
                let (desc, used) = base.sub_descriptor(&faces);
                let rebuilt = base_level(&desc, scheme, o).unwrap();
                let (piece, used2) = sub_level(&base, &faces, scheme, o);
                assert_eq!(used, used2);
                assert_eq!(piece.face_vertices, rebuilt.face_vertices, "{name} {f}");
                assert_eq!(piece.face_edges, rebuilt.face_edges, "{name} {f}");
                assert_eq!(piece.edge_vertices, rebuilt.edge_vertices, "{name} {f}");
                assert_eq!(piece.edge_faces, rebuilt.edge_faces, "{name} {f}");
                assert_eq!(piece.vertex_faces, rebuilt.vertex_faces, "{name} {f}");
                assert_eq!(piece.vertex_edges, rebuilt.vertex_edges, "{name} {f}");
                assert_eq!(piece.edge_sharpness, rebuilt.edge_sharpness, "{name} {f}");
                assert_eq!(
                    piece.vertex_sharpness, rebuilt.vertex_sharpness,
                    "{name} {f}"
                );
                assert_eq!(piece.edge_tags, rebuilt.edge_tags, "{name} {f}");
                assert_eq!(piece.vertex_tags, rebuilt.vertex_tags, "{name} {f}");
                assert_eq!(
                    piece.vertex_face_local, rebuilt.vertex_face_local,
                    "{name} {f}"
                );
                assert_eq!(piece.edge_face_local, rebuilt.edge_face_local, "{name} {f}");
                assert_eq!(
                    piece.vertex_edge_local, rebuilt.vertex_edge_local,
                    "{name} {f}"
                );
            }
        }
    }
}
