//! Stencil tables against level-by-level interpolation: applying the stencils of a level to
//! the base positions gives the interpolated points, limit stencils give the limit of the
//! last level, rows are affine (weights sum to 1) or differences (tangents sum to 0), and a
//! point depends on exactly the control vertices its stencil names.

use std::path::{Path, PathBuf};

mod common;

use knotwork::mesh::{scheme_from_file_name, ObjMesh};
use knotwork::subdiv::{
    EdgeCrease, Options, Refiner, Scheme, StencilTable, TopologyDescriptor, VertexCorner,
};
use knotwork::Error;

const LEVELS: usize = 3;

fn shapes() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/shapes");
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "obj"))
        .collect();
    v.sort();
    assert!(v.len() >= 30, "shape corpus missing");
    v
}

/// A refiner and base positions for a shape file (vertex topology only).
fn load(path: &Path, levels: usize) -> (Refiner, Vec<f64>) {
    let mesh = ObjMesh::read(path).unwrap();
    let mut desc = mesh.descriptor();
    desc.fvar_channels.clear();
    let scheme = scheme_from_file_name(path).unwrap();
    let r = Refiner::try_new(&desc, scheme, mesh.options(), levels).unwrap();
    (r, mesh.positions)
}

/// A unit cube with one creased edge loop and a corner, built here.
fn cube() -> (TopologyDescriptor, Vec<f64>) {
    let mut p = Vec::new();
    for i in 0..8 {
        p.extend([(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64]);
    }
    let faces = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let desc = TopologyDescriptor {
        vertex_count: 8,
        face_counts: vec![4; 6],
        face_vertices: faces.iter().flatten().copied().collect(),
        creases: vec![
            EdgeCrease {
                v0: 0,
                v1: 1,
                sharpness: 1.5,
            },
            EdgeCrease {
                v0: 1,
                v1: 3,
                sharpness: 10.0,
            },
        ],
        corners: vec![VertexCorner {
            vertex: 6,
            sharpness: 2.25,
        }],
        ..Default::default()
    };
    (desc, p)
}

fn scale(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// Largest difference relative to the coordinate scale of the base mesh.
fn rel_diff(a: &[f64], b: &[f64], scale: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
        / scale
}

fn check_interpolation(name: &str, r: &Refiner, base: &[f64]) -> f64 {
    let s = scale(base);
    let all = r.interpolate_all(3, base).unwrap();
    let mut worst = 0.0f64;
    for (l, expected) in all.iter().enumerate() {
        let st = r.stencils(l).unwrap();
        assert_eq!(
            st.len(),
            r.level(l).unwrap().vertex_count,
            "{name} level {l}"
        );
        assert_eq!(st.control_vertices(), base.len() / 3);
        let got = st.apply(3, base).unwrap();
        let d = rel_diff(&got, expected, s);
        assert!(d <= 1e-13, "{name} level {l}: stencils differ by {d:e}");
        worst = worst.max(d);
    }
    worst
}

#[test]
fn stencils_reproduce_interpolation_on_every_shape() {
    let mut worst = 0.0f64;
    let mut schemes = [0usize; 3];
    for path in shapes() {
        let (r, base) = load(&path, LEVELS);
        schemes[r.scheme() as usize] += 1;
        let name = path.file_name().unwrap().to_string_lossy();
        worst = worst.max(check_interpolation(&name, &r, &base));
    }
    assert!(schemes.iter().all(|&n| n > 0), "every scheme covered");
    println!("max relative difference stencils vs interpolate: {worst:e}");
}

#[test]
fn stencils_reproduce_interpolation_on_a_creased_cube() {
    let (desc, base) = cube();
    for scheme in [Scheme::Catmark, Scheme::Bilinear] {
        let r = Refiner::try_new(&desc, scheme, Options::default(), 4).unwrap();
        check_interpolation("cube", &r, &base);
    }
}

#[test]
fn level_zero_is_the_identity() {
    let (desc, _) = cube();
    let r = Refiner::try_new(&desc, Scheme::Catmark, Options::default(), 1).unwrap();
    assert_eq!(r.stencils(0).unwrap(), StencilTable::identity(8).unwrap());
    assert!(matches!(
        r.stencils(2),
        Err(Error::IndexOutOfRange { index: 2, len: 2 })
    ));
}

#[test]
fn limit_stencils_reproduce_limit_of_interpolation() {
    let mut worst = 0.0f64;
    for path in shapes() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let (r, base) = load(&path, 2);
        let s = scale(&base);
        let last = r.interpolate(2, 3, &base).unwrap();
        let expected = r.limit(3, &last).unwrap();
        let ls = r.limit_stencils().unwrap();
        for (what, table, exp) in [
            ("positions", &ls.positions, &expected.positions),
            ("tangent1", &ls.tangent1, &expected.tangent1),
            ("tangent2", &ls.tangent2, &expected.tangent2),
        ] {
            // Tangents are not normalized: compare relative to their own magnitude too.
            let got = table.apply(3, &base).unwrap();
            let d = rel_diff(&got, exp, s.max(scale(exp)));
            assert!(d <= 1e-13, "{name} {what}: differs by {d:e}");
            worst = worst.max(d);
        }
    }
    println!("max relative difference limit stencils vs limit: {worst:e}");
}

/// Every row's weights sum to `target` (1 for points, 0 for tangents), to rounding of the
/// weights' magnitudes.
fn check_sums(name: &str, t: &StencilTable, target: f64) {
    for i in 0..t.len() {
        let (_, w) = t.stencil(i);
        let sum: f64 = w.iter().sum();
        let mag: f64 = w.iter().map(|x| x.abs()).sum::<f64>().max(1.0);
        assert!(
            (sum - target).abs() <= 1e-14 * mag * w.len().max(1) as f64,
            "{name} row {i}: sum {sum}"
        );
    }
}

#[test]
fn rows_are_a_partition_of_unity_and_tangent_rows_sum_to_zero() {
    for path in shapes() {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let (r, _) = load(&path, LEVELS);
        for l in 0..=LEVELS {
            check_sums(&name, &r.stencils(l).unwrap(), 1.0);
        }
        let ls = r.limit_stencils().unwrap();
        check_sums(&name, &ls.positions, 1.0);
        check_sums(&name, &ls.tangent1, 0.0);
        check_sums(&name, &ls.tangent2, 0.0);
    }
}

#[test]
fn stencil_rows_have_no_duplicate_indices() {
    for path in shapes() {
        let (r, _) = load(&path, 2);
        let t = r.stencils(2).unwrap();
        for i in 0..t.len() {
            let (idx, _) = t.stencil(i);
            let mut s = idx.to_vec();
            s.sort_unstable();
            s.dedup();
            assert_eq!(s.len(), idx.len(), "{path:?} row {i}");
            assert!(idx.iter().all(|&j| (j as usize) < t.control_vertices()));
        }
    }
}

/// Moving control vertex `k` changes (by interpolation, independently of the stencils)
/// exactly the points whose stencils give `k` a nonzero weight.
#[test]
fn moving_a_control_vertex_changes_exactly_the_points_that_reference_it() {
    let names = [
        "catmark_box_noisy.obj",
        "catmark_holes_torus.obj",
        "catmark_creases_uniform.obj",
        "loop_icosphere_noisy.obj",
        "loop_open_edgecorner.obj",
    ];
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/shapes");
    for name in names {
        let (r, base) = load(&dir.join(name), LEVELS);
        let st = r.stencils(LEVELS).unwrap();
        let before = r.interpolate(LEVELS, 3, &base).unwrap();
        let n = base.len() / 3;
        for k in [0, n / 3, n / 2, n - 1] {
            let mut moved = base.clone();
            moved[3 * k] += 1.0;
            moved[3 * k + 2] -= 0.5;
            let after = r.interpolate(LEVELS, 3, &moved).unwrap();
            let mut referencing = 0;
            for i in 0..st.len() {
                let (idx, w) = st.stencil(i);
                let refs = idx
                    .iter()
                    .zip(w)
                    .any(|(&j, &w)| j as usize == k && w != 0.0);
                let changed = before[3 * i..3 * i + 3] != after[3 * i..3 * i + 3];
                assert_eq!(refs, changed, "{name}: vertex {k}, point {i}");
                referencing += refs as usize;
            }
            assert!(referencing > 0, "{name}: vertex {k} influences something");
        }
    }
}

#[test]
fn apply_into_reuses_the_buffer_and_checks_its_input() {
    let (desc, base) = cube();
    let r = Refiner::try_new(&desc, Scheme::Catmark, Options::default(), 2).unwrap();
    let st = r.stencils(2).unwrap();
    let mut dst = vec![7.0; st.len() * 3];
    st.apply_into(3, &base, &mut dst).unwrap();
    assert_eq!(dst, st.apply(3, &base).unwrap());
    // Width 1 over one coordinate equals that coordinate of the width-3 result.
    let xs: Vec<f64> = base.iter().step_by(3).copied().collect();
    let x_only = st.apply(1, &xs).unwrap();
    assert!(x_only
        .iter()
        .zip(dst.iter().step_by(3))
        .all(|(a, b)| a == b));

    let sentinel = dst.clone();
    assert!(matches!(
        st.apply_into(0, &base, &mut dst),
        Err(Error::InvalidArgument(m)) if m.contains("width")
    ));
    assert!(matches!(
        st.apply_into(3, &base[..21], &mut dst),
        Err(Error::CountMismatch {
            expected: 24,
            found: 21,
            ..
        })
    ));
    assert!(matches!(
        st.apply_into(3, &base, &mut dst[..3]),
        Err(Error::CountMismatch { found: 3, .. })
    ));
    let mut bad = base.clone();
    bad[5] = f64::NAN;
    assert!(matches!(
        st.apply_into(3, &bad, &mut dst),
        Err(Error::NonFinite { index: 5, .. })
    ));
    assert_eq!(dst, sentinel, "output untouched on error");
}

#[test]
fn borrowed_rows_apply_as_the_table_and_are_checked() {
    use knotwork::subdiv::stencil::apply_csr;
    let (desc, base) = cube();
    let r = Refiner::try_new(&desc, Scheme::Catmark, Options::default(), 2).unwrap();
    let st = r.stencils(2).unwrap();
    let mut dst = vec![0.0; st.len() * 3];
    apply_csr(
        8,
        st.offsets(),
        st.indices(),
        st.weights(),
        3,
        &base,
        &mut dst,
    )
    .unwrap();
    assert_eq!(dst, st.apply(3, &base).unwrap());

    let sentinel = dst.clone();
    let mut off = st.offsets().to_vec();
    off[0] = 1;
    let e = apply_csr(8, &off, st.indices(), st.weights(), 3, &base, &mut dst);
    assert!(matches!(e, Err(Error::InvalidArgument(m)) if m.contains("start at 0")));
    let mut off = st.offsets().to_vec();
    off.swap(3, 4);
    let e = apply_csr(8, &off, st.indices(), st.weights(), 3, &base, &mut dst);
    assert!(matches!(e, Err(Error::InvalidArgument(m)) if m.contains("decrease at 4")));
    let n = st.entries();
    let e = apply_csr(
        8,
        st.offsets(),
        &st.indices()[..n - 1],
        st.weights(),
        3,
        &base,
        &mut dst,
    );
    assert!(
        matches!(e, Err(Error::CountMismatch { expected, found, .. }) if expected == n && found == n - 1)
    );
    let e = apply_csr(
        8,
        st.offsets(),
        st.indices(),
        &st.weights()[..n - 1],
        3,
        &base,
        &mut dst,
    );
    assert!(matches!(
        e,
        Err(Error::CountMismatch {
            what: "stencil weights",
            ..
        })
    ));
    let mut idx = st.indices().to_vec();
    idx[7] = 8;
    let e = apply_csr(8, st.offsets(), &idx, st.weights(), 3, &base, &mut dst);
    assert!(matches!(
        e,
        Err(Error::IndexOutOfRange { index: 8, len: 8 })
    ));
    let mut w = st.weights().to_vec();
    w[2] = f64::INFINITY;
    let e = apply_csr(8, st.offsets(), st.indices(), &w, 3, &base, &mut dst);
    assert!(matches!(e, Err(Error::NonFinite { index: 2, .. })));
    assert_eq!(dst, sentinel, "output untouched on error");
}

#[test]
fn tables_from_parts_are_checked_and_round_trip() {
    let (desc, base) = cube();
    let r = Refiner::try_new(&desc, Scheme::Catmark, Options::default(), 1).unwrap();
    let st = r.stencils(1).unwrap();
    let (cv, o, i, w) = st.clone().into_parts();
    let back = StencilTable::from_parts(cv, o.clone(), i.clone(), w.clone()).unwrap();
    assert_eq!(back, st);
    assert_eq!(back.apply(3, &base).unwrap(), st.apply(3, &base).unwrap());
    let mut bad = i.clone();
    bad[3] = 8;
    assert!(matches!(
        StencilTable::from_parts(8, o.clone(), bad, w.clone()),
        Err(Error::IndexOutOfRange { index: 8, len: 8 })
    ));
    assert!(matches!(
        StencilTable::from_parts(8, vec![], i, w),
        Err(Error::InvalidArgument(m)) if m.contains("start at 0")
    ));
}

/// Level-1 tables of a few thousand rows are kept in the blocks their parallel tasks built:
/// every stencil, the whole-table slices, the copy into one array and the application must
/// read them as one table.
#[test]
fn tables_kept_in_blocks_read_as_one_table() {
    for (scheme, triangles) in [(Scheme::Catmark, false), (Scheme::Loop, true)] {
        let (desc, base) = common::torus(48, 40, triangles);
        let r = Refiner::try_new(&desc, scheme, Options::default(), 1).unwrap();
        let st = r.stencils(1).unwrap();
        assert_eq!(st.len(), r.level(1).unwrap().vertex_count);
        assert!(
            st.len() > 4 * 1024,
            "{scheme:?}: too few rows for several blocks"
        );
        let (o, idx, w) = (st.offsets(), st.indices(), st.weights());
        assert_eq!(o.len(), st.len() + 1);
        assert_eq!((o[0] as usize, o[st.len()] as usize), (0, st.entries()));
        assert_eq!((idx.len(), w.len()), (st.entries(), st.entries()));
        for i in 0..st.len() {
            let (a, b) = (o[i] as usize, o[i + 1] as usize);
            assert_eq!(
                st.stencil(i),
                (&idx[a..b], &w[a..b]),
                "{scheme:?} stencil {i}"
            );
        }
        let (cv, o, idx, w) = st.clone().into_parts();
        let flat = StencilTable::from_parts(cv, o, idx, w).unwrap();
        assert_eq!(flat, st);
        // Width 3 takes the fixed-width kernel, 5 the general one; both bit for bit.
        for width in [3, 5] {
            let src: Vec<f64> = (0..width * cv)
                .map(|k| base[k % base.len()] + k as f64)
                .collect();
            let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
            assert_eq!(
                bits(st.apply(width, &src).unwrap()),
                bits(flat.apply(width, &src).unwrap()),
                "{scheme:?} width {width}"
            );
        }
        check_interpolation(&format!("{scheme:?} torus"), &r, &base);
    }
}
