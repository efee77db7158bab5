//! Exact conics as rational quadratic NURBS: circles, circular and elliptical arcs of any
//! sweep up to a full turn (The NURBS Book A7.1).

use crate::curve::NurbsCurve;
use crate::error::{Error, Result};
use crate::math::DVec3;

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
        let (Some(xh), Some(yh)) = (x_axis.try_normalize(), y_axis.try_normalize()) else {
            return Err(Error::InvalidArgument("axis of zero length".into()));
        };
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

    /// The full circle of `radius` around `center` in the plane with normal `normal`, starting
    /// at `center + radius x̂` where `x̂` is the unit vector along `normal × e` for the
    /// coordinate axis `e` least aligned with the normal, and running counter-clockwise seen
    /// from the normal's tip. 9 control points, 4 quarter arcs, domain `[0, 1]`.
    pub fn circle(center: DVec3, normal: DVec3, radius: f64) -> Result<NurbsCurve> {
        finite3(normal, "normal")?;
        let n = normal
            .try_normalize()
            .ok_or_else(|| Error::InvalidArgument("normal of zero length".into()))?;
        let a = n.abs();
        let e = if a.x <= a.y && a.x <= a.z {
            DVec3::X
        } else if a.y <= a.z {
            DVec3::Y
        } else {
            DVec3::Z
        };
        let x = n.cross(e).normalize();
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

    #[test]
    fn bad_conics() {
        let z = DVec3::ZERO;
        assert!(NurbsCurve::circle(z, DVec3::Z, 0.0).is_err());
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
