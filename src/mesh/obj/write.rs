//! The OBJ writer: checks the mesh, then writes records that [`super::read`] reads back to an
//! equal mesh.

use std::io::Write;

use super::tags;
use super::ObjMesh;
use crate::error::{Error, InputKind, Result};

/// Everything the reader would refuse, refused before a byte is written.
pub(super) fn check(m: &ObjMesh) -> Result<()> {
    let whole = |len: usize, k: usize, what: &'static str| {
        if len % k == 0 {
            Ok(())
        } else {
            Err(Error::CountMismatch {
                what,
                expected: len.next_multiple_of(k),
                found: len,
            })
        }
    };
    whole(m.positions.len(), 3, "position coordinates")?;
    whole(m.uvs.len(), 2, "uv coordinates")?;
    if let Some(index) = m.positions.iter().position(|x| !x.is_finite()) {
        return Err(Error::NonFinite {
            kind: InputKind::Point,
            index,
            value: m.positions[index],
        });
    }
    if let Some(i) = m.uvs.iter().position(|x| !x.is_finite()) {
        return Err(Error::InvalidArgument(format!(
            "uv coordinate {i} is not finite ({:?})",
            m.uvs[i]
        )));
    }
    let corners = m
        .face_counts
        .iter()
        .try_fold(0usize, |s, &n| s.checked_add(n))
        .ok_or(Error::SizeOverflow {
            what: "face corners",
        })?;
    if corners != m.face_vertices.len() {
        return Err(Error::CountMismatch {
            what: "face vertices",
            expected: corners,
            found: m.face_vertices.len(),
        });
    }
    let vertex_count = m.vertex_count();
    let mut start = 0;
    for (face, &size) in m.face_counts.iter().enumerate() {
        if size < 3 {
            return Err(Error::FaceTooSmall { face, size });
        }
        let face_vertices = &m.face_vertices[start..start + size];
        if let Some(corner) = face_vertices.iter().position(|&v| v >= vertex_count) {
            return Err(Error::FaceVertexOutOfRange {
                face,
                corner,
                vertex: face_vertices[corner],
                vertex_count,
            });
        }
        start += size;
    }
    if let Some(face_uvs) = &m.face_uvs {
        if face_uvs.len() != corners {
            return Err(Error::CountMismatch {
                what: "face-varying indices",
                expected: corners,
                found: face_uvs.len(),
            });
        }
        let value_count = m.uvs.len() / 2;
        if let Some(corner) = face_uvs.iter().position(|&t| t >= value_count) {
            return Err(Error::FVarIndexOutOfRange {
                channel: 0,
                corner,
                value: face_uvs[corner],
                value_count,
            });
        }
    }
    let in_range = |index: usize| {
        if index < vertex_count {
            Ok(())
        } else {
            Err(Error::IndexOutOfRange {
                index,
                len: vertex_count,
            })
        }
    };
    let sharp = |what: &'static str, index: usize, value: f64| {
        if value.is_nan() || value < 0.0 {
            Err(Error::InvalidSharpness { what, index, value })
        } else {
            Ok(())
        }
    };
    for (i, c) in m.creases.iter().enumerate() {
        in_range(c.v0)?;
        in_range(c.v1)?;
        sharp("crease", i, c.sharpness)?;
    }
    if let Some(crease) = m.crease_off_edges() {
        let c = &m.creases[crease];
        return Err(Error::CreaseNotAnEdge {
            crease,
            v0: c.v0,
            v1: c.v1,
        });
    }
    for (i, c) in m.corners.iter().enumerate() {
        in_range(c.vertex)?;
        sharp("corner", i, c.sharpness)?;
    }
    let face_count = m.face_count();
    if let Some(index) = m.holes.iter().position(|&f| f >= face_count) {
        return Err(Error::HoleOutOfRange {
            index,
            face: m.holes[index],
            face_count,
        });
    }
    Ok(())
}

/// Sharpness in its shortest form: as `f32` when it is one (what the reader produces), so
/// `7.9f32` is written `7.9` rather than `7.900000095367432`.
fn sharpness(s: f64) -> String {
    let single = s as f32;
    if single as f64 == s {
        format!("{single:?}")
    } else {
        format!("{s:?}")
    }
}

/// Writes a mesh that passed [`check`]. `{:?}` of `f64` is the shortest text that parses back
/// to the same double (and keeps `-0.0` and exponents such as `5e-324`).
pub(super) fn write_obj(m: &ObjMesh, w: &mut impl Write) -> std::io::Result<()> {
    writeln!(w, "# written by knotwork {}", crate::VERSION)?;
    for p in m.positions.chunks_exact(3) {
        writeln!(w, "v {:?} {:?} {:?}", p[0], p[1], p[2])?;
    }
    for t in m.uvs.chunks_exact(2) {
        writeln!(w, "vt {:?} {:?}", t[0], t[1])?;
    }
    let mut start = 0;
    let mut line = String::new();
    for &size in &m.face_counts {
        line.clear();
        line.push('f');
        for k in start..start + size {
            use std::fmt::Write as _;
            let v = m.face_vertices[k] + 1;
            // Writing into a String cannot fail.
            let _ = match &m.face_uvs {
                Some(t) => write!(line, " {v}/{}", t[k] + 1),
                None => write!(line, " {v}"),
            };
        }
        writeln!(w, "{line}")?;
        start += size;
    }
    for c in &m.creases {
        writeln!(
            w,
            "t crease 2/1/0 {} {} {}",
            c.v0,
            c.v1,
            sharpness(c.sharpness)
        )?;
    }
    for c in &m.corners {
        writeln!(w, "t corner 1/1/0 {} {}", c.vertex, sharpness(c.sharpness))?;
    }
    if !m.holes.is_empty() {
        write!(w, "t hole {}/0/0", m.holes.len())?;
        for h in &m.holes {
            write!(w, " {h}")?;
        }
        writeln!(w)?;
    }
    if let Some(b) = m.vtx_boundary {
        writeln!(
            w,
            "t interpolateboundary 1/0/0 {}",
            tags::vtx_boundary_tag(b)
        )?;
    }
    if let Some(f) = m.fvar_linear {
        let k = tags::fvar_linear_tag(f);
        writeln!(w, "t facevaryinginterpolateboundary 1/0/0 {k}")?;
    }
    if let Some(c) = m.creasing {
        writeln!(w, "t creasemethod 0/0/1 {}", tags::creasing_word(c))?;
    }
    if let Some(t) = m.triangle_subdivision {
        writeln!(w, "t smoothtriangles 0/0/1 {}", tags::triangles_word(t))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sharpness_is_written_short_when_it_is_an_f32() {
        assert_eq!(sharpness(7.9f32 as f64), "7.9");
        assert_eq!(sharpness(10.0), "10.0");
        assert_eq!(sharpness(0.0), "0.0");
        assert_eq!(sharpness(f64::INFINITY), "inf");
        // Not an f32 value: the full double, which reads back (and rounds) like any input.
        assert_eq!(sharpness(0.1), "0.1");
        assert_eq!(sharpness(0.1 + 0.2), "0.30000000000000004");
    }
}
