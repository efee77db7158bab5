//! Knot insertion, refinement, removal, degree elevation, splitting, Bezier decomposition,
//! clamping, reversal and reparameterization on random curves: every operation that should
//! leave the curve unchanged is checked against the original at many parameters, and the
//! structural claims (degrees, multiplicities, counts) are checked exactly.

mod common;
use common::*;
use knotwork::{Error, NurbsCurve};

/// `n + 1` parameters from `t0` to `t1`, both ends exact.
fn grid(t0: f64, t1: f64, n: usize) -> Vec<f64> {
    let mut v: Vec<f64> = (0..n)
        .map(|i| t0 + (t1 - t0) * i as f64 / n as f64)
        .collect();
    v.push(t1);
    v
}

/// Largest distance between `a` on `[t0, t1]` and `b` at `map(t)`, relative to the size of
/// `a`'s control polygon.
fn max_rel_diff(a: &NurbsCurve, b: &NurbsCurve, ts: &[f64], map: impl Fn(f64) -> f64) -> f64 {
    let scale = a
        .control_points()
        .iter()
        .fold(1.0f64, |m, x| m.max(x.abs()));
    ts.iter()
        .map(|&t| {
            let pa = a.evaluate(t).unwrap();
            let pb = b.evaluate(map(t)).unwrap();
            pa.iter()
                .zip(&pb)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
        / scale
}

fn curves(seed: u64, count: usize) -> Vec<NurbsCurve> {
    let mut rng = Rng(seed);
    (0..count)
        .filter_map(|i| random_curve(&mut rng, 1 + i % 4, 1 + i % 7, i % 2 == 0))
        .collect()
}

const TOL: f64 = 1e-12;

#[test]
fn insert_and_refine_leave_the_curve_unchanged() {
    let mut rng = Rng(21);
    for c in curves(1, 300) {
        let (a, b) = c.domain();
        let ts = params(&c, &mut rng);
        // One knot, inserted up to the allowed multiplicity.
        let u = a + (b - a) * rng.f();
        let times = 1 + rng.below(c.degree());
        let ins = c.insert_knot(u, times).unwrap();
        assert_eq!(
            ins.knots().multiplicity(u),
            c.knots().multiplicity(u) + times
        );
        assert_eq!(ins.control_point_count(), c.control_point_count() + times);
        assert!(max_rel_diff(&c, &ins, &ts, |t| t) <= TOL);
        // Many knots at once, including existing knots and the domain ends.
        let mut x: Vec<f64> = (0..1 + rng.below(20))
            .map(|_| a + (b - a) * rng.f())
            .collect();
        x.push(a);
        x.push(b);
        x.extend(
            c.knots()
                .breakpoints()
                .iter()
                .copied()
                .filter(|&k| k > a && k < b)
                .take(2),
        );
        x.sort_by(f64::total_cmp);
        let Ok(r) = c.refine(&x) else {
            // Only possible when an existing knot would exceed its allowed multiplicity.
            continue;
        };
        assert_eq!(r.control_point_count(), c.control_point_count() + x.len());
        assert_eq!(r.domain(), c.domain());
        assert!(
            max_rel_diff(&c, &r, &ts, |t| t) <= TOL,
            "refine moved the curve"
        );
        // The Oslo algorithm computes the same control points point by point.
        let oslo = c.refine_oslo(&x).unwrap();
        assert_eq!(oslo.knots().as_slice(), r.knots().as_slice());
        let hs = r
            .homogeneous_points()
            .iter()
            .fold(1.0f64, |m, v| m.max(v.abs()));
        for (p, q) in oslo.homogeneous_points().iter().zip(r.homogeneous_points()) {
            assert!((p - q).abs() <= 1e-12 * hs, "Oslo {p} vs refine {q}");
        }
        // Refinement equals one-at-a-time insertion.
        let mut one = c.clone();
        for &k in &x {
            one = one.insert_knot(k, 1).unwrap();
        }
        assert_eq!(one.knots().as_slice(), r.knots().as_slice());
        for (p, q) in one.homogeneous_points().iter().zip(r.homogeneous_points()) {
            assert!((p - q).abs() <= 1e-12 * (1.0 + q.abs()));
        }
    }
}

#[test]
fn removal_undoes_insertion_and_respects_tolerance() {
    let mut rng = Rng(22);
    for c in curves(2, 300) {
        let (a, b) = c.domain();
        let u = a + (b - a) * (0.1 + 0.8 * rng.f());
        if c.knots().multiplicity(u) > 0 {
            continue;
        }
        let times = 1 + rng.below(c.degree());
        let ins = c.insert_knot(u, times).unwrap();
        // The removal test bounds the deviation conservatively (The NURBS Book eq. 5.30, with
        // w_min down to 1e-3 here), so the tolerance sits well above rounding noise.
        let rem = ins.remove_knot(u, times, 1e-6).unwrap();
        assert_eq!(
            rem.removed,
            times,
            "an inserted knot must be removable: p={} w={:?} k={:?} u={u}",
            c.degree(),
            c.weights(),
            c.knots().as_slice()
        );
        assert!(rem.error <= 1e-6);
        assert_eq!(rem.curve.knots().as_slice(), c.knots().as_slice());
        let scale = c
            .homogeneous_points()
            .iter()
            .fold(1.0f64, |m, x| m.max(x.abs()));
        for (p, q) in rem
            .curve
            .homogeneous_points()
            .iter()
            .zip(c.homogeneous_points())
        {
            assert!((p - q).abs() <= 1e-9 * scale, "{p} vs {q}");
        }
    }
}

#[test]
fn removal_of_a_needed_knot_is_refused_within_a_small_tolerance() {
    // A quadratic with a kink at u = 1 (double knot): removing it would move the curve by a
    // finite amount, so nothing is removed at 1e-9, and the reported error matches the
    // tolerance when a loose one lets the removal happen.
    let k = [0., 0., 0., 1., 1., 2., 2., 2.];
    let pts = [0., 0., 1., 0., 1., 1., 3., 1., 3., 3.];
    let c = NurbsCurve::try_bspline(2, 2, &k, &pts).unwrap();
    let r = c.remove_knot(1.0, 1, 1e-9).unwrap();
    assert_eq!(r.removed, 0);
    assert_eq!(r.error, 0.0);
    let r = c.remove_knot(1.0, 1, 10.0).unwrap();
    assert_eq!(r.removed, 1);
    assert!(r.error > 1e-3 && r.error <= 10.0, "error {}", r.error);
}

#[test]
fn removal_errors() {
    let c = curves(3, 10).remove(0);
    let (a, b) = c.domain();
    assert!(matches!(
        c.remove_knot(0.5 * (a + b), 1, 0.0),
        Err(Error::InvalidTolerance { .. })
    ));
    assert!(matches!(
        c.remove_knot(0.5 * (a + b), 1, f64::NAN),
        Err(Error::InvalidTolerance { .. })
    ));
    assert!(matches!(
        c.remove_knot(a, 1, 1e-6),
        Err(Error::KnotNotFound { .. })
    ));
    let u = a + 0.37123 * (b - a);
    assert!(matches!(
        c.remove_knot(u, 1, 1e-6),
        Err(Error::KnotNotFound { .. })
    ));
    let ins = c.insert_knot(u, 1).unwrap();
    assert!(matches!(
        ins.remove_knot(u, 2, 1e-6),
        Err(Error::MultiplicityExceeded {
            multiplicity: 1,
            requested: 2,
            ..
        })
    ));
}

#[test]
fn huge_counts_are_errors_not_overflows() {
    let c = curves(11, 3).remove(0);
    let (a, b) = c.domain();
    assert!(matches!(
        c.elevate_degree(usize::MAX),
        Err(Error::InvalidDegree { .. })
    ));
    assert!(matches!(
        c.insert_knot(0.5 * (a + b), usize::MAX),
        Err(Error::KnotMultiplicity { .. })
    ));
    assert!(matches!(
        c.remove_knot(0.5 * (a + b), usize::MAX, 1e-6),
        Err(Error::KnotNotFound { .. })
    ));
}

#[test]
fn insertion_errors() {
    let c =
        NurbsCurve::try_bspline(1, 2, &[0., 0., 0., 0.5, 1., 1., 1.], &[0., 1., 2., 3.]).unwrap();
    assert!(matches!(
        c.insert_knot(1.5, 1),
        Err(Error::ParameterOutOfDomain { .. })
    ));
    assert!(matches!(
        c.insert_knot(f64::NAN, 1),
        Err(Error::ParameterOutOfDomain { .. })
    ));
    assert!(matches!(
        c.insert_knot(0.5, 2),
        Err(Error::KnotMultiplicity {
            multiplicity: 3,
            max: 2,
            ..
        })
    ));
    assert!(matches!(
        c.refine(&[0.7, 0.6]),
        Err(Error::KnotsDecreasing { index: 1, .. })
    ));
    assert!(c.insert_knot(0.5, 1).is_ok());
}

#[test]
fn degree_elevation_keeps_the_curve_and_raises_multiplicities() {
    let mut rng = Rng(23);
    for c in curves(4, 300) {
        let t = 1 + rng.below(3);
        let e = c.elevate_degree(t).unwrap();
        assert_eq!(e.degree(), c.degree() + t);
        assert_eq!(e.domain(), c.domain());
        let ts = params(&c, &mut rng);
        let d = max_rel_diff(&c, &e, &ts, |x| x);
        assert!(
            d <= TOL,
            "elevation moved the curve by {d:e}: p={} t={t} rational={} w={:?} k={:?}",
            c.degree(),
            c.is_rational(),
            c.weights(),
            c.knots().as_slice()
        );
        // Every interior breakpoint gains t in multiplicity (after clamping, ends are p+t+1).
        let cl = c.clamp().unwrap();
        for &k in &cl.knots().breakpoints()[1..cl.knots().breakpoints().len() - 1] {
            assert_eq!(e.knots().multiplicity(k), cl.knots().multiplicity(k) + t);
        }
        let segs = cl.knots().breakpoints().len() - 1;
        assert_eq!(e.control_point_count(), cl.control_point_count() + t * segs);
    }
    let c = curves(5, 3).remove(0);
    assert!(matches!(
        c.elevate_degree(30),
        Err(Error::InvalidDegree { .. })
    ));
}

#[test]
fn split_segment_and_bezier_pieces_match_the_curve() {
    let mut rng = Rng(24);
    for c in curves(6, 300) {
        let (a, b) = c.domain();
        let t = a + (b - a) * (0.05 + 0.9 * rng.f());
        let (l, r) = c.split(t).unwrap();
        assert_eq!(l.domain(), (a, t));
        assert_eq!(r.domain(), (t, b));
        let (lt, rt) = (grid(a, t, 50), grid(t, b, 50));
        assert!(max_rel_diff(&c, &l, &lt, |x| x) <= TOL);
        assert!(max_rel_diff(&c, &r, &rt, |x| x) <= TOL);
        let p1 = c.degree() + 1;
        let (lk, rk) = (l.knots().as_slice(), r.knots().as_slice());
        assert!(
            lk[lk.len() - p1..].iter().all(|&k| k == t),
            "left not clamped at t"
        );
        assert!(rk[..p1].iter().all(|&k| k == t), "right not clamped at t");
        // A sub-range.
        let (t0, t1) = (a + (b - a) * 0.2 * rng.f(), b - (b - a) * 0.2 * rng.f());
        let sgm = c.segment(t0, t1).unwrap();
        assert_eq!(sgm.domain(), (t0, t1));
        assert!(sgm.knots().is_clamped());
        let st = grid(t0, t1, 50);
        assert!(max_rel_diff(&c, &sgm, &st, |x| x) <= TOL);
        // Bezier pieces: one per interval, each clamped with degree + 1 control points.
        let pieces = c.to_bezier().unwrap();
        let br = c.knots().breakpoints();
        assert_eq!(pieces.len(), br.len() - 1);
        for (piece, w) in pieces.iter().zip(br.windows(2)) {
            assert_eq!(piece.domain(), (w[0], w[1]));
            assert_eq!(piece.control_point_count(), c.degree() + 1);
            let pt = grid(w[0], w[1], 10);
            assert!(max_rel_diff(&c, piece, &pt, |x| x) <= TOL);
        }
    }
    let c = curves(7, 3).remove(0);
    let (a, b) = c.domain();
    assert!(matches!(
        c.split(a),
        Err(Error::ParameterOutOfDomain { .. })
    ));
    assert!(matches!(
        c.split(b),
        Err(Error::ParameterOutOfDomain { .. })
    ));
    assert!(matches!(c.segment(b, a), Err(Error::InvalidArgument(_))));
}

#[test]
fn clamp_reverse_and_reparameterize() {
    let mut rng = Rng(25);
    for c in curves(8, 300) {
        let (a, b) = c.domain();
        let ts = params(&c, &mut rng);
        let cl = c.clamp().unwrap();
        assert!(cl.knots().is_clamped());
        assert_eq!(cl.domain(), (a, b));
        assert!(
            max_rel_diff(&c, &cl, &ts, |t| t) <= TOL,
            "clamp moved the curve"
        );
        let un = cl.unclamp().unwrap();
        assert_eq!(un.domain(), (a, b));
        let uk = un.knots().as_slice();
        // The knot before each domain end is now distinct from it (the extension copies the
        // spacing at the other end, so it may itself repeat knots).
        let (pp, m) = (c.degree(), uk.len());
        assert!(
            uk[pp - 1] < uk[pp] && uk[m - pp] > uk[m - pp - 1],
            "still clamped: {uk:?}"
        );
        assert!(!un.knots().is_clamped());
        let d = max_rel_diff(&c, &un, &ts, |t| t);
        // Unclamping extrapolates control points (divisions by α and 1 - α); in homogeneous
        // space that costs a few digits, and projecting multiplies a homogeneous error by up to
        // w_max / w_min. Measured here: 1.6e-13 polynomial, 3.5e-10 with weights over 1e6.
        let ratio = c.weights().map_or(1.0, |w| {
            w.iter().fold(0.0f64, |m, &x| m.max(x)) / w.iter().fold(f64::INFINITY, |m, &x| m.min(x))
        });
        assert!(
            d <= 1e-12 * ratio,
            "unclamp moved the curve by {d:e} (p = {})",
            c.degree()
        );
        let rv = c.reverse().unwrap();
        assert_eq!(rv.domain(), (a, b));
        // a + b - t and the reflected knots are rounded (a few ulps of |a| + |b|), which moves
        // a point by up to |C'| times that shift: steep rational pieces need the allowance.
        let scale = c
            .control_points()
            .iter()
            .fold(1.0f64, |m, x| m.max(x.abs()));
        let shift = 8.0 * f64::EPSILON * (a.abs() + b.abs());
        for &t in &ts {
            let s_ = (a + b - t).clamp(a, b);
            let d = c.derivatives(t, 1).unwrap();
            let speed = d[c.dimension()..]
                .iter()
                .fold(0.0f64, |m, x| m.max(x.abs()));
            let pr = rv.evaluate(s_).unwrap();
            for (x, y) in d[..c.dimension()].iter().zip(&pr) {
                assert!(
                    (x - y).abs() <= TOL * scale + 4.0 * speed * shift,
                    "reverse at {t}"
                );
            }
        }
        let rp = c.reparameterize(-2.0, 5.0).unwrap();
        assert_eq!(rp.domain(), (-2.0, 5.0));
        let map = |t: f64| (-2.0 + (t - a) * 7.0 / (b - a)).clamp(-2.0, 5.0);
        assert!(max_rel_diff(&c, &rp, &ts, map) <= 1e-10);
    }
    let c = curves(9, 3).remove(0);
    assert!(matches!(
        c.reparameterize(1.0, 1.0),
        Err(Error::InvalidArgument(_))
    ));
}

/// At high degrees re-solving the end control points loses the curve; that is refused, not
/// returned.
#[test]
fn unstable_unclamping_is_refused() {
    let p = 20;
    let mut k = vec![0.0; p + 1];
    k.extend(vec![1.0; p + 1]);
    let pts: Vec<f64> = (0..=p).map(|i| ((i * 7) % 5) as f64 - 2.0).collect();
    let c = NurbsCurve::try_bspline(1, p, &k, &pts).unwrap();
    assert!(matches!(c.unclamp(), Err(Error::InvalidArgument(m)) if m.contains("unstable")));
    // A cubic is fine.
    let c3 = NurbsCurve::try_bspline(1, 3, &[0., 0., 0., 0., 1., 1., 1., 1.], &[0., 1., -1., 2.])
        .unwrap();
    assert!(c3.unclamp().is_ok());
}

/// A removal whose solution needs a negative weight is refused even at a huge tolerance
/// (found by the Open CASCADE cross-check: the accepted curve had a pole).
#[test]
#[allow(clippy::excessive_precision)] // the curve as printed with %.17g by the cross-check
fn removal_never_creates_non_positive_weights() {
    let a = 0.22238886020941323;
    let b = 4.46925341789375;
    let mut k = vec![a; 10];
    k.push(2.0653596666572787);
    k.extend(vec![b; 10]);
    let pts = [
        0.0061416101771206901,
        0.048397213481441242,
        -0.035007078236966853,
        0.056533488981303531,
        0.016907494036968597,
        -0.01403838917628596,
        0.028392345981697965,
        0.017996414241033647,
        0.020074542348114656,
        0.039035104641797269,
        -0.020082382147067215,
        0.042266935977530493,
        -0.015415225653833315,
        0.052474946535684221,
        -0.031495846988904369,
        0.045028117722320134,
        0.041222799379919392,
        0.069723065313224405,
        -0.012741199908191787,
        0.00080444761210104326,
        -0.035716089269292567,
        0.012318232995028804,
    ];
    let w = [
        20.535601532658031,
        38.103974245771163,
        0.038461275240143103,
        0.098232500216554997,
        30.610556635825507,
        0.17705213848892834,
        2.1081274011660236,
        0.12587079160538225,
        0.04114554092964836,
        4.6251648339703566,
        38.113007021086247,
    ];
    let c = NurbsCurve::try_new(2, 9, &k, &pts, Some(&w)).unwrap();
    let r = c.remove_knot(2.0653596666572787, 1, 1000.0).unwrap();
    if r.removed > 0 {
        assert!(r.curve.weights().unwrap().iter().all(|&w| w > 0.0));
        assert!(r.error <= 1000.0);
    }
}
