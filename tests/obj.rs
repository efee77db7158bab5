//! The OBJ-with-tags reader and writer: hand-written snippets with known content, every error
//! with its line, shortest round-trip doubles, whole-file round trips of the OpenSubdiv corpus
//! (when present) and of our own shapes in `tests/shapes`, and the tag -> option mapping.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use knotwork::mesh::{scheme_from_file_name, ObjMesh};
use knotwork::subdiv::{
    CreasingMethod, EdgeCrease, FVarLinearInterpolation, Options, Scheme, TriangleSubdivision,
    VertexCorner, VtxBoundaryInterpolation,
};
use knotwork::Error;

fn parse(text: &str) -> ObjMesh {
    ObjMesh::parse(text, "<memory>").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn written(m: &ObjMesh) -> String {
    let mut out = Vec::new();
    m.write_to(&mut out).unwrap();
    String::from_utf8(out).unwrap()
}

fn round_trip(m: &ObjMesh) -> ObjMesh {
    let text = written(m);
    ObjMesh::parse(&text, "<written>").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn snippet_with_known_content() {
    let m = parse(
        "# a square and a triangle\r\n\
         v 0 0 0\r\n\
         v 1 0 0   # trailing comment\n\
         v 1 1 0\n\
         \tv  0 1 0\n\
         v 2 0.5 -1e-3\n\
         vn 0 0 1\n\
         vt 0 0\n\
         vt 1 0 0.25\n\
         vt 1 1\n\
         vt 0 1\n\
         s off\n\
         g group\n\
         o object\n\
         usemtl red\n\
         mtllib a.mtl\n\
         l 1 2\n\
         f 1/1/1 2/2/1 3/3/1 4/4/1\n\
         f -4/-3 -1/-2/1 -3/4\n\
         #t crease 2/1/0 0 1 5\n",
    );
    assert_eq!(m.vertex_count(), 5);
    assert_eq!(m.face_count(), 2);
    assert_eq!(m.positions[12..], [2.0, 0.5, -1e-3]);
    assert_eq!(m.uvs, [0., 0., 1., 0., 1., 1., 0., 1.]);
    assert_eq!(m.face_counts, [4, 3]);
    // -4 of 5 vertices is the second, -1 the fifth, -3 the third.
    assert_eq!(m.face_vertices, [0, 1, 2, 3, 1, 4, 2]);
    assert_eq!(m.face_uvs, Some(vec![0, 1, 2, 3, 1, 2, 3]));
    assert!(m.creases.is_empty() && m.corners.is_empty() && m.holes.is_empty());
    assert_eq!(m.options(), Options::default());
    assert_eq!(round_trip(&m), m);
}

#[test]
fn vertex_weights_colours_and_continued_lines_read_as_the_plain_records() {
    let plain = parse("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\nt corner 1/1/0 3 2\n");
    // The specification's weight, a colour (with and without alpha or weight), and faces
    // and tags continued over lines with a backslash.
    let decorated = parse(
        "v 0 0 0 1\n\
         v 1 0 0 0.25 0.5 0.75\n\
         v 1 1 0 0.1 0.2 0.3 1\n\
         v 0 1 0\n\
         f 1 2 \\\n\
         3 \\\n\
         4\n\
         t corner \\\n1/1/0 3 2\n",
    );
    assert_eq!(decorated, plain);
    // The line of an error is the line its record starts on.
    let err = ObjMesh::parse("v 0 0 0\nf 1 \\\n2 \\\n9\n", "x.obj").unwrap_err();
    assert!(err.to_string().starts_with("x.obj:2:"), "{err}");
    // A backslash on the last line continues nothing.
    assert_eq!(parse("v 0 0 0 \\").positions, vec![0.0; 3]);
}

#[test]
fn faces_without_vt_indices_have_no_face_uvs() {
    // vt records alone do not make face-varying data; neither do v//n corners.
    let m = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1//1 2//1 3//1\n");
    assert_eq!(m.face_vertices, [0, 1, 2]);
    assert_eq!(m.uvs, [0.0, 0.0]);
    assert_eq!(m.face_uvs, None);
    assert_eq!(m.descriptor().fvar_channels, vec![]);
    assert_eq!(round_trip(&m), m);
    // A few shared values for every corner are legal.
    let m = parse(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0.5 0.5\nvt 1 1\nf 1/1 2/1 3/2\nf 2/2 4/1 3/1\n",
    );
    assert_eq!(m.face_uvs, Some(vec![0, 0, 1, 1, 0, 0]));
    let d = m.descriptor();
    assert_eq!(d.fvar_channels.len(), 1);
    assert_eq!(d.fvar_channels[0].value_count, 2);
    assert_eq!(d.fvar_channels[0].value_indices, [0, 0, 1, 1, 0, 0]);
}

#[test]
fn tags_accumulate_and_options_take_the_last_line() {
    let m = parse(
        "t crease 2/1/0 0 1 2.5\n\
         t interpolateboundary 1/0/0 0\n\
         v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n\
         f 1 2 3 4\nf 2 5 6 3\n\
         t crease 4/1/0 1 2 2 3 0.3\n\
         t crease 4/2/0 4 5 5 2 1.7 10\n\
         t crease 2/1/0 3 0 -4\n\
         t corner 1/1/0 0 7.9\n\
         t corner 2/1/0 3 4 0.5\n\
         t corner 2/2/0 5 2 10.0 12.5\n\
         t hole 1/0/0 1\n\
         t hole 2/0/0 0 1\n\
         t hole 0/0/0\n\
         t interpolateboundary 1/0/0 2\n\
         t facevaryinginterpolateboundary 1/0/0 3\n\
         t creasemethod 0/0/1 normal\n\
         t creasemethod 0/0/1 chaikin\n\
         t smoothtriangles 0/0/1 smooth\n\
         t facevaryingpropagatecorners 1/0/0 1\n\
         t vertexedit 2/1/3 0 1 0.5 add P value\n\
         t somethingnew 0/2/1 1 2 word\n",
    );
    let f = |x: f64| x as f32 as f64;
    let e = |v0, v1, s: f64| EdgeCrease {
        v0,
        v1,
        sharpness: s,
    };
    assert_eq!(
        m.creases,
        [
            e(0, 1, 2.5),
            e(1, 2, f(0.3)),
            e(2, 3, f(0.3)),
            e(4, 5, f(1.7)),
            e(5, 2, 10.0),
            e(3, 0, 0.0), // negative counts as smooth
        ]
    );
    let c = |vertex, s: f64| VertexCorner {
        vertex,
        sharpness: s,
    };
    assert_eq!(
        m.corners,
        [c(0, f(7.9)), c(3, 0.5), c(4, 0.5), c(5, 10.0), c(2, 12.5)]
    );
    assert_eq!(m.holes, [1, 0, 1]);
    assert_eq!(m.vtx_boundary, Some(VtxBoundaryInterpolation::EdgeOnly));
    assert_eq!(m.fvar_linear, Some(FVarLinearInterpolation::CornersPlus2));
    assert_eq!(m.creasing, Some(CreasingMethod::Chaikin));
    assert_eq!(m.triangle_subdivision, Some(TriangleSubdivision::Smooth));
    let d = m.descriptor();
    assert_eq!(d.vertex_count, 6);
    assert_eq!(d.creases, m.creases);
    assert_eq!(d.corners, m.corners);
    assert_eq!(d.holes, m.holes);
    assert!(!d.left_handed);
    assert_eq!(round_trip(&m), m);
    // Sharpness is written in its short f32 form.
    let text = written(&m);
    assert!(text.contains("t crease 2/1/0 1 2 0.3\n"), "{text}");
    assert!(text.contains("t corner 1/1/0 0 7.9\n"), "{text}");
}

#[test]
fn every_tag_value_maps_to_its_option() {
    let base = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let opts = |tag: &str| parse(&format!("{base}{tag}\n")).options();
    let d = Options::default();
    assert_eq!(opts(""), d);
    assert_eq!(d.vtx_boundary, VtxBoundaryInterpolation::EdgeOnly);
    assert_eq!(d.fvar_linear, FVarLinearInterpolation::All);
    for (k, v) in [
        VtxBoundaryInterpolation::None,
        VtxBoundaryInterpolation::EdgeAndCorner,
        VtxBoundaryInterpolation::EdgeOnly,
    ]
    .into_iter()
    .enumerate()
    {
        let o = opts(&format!("t interpolateboundary 1/0/0 {k}"));
        assert_eq!(
            o,
            Options {
                vtx_boundary: v,
                ..d
            }
        );
    }
    for (k, v) in [
        FVarLinearInterpolation::None,
        FVarLinearInterpolation::CornersOnly,
        FVarLinearInterpolation::CornersPlus1,
        FVarLinearInterpolation::CornersPlus2,
        FVarLinearInterpolation::Boundaries,
        FVarLinearInterpolation::All,
    ]
    .into_iter()
    .enumerate()
    {
        let o = opts(&format!("t facevaryinginterpolateboundary 1/0/0 {k}"));
        assert_eq!(
            o,
            Options {
                fvar_linear: v,
                ..d
            }
        );
    }
    for (w, v) in [
        ("normal", CreasingMethod::Uniform),
        ("chaikin", CreasingMethod::Chaikin),
    ] {
        let o = opts(&format!("t creasemethod 0/0/1 {w}"));
        assert_eq!(o, Options { creasing: v, ..d });
    }
    for (w, v) in [
        ("catmark", TriangleSubdivision::Catmark),
        ("smooth", TriangleSubdivision::Smooth),
    ] {
        let o = opts(&format!("t smoothtriangles 0/0/1 {w}"));
        assert_eq!(
            o,
            Options {
                triangle_subdivision: v,
                ..d
            }
        );
    }
    // Each option written back reads as the same option.
    for tag in [
        "t interpolateboundary 1/0/0 0",
        "t interpolateboundary 1/0/0 1",
        "t interpolateboundary 1/0/0 2",
        "t facevaryinginterpolateboundary 1/0/0 0",
        "t facevaryinginterpolateboundary 1/0/0 5",
        "t creasemethod 0/0/1 normal",
        "t smoothtriangles 0/0/1 catmark",
    ] {
        let m = parse(&format!("{base}{tag}\n"));
        let text = written(&m);
        assert!(text.contains(&format!("{tag}\n")), "{text}");
        assert_eq!(round_trip(&m), m);
    }
}

#[test]
fn malformed_records_report_their_line() {
    let tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    // (text after the three vertices on lines 1-3, line of the error, message fragment)
    let cases: &[(&str, usize, &str)] = &[
        ("v 1 2\n", 4, "3 expected"),
        ("v 1 2 3 1 1\n", 4, "3 expected"),
        ("v 1 2 3 1 1 1 1 1\n", 4, "3 expected"),
        ("v 1 2 3 w\n", 4, "weight or colour \"w\" is not a number"),
        ("v 1 2 3 0.5 0.5 nan\n", 4, "not finite"),
        ("v 1 2 \\\n3 x\n", 4, "weight or colour"),
        // A comment after the backslash: the line does not end in one.
        (
            "f 1 2 \\ # continued\n3\n",
            4,
            "index \"\\\\\" is not an integer",
        ),
        ("v 1 x 3\n", 4, "not a number"),
        ("v 1 nan 3\n", 4, "not finite"),
        ("v inf 0 0\n", 4, "not finite"),
        ("v 0 0 1e999\n", 4, "not finite"),
        ("vt 1\n", 4, "2 or 3 expected"),
        ("vt 1 2 3 4\n", 4, "2 or 3 expected"),
        ("vt 0 -inf\n", 4, "not finite"),
        ("\nf 1 2\n", 5, "at least 3"),
        ("f 1 2 0\n", 4, "index 0"),
        ("f 1 2 4\n", 4, "out of range"),
        ("f 1 2 -4\n", 4, "out of range"),
        ("f 1 2 3.0\n", 4, "not an integer"),
        ("f 1 2 99999999999999999999\n", 4, "not an integer"),
        ("f 1 2 -9223372036854775808\n", 4, "out of range"),
        ("f 1 2 3/\n", 4, "malformed"),
        ("f 1 2 3/1/\n", 4, "malformed"),
        ("f 1 2 3/1/1/1\n", 4, "malformed"),
        ("f 1 2 3//0\n", 4, "normal index"),
        ("f 1 2 3//x\n", 4, "normal index"),
        ("f 1/1 2/1 3/1\n", 4, "vt index 1 out of range"),
        (
            "vt 0 0\nf 1/1 2/1 3/1\nf 1/1 2 3/1\n",
            6,
            "lacks a vt index",
        ),
        ("vt 0 0\nf 1 2 3\nf 1/1 2/1 3/1\n", 6, "has a vt index"),
        ("vt 0 0\nf 1/1 2 3\n", 5, "lacks a vt index"),
        // Forward references are not OBJ: the vertex must come first.
        ("f 1 2 4\nv 1 1 1\n", 4, "out of range"),
        ("t\n", 4, "without a tag name"),
        ("t crease\n", 4, "no I/F/S"),
        ("t crease 2/1 0 1 1\n", 4, "bad count header"),
        ("t crease 2/1/0/0 0 1 1\n", 4, "bad count header"),
        ("t crease 2/-1/0 0 1 1\n", 4, "bad count header"),
        ("t crease 2/1/0 0 1\n", 4, "declares 3 arguments"),
        ("t crease 2/1/0 0 1 1 1\n", 4, "declares 3 arguments"),
        ("t vertexedit 1/0/0\n", 4, "declares 1 arguments"),
        ("t crease 18446744073709551615/1/1 0\n", 4, "overflow"),
        ("t crease 2/1/0 0 x 1\n", 4, "not an integer"),
        ("t crease 2/1/0 0 1.5 1\n", 4, "not an integer"),
        ("t crease 2/1/0 0 1 y\n", 4, "not a number"),
        ("t crease 2/1/0 0 1 nan\n", 4, "NaN"),
        ("t crease 2/1/0 0 -1 1\n", 4, "negative"),
        ("t crease 3/1/0 0 1 2 1\n", 4, "2k/1/0"),
        ("t crease 4/3/0 0 1 1 2 1 1 1\n", 4, "2k/1/0"),
        ("t crease 0/1/0 1\n", 4, "2k/1/0"),
        ("t crease 2/1/1 0 1 1 w\n", 4, "2k/1/0"),
        ("t crease 2/1/0 0 3 1\n", 4, "crease vertex 3 out of range"),
        // Vertices that exist but share no face edge, reported at the tag's line.
        (
            "v 5 5 5\nf 1 2 3\nt crease 2/1/0 0 3 1\n",
            6,
            "crease 0 3: the vertices share no face edge",
        ),
        (
            "t crease 4/1/0 0 1 1 1 2\nf 1 2 3\n",
            4,
            "crease 1 1: the vertices share no face edge",
        ),
        ("t corner 1/1/0 3 1\n", 4, "corner vertex 3 out of range"),
        ("t corner 1/0/0 0\n", 4, "k/1/0"),
        ("t corner 2/3/0 0 1 1 1 1\n", 4, "k/1/0"),
        ("t corner 1/1/0 -2 1\n", 4, "negative"),
        ("f 1 2 3\nt hole 1/0/0 1\n", 5, "hole face 1 out of range"),
        ("t hole 1/1/0 0 1\n", 4, "N/0/0"),
        ("t hole 1/0/0 -1\n", 4, "negative"),
        ("t interpolateboundary 1/0/0 3\n", 4, "not in 0..=2"),
        ("t interpolateboundary 1/0/0 -1\n", 4, "negative"),
        ("t interpolateboundary 2/0/0 1 1\n", 4, "1/0/0"),
        ("t interpolateboundary 0/0/1 edge\n", 4, "1/0/0"),
        (
            "t facevaryinginterpolateboundary 1/0/0 6\n",
            4,
            "not in 0..=5",
        ),
        ("t creasemethod 0/0/1 uniform\n", 4, "normal or chaikin"),
        ("t creasemethod 1/0/0 1\n", 4, "0/0/1"),
        ("t smoothtriangles 0/0/1 loop\n", 4, "catmark or smooth"),
        ("t smoothtriangles 0/0/2 smooth smooth\n", 4, "0/0/1"),
    ];
    for &(tail, line, fragment) in cases {
        let text = format!("{tri}{tail}");
        match ObjMesh::parse(&text, "shape.obj") {
            Err(Error::Parse {
                file,
                line: l,
                message,
            }) => {
                assert_eq!(file, "shape.obj");
                assert_eq!(l, line, "{tail:?}: {message}");
                assert!(message.contains(fragment), "{tail:?}: {message}");
            }
            other => panic!("{tail:?}: expected a parse error, got {other:?}"),
        }
    }
}

#[test]
fn coordinates_round_trip_to_the_same_doubles() {
    let awkward = [
        0.1 + 0.2,
        1e-300,
        5e-324,
        -0.0,
        1e300,
        f64::MAX,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE / 3.0,
        1.0 / 3.0,
        std::f64::consts::PI,
        -2.5e-17,
        123_456_789.0 / 7.0,
    ];
    let mut m = ObjMesh::default();
    for (i, &x) in awkward.iter().enumerate() {
        m.positions.extend([x, -x, i as f64]);
        m.uvs.extend([x, 1.0 - x]);
    }
    let back = round_trip(&m);
    assert_eq!(back.positions.len(), m.positions.len());
    for (a, b) in back
        .positions
        .iter()
        .chain(&back.uvs)
        .zip(m.positions.iter().chain(&m.uvs))
    {
        assert_eq!(a.to_bits(), b.to_bits(), "{a:?} vs {b:?}");
    }
    assert!(back.positions[9].is_sign_negative(), "-0.0 keeps its sign");
}

#[test]
fn writer_refuses_what_the_reader_would_refuse() {
    let good = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\n");
    let refuse = |m: &ObjMesh| {
        let mut out = Vec::new();
        let e = m.write_to(&mut out).unwrap_err();
        assert!(out.is_empty(), "nothing written before {e}");
        e
    };
    let mut m = good.clone();
    m.positions.push(1.0);
    assert!(matches!(refuse(&m), Error::CountMismatch { .. }));
    let mut m = good.clone();
    m.positions[4] = f64::NAN;
    assert!(matches!(refuse(&m), Error::NonFinite { index: 4, .. }));
    let mut m = good.clone();
    m.uvs[1] = f64::INFINITY;
    assert!(matches!(refuse(&m), Error::InvalidArgument(_)));
    let mut m = good.clone();
    m.face_counts = vec![2];
    m.face_vertices.pop();
    m.face_uvs = Some(vec![0, 0]);
    assert_eq!(refuse(&m), Error::FaceTooSmall { face: 0, size: 2 });
    let mut m = good.clone();
    m.face_vertices[2] = 3;
    assert!(matches!(
        refuse(&m),
        Error::FaceVertexOutOfRange { vertex: 3, .. }
    ));
    let mut m = good.clone();
    m.face_uvs = Some(vec![0, 1, 0]);
    assert!(matches!(
        refuse(&m),
        Error::FVarIndexOutOfRange { value: 1, .. }
    ));
    let mut m = good.clone();
    m.face_uvs = Some(vec![0, 0]);
    assert!(matches!(refuse(&m), Error::CountMismatch { .. }));
    let mut m = good.clone();
    m.creases.push(EdgeCrease {
        v0: 0,
        v1: 1,
        sharpness: -1.0,
    });
    assert!(matches!(refuse(&m), Error::InvalidSharpness { .. }));
    let mut m = good.clone();
    m.creases.push(EdgeCrease {
        v0: 2,
        v1: 2,
        sharpness: 1.0,
    });
    assert_eq!(
        refuse(&m),
        Error::CreaseNotAnEdge {
            crease: 0,
            v0: 2,
            v1: 2
        }
    );
    let mut m = good.clone();
    m.corners.push(VertexCorner {
        vertex: 3,
        sharpness: 1.0,
    });
    assert!(matches!(
        refuse(&m),
        Error::IndexOutOfRange { index: 3, .. }
    ));
    let mut m = good.clone();
    m.holes.push(1);
    assert!(matches!(refuse(&m), Error::HoleOutOfRange { face: 1, .. }));
}

#[test]
fn files_read_and_write_with_their_path_in_errors() {
    let dir = std::env::temp_dir().join(format!("knotwork-obj-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let missing = dir.join("missing.obj");
    match ObjMesh::read(&missing) {
        Err(Error::Io { path, .. }) => assert!(path.ends_with("missing.obj")),
        other => panic!("{other:?}"),
    }
    let m = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt corner 1/1/0 2 1.5\n");
    let path = dir.join("tri.obj");
    m.write(&path).unwrap();
    assert_eq!(ObjMesh::read(&path).unwrap(), m);
    match m.write(&dir.join("no-such-dir").join("x.obj")) {
        Err(Error::Io { path, .. }) => assert!(path.ends_with("x.obj")),
        other => panic!("{other:?}"),
    }
    let bad = dir.join("bad.obj");
    std::fs::write(&bad, b"v 0 0 0\nv 1 0 0\nv 0 \xff 0\n").unwrap();
    match ObjMesh::read(&bad) {
        Err(Error::Parse { line, message, .. }) => {
            assert_eq!(line, 3);
            assert!(message.contains("UTF-8"));
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_face_with_a_million_corners_is_legal() {
    let n = 1_000_000;
    let mut text = String::with_capacity(20 * n);
    for i in 0..n {
        text.push_str(&format!("v {i} {} 0\n", i % 7));
    }
    text.push('f');
    for i in 1..=n {
        text.push_str(&format!(" {i}"));
    }
    text.push('\n');
    let m = parse(&text);
    assert_eq!(m.face_counts, [n]);
    assert_eq!(m.face_vertices[n - 1], n - 1);
}

#[test]
fn scheme_comes_from_the_file_name_prefix() {
    assert_eq!(
        scheme_from_file_name("a/b/catmark_cube.obj"),
        Some(Scheme::Catmark)
    );
    assert_eq!(scheme_from_file_name("loop_x.obj"), Some(Scheme::Loop));
    assert_eq!(
        scheme_from_file_name(Path::new("/t/bilinear_q.obj")),
        Some(Scheme::Bilinear)
    );
    assert_eq!(scheme_from_file_name("catmark.obj"), None);
    assert_eq!(scheme_from_file_name("loopy_x.obj"), None);
    assert_eq!(scheme_from_file_name("catmark_dir/cube.obj"), None);
    assert_eq!(scheme_from_file_name("x_catmark_cube.obj"), None);
}

// ---- whole files ---------------------------------------------------------------------------

fn obj_files(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "obj"))
        .collect();
    files.sort();
    files
}

fn conformance_dir() -> PathBuf {
    std::env::var_os("KNOTWORK_CONFORMANCE_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/conformance"))
}

/// The README's table of the corpus: name -> (scheme, vertices, faces, features).
fn corpus_table(readme: &str) -> Vec<(String, String, usize, usize, String)> {
    readme
        .lines()
        .filter_map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            let name = cells.get(1)?.strip_prefix('`')?.strip_suffix('`')?;
            Some((
                name.to_string(),
                cells[2].to_string(),
                cells[3].parse().ok()?,
                cells[4].parse().ok()?,
                cells[5].to_string(),
            ))
        })
        .collect()
}

#[test]
fn corpus_parses_as_its_readme_describes_and_round_trips() {
    let dir = conformance_dir();
    let shapes = dir.join("shapes");
    if !shapes.is_dir() {
        println!("corpus not found, skipped ({})", dir.display());
        return;
    }
    // Every shape parses and round-trips; those the README's table describes (all of the
    // public corpus) must also have what it says.
    let files = obj_files(&shapes);
    for path in &files {
        let m = ObjMesh::read(path).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(round_trip(&m), m, "{}", path.display());
    }
    let readme = std::fs::read_to_string(dir.join("README.md")).unwrap_or_default();
    let table = corpus_table(&readme);
    let listed: HashSet<&str> = table.iter().map(|t| &t.0[..]).collect();
    let unlisted = files
        .iter()
        .filter(|p| !listed.contains(p.file_name().unwrap().to_str().unwrap()))
        .count();
    println!(
        "{} shapes in the README's table, {unlisted} more",
        table.len()
    );
    if dir.join("README.md").is_file() && table.is_empty() {
        panic!("no shape table in {}", dir.join("README.md").display());
    }
    for (name, scheme, vertices, faces, features) in &table {
        let path = shapes.join(name);
        let m = ObjMesh::read(&path).unwrap();
        assert_eq!(
            scheme_from_file_name(&path).map(Scheme::name),
            Some(&scheme[..])
        );
        assert_eq!(
            (m.vertex_count(), m.face_count()),
            (*vertices, *faces),
            "{name}"
        );
        let has = |f: &str| features.contains(f);
        assert_eq!(m.face_uvs.is_some(), has("face-varying"), "{name}");
        assert_eq!(!m.holes.is_empty(), has("holes"), "{name}");
        assert_eq!(!m.corners.is_empty(), has("corners"), "{name}");
        let semi = m
            .creases
            .iter()
            .any(|c| c.sharpness > 0.0 && c.sharpness < 10.0);
        let inf = m.creases.iter().any(|c| c.sharpness >= 10.0);
        assert_eq!(semi, has("semi-sharp creases"), "{name}");
        assert_eq!(inf, has("infinitely sharp creases"), "{name}");
        assert_eq!(
            m.creasing == Some(CreasingMethod::Chaikin),
            has("Chaikin"),
            "{name}"
        );
        let normal = m.creasing == Some(CreasingMethod::Uniform);
        assert_eq!(normal, has("creasemethod normal"), "{name}");
        assert_eq!(
            m.triangle_subdivision.is_some(),
            has("smooth weights"),
            "{name}"
        );
        assert_eq!(m.fvar_linear.is_some(), has("(FVAR_LINEAR_"), "{name}");
        if has("interpolateboundary 0") {
            assert_eq!(
                m.vtx_boundary,
                Some(VtxBoundaryInterpolation::None),
                "{name}"
            );
        }
        if has("boundary (edge-and-corner)") {
            assert_eq!(
                m.options().vtx_boundary,
                VtxBoundaryInterpolation::EdgeAndCorner
            );
        }
        if has("boundary (edge-only)") {
            assert_eq!(m.options().vtx_boundary, VtxBoundaryInterpolation::EdgeOnly);
        }
        if scheme == "loop" {
            assert!(m.face_counts.iter().all(|&n| n == 3), "{name}");
        }
        assert_eq!(round_trip(&m), m, "{name}");
    }
}

/// Topology checks the generator also makes: faces of three or more distinct vertices
/// (except in the shape of folded faces), creases on edges, tag indices in range, loop
/// shapes of triangles.
fn check_valid_topology(name: &str, m: &ObjMesh) {
    let mut edges = HashSet::new();
    let mut start = 0;
    for &n in &m.face_counts {
        let f = &m.face_vertices[start..start + n];
        let distinct: HashSet<_> = f.iter().collect();
        if name != "catmark_nonman_folded.obj" {
            assert_eq!(distinct.len(), n, "{name}: repeated vertex in {f:?}");
        }
        for k in 0..n {
            let (a, b) = (f[k], f[(k + 1) % n]);
            edges.insert((a.min(b), a.max(b)));
        }
        start += n;
    }
    for c in &m.creases {
        assert!(
            edges.contains(&(c.v0.min(c.v1), c.v0.max(c.v1))),
            "{name}: {c:?}"
        );
    }
    if name.starts_with("loop_") {
        assert!(m.face_counts.iter().all(|&n| n == 3), "{name}");
    }
}

#[test]
fn our_shapes_parse_are_valid_and_round_trip() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/shapes");
    let files = obj_files(&dir);
    assert!((25..=40).contains(&files.len()), "{} shapes", files.len());
    for path in &files {
        let name = path.file_name().unwrap().to_str().unwrap();
        let text = std::fs::read_to_string(path).unwrap();
        assert!(text.starts_with("# "), "{name} starts with a comment");
        assert!(scheme_from_file_name(path).is_some(), "{name}");
        let m = ObjMesh::read(path).unwrap();
        assert!(m.face_count() <= 500, "{name}");
        check_valid_topology(name, &m);
        assert_eq!(round_trip(&m), m, "{name}");
    }
}

#[test]
fn shapes_are_what_the_generator_writes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let run = std::process::Command::new("python3")
        .arg(root.join("scripts/make_shapes.py"))
        .arg("--check")
        .output();
    match run {
        Ok(out) => assert!(
            out.status.success(),
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
        Err(e) => println!("python3 not available ({e}), skipped"),
    }
}

#[test]
fn infinite_sharpness_reads_and_writes() {
    let m = parse(
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt corner 1/1/0 1 inf\nt crease 2/1/0 0 2 1e40\n",
    );
    assert_eq!(m.corners[0].sharpness, f64::INFINITY);
    // 1e40 is beyond f32: OpenSubdiv's float makes it infinite too.
    assert_eq!(m.creases[0].sharpness, f64::INFINITY);
    assert!(written(&m).contains("t corner 1/1/0 1 inf\n"));
    assert_eq!(round_trip(&m), m);
}
