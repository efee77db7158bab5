//! The `knotwork` command-line tool.
//!
//! ```text
//! knotwork subdivide [--scheme catmark|loop|bilinear|centroid|sqrt3|butterfly] --levels N [--limit]
//!                    [--boundary none|edge|edge-and-corner]
//!                    [--fvar none|corners-only|corners-plus1|corners-plus2|boundaries|all]
//!                    [--crease-method uniform|chaikin] [--tri-sub catmark|smooth]
//!                    [--ignore-fvar] IN.obj -o OUT.obj
//! ```
//!
//! The input's tags set the options unless a flag overrides them; the scheme comes from
//! `--scheme`, else from the file-name prefix (`catmark_`, `loop_`, `bilinear_`), else
//! Catmull–Clark. The output holds the last level without its hole faces, with `vt` values and
//! `f v/t` corners when the input has face-varying data (`--ignore-fvar` drops it); with
//! `--limit` positions and face-varying values are replaced by their limits. The schemes
//! beyond OpenSubdiv (`centroid`, `sqrt3`, `butterfly`, `knotwork::subdiv::schemes`) refine
//! positions only: they take creases and corners from the tags, drop face-varying data, and
//! have no `--limit`; the option flags do not apply to them.

use std::path::PathBuf;
use std::process::ExitCode;

use knotwork::mesh::{scheme_from_file_name, ObjMesh};
use knotwork::subdiv::schemes::{self, Method};
use knotwork::subdiv::{
    CreasingMethod, FVarLinearInterpolation, Refiner, Scheme, TriangleSubdivision,
    VtxBoundaryInterpolation,
};

const USAGE: &str = "usage: knotwork subdivide \
[--scheme catmark|loop|bilinear|centroid|sqrt3|butterfly] --levels N \
[--limit] [--boundary none|edge|edge-and-corner] \
[--fvar none|corners-only|corners-plus1|corners-plus2|boundaries|all] \
[--crease-method uniform|chaikin] [--tri-sub catmark|smooth] [--ignore-fvar] IN.obj -o OUT.obj";

/// Parsed command line of `subdivide`.
#[derive(Default)]
struct Args {
    scheme: Option<Scheme>,
    method: Option<Method>,
    levels: Option<usize>,
    limit: bool,
    boundary: Option<VtxBoundaryInterpolation>,
    fvar: Option<FVarLinearInterpolation>,
    creasing: Option<CreasingMethod>,
    tri_sub: Option<TriangleSubdivision>,
    ignore_fvar: bool,
    input: Option<PathBuf>,
    output: Option<PathBuf>,
}

fn pick<T: Copy>(flag: &str, value: &str, table: &[(&str, T)]) -> Result<T, String> {
    table
        .iter()
        .find(|(name, _)| *name == value)
        .map(|&(_, v)| v)
        .ok_or_else(|| {
            let names: Vec<&str> = table.iter().map(|(n, _)| *n).collect();
            format!("{flag}: `{value}` is not one of {}", names.join(", "))
        })
}

fn parse(mut it: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut a = Args::default();
    while let Some(arg) = it.next() {
        let mut value = |flag: &str| it.next().ok_or(format!("{flag} needs a value"));
        match arg.as_str() {
            "--scheme" => {
                let v = value("--scheme")?;
                if let Ok(m) = Method::from_name(&v) {
                    a.method = Some(m);
                    continue;
                }
                a.scheme = Some(pick(
                    "--scheme",
                    &v,
                    &[
                        ("catmark", Scheme::Catmark),
                        ("loop", Scheme::Loop),
                        ("bilinear", Scheme::Bilinear),
                    ],
                )?);
            }
            "--levels" => {
                let v = value("--levels")?;
                a.levels = Some(
                    v.parse()
                        .map_err(|_| format!("--levels: `{v}` is not a count"))?,
                );
            }
            "--limit" => a.limit = true,
            "--ignore-fvar" => a.ignore_fvar = true,
            "--boundary" => {
                use VtxBoundaryInterpolation as B;
                let v = value("--boundary")?;
                let table = [
                    ("none", B::None),
                    ("edge", B::EdgeOnly),
                    ("edge-and-corner", B::EdgeAndCorner),
                ];
                a.boundary = Some(pick("--boundary", &v, &table)?);
            }
            "--fvar" => {
                use FVarLinearInterpolation as F;
                let v = value("--fvar")?;
                let table = [
                    ("none", F::None),
                    ("corners-only", F::CornersOnly),
                    ("corners-plus1", F::CornersPlus1),
                    ("corners-plus2", F::CornersPlus2),
                    ("boundaries", F::Boundaries),
                    ("all", F::All),
                ];
                a.fvar = Some(pick("--fvar", &v, &table)?);
            }
            "--crease-method" => {
                let v = value("--crease-method")?;
                let table = [
                    ("uniform", CreasingMethod::Uniform),
                    ("chaikin", CreasingMethod::Chaikin),
                ];
                a.creasing = Some(pick("--crease-method", &v, &table)?);
            }
            "--tri-sub" => {
                let v = value("--tri-sub")?;
                let table = [
                    ("catmark", TriangleSubdivision::Catmark),
                    ("smooth", TriangleSubdivision::Smooth),
                ];
                a.tri_sub = Some(pick("--tri-sub", &v, &table)?);
            }
            "-o" | "--output" => a.output = Some(PathBuf::from(value("-o")?)),
            s if s.starts_with('-') => return Err(format!("unknown option {s}")),
            s => {
                if a.input.replace(PathBuf::from(s)).is_some() {
                    return Err("more than one input file".into());
                }
            }
        }
    }
    Ok(a)
}

fn subdivide(a: Args) -> Result<(), String> {
    let input = a.input.ok_or("no input file")?;
    let output = a.output.ok_or("no output file (-o OUT.obj)")?;
    let levels = a.levels.ok_or("--levels N is required")?;
    let mesh = ObjMesh::read(&input).map_err(|e| e.to_string())?;
    if let Some(m) = a.method {
        if mesh.face_uvs.is_some() && !a.ignore_fvar {
            // OpenSubdiv's face-varying rules belong to its schemes; these have none.
            eprintln!(
                "{}: note: {} has no face-varying rules; the texture coordinates are not written \
                 (--ignore-fvar silences this)",
                input.display(),
                m.name()
            );
        }
        return subdivide_beyond(m, &mesh, levels, a.limit, &input, &output);
    }
    let scheme = a
        .scheme
        .or_else(|| scheme_from_file_name(&input))
        .unwrap_or(Scheme::Catmark);
    let mut options = mesh.options();
    if let Some(b) = a.boundary {
        options.vtx_boundary = b;
    }
    if let Some(f) = a.fvar {
        options.fvar_linear = f;
    }
    if let Some(c) = a.creasing {
        options.creasing = c;
    }
    if let Some(t) = a.tri_sub {
        options.triangle_subdivision = t;
    }
    let mut desc = mesh.descriptor();
    let with_fvar = mesh.face_uvs.is_some() && !a.ignore_fvar;
    if !with_fvar {
        desc.fvar_channels.clear();
    }
    let refiner = Refiner::try_new(&desc, scheme, options, levels).map_err(|e| e.to_string())?;
    let mut points = refiner
        .interpolate(levels, 3, &mesh.positions)
        .map_err(|e| e.to_string())?;
    if a.limit {
        points = refiner
            .limit(3, &points)
            .map_err(|e| e.to_string())?
            .positions;
    }
    let level = refiner.level_faces(levels).map_err(|e| e.to_string())?;
    let (counts, verts) = refiner.faces(levels).map_err(|e| e.to_string())?;
    let mut out = ObjMesh {
        positions: points,
        ..ObjMesh::default()
    };
    let corner_uvs = if with_fvar {
        let mut uvs = refiner
            .interpolate_fvar(0, levels, 2, &mesh.uvs)
            .map_err(|e| e.to_string())?;
        if a.limit {
            uvs = refiner.limit_fvar(0, 2, &uvs).map_err(|e| e.to_string())?;
        }
        out.uvs = uvs;
        Some(
            refiner
                .fvar_face_values(0, levels)
                .map_err(|e| e.to_string())?,
        )
    } else {
        None
    };
    let mut face_uvs = Vec::new();
    let mut start = 0;
    for (f, &n) in counts.iter().enumerate() {
        if !level.face_holes[f] {
            out.face_counts.push(n);
            out.face_vertices
                .extend(verts[start..start + n].iter().map(|&v| v as usize));
            if let Some(c) = &corner_uvs {
                face_uvs.extend(c[start..start + n].iter().map(|&t| t as usize));
            }
        }
        start += n;
    }
    if corner_uvs.is_some() {
        out.face_uvs = Some(face_uvs);
    }
    out.write(&output).map_err(|e| e.to_string())?;
    println!(
        "{}: {} level {levels}: {} vertices, {} faces -> {}",
        input.display(),
        scheme.name(),
        level.vertex_count,
        out.face_counts.len(),
        output.display()
    );
    Ok(())
}

/// `subdivide` with one of the schemes beyond OpenSubdiv.
fn subdivide_beyond(
    method: Method,
    mesh: &ObjMesh,
    levels: usize,
    limit: bool,
    input: &std::path::Path,
    output: &std::path::Path,
) -> Result<(), String> {
    if limit {
        return Err(format!("--limit is not available for {}", method.name()));
    }
    let mut desc = mesh.descriptor();
    desc.fvar_channels.clear();
    let r =
        schemes::subdivide(&desc, method, 3, &mesh.positions, levels).map_err(|e| e.to_string())?;
    let out = ObjMesh {
        face_counts: r.face_counts.clone(),
        face_vertices: r.face_vertices.iter().map(|&v| v as usize).collect(),
        positions: r.points,
        ..ObjMesh::default()
    };
    out.write(output).map_err(|e| e.to_string())?;
    println!(
        "{}: {} level {levels}: {} vertices, {} faces -> {}",
        input.display(),
        method.name(),
        out.positions.len() / 3,
        out.face_counts.len(),
        output.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let result = match args.next().as_deref() {
        Some("subdivide") => parse(args).and_then(subdivide),
        Some("--help") | Some("-h") | None => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Some(other) => Err(format!("unknown command `{other}`\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("knotwork: {message}");
            ExitCode::from(2)
        }
    }
}
