//! Arc-length sampler and arc-length reparameterization, checked on exact circles (whose
//! arc-length parameterization is known in closed form) and polylines.

use knotwork::curve::reparam::{
    reparameterize_by_arc_length, ArcLengthSampler, MIN_RELATIVE_TOLERANCE, REPARAM_DEGREE,
};
use knotwork::math::DVec3;
use knotwork::{Error, NurbsCurve};

mod common;
use common::Rng;

fn circle() -> (NurbsCurve, DVec3, f64) {
    let (center, r) = (DVec3::new(1.0, -2.0, 0.5), 2.5);
    (
        NurbsCurve::circle(center, DVec3::new(0.3, 0.4, 1.0), r).unwrap(),
        center,
        r,
    )
}

/// The exact point at arc length `s` on the circle: start point turned by `s / r`.
fn exact(c: &NurbsCurve, center: DVec3, r: f64, s: f64) -> DVec3 {
    let x = (c.point3(0.0).unwrap() - center) / r;
    let d = c.derivatives(0.0, 1).unwrap();
    let y = DVec3::new(d[3], d[4], d[5]).normalize();
    center + r * ((s / r).cos() * x + (s / r).sin() * y)
}

/// Equally spaced points on a circle: every chord is 2 r sin(π / (n - 1)); each point is off
/// by at most the tolerance in length, so a chord by at most twice that.
#[test]
fn sampler_points_on_a_circle_are_equally_spaced() {
    let (c, _, r) = circle();
    let tol = 1e-10;
    let sampler = ArcLengthSampler::new(&c, tol).unwrap();
    assert!((sampler.length() - std::f64::consts::TAU * r).abs() <= tol);
    for n in [2, 3, 17, 100] {
        let pts = sampler.points_at_equal_length(n).unwrap();
        let chord = 2.0 * r * (std::f64::consts::PI / (n - 1) as f64).sin();
        let mut worst = 0.0f64;
        for k in 1..n {
            let (a, b) = (&pts[3 * (k - 1)..3 * k], &pts[3 * k..3 * k + 3]);
            let d = DVec3::from_slice(a).distance(DVec3::from_slice(b));
            worst = worst.max((d - chord).abs());
        }
        assert!(worst <= 2.0 * tol + 1e-14, "n {n}: {worst:e}");
    }
}

/// The sampler's parameters match lengths measured independently by the adaptive quadrature,
/// on random B-spline curves.
#[test]
fn sampler_params_have_the_requested_lengths() {
    let mut rng = Rng(31);
    let mut done = 0;
    for case in 0..30 {
        let Some(c) = common::random_curve(&mut rng, 2 + case % 2, 1 + case % 5, false) else {
            continue;
        };
        let tol = 1e-8;
        let sampler = ArcLengthSampler::new(&c, tol).unwrap();
        let total = sampler.length();
        let s: Vec<f64> = (0..25).map(|_| total * rng.f()).collect();
        let t = sampler.params(&s).unwrap();
        let (a, _) = c.domain();
        for (&si, &ti) in s.iter().zip(&t) {
            let len = c.arc_length_between(a, ti, 1e-11).unwrap();
            assert!(
                (len - si).abs() <= tol + 1e-11,
                "case {case}: {len} vs {si}"
            );
        }
        done += 1;
    }
    assert!(done > 15);
}

/// The arc-length approximation of a circle: the reported error meets the tolerance and
/// agrees with the distance to the exact arc-length circle on an independent, denser grid;
/// the speed is 1 to within what the error allows.
#[test]
fn reparameterized_circle_is_unit_speed() {
    let (c, center, r) = circle();
    for tol in [1e-3, 1e-6] {
        let (b, err) = reparameterize_by_arc_length(&c, tol).unwrap();
        assert!(err <= tol);
        let total = std::f64::consts::TAU * r;
        let (s0, s1) = b.domain();
        assert_eq!(s0, 0.0);
        assert!((s1 - total).abs() <= tol / 64.0);
        let n = 20_000;
        let (mut indep, mut speed_dev) = (0.0f64, 0.0f64);
        for i in 0..=n {
            // `s1 * n / n` may round one ulp past the domain's end.
            let s = (s1 * i as f64 / n as f64).min(s1);
            indep = indep.max(b.point3(s).unwrap().distance(exact(&c, center, r, s)));
            let d = b.derivatives(s, 1).unwrap();
            speed_dev = speed_dev.max((DVec3::new(d[3], d[4], d[5]).length() - 1.0).abs());
        }
        // The reported error is a maximum over fewer points than the test's grid (so at most
        // the true maximum, up to the sampler's tolerance tol / 64), and the true maximum of
        // the smooth error curve exceeds the sampled one only slightly.
        assert!(err <= indep + tol / 64.0, "tol {tol}: {err:e} vs {indep:e}");
        assert!(
            indep <= 1.25 * err + tol / 64.0,
            "tol {tol}: {err:e} vs {indep:e}"
        );
        // On a knot interval of length h the error is close to a polynomial of degree p + 1,
        // whose derivative Markov's inequality bounds by 2 (p + 1)² / h times its maximum.
        let br = b.knots().breakpoints();
        let h = br
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let q = (REPARAM_DEGREE + 1) as f64;
        let bound = 2.0 * q * q / h * (indep + tol / 64.0);
        println!("tol {tol:e}: err {err:e} indep {indep:e} speed-1 {speed_dev:e} bound {bound:e}");
        assert!(speed_dev <= bound, "tol {tol}: {speed_dev:e} > {bound:e}");
    }
}

/// A polyline is reproduced exactly (its arc-length parameterization is piecewise linear and
/// the corners become knots of full multiplicity).
#[test]
fn reparameterized_polyline_is_exact() {
    let pts = [0., 0., 3., 0., 3., 4., -1., 4.];
    let c = NurbsCurve::try_bspline(2, 1, &[0., 0., 0.2, 0.7, 1., 1.], &pts).unwrap();
    let (b, err) = reparameterize_by_arc_length(&c, 1e-9).unwrap();
    assert!(err <= 1e-12, "{err:e}");
    assert!((b.domain().1 - 11.0).abs() <= 1e-12);
    for (s, x, y) in [
        (1.5, 1.5, 0.0),
        (3.0, 3.0, 0.0),
        (5.0, 3.0, 2.0),
        (9.0, 1.0, 4.0),
    ] {
        let v = b.evaluate(s).unwrap();
        assert!(
            (v[0] - x).abs() <= 1e-12 && (v[1] - y).abs() <= 1e-12,
            "{s}: {v:?}"
        );
    }
}

#[test]
fn bad_input() {
    let (c, _, _) = circle();
    for tol in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            ArcLengthSampler::new(&c, tol),
            Err(Error::InvalidTolerance { .. })
        ));
        assert!(matches!(
            reparameterize_by_arc_length(&c, tol),
            Err(Error::InvalidTolerance { .. })
        ));
    }
    let s = ArcLengthSampler::new(&c, 1e-9).unwrap();
    for bad in [-1.0, f64::NAN, 100.0] {
        assert!(matches!(s.param(bad), Err(Error::InvalidArgument(m)) if m.contains("outside")));
    }
    assert!(matches!(
        s.points_at_equal_length(1),
        Err(Error::TooFewControlPoints { .. })
    ));
    // Below the rounding floor of the lengths (length 5π).
    let floor = MIN_RELATIVE_TOLERANCE * 5.0 * std::f64::consts::PI;
    assert!(matches!(
        reparameterize_by_arc_length(&c, 0.99 * floor),
        Err(Error::InvalidTolerance { .. })
    ));
    let point = NurbsCurve::try_bspline(2, 1, &[0., 0., 1., 1.], &[1., 1., 1., 1.]).unwrap();
    assert!(matches!(
        reparameterize_by_arc_length(&point, 1e-6),
        Err(Error::InvalidArgument(m)) if m.contains("zero length")
    ));
}
