//! Exact conics as rational quadratic NURBS: circles, circular and elliptical arcs of any
//! sweep up to a full turn (The NURBS Book A7.1).

use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::math::{least_aligned_axis, DVec3};

/// The unit vector along `v`, scaled by its largest component first so that directions whose
/// squared length would underflow or overflow (1e-200, 1e200) still normalize.
fn unit(v: DVec3, what: &str) -> Result<DVec3> {
    let m = v.abs().max_element();
    if v.is_finite() && m > 0.0 {
        Ok((v / m).normalize())
    } else {
        Err(Error::InvalidArgument(format!(
            "{what} {v:?} has zero length or is not finite"
        )))
    }
}

fn finite3(v: DVec3, what: &str) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(Error::InvalidArgument(format!(
            "{what} {v:?} is not finite"
        )))
    }
}

impl NurbsCurve {
    /// The elliptical arc `C(θ) = center + rx cos θ x̂ + ry sin θ ŷ`, `θ` from `start` to
    /// `end` (radians, `0 < end - start <= 2π`), as a 3D rational quadratic on `[0, 1]`.
    /// The sweep is cut into `ceil(sweep / 90°)` equal pieces of angle `Δ`; each is a
    /// rational quadratic Bezier with end weights 1, middle weight `cos(Δ/2)` and middle
    /// point `center + (rx cos m x̂ + ry sin m ŷ) / cos(Δ/2)` at the mid-angle `m` (The NURBS
    /// Book A7.1, here for an ellipse as the affine image of a circle). Exact: every point
    /// lies on the ellipse up to rounding.
    ///
    /// `x_axis` and `y_axis` give the directions of `x̂`, `ŷ` (any non-zero lengths; they are
    /// not orthogonalized, so they must be perpendicular within 1e-12 after normalization).
    pub fn ellipse_arc(
        center: DVec3,
        x_axis: DVec3,
        y_axis: DVec3,
        rx: f64,
        ry: f64,
        start: f64,
        end: f64,
    ) -> Result<NurbsCurve> {
        finite3(center, "center")?;
        finite3(x_axis, "x axis")?;
        finite3(y_axis, "y axis")?;
        for (name, r) in [("rx", rx), ("ry", ry)] {
            if !(r > 0.0 && r.is_finite()) {
                return Err(Error::InvalidArgument(format!(
                    "radius {name} = {r:?} must be positive and finite"
                )));
            }
        }
        let sweep = end - start;
        if !(start.is_finite() && end.is_finite() && sweep > 0.0)
            || sweep > std::f64::consts::TAU * (1.0 + 4.0 * f64::EPSILON)
        {
            return Err(Error::InvalidArgument(format!(
                "arc from {start:?} to {end:?} rad: the sweep must be in (0, 2π]"
            )));
        }
        let (xh, yh) = (unit(x_axis, "x axis")?, unit(y_axis, "y axis")?);
        if xh.dot(yh).abs() > 1e-12 {
            return Err(Error::InvalidArgument(format!(
                "axes are not perpendicular (cosine {:?})",
                xh.dot(yh)
            )));
        }
        let narcs = ((sweep / std::f64::consts::FRAC_PI_2) - 1e-12)
            .ceil()
            .clamp(1.0, 4.0) as usize;
        let d = sweep / narcs as f64;
        let w1 = (0.5 * d).cos();
        let at = |theta: f64, scale: f64| {
            center + (rx * theta.cos() * xh + ry * theta.sin() * yh) * scale
        };
        let mut pts = Vec::with_capacity(3 * (2 * narcs + 1));
        let mut w = Vec::with_capacity(2 * narcs + 1);
        for i in 0..narcs {
            let t0 = start + d * i as f64;
            pts.extend(at(t0, 1.0).to_array());
            w.push(1.0);
            pts.extend(at(t0 + 0.5 * d, 1.0 / w1).to_array());
            w.push(w1);
        }
        pts.extend(at(end, 1.0).to_array());
        w.push(1.0);
        let mut knots = vec![0.0; 3];
        for i in 1..narcs {
            let k = i as f64 / narcs as f64;
            knots.extend([k, k]);
        }
        knots.extend([1.0; 3]);
        NurbsCurve::try_new(3, 2, &knots, &pts, Some(&w))
    }

    /// The conic arc from `p0` to `p2` with end tangent directions `t0` and `t2` that passes
    /// through `p` (The NURBS Book §7.3): a rational quadratic Bezier whose middle control
    /// point is the intersection `P1` of the tangent lines and whose middle weight follows from
    /// the barycentric coordinates `(a0, a1, a2)` of `p` in the triangle `p0 P1 p2`:
    /// `w = a1 / (2 sqrt(a0 a2))` (the curve reaches `p` at `u = 1 / (1 + sqrt(a0 / a2))`).
    /// `w < 1` gives an ellipse, `w = 1` a parabola, `w > 1` a hyperbola. Domain `[0, 1]`, 3D.
    ///
    /// Errors ([`Error::InvalidArgument`]): non-finite input, parallel or non-intersecting
    /// tangent lines, `p` off the plane of the triangle or outside it (no arc with positive
    /// weights passes through it).
    pub fn conic_arc(p0: DVec3, t0: DVec3, p2: DVec3, t2: DVec3, p: DVec3) -> Result<NurbsCurve> {
        for (v, what) in [(p0, "p0"), (t0, "t0"), (p2, "p2"), (t2, "t2"), (p, "p")] {
            finite3(v, what)?;
        }
        let scale = (p2 - p0)
            .length()
            .max((p - p0).length())
            .max(f64::MIN_POSITIVE);
        // Closest points of the two tangent lines: p0 + s t0 and p2 + r t2.
        let w0 = p0 - p2;
        let (a, b, c) = (t0.dot(t0), t0.dot(t2), t2.dot(t2));
        let (d, e) = (t0.dot(w0), t2.dot(w0));
        let den = a * c - b * b;
        // NaN (zero tangents) fails the comparison as well.
        if den.partial_cmp(&(1e-24 * a * c)) != Some(std::cmp::Ordering::Greater) {
            return Err(Error::InvalidArgument(
                "tangent lines are parallel (or a tangent is zero)".into(),
            ));
        }
        let s = (b * e - c * d) / den;
        let r = (a * e - b * d) / den;
        let (q0, q2) = (p0 + s * t0, p2 + r * t2);
        if (q0 - q2).length() > 1e-12 * scale {
            return Err(Error::InvalidArgument(
                "tangent lines do not intersect (the end conditions are not coplanar)".into(),
            ));
        }
        let p1 = 0.5 * (q0 + q2);
        // Barycentric coordinates of p in (p0, p1, p2) by least squares in the plane.
        let (e1, e2, f) = (p1 - p0, p2 - p0, p - p0);
        let (g11, g12, g22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let det = g11 * g22 - g12 * g12;
        let (r1, r2) = (e1.dot(f), e2.dot(f));
        let a1 = (g22 * r1 - g12 * r2) / det;
        let a2 = (g11 * r2 - g12 * r1) / det;
        let a0 = 1.0 - a1 - a2;
        if (p0 + a1 * e1 + a2 * e2 - p).length() > 1e-12 * scale {
            return Err(Error::InvalidArgument(
                "the point is not in the plane of the end points and tangents".into(),
            ));
        }
        if !(a0 > 0.0 && a1 > 0.0 && a2 > 0.0) {
            return Err(Error::InvalidArgument(format!(
                "the point lies outside the control triangle (barycentric {a0:?}, {a1:?}, {a2:?})"
            )));
        }
        let w = a1 / (2.0 * (a0 * a2).sqrt());
        let pts: Vec<f64> = [p0, p1, p2].iter().flat_map(|q| q.to_array()).collect();
        NurbsCurve::try_new(3, 2, &[0., 0., 0., 1., 1., 1.], &pts, Some(&[1.0, w, 1.0]))
    }

    /// The full circle of `radius` around `center` in the plane with normal `normal`, starting
    /// at `center + radius x̂` where `x̂` is the unit vector along `normal × e` for the
    /// coordinate axis `e` least aligned with the normal, and running counter-clockwise seen
    /// from the normal's tip. 9 control points, 4 quarter arcs, domain `[0, 1]`.
    pub fn circle(center: DVec3, normal: DVec3, radius: f64) -> Result<NurbsCurve> {
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(Error::InvalidArgument(format!(
                "radius {radius:?} must be positive and finite"
            )));
        }
        let n = unit(normal, "normal")?;
        let x = n.cross(least_aligned_axis(n)).normalize();
        let y = n.cross(x);
        Self::ellipse_arc(center, x, y, radius, radius, 0.0, std::f64::consts::TAU)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, PI, TAU};

    fn radius_error(c: &NurbsCurve, center: DVec3, r: f64) -> f64 {
        (0..=10_000)
            .map(|i| {
                let p = c.point3(i as f64 / 10_000.0).unwrap();
                ((p - center).length() - r).abs() / r
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn circles_are_exact() {
        let center = DVec3::new(1.0, -2.0, 0.5);
        for normal in [
            DVec3::Z,
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(0.0, -1.0, 1e-3),
        ] {
            let c = NurbsCurve::circle(center, normal, 2.5).unwrap();
            assert_eq!(c.control_point_count(), 9);
            assert!(radius_error(&c, center, 2.5) <= 1e-15 * 4.0);
            // The circle lies in the plane.
            let n = normal.normalize();
            for i in 0..=100 {
                let p = c.point3(i as f64 / 100.0).unwrap();
                assert!((p - center).dot(n).abs() <= 1e-14);
            }
        }
    }

    /// Arcs of several sweeps start and end at the given angles and stay on the circle; an
    /// ellipse arc satisfies (x/rx)^2 + (y/ry)^2 = 1.
    #[test]
    fn arcs_and_ellipses() {
        let c0 = DVec3::ZERO;
        for (s, e) in [
            (0.0, 0.3),
            (0.5, 0.5 + FRAC_PI_2),
            (-1.0, 2.0),
            (1.0, 1.0 + 1.5 * PI),
            (0.0, TAU),
        ] {
            let c = NurbsCurve::ellipse_arc(c0, DVec3::X, DVec3::Y, 1.0, 1.0, s, e).unwrap();
            assert!(radius_error(&c, c0, 1.0) <= 4e-15);
            let p0 = c.point3(0.0).unwrap();
            let p1 = c.point3(1.0).unwrap();
            assert!((p0 - DVec3::new(s.cos(), s.sin(), 0.0)).length() <= 1e-15);
            assert!((p1 - DVec3::new(e.cos(), e.sin(), 0.0)).length() <= 1e-15);
        }
        let el = NurbsCurve::ellipse_arc(c0, DVec3::X, DVec3::Y, 3.0, 0.5, 0.0, TAU).unwrap();
        for i in 0..=1000 {
            let p = el.point3(i as f64 / 1000.0).unwrap();
            let f = (p.x / 3.0).powi(2) + (p.y / 0.5).powi(2);
            assert!((f - 1.0).abs() <= 1e-14);
        }
    }

    /// Conics through two points with tangents and a third point: an ellipse arc, a parabola
    /// and a hyperbola, each checked against its implicit equation.
    #[test]
    fn general_conic_arcs() {
        // Ellipse x^2/9 + y^2 = 1: points at angles 0.2 and 2.0, third point at 1.1.
        let e = |t: f64| DVec3::new(3.0 * t.cos(), t.sin(), 0.0);
        let de = |t: f64| DVec3::new(-3.0 * t.sin(), t.cos(), 0.0);
        let c = NurbsCurve::conic_arc(e(0.2), de(0.2), e(2.0), de(2.0), e(1.1)).unwrap();
        assert!(c.weights().unwrap()[1] < 1.0);
        for i in 0..=1000 {
            let q = c.point3(i as f64 / 1000.0).unwrap();
            assert!((q.x * q.x / 9.0 + q.y * q.y - 1.0).abs() <= 1e-14);
        }
        // Parabola y = x^2 through (-1, 1), (0, 0), (1, 1): weight exactly 1.
        let c = NurbsCurve::conic_arc(
            DVec3::new(-1., 1., 0.),
            DVec3::new(1., -2., 0.),
            DVec3::new(1., 1., 0.),
            DVec3::new(1., 2., 0.),
            DVec3::ZERO,
        )
        .unwrap();
        assert!((c.weights().unwrap()[1] - 1.0).abs() <= 1e-15);
        for i in 0..=100 {
            let q = c.point3(i as f64 / 100.0).unwrap();
            assert!((q.y - q.x * q.x).abs() <= 1e-14);
        }
        // Hyperbola x y = 1 in a tilted plane: branch between x = 0.5 and x = 4.
        let tilt = |v: DVec3| DVec3::new(v.x, v.y * 0.6, v.y * 0.8);
        let h = |x: f64| tilt(DVec3::new(x, 1.0 / x, 0.0));
        let dh = |x: f64| tilt(DVec3::new(1.0, -1.0 / (x * x), 0.0));
        let c = NurbsCurve::conic_arc(h(0.5), dh(0.5), h(4.0), dh(4.0), h(1.3)).unwrap();
        assert!(c.weights().unwrap()[1] > 1.0);
        for i in 0..=100 {
            let q = c.point3(i as f64 / 100.0).unwrap();
            let y = q.y / 0.6;
            assert!((q.x * y - 1.0).abs() <= 1e-13, "{}", q.x * y);
            assert!((q.z - 0.8 * y).abs() <= 1e-14);
        }
    }

    #[test]
    fn bad_conics() {
        let x = DVec3::X;
        assert!(
            NurbsCurve::conic_arc(DVec3::ZERO, x, DVec3::Y, x, DVec3::new(0.5, 0.2, 0.)).is_err()
        );
        assert!(NurbsCurve::conic_arc(
            DVec3::ZERO,
            x,
            DVec3::new(2., 0., 0.),
            DVec3::Y,
            DVec3::new(1., 0.5, 0.3)
        )
        .is_err());
        let z = DVec3::ZERO;
        assert!(NurbsCurve::circle(z, DVec3::Z, 0.0).is_err());
        // Tiny and huge directions are directions all the same.
        assert!(NurbsCurve::circle(z, DVec3::new(0., 0., 1e-200), 1.0).is_ok());
        assert!(NurbsCurve::circle(z, DVec3::new(0., 0., 1e200), 1.0).is_ok());
        assert!(NurbsCurve::circle(z, DVec3::new(5e-324, 0., 0.), 1.0).is_ok());
        assert!(NurbsCurve::circle(z, DVec3::ZERO, 1.0).is_err());
        assert!(NurbsCurve::circle(z, DVec3::new(f64::NAN, 0.0, 1.0), 1.0).is_err());
        assert!(NurbsCurve::ellipse_arc(
            z,
            DVec3::X,
            DVec3::new(1.0, 1.0, 0.0),
            1.0,
            1.0,
            0.0,
            1.0
        )
        .is_err());
        assert!(NurbsCurve::ellipse_arc(z, DVec3::X, DVec3::Y, 1.0, 1.0, 1.0, 1.0).is_err());
        assert!(NurbsCurve::ellipse_arc(z, DVec3::X, DVec3::Y, 1.0, 1.0, 0.0, 7.0).is_err());
    }
}
