//! Small complex helpers on the hot path.

use crate::C;

/// Principal square root, without the polar round trip (atan2, sin, cos)
/// of the generic implementation: about ten times faster, same branch
/// (non-negative real part; on the negative real axis the sign of the
/// imaginary part, including a signed zero, picks the root).
#[inline]
/// `z` with subnormal components read as 0: they carry no information at
/// the sizes phfast accepts but break normalisations, root solves and
/// parry's spatial index.
pub fn flush_subnormal(z: C) -> C {
    let flush = |x: f64| if x.abs() < f64::MIN_POSITIVE { 0.0 } else { x };
    C::new(flush(z.re), flush(z.im))
}

pub fn sqrt(z: C) -> C {
    let (x, y) = (z.re, z.im);
    if x == 0.0 && y == 0.0 {
        return C::new(0.0, y);
    }
    // |z| without hypot's guard where the squares are safe (the common case,
    // and bitwise what it always was); hypot where they would under- or
    // overflow (tiny tangent magnitudes give |z| ~ 1e-160).
    let m = x.abs().max(y.abs());
    let r = if m > 1e-150 && m < 1e150 { (x * x + y * y).sqrt() } else { x.hypot(y) };
    if x >= 0.0 {
        let t = (0.5 * (r + x)).sqrt();
        C::new(t, y / (2.0 * t))
    } else {
        let t = (0.5 * (r - x)).sqrt();
        C::new(y.abs() / (2.0 * t), t.copysign(y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_generic_principal_root() {
        let mut s: u64 = 7;
        for _ in 0..10_000 {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let a = ((s >> 11) as f64) / ((1u64 << 53) as f64) * 20.0 - 10.0;
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let b = ((s >> 11) as f64) / ((1u64 << 53) as f64) * 20.0 - 10.0;
            let z = C::new(a, b);
            let r = sqrt(z);
            assert!((r - z.sqrt()).norm() <= 1e-14 * (1.0 + z.norm().sqrt()), "{z} {r}");
            assert!((r * r - z).norm() <= 1e-14 * (1.0 + z.norm()));
            assert!(r.re >= 0.0);
        }
        assert_eq!(sqrt(C::new(-4.0, 0.0)), C::new(0.0, 2.0));
        assert_eq!(sqrt(C::new(-4.0, -0.0)), C::new(0.0, -2.0));
    }
}
