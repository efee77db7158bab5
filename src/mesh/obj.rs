//! Wavefront OBJ restricted to what subdivision needs, plus OpenSubdiv's `t` tag lines (the
//! format of OpenSubdiv's regression shapes, described in `shared/conformance/README.md`).
//!
//! Reading ([`ObjMesh::parse`], [`ObjMesh::read`]):
//!
//! * `v x y z`: three finite coordinates, optionally followed by the specification's weight
//!   `w` (meaningful for rational curves only) or by a vertex colour `r g b` (`x y z r g b`,
//!   and seven values for `w r g b` or `r g b a`), as many exporters write them. Those extra
//!   values must be finite numbers and are then dropped: the mesh holds positions only.
//! * `vt u v [w]`: two or three finite values; `w` is checked and dropped.
//! * `f c1 c2 c3 ...`: three or more corners `v`, `v/t`, `v/t/n` or `v//n`. Indices are 1-based,
//!   or negative relative to the records read so far (`-1` is the last `v`). As in standard
//!   OBJ an index may only name a record that appears *before* the face, so ranges are checked
//!   on the spot. Normal indices are checked to be non-zero integers and otherwise ignored.
//!   Either every corner of the file has a `t` index or none has one.
//! * `t name I/F/S args`: exactly `I` integers, `F` numbers and `S` words. Known tags are
//!   `crease`, `corner`, `hole`, `interpolateboundary`, `facevaryinginterpolateboundary`,
//!   `creasemethod` and `smoothtriangles`; other tags (the hierarchical edits `vertexedit`,
//!   `edgeedit`, `faceedit`, `facevaryingpropagatecorners`, anything unknown) are checked for
//!   the `I/F/S` structure only (counts, integer and number syntax) and then ignored, as
//!   OpenSubdiv 3 ignores them. Crease, corner and
//!   hole lines accumulate; for the option tags the last line wins. Tag indices are 0-based and
//!   are range-checked once the whole file is read (tags may precede the faces), with the
//!   tag's line number.
//! * Everything after `#` on a line is a comment; `vn`, `s`, `g`, `o`, `usemtl`, `mtllib` and
//!   any other record are ignored. Lines may end in `\r\n`. A line ending in a backslash
//!   continues on the next (errors name the line the record starts on).
//!
//! Sharpness follows OpenSubdiv: a negative value counts as 0 (smooth), 10 or more is
//! infinitely sharp, and the value is rounded to `f32` as `Sdc` stores it (`7.9` becomes
//! `7.900000095367432`). NaN is a parse error.
//!
//! Writing ([`ObjMesh::write_to`], [`ObjMesh::write`]) produces the same subset: coordinates in
//! Rust's shortest round-trip form (they read back to the same doubles), sharpness in `f32`
//! shortest form when it is an `f32` value, and one tag line per crease and corner.
//! Parsing what was written gives an equal [`ObjMesh`], except that a `face_uvs` of
//! `Some(vec![])` reads back as `None` and sharpness that is not an `f32` value (or negative)
//! is rounded as on any read.

use std::path::Path;

use crate::error::{Error, Result};
use crate::subdiv::{
    CreasingMethod, EdgeCrease, FVarChannel, FVarLinearInterpolation, Options, Scheme,
    TopologyDescriptor, TriangleSubdivision, VertexCorner, VtxBoundaryInterpolation,
};

mod read;
mod tags;
mod write;

/// A polygon mesh as read from an OBJ file with OpenSubdiv tags. Plain data, not validated as
/// topology (repeated vertices in a face or creases that are not edges are the refiner's to
/// report); the reader only guarantees that every index is in range.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObjMesh {
    /// Vertex positions, three coordinates per `v` record, in file order.
    pub positions: Vec<f64>,
    /// Face-varying values, two per `vt` record (a third `w` component is dropped).
    pub uvs: Vec<f64>,
    /// Number of corners of each face.
    pub face_counts: Vec<usize>,
    /// The faces' vertex indices (0-based), face after face.
    pub face_vertices: Vec<usize>,
    /// One 0-based `vt` index per face corner (parallel to `face_vertices`); `Some` exactly
    /// when the faces carry `t` indices (which requires `vt` records and at least one face).
    pub face_uvs: Option<Vec<usize>>,
    /// `t crease` tags, one entry per vertex pair, in file order.
    pub creases: Vec<EdgeCrease>,
    /// `t corner` tags, one entry per vertex, in file order.
    pub corners: Vec<VertexCorner>,
    /// `t hole` tags: 0-based face indices, in file order.
    pub holes: Vec<usize>,
    /// `t interpolateboundary k` (0 = none, 1 = edge and corner, 2 = edge only).
    pub vtx_boundary: Option<VtxBoundaryInterpolation>,
    /// `t facevaryinginterpolateboundary k` (0 = none ... 5 = all, in `Sdc` order).
    pub fvar_linear: Option<FVarLinearInterpolation>,
    /// `t creasemethod normal|chaikin`.
    pub creasing: Option<CreasingMethod>,
    /// `t smoothtriangles catmark|smooth`.
    pub triangle_subdivision: Option<TriangleSubdivision>,
}

impl ObjMesh {
    /// Parses OBJ text; `file` names the source in [`Error::Parse`] messages (e.g.
    /// `"<memory>"`), which are also given for tags naming what the text lacks (a vertex or
    /// face out of range, a crease on two vertices that share no face edge).
    pub fn parse(text: &str, file: &str) -> Result<ObjMesh> {
        read::parse(text, file)
    }

    /// Reads and parses the file at `path`: [`Error::Io`] when it cannot be read,
    /// [`Error::Parse`] for malformed records and for text that is not UTF-8.
    pub fn read(path: &Path) -> Result<ObjMesh> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| Error::Io {
            path: name.clone(),
            message: e.to_string(),
        })?;
        match std::str::from_utf8(&bytes) {
            Ok(text) => read::parse(text, &name),
            Err(e) => {
                let good = &bytes[..e.valid_up_to()];
                Err(Error::Parse {
                    file: name,
                    line: good.iter().filter(|&&b| b == b'\n').count() + 1,
                    message: "text is not valid UTF-8".into(),
                })
            }
        }
    }

    /// Writes the mesh as OBJ with tags. The mesh is checked first (whole coordinate triples
    /// and pairs, finite values, face sizes, every index in range, sharpness not negative or
    /// NaN), so invalid data is refused before anything is written; [`Error::Io`] (path
    /// `"<writer>"`) if writing fails.
    pub fn write_to(&self, w: &mut impl std::io::Write) -> Result<()> {
        write::check(self)?;
        write::write_obj(self, w).map_err(|e| Error::Io {
            path: "<writer>".into(),
            message: e.to_string(),
        })
    }

    /// [`ObjMesh::write_to`] into a new (or truncated) file at `path`.
    pub fn write(&self, path: &Path) -> Result<()> {
        write::check(self)?;
        let io = |e: std::io::Error| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let file = std::fs::File::create(path).map_err(io)?;
        let mut w = std::io::BufWriter::new(file);
        write::write_obj(self, &mut w).map_err(io)?;
        std::io::Write::flush(&mut w).map_err(io)
    }

    /// The first crease whose two vertices are not joined by an edge of a face (consecutive
    /// corners), as its index: one pass over the corners that keeps only the edges at crease
    /// vertices (none without creases).
    fn crease_off_edges(&self) -> Option<usize> {
        if self.creases.is_empty() {
            return None;
        }
        let n = self.vertex_count();
        let mut at_crease = vec![false; n];
        for c in self.creases.iter().filter(|c| c.v0 < n && c.v1 < n) {
            at_crease[c.v0] = true;
            at_crease[c.v1] = true;
        }
        let mut edges = std::collections::HashSet::new();
        let mut start = 0;
        for &k in &self.face_counts {
            let f = &self.face_vertices[start..(start + k).min(self.face_vertices.len())];
            for (j, &a) in f.iter().enumerate() {
                let b = f[(j + 1) % f.len()];
                if a < n && b < n && (at_crease[a] || at_crease[b]) {
                    edges.insert((a.min(b), a.max(b)));
                }
            }
            start += k;
        }
        self.creases
            .iter()
            .position(|c| !edges.contains(&(c.v0.min(c.v1), c.v0.max(c.v1))))
    }

    /// Number of vertices (`positions.len() / 3`).
    pub fn vertex_count(&self) -> usize {
        self.positions.len() / 3
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.face_counts.len()
    }

    /// The topology for the refiner: every vertex (unused ones included), the faces in file
    /// winding, the tags, and one face-varying channel of `uvs.len() / 2` values when
    /// `face_uvs` is `Some`.
    pub fn descriptor(&self) -> TopologyDescriptor {
        TopologyDescriptor {
            vertex_count: self.vertex_count(),
            face_counts: self.face_counts.clone(),
            face_vertices: self.face_vertices.clone(),
            creases: self.creases.clone(),
            corners: self.corners.clone(),
            holes: self.holes.clone(),
            fvar_channels: self
                .face_uvs
                .iter()
                .map(|indices| FVarChannel {
                    value_count: self.uvs.len() / 2,
                    value_indices: indices.clone(),
                })
                .collect(),
            left_handed: false,
            // The format is OpenSubdiv's, whose regression shapes fold faces onto
            // themselves (`catmark_nonman_edges`): read them as OpenSubdiv does.
            allow_repeated_vertices: true,
        }
    }

    /// [`Options::default`] with the file's option tags applied.
    pub fn options(&self) -> Options {
        let d = Options::default();
        Options {
            vtx_boundary: self.vtx_boundary.unwrap_or(d.vtx_boundary),
            fvar_linear: self.fvar_linear.unwrap_or(d.fvar_linear),
            creasing: self.creasing.unwrap_or(d.creasing),
            triangle_subdivision: self.triangle_subdivision.unwrap_or(d.triangle_subdivision),
        }
    }
}

/// The scheme named by the prefix of the file name (`catmark_`, `loop_`, `bilinear_`), as in
/// OpenSubdiv's regression shapes; `None` for any other name.
pub fn scheme_from_file_name(path: impl AsRef<Path>) -> Option<Scheme> {
    let name = path.as_ref().file_name()?.to_str()?;
    [Scheme::Catmark, Scheme::Loop, Scheme::Bilinear]
        .into_iter()
        .find(|s| {
            name.strip_prefix(s.name())
                .is_some_and(|rest| rest.starts_with('_'))
        })
}
