//! The OBJ reader: one pass over the lines, index ranges checked as records arrive, tag
//! indices checked at the end (tags may precede the records they name).

use std::borrow::Cow;

use super::tags;
use super::ObjMesh;
use crate::error::{Error, Result};
use crate::subdiv::{EdgeCrease, VertexCorner};

/// A message for [`Error::Parse`]; the line is attached by the caller.
type Msg = std::result::Result<(), String>;

/// A tag index that can only be range-checked once the whole file is read.
struct Pending {
    line: usize,
    index: usize,
    what: &'static str,
}

struct Reader {
    mesh: ObjMesh,
    /// Whether the corners read so far carry `t` indices (`None` before the first corner).
    corners_have_uv: Option<bool>,
    face_uvs: Vec<usize>,
    /// Tag vertex indices (creases, corners) and hole face indices.
    pending_vertices: Vec<Pending>,
    pending_faces: Vec<Pending>,
    /// The line of each crease (parallel to the mesh's creases), for the edge check at the
    /// end.
    crease_lines: Vec<usize>,
}

pub(super) fn parse(text: &str, file: &str) -> Result<ObjMesh> {
    let mut r = Reader {
        mesh: ObjMesh::default(),
        corners_have_uv: None,
        face_uvs: Vec::new(),
        pending_vertices: Vec::new(),
        pending_faces: Vec::new(),
        crease_lines: Vec::new(),
    };
    let err = |line: usize, message: String| Error::Parse {
        file: file.to_string(),
        line,
        message,
    };
    for (line, data) in records(text) {
        let tokens: Vec<&str> = data.split_ascii_whitespace().collect();
        let Some((&keyword, args)) = tokens.split_first() else {
            continue;
        };
        let result = match keyword {
            "v" => r.vertex(args),
            "vt" => r.uv(args),
            "f" => r.face(args),
            "t" => r.tag(args, line),
            // vn, s, g, o, usemtl, mtllib and anything else carry nothing for subdivision.
            _ => Ok(()),
        };
        result.map_err(|m| err(line, m))?;
    }
    let vertex_count = r.mesh.vertex_count();
    for p in &r.pending_vertices {
        if p.index >= vertex_count {
            let m = format!(
                "{} vertex {} out of range ({vertex_count} vertices)",
                p.what, p.index
            );
            return Err(err(p.line, m));
        }
    }
    let face_count = r.mesh.face_count();
    for p in &r.pending_faces {
        if p.index >= face_count {
            let m = format!("hole face {} out of range ({face_count} faces)", p.index);
            return Err(err(p.line, m));
        }
    }
    // A crease must name an edge (the topology check would refuse it without the line).
    if let Some(k) = r.mesh.crease_off_edges() {
        let c = &r.mesh.creases[k];
        let m = format!("crease {} {}: the vertices share no face edge", c.v0, c.v1);
        return Err(err(r.crease_lines[k], m));
    }
    if r.corners_have_uv == Some(true) {
        r.mesh.face_uvs = Some(r.face_uvs);
    }
    Ok(r.mesh)
}

/// The records of an OBJ text with the line each starts on, comments removed. A line whose
/// data ends in a backslash (with no comment after it) continues on the next line (the OBJ
/// specification's line continuation, which some exporters use for long faces); only such
/// records are copied, the others are borrowed from the text.
fn records(text: &str) -> impl Iterator<Item = (usize, Cow<'_, str>)> + '_ {
    // The code of a line, and what precedes its continuing backslash if it has one.
    fn split(line: &str) -> (&str, Option<&str>) {
        let code = line.split('#').next().unwrap_or("");
        let continued = code.len() == line.len();
        (
            code,
            code.trim_end().strip_suffix('\\').filter(|_| continued),
        )
    }
    let mut lines = text.lines().enumerate();
    std::iter::from_fn(move || {
        let (i, raw) = lines.next()?;
        let (code, mut head) = split(raw);
        if head.is_none() {
            return Some((i + 1, Cow::Borrowed(code)));
        }
        let mut data = String::new();
        while let Some(h) = head {
            data.push_str(h);
            data.push(' ');
            let Some((_, next)) = lines.next() else {
                return Some((i + 1, Cow::Owned(data)));
            };
            let (code, more) = split(next);
            head = more;
            if head.is_none() {
                data.push_str(code);
            }
        }
        Some((i + 1, Cow::Owned(data)))
    })
}

/// A finite decimal number (Rust's `f64` grammar, which is `strtod`'s without hex floats).
fn number(tok: &str, what: &str) -> std::result::Result<f64, String> {
    let x: f64 = tok
        .parse()
        .map_err(|_| format!("{what} {tok:?} is not a number"))?;
    if !x.is_finite() {
        return Err(format!("{what} {tok:?} is not finite"));
    }
    Ok(x)
}

/// An OBJ index into the `count` records read so far: `1..=count`, or `-count..=-1` counted
/// back from the last one. Returns the 0-based index.
fn obj_index(tok: &str, count: usize, what: &str) -> std::result::Result<usize, String> {
    let i: i64 = tok
        .parse()
        .map_err(|_| format!("{what} index {tok:?} is not an integer"))?;
    let out_of_range = || format!("{what} index {i} out of range ({count} {what}s so far)");
    match i {
        0 => Err(format!("{what} index 0 (OBJ indices start at 1)")),
        1.. => {
            let k = usize::try_from(i - 1).map_err(|_| out_of_range())?;
            if k < count {
                Ok(k)
            } else {
                Err(out_of_range())
            }
        }
        _ => {
            let back = usize::try_from(i.unsigned_abs()).map_err(|_| out_of_range())?;
            count.checked_sub(back).ok_or_else(out_of_range)
        }
    }
}

impl Reader {
    fn vertex(&mut self, args: &[&str]) -> Msg {
        // x y z, optionally followed by the specification's weight w or by the colour r g b
        // (a, or w r g b) that many exporters append. Subdivision reads the position; the
        // rest must still be numbers.
        if ![3, 4, 6, 7].contains(&args.len()) {
            return Err(format!(
                "v has {} values, 3 expected (or 4 with a weight, 6 or 7 with a colour)",
                args.len()
            ));
        }
        for a in &args[..3] {
            self.mesh.positions.push(number(a, "coordinate")?);
        }
        for a in &args[3..] {
            number(a, "vertex weight or colour")?;
        }
        Ok(())
    }

    fn uv(&mut self, args: &[&str]) -> Msg {
        if !(2..=3).contains(&args.len()) {
            return Err(format!("vt has {} values, 2 or 3 expected", args.len()));
        }
        let values = args
            .iter()
            .map(|a| number(a, "vt value"))
            .collect::<std::result::Result<Vec<f64>, String>>()?;
        self.mesh.uvs.extend_from_slice(&values[..2]);
        Ok(())
    }

    fn face(&mut self, args: &[&str]) -> Msg {
        if args.len() < 3 {
            return Err(format!("f has {} corners, at least 3 needed", args.len()));
        }
        let vertex_count = self.mesh.vertex_count();
        let uv_count = self.mesh.uvs.len() / 2;
        let start = self.mesh.face_vertices.len();
        for corner in args {
            let parts: Vec<&str> = corner.split('/').collect();
            let (v, t, n) = match parts[..] {
                [v] => (v, "", ""),
                [v, t] if !t.is_empty() => (v, t, ""),
                [v, t, n] if !n.is_empty() => (v, t, n),
                _ => return Err(format!("face corner {corner:?} is malformed")),
            };
            self.mesh
                .face_vertices
                .push(obj_index(v, vertex_count, "vertex")?);
            let has_uv = !t.is_empty();
            match self.corners_have_uv {
                None => self.corners_have_uv = Some(has_uv),
                Some(h) if h != has_uv => {
                    return Err(format!(
                        "face corner {corner:?} {} a vt index, earlier corners {}",
                        if has_uv { "has" } else { "lacks" },
                        if h { "have one" } else { "do not" }
                    ))
                }
                Some(_) => {}
            }
            if has_uv {
                self.face_uvs.push(obj_index(t, uv_count, "vt")?);
            }
            if !n.is_empty() {
                // Normals are ignored, but a malformed index is still a malformed record.
                match n.parse::<i64>() {
                    Ok(k) if k != 0 => {}
                    _ => return Err(format!("normal index {n:?} is not a non-zero integer")),
                }
            }
        }
        self.mesh
            .face_counts
            .push(self.mesh.face_vertices.len() - start);
        Ok(())
    }

    fn tag(&mut self, args: &[&str], line: usize) -> Msg {
        let Some((&name, rest)) = args.split_first() else {
            return Err("t record without a tag name".into());
        };
        let Some((&header, values)) = rest.split_first() else {
            return Err(format!("tag {name} has no I/F/S count header"));
        };
        let counts: Vec<usize> = header
            .split('/')
            .map(|c| c.parse::<usize>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| format!("tag {name}: bad count header {header:?}"))?;
        let [ni, nf, ns] = counts[..] else {
            return Err(format!("tag {name}: bad count header {header:?}"));
        };
        let total = ni
            .checked_add(nf)
            .and_then(|s| s.checked_add(ns))
            .ok_or_else(|| format!("tag {name}: counts {header} overflow"))?;
        if values.len() != total {
            return Err(format!(
                "tag {name} declares {total} arguments ({header}), {} given",
                values.len()
            ));
        }
        let ints = values[..ni]
            .iter()
            .map(|s| {
                s.parse::<i64>()
                    .map_err(|_| format!("tag {name}: {s:?} is not an integer"))
            })
            .collect::<std::result::Result<Vec<i64>, String>>()?;
        let floats = values[ni..ni + nf]
            .iter()
            .map(|s| {
                s.parse::<f64>()
                    .map_err(|_| format!("tag {name}: {s:?} is not a number"))
            })
            .collect::<std::result::Result<Vec<f64>, String>>()?;
        let words = &values[ni + nf..];
        let known = matches!(
            name,
            "crease"
                | "corner"
                | "hole"
                | "interpolateboundary"
                | "facevaryinginterpolateboundary"
                | "creasemethod"
                | "smoothtriangles"
        );
        if !known {
            // Hierarchical edits, facevaryingpropagatecorners and unknown tags: no Sdc/Far
            // equivalent, OpenSubdiv 3 ignores them.
            return Ok(());
        }
        let indices = ints
            .iter()
            .map(|&k| usize::try_from(k).map_err(|_| format!("tag {name}: negative integer {k}")))
            .collect::<std::result::Result<Vec<usize>, String>>()?;
        if let Some(x) = floats.iter().find(|x| x.is_nan()) {
            return Err(format!("tag {name}: value {x} is NaN"));
        }
        let shape = |i: bool, f: usize, s: usize| {
            let ok_i = if i { ni == 1 } else { ni == 0 };
            if ok_i && nf == f && ns == s {
                Ok(())
            } else {
                Err(format!(
                    "tag {name} takes {}/{f}/{s} arguments, {header} given",
                    i as u8
                ))
            }
        };
        match name {
            "crease" => {
                if ni == 0 || ni % 2 != 0 || ns != 0 || !(nf == 1 || nf == ni / 2) {
                    return Err(format!(
                        "tag crease takes 2k/1/0 or 2k/k/0 arguments, {header} given"
                    ));
                }
                for (k, pair) in indices.chunks_exact(2).enumerate() {
                    let s = floats[if nf == 1 { 0 } else { k }];
                    for &index in pair {
                        self.pending_vertices.push(Pending {
                            line,
                            index,
                            what: "crease",
                        });
                    }
                    self.crease_lines.push(line);
                    self.mesh.creases.push(EdgeCrease {
                        v0: pair[0],
                        v1: pair[1],
                        sharpness: tags::sharpness_from_file(s),
                    });
                }
            }
            "corner" => {
                if ni == 0 || ns != 0 || !(nf == 1 || nf == ni) {
                    return Err(format!(
                        "tag corner takes k/1/0 or k/k/0 arguments, {header} given"
                    ));
                }
                for (k, &vertex) in indices.iter().enumerate() {
                    let s = floats[if nf == 1 { 0 } else { k }];
                    self.pending_vertices.push(Pending {
                        line,
                        index: vertex,
                        what: "corner",
                    });
                    self.mesh.corners.push(VertexCorner {
                        vertex,
                        sharpness: tags::sharpness_from_file(s),
                    });
                }
            }
            "hole" => {
                if nf != 0 || ns != 0 {
                    return Err(format!("tag hole takes N/0/0 arguments, {header} given"));
                }
                for &face in &indices {
                    self.pending_faces.push(Pending {
                        line,
                        index: face,
                        what: "hole",
                    });
                }
                self.mesh.holes.extend_from_slice(&indices);
            }
            "interpolateboundary" => {
                shape(true, 0, 0)?;
                self.mesh.vtx_boundary = Some(
                    tags::vtx_boundary_from_tag(ints[0])
                        .ok_or_else(|| format!("interpolateboundary {} not in 0..=2", ints[0]))?,
                );
            }
            "facevaryinginterpolateboundary" => {
                shape(true, 0, 0)?;
                self.mesh.fvar_linear =
                    Some(tags::fvar_linear_from_tag(ints[0]).ok_or_else(|| {
                        format!("facevaryinginterpolateboundary {} not in 0..=5", ints[0])
                    })?);
            }
            "creasemethod" => {
                shape(false, 0, 1)?;
                self.mesh.creasing = Some(tags::creasing_from_word(words[0]).ok_or_else(|| {
                    format!("creasemethod {:?} is not normal or chaikin", words[0])
                })?);
            }
            _ => {
                shape(false, 0, 1)?;
                self.mesh.triangle_subdivision =
                    Some(tags::triangles_from_word(words[0]).ok_or_else(|| {
                        format!("smoothtriangles {:?} is not catmark or smooth", words[0])
                    })?);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_indices_are_one_based_or_relative_to_the_records_so_far() {
        assert_eq!(obj_index("1", 3, "vertex"), Ok(0));
        assert_eq!(obj_index("+3", 3, "vertex"), Ok(2));
        assert_eq!(obj_index("-1", 3, "vertex"), Ok(2));
        assert_eq!(obj_index("-3", 3, "vertex"), Ok(0));
        for bad in ["0", "4", "-4", "1.0", "", "x", "9223372036854775808"] {
            assert!(obj_index(bad, 3, "vertex").is_err(), "{bad:?}");
        }
        assert!(obj_index("-9223372036854775808", usize::MAX, "vertex").is_ok());
        assert!(obj_index("1", 0, "vt")
            .unwrap_err()
            .contains("0 vts so far"));
    }

    #[test]
    fn numbers_must_be_finite() {
        assert_eq!(number("-2.5e-3", "c"), Ok(-2.5e-3));
        assert_eq!(number(".5", "c"), Ok(0.5));
        for bad in ["nan", "inf", "-infinity", "1e309", "0x10", "1,5"] {
            assert!(number(bad, "c").is_err(), "{bad:?}");
        }
    }
}
