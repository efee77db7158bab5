//! Analysis of stationary subdivision schemes against results derived independently: the
//! B-spline evaluation of Lane–Riesenfeld limits, polynomial reproduction of the 4-point
//! scheme, and the limit masks checked on polygons refined by `subdivide`.

mod common;

use common::Rng;
use knotwork::curve::subdivision::{self, lane_riesenfeld_limit, Mask};
use knotwork::curve::subdivision_analysis::{analyze_mask, MaskAnalysis};

fn analyze(mask: &Mask) -> MaskAnalysis {
    analyze_mask(mask.coefficients()).unwrap()
}

/// Lane–Riesenfeld of degree d: the local matrix of the B-spline of degree d has eigenvalues
/// 1, 1/2, …, 1/2^(N-1) (it maps samples of x^k, k < N, to 2^-k times themselves), and the
/// scheme is C^(d-1) and not C^d (the limit is a spline of degree d with simple knots).
#[test]
fn lane_riesenfeld_spectra_and_smoothness() {
    for d in 1..=7 {
        let a = analyze(&Mask::lane_riesenfeld(d).unwrap());
        // N = d for d > 1 (d + 1 taps; one point at degree 1).
        assert_eq!(a.eigenvalues.len(), d.max(1), "d={d}");
        for (i, e) in a.eigenvalues.iter().enumerate() {
            assert!(
                (e.re - 0.5f64.powi(i as i32)).abs() <= 1e-12,
                "d={d}: {e:?}"
            );
            assert_eq!(e.im, 0.0);
        }
        assert_eq!(a.smoothness, Some(d - 1), "d={d}");
        assert_eq!(a.necessary_smoothness, Some(d - 1), "d={d}");
        assert!(a.converges() && a.affine_invariant);
        assert_eq!(a.primal, d % 2 == 1);
        // The test that failed is the one for C^d, and the ones before all contract.
        let last = a.difference_tests.last().unwrap();
        assert_eq!((last.order, last.contracts), (d, false));
        assert!(a.difference_tests[..d].iter().all(|t| t.contracts));
    }
}

/// Cubic B-spline: the limit at a knot is (P_{-1} + 4 P_0 + P_1) / 6 and the derivative
/// (P_1 - P_{-1}) / 2 (uniform cubic B-spline with unit spacing).
#[test]
fn cubic_bspline_masks() {
    let a = analyze(&Mask::lane_riesenfeld(3).unwrap());
    for (x, y) in a
        .limit_mask
        .unwrap()
        .iter()
        .zip([1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0])
    {
        assert!((x - y).abs() <= 1e-14);
    }
    for (x, y) in a.tangent_mask.unwrap().iter().zip([-0.5, 0.0, 0.5]) {
        assert!((x - y).abs() <= 1e-13);
    }
}

/// Chaikin (quadratic B-spline) is dual: at the midpoint of an edge the limit is the
/// average of its endpoints and the derivative their difference.
#[test]
fn chaikin_edge_masks() {
    let a = analyze(&Mask::chaikin());
    assert!(!a.primal);
    assert_eq!(a.smoothness, Some(1));
    for (x, y) in a.limit_mask.unwrap().iter().zip([0.5, 0.5]) {
        assert!((x - y).abs() <= 1e-15);
    }
    for (x, y) in a.tangent_mask.unwrap().iter().zip([-1.0, 1.0]) {
        assert!((x - y).abs() <= 1e-13);
    }
}

/// The 4-point scheme with w = 1/16 reproduces cubics, so samples of 1, x, x^2, x^3 at
/// -2..2 are eigenvectors of 1, 1/2, 1/4, 1/8; the trace 2 + 2w = 17/8 gives the fifth
/// eigenvalue 1/4. It is interpolating (limit mask = the centre), C^1, and fails the
/// necessary condition for C^2 (1/4 is double).
#[test]
fn four_point_spectrum() {
    let a = analyze(&Mask::four_point(1.0 / 16.0).unwrap());
    let e: Vec<f64> = a.eigenvalues.iter().map(|e| e.re).collect();
    assert_eq!(e.len(), 5);
    assert!((e[0] - 1.0).abs() <= 1e-12 && (e[1] - 0.5).abs() <= 1e-12);
    assert!((e[4] - 0.125).abs() <= 1e-12);
    // 1/4 is a double eigenvalue in a 2x2 Jordan block: computed to ~sqrt(eps).
    assert!(
        (e[2] - 0.25).abs() <= 1e-7 && (e[3] - 0.25).abs() <= 1e-7,
        "{e:?}"
    );
    assert!(a.eigenvalues.iter().all(|e| e.im.abs() <= 1e-7));
    assert_eq!(a.smoothness, Some(1));
    assert_eq!(a.necessary_smoothness, Some(1));
    let l = a.limit_mask.unwrap();
    for (i, x) in l.iter().enumerate() {
        assert!((x - if i == 2 { 1.0 } else { 0.0 }).abs() <= 1e-14, "{l:?}");
    }
    // The limit of cubic data is that cubic, so the tangent mask gives its derivative.
    let f = |x: f64| 0.7 * x * x * x - 1.3 * x * x + 2.1 * x - 0.4;
    let t = a.tangent_mask.unwrap();
    let df: f64 = t.iter().zip(&a.neighbourhood).map(|(w, &x)| w * f(x)).sum();
    assert!((df - 2.1).abs() <= 1e-12, "{df}");
}

/// Non-convergent schemes get a negative verdict: the 4-point scheme with w = 1 (the local
/// matrix has the eigenvalue 2w = 2; refined polygons blow up, checked below) and a mask that
/// is not affine invariant.
#[test]
fn divergent_masks() {
    let w = 1.0;
    let a = analyze(&Mask::four_point(w).unwrap());
    assert!(!a.converges());
    assert_eq!(a.necessary_smoothness, None);
    assert!(a.limit_mask.is_none() && a.tangent_mask.is_none());
    assert!((a.eigenvalues[0].re - 2.0 * w).abs() <= 1e-12);
    // Independent check: differences of a refined polygon grow instead of shrinking.
    let p = [0.0, 1.0, 0.0, -1.0, 2.0, 0.5];
    let q = subdivision::subdivide(&p, 1, &Mask::four_point(w).unwrap(), 8, true).unwrap();
    let diff = |v: &[f64]| {
        (0..v.len())
            .map(|i| (v[(i + 1) % v.len()] - v[i]).abs())
            .fold(0.0, f64::max)
    };
    assert!(diff(&q) > 100.0 * diff(&p));
    let good = subdivision::subdivide(&p, 1, &Mask::four_point(1.0 / 16.0).unwrap(), 8, true);
    assert!(diff(&good.unwrap()) < 0.05 * diff(&p));

    let n = analyze_mask(&[0.5, 1.0, 0.5, 0.1]).unwrap();
    assert!(!n.affine_invariant && !n.converges());
    assert_eq!(n.necessary_smoothness, None);
    assert!(n.difference_tests.is_empty() && n.limit_mask.is_none());
}

/// Open polygon with the parameter as coordinate 0 (reproduced exactly by these symmetric
/// schemes) and random data as coordinate 1.
fn polygon(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..n)
        .flat_map(|j| [j as f64, rng.f() * 4.0 - 2.0])
        .collect()
}

/// `mask · data` over the points whose parameter is `centre + pos * h` in the refined polygon
/// `q` (located through the parameter coordinate).
fn apply(q: &[f64], centre: f64, h: f64, positions: &[f64], mask: &[f64]) -> f64 {
    positions
        .iter()
        .zip(mask)
        .map(|(&x, w)| {
            let want = centre + x * h;
            let i = (0..q.len() / 2)
                .find(|&i| (q[2 * i] - want).abs() <= 1e-9)
                .unwrap_or_else(|| panic!("no point at parameter {want}"));
            w * q[2 * i + 1]
        })
        .sum()
}

/// The limit mask gives the same value at every level (it is a left eigenvector of 1) and
/// the tangent mask scaled by 2^L too; for Lane–Riesenfeld both equal the B-spline limit's
/// value and derivative from `lane_riesenfeld_limit` (an independent evaluation).
#[test]
fn masks_against_refined_polygons_and_limit_curves() {
    let mut rng = Rng(7);
    let mut schemes: Vec<(Mask, Option<usize>)> = (2..=6)
        .map(|d| (Mask::lane_riesenfeld(d).unwrap(), Some(d)))
        .collect();
    schemes.push((Mask::four_point(1.0 / 16.0).unwrap(), None));
    schemes.push((Mask::four_point(0.1).unwrap(), None));
    for (mask, degree) in schemes {
        let a = analyze(&mask);
        let (l, t) = (
            a.limit_mask.clone().unwrap(),
            a.tangent_mask.clone().unwrap(),
        );
        let p = polygon(&mut rng, 16);
        let centre = if a.primal { 7.0 } else { 7.5 };
        let value = apply(&p, centre, 1.0, &a.neighbourhood, &l);
        let slope = apply(&p, centre, 1.0, &a.neighbourhood, &t);
        for levels in 1..=6 {
            let q = subdivision::subdivide(&p, 2, &mask, levels, false).unwrap();
            let h = 0.5f64.powi(levels as i32);
            let v = apply(&q, centre, h, &a.neighbourhood, &l);
            let s = apply(&q, centre, h, &a.neighbourhood, &t) / h;
            assert!((v - value).abs() <= 1e-12, "{a:?} L={levels}");
            assert!(
                (s - slope).abs() <= 1e-10 * (1.0 + slope.abs()),
                "L={levels}"
            );
        }
        if let Some(d) = degree {
            let data: Vec<f64> = p.iter().skip(1).step_by(2).copied().collect();
            let c = lane_riesenfeld_limit(&data, 1, d, false).unwrap();
            // P_j sits at B-spline parameter j + (d + 1) / 2.
            let u = centre + (d as f64 + 1.0) / 2.0;
            let der = c.derivatives(u, 1).unwrap();
            assert!((der[0] - value).abs() <= 1e-13, "d={d}");
            assert!((der[1] - slope).abs() <= 1e-12, "d={d}");
        }
    }
}

/// High degrees: the difference schemes still verify C^(d-1) exactly (their norms are 1/2 and
/// 1 by the binomial structure), while the eigenvalue conditions, limited by the accuracy of
/// tiny eigenvalues, never claim more than that.
#[test]
fn high_degree_lane_riesenfeld() {
    for d in 8..=25 {
        let a = analyze(&Mask::lane_riesenfeld(d).unwrap());
        assert_eq!(a.smoothness, Some(d - 1), "d={d}");
        assert!(a.necessary_smoothness.is_some_and(|k| k < d), "d={d}");
    }
}
