//! Double-double arithmetic (Dekker 1971; Knuth's two-sum) for the unit tests: reference
//! values whose own rounding (about 1e-32 relative) is far below the roundings they measure.

/// An unevaluated sum `hi + lo` with `|lo| <= ulp(hi) / 2`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dd(pub(crate) f64, pub(crate) f64);

impl Dd {
    fn two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let bb = s - a;
        Dd(s, (a - (s - bb)) + (b - bb))
    }

    fn split(a: f64) -> (f64, f64) {
        let c = 134_217_729.0 * a;
        let hi = c - (c - a);
        (hi, a - hi)
    }

    fn two_prod(a: f64, b: f64) -> Dd {
        let p = a * b;
        let ((ah, al), (bh, bl)) = (Self::split(a), Self::split(b));
        Dd(p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
    }

    pub(crate) fn add(self, o: Dd) -> Dd {
        let s = Self::two_sum(self.0, o.0);
        Self::two_sum(s.0, s.1 + self.1 + o.1)
    }

    pub(crate) fn sub(self, o: Dd) -> Dd {
        self.add(Dd(-o.0, -o.1))
    }

    pub(crate) fn mul(self, o: Dd) -> Dd {
        let p = Self::two_prod(self.0, o.0);
        Self::two_sum(p.0, p.1 + self.0 * o.1 + self.1 * o.0)
    }

    pub(crate) fn div(self, o: Dd) -> Dd {
        let q = self.0 / o.0;
        let r = self.sub(o.mul(Dd(q, 0.0)));
        Self::two_sum(q, r.0 / o.0)
    }
}

impl From<f64> for Dd {
    fn from(x: f64) -> Dd {
        Dd(x, 0.0)
    }
}

/// The point at `t` of a B-spline of degree `p` on knots `u` with control points `ctrl`
/// (`d` coordinates each), by de Boor's algorithm (Piegl & Tiller A3.1) in double-double, on
/// the span `span` (`u[span] <= t <= u[span + 1]`).
pub(crate) fn de_boor(u: &[f64], p: usize, span: usize, ctrl: &[f64], d: usize, t: f64) -> Vec<Dd> {
    let mut c: Vec<Vec<Dd>> = (0..=p)
        .map(|j| {
            (0..d)
                .map(|e| Dd::from(ctrl[(span - p + j) * d + e]))
                .collect()
        })
        .collect();
    let t = Dd::from(t);
    for r in 1..=p {
        for j in (r..=p).rev() {
            let i = span - p + j;
            let (lo_knot, hi_knot) = (Dd::from(u[i]), Dd::from(u[i + p + 1 - r]));
            let den = hi_knot.sub(lo_knot);
            let a = t.sub(lo_knot).div(den);
            let a1 = hi_knot.sub(t).div(den);
            let (lo, hi) = c.split_at_mut(j);
            for (x, &prev) in hi[0].iter_mut().zip(&lo[j - 1]) {
                *x = a1.mul(prev).add(a.mul(*x));
            }
        }
    }
    c.swap_remove(p)
}
