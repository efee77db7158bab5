//! Midpoint refinement by doubling and knot-weighted averaging (`refine_midpoints`) against
//! knot refinement (A5.4) with the same knots, the curve itself, and Lane–Riesenfeld on
//! uniform knots.

mod common;

use common::{random_curve, Rng};
use knotwork::curve::subdivision::lane_riesenfeld;
use knotwork::NurbsCurve;

/// The midpoints of the non-empty intervals of the domain.
fn midpoints(c: &NurbsCurve) -> Vec<f64> {
    let t = c.knots().as_slice();
    let (d, n) = (c.degree(), c.control_point_count());
    (d..n)
        .filter(|&j| t[j] < t[j + 1])
        .map(|j| 0.5 * (t[j] + t[j + 1]))
        .collect()
}

fn size(c: &NurbsCurve) -> f64 {
    c.control_points()
        .iter()
        .fold(0.0, |m: f64, x| m.max(x.abs()))
}

/// Random curves of degrees 1..7 (clamped or not, interior multiplicities up to the degree,
/// rational or not), one to three levels: the same knots and homogeneous control points as
/// `refine` with all midpoints, level by level.
#[test]
fn equals_knot_refinement() {
    let mut rng = Rng(2009);
    let mut worst: f64 = 0.0;
    let mut cases = 0;
    for d in 1..=7 {
        for trial in 0..40 {
            let rational = trial % 2 == 1;
            let Some(c) = random_curve(&mut rng, 1 + trial % 3, d, rational) else {
                continue;
            };
            let levels = 1 + trial % 3;
            let a = c.refine_midpoints(levels).unwrap();
            let mut b = c.clone();
            for _ in 0..levels {
                b = b.refine(&midpoints(&b)).unwrap();
            }
            assert_eq!(a.knots().as_slice(), b.knots().as_slice(), "d={d}");
            let scale = size(&c).max(1.0);
            for (x, y) in a.homogeneous_points().iter().zip(b.homogeneous_points()) {
                let e = (x - y).abs() / scale;
                worst = worst.max(e);
                assert!(e <= 1e-12, "d={d} trial={trial}: {x} vs {y}");
            }
            cases += 1;
        }
    }
    assert!(cases > 150, "{cases}");
    eprintln!("worst relative control point difference: {worst:e}");
}

/// The refined curve is the same curve: points agree at random parameters.
#[test]
fn leaves_the_curve_unchanged() {
    let mut rng = Rng(31);
    for d in 1..=7 {
        for trial in 0..10 {
            let Some(c) = random_curve(&mut rng, 3, d, trial % 2 == 0) else {
                continue;
            };
            let r = c.refine_midpoints(2).unwrap();
            assert_eq!(r.domain(), c.domain());
            for t in common::params(&c, &mut rng) {
                let (p, q) = (c.evaluate(t).unwrap(), r.evaluate(t).unwrap());
                for (x, y) in p.iter().zip(&q) {
                    assert!((x - y).abs() <= 1e-11 * (1.0 + x.abs()), "d={d} t={t}");
                }
            }
        }
    }
}

/// On uniform knots 0..n+d, the refined points away from the ends (whose knots outside the
/// domain are not halved) are Lane–Riesenfeld's: new point k sits on the refined knots
/// s_{k+1..k+d}, which are uniform with spacing 1/2 for d-1 <= k <= N-d, exactly the knots of
/// Lane–Riesenfeld's output (spacing 1/2 from d/2), with the same index.
#[test]
fn uniform_knots_give_lane_riesenfeld() {
    let mut rng = Rng(5);
    for d in 1..=7 {
        let n = d + 8;
        let knots: Vec<f64> = (0..=n + d).map(|i| i as f64).collect();
        let pts: Vec<f64> = (0..2 * n).map(|_| rng.f() * 2.0 - 1.0).collect();
        let c = NurbsCurve::try_bspline(2, d, &knots, &pts).unwrap();
        let q = c.refine_midpoints(1).unwrap().control_points();
        let lr = lane_riesenfeld(&pts, 2, d, 1, false).unwrap();
        assert_eq!(q.len(), lr.len(), "d={d}: both 2n - d points");
        let big_n = q.len() / 2;
        for k in d - 1..=big_n - d {
            for c in 0..2 {
                assert!((q[2 * k + c] - lr[2 * k + c]).abs() <= 1e-14, "d={d} k={k}");
            }
        }
    }
}
