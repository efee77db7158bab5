//! `knotwork subdivide --scheme centroid|sqrt3|butterfly`: the written OBJ is the core's
//! result (positions read back to the same doubles), creases come from the file's tags, and
//! `--limit` is refused.

use knotwork::mesh::ObjMesh;
use knotwork::subdiv::schemes::{subdivide, Method};
use knotwork::subdiv::EdgeCrease;
use std::process::Command;

fn octahedron() -> ObjMesh {
    let positions = vec![
        1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.1, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.9, 0.0, 0.0, -1.0,
    ];
    let faces = [
        [0, 2, 4],
        [2, 1, 4],
        [1, 3, 4],
        [3, 0, 4],
        [2, 0, 5],
        [1, 2, 5],
        [3, 1, 5],
        [0, 3, 5],
    ];
    ObjMesh {
        positions,
        face_counts: vec![3; 8],
        face_vertices: faces.iter().flatten().copied().collect(),
        creases: vec![
            EdgeCrease {
                v0: 0,
                v1: 2,
                sharpness: 10.0,
            },
            EdgeCrease {
                v0: 2,
                v1: 1,
                sharpness: 10.0,
            },
        ],
        ..ObjMesh::default()
    }
}

#[test]
fn the_cli_writes_the_schemes_results() {
    let dir = std::env::temp_dir().join(format!("knotwork-cli-schemes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("octahedron.obj");
    let mesh = octahedron();
    mesh.write(&input).unwrap();
    for m in [Method::Sqrt3, Method::Butterfly, Method::Centroid] {
        let output = dir.join(format!("{}.obj", m.name()));
        let status = Command::new(env!("CARGO_BIN_EXE_knotwork"))
            .args(["subdivide", "--scheme", m.name(), "--levels", "2"])
            .arg(&input)
            .arg("-o")
            .arg(&output)
            .output()
            .unwrap();
        assert!(status.status.success(), "{status:?}");
        let got = ObjMesh::read(&output).unwrap();
        let want = subdivide(&mesh.descriptor(), m, 3, &mesh.positions, 2).unwrap();
        assert_eq!(got.positions, want.points);
        assert_eq!(got.face_counts, want.face_counts);
        let fv: Vec<usize> = want.face_vertices.iter().map(|&v| v as usize).collect();
        assert_eq!(got.face_vertices, fv);
        // The creases were read from the tags: without them the result differs.
        let mut smooth = mesh.descriptor();
        smooth.creases.clear();
        let s = subdivide(&smooth, m, 3, &mesh.positions, 2).unwrap();
        assert_ne!(s.points, want.points);
        let limit = Command::new(env!("CARGO_BIN_EXE_knotwork"))
            .args([
                "subdivide",
                "--scheme",
                m.name(),
                "--levels",
                "1",
                "--limit",
            ])
            .arg(&input)
            .arg("-o")
            .arg(&output)
            .output()
            .unwrap();
        assert_eq!(limit.status.code(), Some(2));
        let err = String::from_utf8_lossy(&limit.stderr);
        assert!(err.contains("--limit is not available for"), "{err}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Face-varying data have no rules in these schemes: the output has no `vt`, and stderr says
/// so unless `--ignore-fvar` asks for that.
#[test]
fn the_cli_says_when_it_drops_texture_coordinates() {
    let dir = std::env::temp_dir().join(format!("knotwork-cli-fvar-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("octahedron_uv.obj");
    let mut mesh = octahedron();
    mesh.uvs = (0..6).flat_map(|i| [i as f64 / 6.0, 0.5]).collect();
    mesh.face_uvs = Some(mesh.face_vertices.clone());
    mesh.write(&input).unwrap();
    let output = dir.join("out.obj");
    for (flags, noted) in [(&[][..], true), (&["--ignore-fvar"][..], false)] {
        let run = Command::new(env!("CARGO_BIN_EXE_knotwork"))
            .args(["subdivide", "--scheme", "butterfly", "--levels", "1"])
            .args(flags)
            .arg(&input)
            .arg("-o")
            .arg(&output)
            .output()
            .unwrap();
        assert!(run.status.success(), "{run:?}");
        let err = String::from_utf8_lossy(&run.stderr);
        assert_eq!(err.contains("has no face-varying rules"), noted, "{err}");
        let got = ObjMesh::read(&output).unwrap();
        assert!(got.face_uvs.is_none() && got.uvs.is_empty());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
