//! Knot insertion of 1000 knots and degree elevation by 2 on a 1000-control-point cubic 3D
//! NURBS. Run: `cargo bench --bench curve_ops`. The side-by-side comparison with Open CASCADE
//! is `cpp-tests/occt/bench_occt_ops` (see BENCHMARKS.md).

use std::time::Instant;

use knotwork::NurbsCurve;

struct Rng(u64);
impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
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
    (best, last.unwrap())
}

fn main() {
    let mut rng = Rng(0x1234_5678_9ABC_DEF1);
    let (n, p) = (1000usize, 3usize);
    let mut interior: Vec<f64> = (0..n - p - 1).map(|_| rng.next_f64()).collect();
    interior.sort_by(f64::total_cmp);
    let mut knots = vec![0.0; p + 1];
    knots.extend(interior);
    knots.extend([1.0; 4]);
    let pts: Vec<f64> = (0..3 * n).map(|_| rng.next_f64()).collect();
    let w: Vec<f64> = (0..n).map(|_| 0.5 + 1.5 * rng.next_f64()).collect();
    let c = NurbsCurve::try_new(3, p, &knots, &pts, Some(&w)).unwrap();
    let mut new_knots: Vec<f64> = (0..1000).map(|_| rng.next_f64()).collect();
    new_knots.sort_by(f64::total_cmp);

    println!("| operation | ms |");
    println!("|---|---:|");
    let (t, r) = best_of(10, || c.refine(&new_knots).unwrap());
    println!("| refine with 1000 knots (A5.4) | {:.3} |", t * 1e3);
    std::hint::black_box(r);
    let (t, r) = best_of(3, || {
        let mut x = c.clone();
        for &u in &new_knots {
            x = x.insert_knot(u, 1).unwrap();
        }
        x
    });
    println!("| 1000 single insertions (Boehm) | {:.3} |", t * 1e3);
    std::hint::black_box(r);
    let (t, r) = best_of(10, || c.elevate_degree(2).unwrap());
    println!(
        "| degree elevation by 2 (blossom averaging) | {:.3} |",
        t * 1e3
    );
    std::hint::black_box(r);
}
