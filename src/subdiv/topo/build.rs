//! Validation of a [`TopologyDescriptor`] and construction of the base level with its tags
//! (OpenSubdiv's `TopologyRefinerFactory`): user creases and corners, holes, and the implicit
//! sharpening of boundary and non-manifold features.

use super::descriptor::TopologyDescriptor;
use super::level::{Index, Level, Relation, MAX_FACE_SIZE};
use crate::error::{Error, Result};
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
        // A vertex may repeat only next to itself (a degenerate edge, which OpenSubdiv
        // refines as non-manifold): then the runs of equal vertices are the distinct ones.
        if let Some(v) = repeated {
            let runs = (0..n).filter(|&j| src[j] != src[(j + n - 1) % n]).count();
            if runs != distinct && distinct > 1 {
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
    for e in 0..level.edge_count() {
        let tag = &mut level.edge_tags[e];
        tag.boundary = level.edge_faces.count(e) < 2;
        if tag.boundary || tag.non_manifold {
            level.edge_sharpness[e] = crease::INFINITE;
        }
        let s = level.edge_sharpness[e];
        tag.inf_sharp = is_infinite(s);
        tag.semi_sharp = is_sharp(s) && !tag.inf_sharp;
    }
    let sharpen_corners = options.vtx_boundary == VtxBoundaryInterpolation::EdgeAndCorner;
    for v in 0..level.vertex_count {
        let edges = level.vertex_edges.get(v);
        let face_count = level.vertex_faces.count(v);
        let (mut boundary, mut inf, mut semi, mut non_manifold) = (0, 0, 0, 0);
        for &e in edges {
            let t = level.edge_tags[e as usize];
            boundary += t.boundary as usize;
            inf += t.inf_sharp as usize;
            semi += t.semi_sharp as usize;
            non_manifold += t.non_manifold as usize;
        }
        let topological_corner = face_count == 1 && edges.len() == 2;
        let tag = &mut level.vertex_tags[v];
        let s = &mut level.vertex_sharpness[v];
        if topological_corner && sharpen_corners {
            *s = crease::INFINITE;
        } else if tag.non_manifold {
            // A non-manifold vertex is a corner unless it lies on one non-manifold crease
            // through more faces than edges (e.g. two sheets touching along a line).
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
    }
}
