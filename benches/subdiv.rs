//! Subdivision on generated closed meshes (torus grids of quads for Catmull–Clark, the same
//! grids triangulated for Loop): `Refiner::try_new` (topology), `interpolate` of positions,
//! `Refiner::stencils` (table build) and `StencilTable::apply_into` (buffer reused), levels
//! 1..=3. Run: `cargo bench --bench subdiv -- [FACES] [MAX_LEVEL] [stencils]` (default 100000 faces, level
//! 3); `RAYON_NUM_THREADS` sets the threads. The comparison with OpenSubdiv is
//! `cpp-tests/osd_bench` (scripts/bench-subdiv.sh, results in BENCHMARKS.md).

use std::time::Instant;

use knotwork::subdiv::{Options, Refiner, Scheme, TopologyDescriptor};

/// A torus of `nu` x `nv` quads, or twice as many triangles.
fn torus(nu: usize, nv: usize, triangles: bool) -> (TopologyDescriptor, Vec<f64>) {
    let tau = std::f64::consts::TAU;
    let mut points = Vec::with_capacity(3 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let (u, v) = (tau * i as f64 / nu as f64, tau * j as f64 / nv as f64);
            points.extend([
                (3.0 + v.cos()) * u.cos(),
                (3.0 + v.cos()) * u.sin(),
                v.sin(),
            ]);
        }
    }
    let at = |i: usize, j: usize| (i % nu) * nv + j % nv;
    let mut desc = TopologyDescriptor {
        vertex_count: nu * nv,
        ..Default::default()
    };
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if triangles {
                desc.face_counts.extend([3, 3]);
                desc.face_vertices.extend([a, b, c, a, c, d]);
            } else {
                desc.face_counts.push(4);
                desc.face_vertices.extend([a, b, c, d]);
            }
        }
    }
    (desc, points)
}

fn torus_with_faces(faces: usize, triangles: bool) -> (TopologyDescriptor, Vec<f64>) {
    let quads = if triangles { faces / 2 } else { faces };
    let nu = ((quads as f64 * 0.625).sqrt().round() as usize).max(3);
    torus(nu, (quads / nu).max(3), triangles)
}

fn best_of<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut last = None;
    for _ in 0..reps {
        let t = Instant::now();
        let r = f();
        best = best.min(t.elapsed().as_secs_f64());
        last = Some(r);
    }
    (best, last.expect("at least one repetition"))
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    let faces: usize = args.first().and_then(|a| a.parse().ok()).unwrap_or(100_000);
    let max_level: usize = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(3);
    // Optional third argument: only `stencils` (for profiling the table build), or only
    // `refine` (topology and interpolation, for profiling those).
    let only_stencils = args.get(2).is_some_and(|a| a == "stencils");
    let only_refine = args.get(2).is_some_and(|a| a == "refine");
    let threads = std::env::var("RAYON_NUM_THREADS").unwrap_or_else(|_| "default".into());
    println!("threads: {threads}; best of 3 (best of 2 above 10M output vertices)");
    println!(
        "| scheme | faces | level | out verts | try_new ms | interpolate ms | refine+interp Mvert/s \
| stencils ms | stencil Mvert/s | entries | apply ms | apply Mvert/s |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for (scheme, triangles) in [(Scheme::Catmark, false), (Scheme::Loop, true)] {
        let (desc, points) = torus_with_faces(faces, triangles);
        for level in 1..=max_level {
            let (t_new, r) = best_of(3, || {
                Refiner::try_new(&desc, scheme, Options::default(), level).unwrap()
            });
            if only_stencils {
                let (t, st) = best_of(3, || r.stencils(level).unwrap());
                println!(
                    "{scheme:?} L{level}: stencils {:.1} ms, {} entries",
                    t * 1e3,
                    st.entries()
                );
                continue;
            }
            let n = r.level(level).unwrap().vertex_count;
            if only_refine {
                let (t, _) = best_of(3, || r.interpolate(level, 3, &points).unwrap());
                println!(
                    "{scheme:?} L{level}: try_new {:.1} ms, interpolate {:.1} ms",
                    t_new * 1e3,
                    t * 1e3
                );
                continue;
            }
            let reps = if n > 10_000_000 { 2 } else { 3 };
            let (t_interp, out) = best_of(reps, || r.interpolate(level, 3, &points).unwrap());
            let (t_st, st) = best_of(reps, || r.stencils(level).unwrap());
            let mut dst = vec![0.0; st.len() * 3];
            let (t_apply, ()) = best_of(reps + 2, || st.apply_into(3, &points, &mut dst).unwrap());
            assert_eq!(out.len(), dst.len());
            let mv = |t: f64| n as f64 / t / 1e6;
            println!(
                "| {scheme:?} | {} | {level} | {n} | {:.1} | {:.1} | {:.1} | {:.1} | {:.1} | {} | {:.1} | {:.1} |",
                desc.face_counts.len(),
                t_new * 1e3,
                t_interp * 1e3,
                mv(t_new + t_interp),
                t_st * 1e3,
                mv(t_st),
                st.entries(),
                t_apply * 1e3,
                mv(t_apply),
            );
            std::hint::black_box((out, dst));
        }
    }
}
