//! Random, mostly invalid input through the C ABI: every call must return a status (never
//! panic, never KW_STATUS_PANIC), write outputs only on success, and leave a message on error.

use knotwork::ffi::*;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    fn f(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Mostly ordinary numbers, sometimes the values that break naive code.
    fn value(&mut self) -> f64 {
        match self.below(20) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 0.0,
            4 => -0.0,
            5 => f64::MIN_POSITIVE / 4.0,
            6 => 1e300,
            7 => -1e300,
            _ => self.f() * 4.0 - 1.0,
        }
    }
}

fn last_message() -> String {
    let mut buf = vec![0 as std::ffi::c_char; 1024];
    let mut needed = 0usize;
    // SAFETY: buffer of the stated length and a valid `needed`.
    let s = unsafe { kw_last_error_message(buf.as_mut_ptr(), buf.len(), &mut needed) };
    assert_eq!(
        s,
        kw_status::KW_STATUS_OK,
        "message longer than 1 KiB ({needed})"
    );
    // SAFETY: NUL-terminated on success.
    unsafe { std::ffi::CStr::from_ptr(buf.as_ptr()) }
        .to_string_lossy()
        .into_owned()
}

fn knots(rng: &mut Rng, len: usize) -> Vec<f64> {
    let mut k: Vec<f64> = (0..len).map(|_| rng.f() * 3.0).collect();
    match rng.below(4) {
        0 => {} // unsorted
        1 => {
            k.sort_by(f64::total_cmp);
            // Repeat some values to provoke multiplicity errors.
            for i in 1..len {
                if rng.below(3) == 0 {
                    k[i] = k[i - 1];
                }
            }
        }
        _ => k.sort_by(f64::total_cmp),
    }
    if len > 0 && rng.below(10) == 0 {
        let i = rng.below(len as u64) as usize;
        k[i] = rng.value();
    }
    k
}

#[test]
fn random_input_never_panics_and_never_writes_on_error() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let (mut built, mut rejected) = (0, 0);
    for _ in 0..20_000 {
        let dim = rng.below(7) as usize;
        let degree = rng.below(30) as usize;
        let n = rng.below(40) as usize;
        // Usually a consistent knot count, sometimes off by a little.
        let kc = match rng.below(5) {
            0 => (n + degree + 1).saturating_sub(1),
            1 => n + degree + 2,
            _ => n + degree + 1,
        };
        let k = knots(&mut rng, kc);
        let pts: Vec<f64> = (0..n * dim.max(1))
            .map(|_| {
                if rng.below(50) == 0 {
                    rng.value()
                } else {
                    rng.f()
                }
            })
            .collect();
        let w: Vec<f64> = (0..n)
            .map(|_| {
                if rng.below(30) == 0 {
                    rng.value()
                } else {
                    0.1 + rng.f()
                }
            })
            .collect();
        let rational = rng.below(2) == 0;
        let sentinel = std::ptr::dangling_mut::<kw_nurbs_curve>();
        let mut out = sentinel;
        // Point count as the caller claims it: only what the buffer really holds.
        let claimed = pts.len().checked_div(dim).unwrap_or(n);
        // SAFETY: every pointer is valid for the count passed with it.
        let s = unsafe {
            kw_nurbs_curve_new(
                dim,
                degree,
                k.as_ptr(),
                k.len(),
                pts.as_ptr(),
                claimed,
                if rational {
                    w.as_ptr()
                } else {
                    std::ptr::null()
                },
                if rational { w.len() } else { 0 },
                &mut out,
            )
        };
        assert_ne!(s, kw_status::KW_STATUS_PANIC, "{}", last_message());
        if s != kw_status::KW_STATUS_OK {
            assert_eq!(out, sentinel, "output written on error {s:?}");
            assert!(!last_message().is_empty());
            rejected += 1;
            continue;
        }
        built += 1;
        let mut start = 0.0;
        let mut end = 0.0;
        // SAFETY: live handle, valid out-pointers.
        assert_eq!(
            unsafe { kw_nurbs_curve_domain(out, &mut start, &mut end) },
            kw_status::KW_STATUS_OK
        );
        for _ in 0..20 {
            let t = match rng.below(4) {
                0 => rng.value(),
                _ => start + (end - start) * rng.f(),
            };
            let order = rng.below(8) as usize;
            let len = rng.below(((order + 1) * dim + 2) as u64) as usize;
            let mut buf = vec![7.25f64; len];
            // SAFETY: live handle; buffer of the stated length.
            let s = unsafe { kw_nurbs_curve_derivatives(out, t, order, buf.as_mut_ptr(), len) };
            assert_ne!(s, kw_status::KW_STATUS_PANIC, "{}", last_message());
            if s == kw_status::KW_STATUS_OK {
                assert!(
                    buf[..(order + 1) * dim].iter().all(|v| v.is_finite()),
                    "non-finite result reported as success: dim {dim} degree {degree} knots {k:?} points {pts:?} weights {:?} t {t} order {order}: {buf:?}",
                    rational.then_some(&w)
                );
            } else {
                assert!(buf.iter().all(|&v| v == 7.25), "partial write on {s:?}");
            }
            let ts: Vec<f64> = (0..rng.below(5))
                .map(|_| {
                    if rng.below(6) == 0 {
                        rng.value()
                    } else {
                        start + (end - start) * rng.f()
                    }
                })
                .collect();
            let mut pbuf = vec![7.25f64; ts.len() * dim];
            // SAFETY: as above.
            let s = unsafe {
                kw_nurbs_curve_evaluate_many(
                    out,
                    ts.as_ptr(),
                    ts.len(),
                    pbuf.as_mut_ptr(),
                    pbuf.len(),
                )
            };
            assert_ne!(s, kw_status::KW_STATUS_PANIC);
            if s == kw_status::KW_STATUS_OK {
                assert!(
                    pbuf.iter().all(|v| v.is_finite()),
                    "non-finite point reported as success"
                );
            } else {
                assert!(pbuf.iter().all(|&v| v == 7.25), "partial write on {s:?}");
            }
        }
        // SAFETY: live handle, freed once.
        unsafe { kw_nurbs_curve_free(out) };
    }
    // Both outcomes must be well represented for the test to mean anything.
    assert!(
        built > 1000 && rejected > 5000,
        "built {built}, rejected {rejected}"
    );
}
