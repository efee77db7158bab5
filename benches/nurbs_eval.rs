//! Evaluation throughput of a cubic 3D NURBS curve with 1000 control points at 10^6
//! parameters, in order and shuffled, single-threaded and with rayon.
//!
//! Run: `cargo bench --bench nurbs_eval`. The Open CASCADE side of the comparison is
//! `cpp-tests/occt/bench_occt_nurbs` (see BENCHMARKS.md).

use std::time::Instant;

use knotwork::NurbsCurve;

/// Small deterministic generator (SplitMix64) so the bench needs no dependencies.
struct Rng(u64);
impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn curve(rng: &mut Rng) -> NurbsCurve {
    let (n, p) = (1000usize, 3usize);
    let mut interior: Vec<f64> = (0..n - p - 1).map(|_| rng.next_f64()).collect();
    interior.sort_by(f64::total_cmp);
    let mut knots = vec![0.0; p + 1];
    knots.extend(interior);
    knots.extend(vec![1.0; p + 1]);
    let pts: Vec<f64> = (0..3 * n).map(|_| rng.next_f64() * 10.0).collect();
    let w: Vec<f64> = (0..n).map(|_| 0.5 + 1.5 * rng.next_f64()).collect();
    NurbsCurve::try_new(3, p, &knots, &pts, Some(&w)).unwrap()
}

fn best_of(reps: usize, mut f: impl FnMut()) -> f64 {
    (0..reps)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let mut rng = Rng(42);
    let c = curve(&mut rng);
    let m: usize = std::env::var("KW_BENCH_POINTS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let ordered: Vec<f64> = (0..m).map(|i| i as f64 / (m - 1) as f64).collect();
    let mut shuffled = ordered.clone();
    for i in (1..m).rev() {
        let j = (rng.next_f64() * (i + 1) as f64) as usize;
        shuffled.swap(i, j.min(i));
    }
    let mut out = vec![0.0; 3 * m];
    println!("| order | mode | Mpts/s |");
    println!("|---|---|---|");
    for (name, ts) in [("in order", &ordered), ("shuffled", &shuffled)] {
        // Single-threaded: chunks below the parallel threshold run on the calling thread.
        let single = best_of(5, || {
            for (tc, oc) in ts.chunks(8192).zip(out.chunks_mut(8192 * 3)) {
                c.evaluate_many_into(tc, oc).unwrap();
            }
        });
        let per_point = best_of(3, || {
            for (t, o) in ts.iter().zip(out.chunks_mut(3)) {
                c.evaluate_into(*t, o).unwrap();
            }
        });
        let parallel = best_of(5, || c.evaluate_many_into(ts, &mut out).unwrap());
        let mpts = |s: f64| m as f64 / s / 1e6;
        println!("| {name} | batch, 1 thread | {:.1} |", mpts(single));
        println!("| {name} | one call per point | {:.1} |", mpts(per_point));
        println!(
            "| {name} | batch, rayon ({} threads) | {:.1} |",
            rayon::current_num_threads(),
            mpts(parallel)
        );
    }
    std::hint::black_box(&out);
}
