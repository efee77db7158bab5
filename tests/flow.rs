//! Curve-shortening flow of closed polylines (`curve::flow`) against mathematics: shrinking
//! circles r(t) = sqrt(r0² - 2t) with the error falling under refinement, the area rate
//! dA/dt = -2π (Gage–Hamilton) and its exact discrete form, monotone length, ellipses that
//! become round (isoperimetric ratio towards 4π), re-sampling, and the errors.

use knotwork::curve::flow::{
    curvature_vectors, curve_shortening_flow, FlowOptions, FlowResult, MAX_FLOW_STEPS,
    RESAMPLE_RATIO,
};
use knotwork::Error;
use std::f64::consts::{PI, TAU};

/// `n` points of the closed curve `f(θ)`, θ = 2π i / n.
fn sample(n: usize, f: impl Fn(f64) -> Vec<f64>) -> Vec<f64> {
    (0..n).flat_map(|i| f(TAU * i as f64 / n as f64)).collect()
}

fn circle(n: usize, r: f64) -> Vec<f64> {
    sample(n, |a| vec![r * a.cos(), r * a.sin()])
}

fn auto() -> FlowOptions {
    FlowOptions::default()
}

/// Turning angles θ_i (signed, counter-clockwise positive) of a closed planar polygon.
fn turning_angles(p: &[f64]) -> Vec<f64> {
    let n = p.len() / 2;
    (0..n)
        .map(|i| {
            let (a, b, c) = ((i + n - 1) % n, i, (i + 1) % n);
            let u = (p[2 * b] - p[2 * a], p[2 * b + 1] - p[2 * a + 1]);
            let v = (p[2 * c] - p[2 * b], p[2 * c + 1] - p[2 * b + 1]);
            (u.0 * v.1 - u.1 * v.0).atan2(u.0 * v.0 + u.1 * v.1)
        })
        .collect()
}

fn shoelace(p: &[f64]) -> f64 {
    let n = p.len() / 2;
    0.5 * (0..n)
        .map(|i| {
            let j = (i + 1) % n;
            p[2 * i] * p[2 * j + 1] - p[2 * j] * p[2 * i + 1]
        })
        .sum::<f64>()
}

fn edges(p: &[f64], dim: usize) -> Vec<f64> {
    let n = p.len() / dim;
    (0..n)
        .map(|i| {
            let j = (i + 1) % n;
            (0..dim)
                .map(|c| (p[j * dim + c] - p[i * dim + c]).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect()
}

fn assert_length_decreases(r: &FlowResult) {
    for w in r.lengths.windows(2) {
        assert!(w[1] <= w[0], "length grew: {} -> {}", w[0], w[1]);
    }
}

/// A regular n-gon on a circle of radius R has K_i = 1/R exactly, so the polygon stays
/// regular and R' = -1/R: the smooth solution R = sqrt(r0² - 2t) up to the time stepping
/// alone. Explicit Euler is first order in Δt and the stable Δt scales as h² ∝ 1/n², so the
/// error must fall about 4x per doubling of n (and 2x per halving of Δt at fixed n).
#[test]
fn circle_shrinks_as_sqrt_r0_squared_minus_2t() {
    let (r0, time) = (1.0f64, 0.3);
    let exact = (r0 * r0 - 2.0 * time).sqrt();
    let radius_error = |p: &[f64], dim: usize| {
        p.chunks_exact(dim)
            .map(|q| (q.iter().map(|x| x * x).sum::<f64>().sqrt() - exact).abs())
            .fold(0.0f64, f64::max)
    };
    let mut errors = Vec::new();
    for n in [16, 32, 64, 128] {
        let r = curve_shortening_flow(&circle(n, r0), 2, time, auto()).unwrap();
        assert_eq!(r.points.len(), 2 * n);
        assert_eq!(*r.times.last().unwrap(), time);
        assert_length_decreases(&r);
        errors.push(radius_error(&r.points, 2));
    }
    println!("circle radius error for n = 16, 32, 64, 128: {errors:?}");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.5..=4.5).contains(&ratio), "{errors:?}");
    }
    // Fixed n, the step refined through `steps` (below the stability bound): first order.
    let mut by_steps = Vec::new();
    for steps in [400, 800, 1600] {
        let opts = FlowOptions {
            steps,
            resample: false,
        };
        let r = curve_shortening_flow(&circle(16, r0), 2, time, opts).unwrap();
        assert_eq!(r.steps, steps);
        by_steps.push(radius_error(&r.points, 2));
    }
    println!("by steps 400, 800, 1600: {by_steps:?}");
    for w in by_steps.windows(2) {
        let ratio = w[0] / w[1];
        assert!((ratio - 2.0).abs() <= 0.05, "{by_steps:?}");
    }
    // The same circle tilted in 3D, with re-sampling on (a no-op on a regular polygon).
    let (u, v) = ([0.6, 0.0, 0.8], [0.0, 1.0, 0.0]);
    let tilted = sample(64, |a| {
        (0..3)
            .map(|c| r0 * (a.cos() * u[c] + a.sin() * v[c]))
            .collect()
    });
    let opts = FlowOptions {
        steps: 0,
        resample: true,
    };
    let r3 = curve_shortening_flow(&tilted, 3, time, opts).unwrap();
    let r2 = curve_shortening_flow(&circle(64, r0), 2, time, auto()).unwrap();
    assert!((radius_error(&r3.points, 3) - radius_error(&r2.points, 2)).abs() <= 1e-12);
    assert!(r3.areas.is_empty());
}

/// For a planar polygon the flow changes the (quadratic) area by exactly
/// ΔA = -Δt Σ sin θ_i + Δt² A(K) in one step (A(K) the shoelace form of the curvature
/// vectors), the discrete Gage–Hamilton law; over a run on a non-convex simple curve the rate
/// is -2π to within Σ (θ_i - sin θ_i) and the O(Δt) term.
#[test]
fn area_decreases_at_two_pi() {
    // r = 1 + 0.3 cos 3θ: simple, star-shaped, not convex (r² - r r'' < 0 at θ = π/3).
    let p = sample(300, |a| {
        let r = 1.0 + 0.3 * (3.0 * a).cos();
        vec![r * a.cos(), r * a.sin()]
    });
    let theta = turning_angles(&p);
    assert!(
        (theta.iter().sum::<f64>() - TAU).abs() <= 1e-12,
        "turning number 1"
    );
    assert!(theta.iter().any(|&t| t < 0.0), "not convex");
    // One step, below the stability bound.
    let dt = 1e-6;
    let one = curve_shortening_flow(&p, 2, dt, auto()).unwrap();
    assert_eq!(one.steps, 1);
    let k = curvature_vectors(&p, 2).unwrap();
    let sin_sum: f64 = theta.iter().map(|t| t.sin()).sum();
    let predicted = -dt * sin_sum + dt * dt * shoelace(&k);
    let da = one.areas[1] - one.areas[0];
    assert!((da - predicted).abs() <= 1e-14, "{da:e} vs {predicted:e}");
    assert!((one.areas[0] - shoelace(&p)).abs() <= 1e-15);
    // A run: average rate against -2π.
    let time = 0.05;
    let r = curve_shortening_flow(&p, 2, time, auto()).unwrap();
    let rate = (r.areas.last().unwrap() - r.areas[0]) / time;
    let gap = theta.iter().map(|t| (t - t.sin()).abs()).sum::<f64>();
    println!(
        "area rate {rate} (2π = {TAU}), Σ|θ - sin θ| = {gap:e}, {} steps",
        r.steps
    );
    assert!((rate + TAU).abs() <= 2.0 * gap + 1e-3, "{rate}");
    assert!((rate + TAU).abs() <= 2e-3 * TAU);
    assert_length_decreases(&r);
    let areas_fall = r.areas.windows(2).all(|w| w[1] < w[0]);
    assert!(areas_fall);
}

/// An ellipse with axes 2 and 1 becomes round: the isoperimetric ratio L²/A falls towards 4π
/// (Gage 1983), stays above the n-gon's bound 4n tan(π/n) (the discrete isoperimetric
/// inequality), the area follows A0 - 2πt and the axis ratio approaches 1 (by the time 80% of
/// the area is gone, 2 has become about 1.16).
#[test]
fn ellipse_becomes_round() {
    let n = 100;
    let p = sample(n, |a| vec![2.0 * a.cos(), a.sin()]);
    let a0 = shoelace(&p);
    let time = 0.8 * a0 / TAU;
    let opts = FlowOptions {
        steps: 0,
        resample: true,
    };
    let r = curve_shortening_flow(&p, 2, time, opts).unwrap();
    let ratio: Vec<f64> = r
        .lengths
        .iter()
        .zip(&r.areas)
        .map(|(l, a)| l * l / a)
        .collect();
    let polygon_bound = 4.0 * n as f64 * (PI / n as f64).tan();
    for w in ratio.windows(2) {
        assert!(
            w[1] <= w[0] * (1.0 + 1e-12),
            "ratio grew {} -> {}",
            w[0],
            w[1]
        );
    }
    let (first, last) = (ratio[0], *ratio.last().unwrap());
    println!(
        "L²/A: {first} -> {last} (4π = {}), {} steps",
        4.0 * PI,
        r.steps
    );
    assert!(last >= polygon_bound);
    assert!(
        last - 4.0 * PI <= 0.05 * (first - 4.0 * PI),
        "{first} -> {last}"
    );
    let a_end = *r.areas.last().unwrap();
    assert!(
        (a_end - (a0 - TAU * time)).abs() <= 2e-3 * a0,
        "{a_end} vs {}",
        a0 - TAU * time
    );
    assert_length_decreases(&r);
    // The axes: the points' spread in x and y becomes equal.
    let spread = |c: usize| {
        let v: Vec<f64> = r.points.iter().skip(c).step_by(2).copied().collect();
        v.iter().fold(f64::MIN, |m, &x| m.max(x)) - v.iter().fold(f64::MAX, |m, &x| m.min(x))
    };
    let aspect = spread(0) / spread(1);
    println!("axis ratio 2 -> {aspect}");
    assert!(
        aspect > 1.0 && aspect - 1.0 <= 0.2 * (2.0 - 1.0),
        "{aspect}"
    );
}

/// Re-sampling keeps the edges within the documented ratio, never lengthens the curve, and
/// a space curve (a (2, 3) torus knot) shortens monotonically.
#[test]
fn resampling_and_space_curves() {
    let knot = sample(240, |a| {
        let r = 2.0 + (3.0 * a).cos();
        vec![r * (2.0 * a).cos(), r * (2.0 * a).sin(), -(3.0 * a).sin()]
    });
    let opts = FlowOptions {
        steps: 0,
        resample: true,
    };
    let r = curve_shortening_flow(&knot, 3, 0.05, opts).unwrap();
    assert_length_decreases(&r);
    assert!(r.lengths.last().unwrap() < &r.lengths[0]);
    let h = edges(&r.points, 3);
    let (lo, hi) = h
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
    // The check runs before each step; the last step can stretch the ratio only slightly.
    assert!(hi <= 1.05 * RESAMPLE_RATIO * lo, "{lo} {hi}");
    // Uneven input: half the points bunched on a tenth of a circle.
    let uneven: Vec<f64> = (0..100)
        .map(|i| {
            if i < 50 {
                0.2 * PI * i as f64 / 50.0
            } else {
                0.2 * PI + 1.8 * PI * (i - 50) as f64 / 50.0
            }
        })
        .flat_map(|a: f64| [a.cos(), a.sin()])
        .collect();
    let plain = curve_shortening_flow(&uneven, 2, 0.01, auto()).unwrap();
    let even = curve_shortening_flow(&uneven, 2, 0.01, opts).unwrap();
    let ratio = |p: &[f64]| {
        let h = edges(p, 2);
        h.iter().fold(0.0f64, |m, &x| m.max(x)) / h.iter().fold(f64::MAX, |m, &x| m.min(x))
    };
    assert!(ratio(&plain.points) > 5.0);
    assert!(ratio(&even.points) <= 1.05 * RESAMPLE_RATIO);
    // Both are still (nearly) circles of radius sqrt(1 - 0.02), resampled with fewer steps.
    assert!(even.steps < plain.steps);
    assert_length_decreases(&even);
    let r_exact = (1.0f64 - 0.02).sqrt();
    for q in even.points.chunks_exact(2) {
        assert!(((q[0] * q[0] + q[1] * q[1]).sqrt() - r_exact).abs() <= 2e-3);
    }
}

#[test]
fn bad_input() {
    let p = circle(8, 1.0);
    let run = |p: &[f64], dim, time, steps| {
        curve_shortening_flow(
            p,
            dim,
            time,
            FlowOptions {
                steps,
                resample: false,
            },
        )
    };
    assert!(matches!(
        run(&p[..4], 2, 0.1, 0),
        Err(Error::TooFewControlPoints {
            needed: 3,
            found: 2
        })
    ));
    assert!(matches!(
        run(&p, 0, 0.1, 0),
        Err(Error::InvalidDimension { .. })
    ));
    assert!(matches!(
        run(&p, 5, 0.1, 0),
        Err(Error::InvalidDimension { .. })
    ));
    assert!(matches!(run(&p, 1, 0.1, 0), Err(Error::InvalidArgument(m)) if m.contains(">= 2")));
    assert!(matches!(
        run(&p, 3, 0.1, 0),
        Err(Error::CountMismatch { .. })
    ));
    let mut bad = p.clone();
    bad[5] = f64::NAN;
    assert!(matches!(
        run(&bad, 2, 0.1, 0),
        Err(Error::NonFinite { index: 5, .. })
    ));
    for t in [-1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(run(&p, 2, t, 0), Err(Error::InvalidArgument(m)) if m.contains("time")));
    }
    let mut dup = p.clone();
    dup[6] = dup[4];
    dup[7] = dup[5];
    assert!(matches!(
        run(&dup, 2, 0.1, 0),
        Err(Error::CoincidentPoints {
            first: 2,
            second: 3
        })
    ));
    let mut closed = p.clone();
    closed.extend_from_slice(&p[..2]);
    assert!(matches!(
        run(&closed, 2, 0.1, 0),
        Err(Error::CoincidentPoints {
            first: 8,
            second: 0
        })
    ));
    assert!(matches!(
        curvature_vectors(&dup, 2),
        Err(Error::CoincidentPoints { .. })
    ));
    assert!(matches!(
        run(&p, 2, 0.1, MAX_FLOW_STEPS + 1),
        Err(Error::TooManyLevels {
            max: MAX_FLOW_STEPS,
            ..
        })
    ));
    assert!(run(&p, 2, 0.1, MAX_FLOW_STEPS.min(1000)).is_ok());
    // Time 0 returns the input; a time beyond the collapse (1/2 for the unit circle) fails.
    let same = run(&p, 2, 0.0, 0).unwrap();
    assert_eq!((same.points, same.steps), (p.clone(), 0));
    assert!(matches!(
        run(&p, 2, 1.0, 0),
        Err(Error::CoincidentPoints { .. } | Error::TooManyLevels { .. })
    ));
}

/// The flow commutes with rigid motions: translating and rotating the input moves the output
/// alike (the step sizes depend only on edge lengths), to rounding.
#[test]
fn rigid_motion_invariance() {
    let p = sample(60, |a| {
        vec![
            1.5 * a.cos(),
            0.8 * a.sin() + 0.2 * (2.0 * a).cos(),
            0.3 * (3.0 * a).sin(),
        ]
    });
    let (c, s) = (0.6f64, 0.8f64);
    let shift = [3.0, -2.0, 0.5];
    let moved: Vec<f64> = p
        .chunks_exact(3)
        .flat_map(|q| {
            [
                c * q[0] - s * q[1] + shift[0],
                s * q[0] + c * q[1] + shift[1],
                q[2] + shift[2],
            ]
        })
        .collect();
    let a = curve_shortening_flow(&p, 3, 0.02, auto()).unwrap();
    let b = curve_shortening_flow(&moved, 3, 0.02, auto()).unwrap();
    assert_eq!(a.steps, b.steps);
    let mut worst = 0.0f64;
    for (q, r) in a.points.chunks_exact(3).zip(b.points.chunks_exact(3)) {
        let want = [
            c * q[0] - s * q[1] + shift[0],
            s * q[0] + c * q[1] + shift[1],
            q[2] + shift[2],
        ];
        for k in 0..3 {
            worst = worst.max((r[k] - want[k]).abs());
        }
    }
    assert!(worst <= 1e-12, "{worst:e}");
    for (x, y) in a.lengths.iter().zip(&b.lengths) {
        assert!((x - y).abs() <= 1e-12 * x);
    }
}
