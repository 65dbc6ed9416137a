//! Real roots on [0, 1] of polynomials of any degree: the crate's root
//! finder ([`crate::poly::roots_in`]) up to its [`crate::poly::MAX_DEGREE`],
//! beyond it the same method (Descartes' rule of signs on the Bernstein
//! coefficients with de Casteljau bisection), each isolated root refined by
//! bisection to the last bits (the speed's and the climb angle's critical
//! points; curvature and torsion use [`super::crit`]).

use crate::poly;

/// Real roots of the power-form `c` (lowest first) in [0, 1], ascending.
pub fn roots_unit(c: &[f64]) -> Vec<f64> {
    let scale = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return Vec::new();
    }
    let mut n = c.len() - 1;
    while n > 0 && c[n].abs() <= 1e-15 * scale {
        n -= 1;
    }
    if n <= poly::MAX_DEGREE {
        return poly::roots_in(&c[..=n], 0.0, 1.0).as_slice().to_vec();
    }
    let p = &c[..=n];
    // Power -> Bernstein on [0, 1]: b_k = sum_{j<=k} C(k,j)/C(n,j) c_j.
    let binom = |n: usize, k: usize| -> f64 { (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64) };
    let b: Vec<f64> = (0..=n).map(|k| (0..=k).map(|j| binom(k, j) / binom(n, j) * p[j]).sum()).collect();
    let bscale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut out = Vec::new();
    if b[0] == 0.0 {
        out.push(0.0);
    }
    isolate(p, &b, 0.0, 1.0, bscale, 0, &mut out);
    if b[n] == 0.0 {
        out.push(1.0);
    }
    out.sort_by(|x, y| x.total_cmp(y));
    out.dedup_by(|x, y| (*x - *y).abs() <= 1e-15);
    out
}

/// Sign changes of the non-zero entries of `b` (Descartes / Bernstein bound).
pub(super) fn variations(b: &[f64]) -> usize {
    let mut last = 0.0f64;
    let mut v = 0;
    for &x in b {
        if x != 0.0 {
            if last != 0.0 && (x > 0.0) != (last > 0.0) {
                v += 1;
            }
            last = x;
        }
    }
    v
}

fn isolate(p: &[f64], b: &[f64], u0: f64, u1: f64, scale: f64, depth: u32, out: &mut Vec<f64>) {
    let var = variations(b);
    if var == 0 {
        return;
    }
    let n = b.len() - 1;
    let (f0, f1) = (b[0], b[n]);
    if var == 1 && f0 != 0.0 && f1 != 0.0 {
        out.push(bisect(p, u0, u1, f0 < 0.0));
        return;
    }
    if u1 - u0 <= 1e-12 || depth > 60 {
        let m = 0.5 * (u0 + u1);
        if poly::eval(p, m).abs() <= 1e-10 * scale {
            out.push(m);
        }
        return;
    }
    // de Casteljau split at the middle.
    let mut w = b.to_vec();
    let mut left = vec![0.0; n + 1];
    let mut right = vec![0.0; n + 1];
    for r in 0..=n {
        left[r] = w[0];
        right[n - r] = w[n - r];
        for i in 0..(n - r) {
            w[i] = 0.5 * (w[i] + w[i + 1]);
        }
    }
    let m = 0.5 * (u0 + u1);
    isolate(p, &left, u0, m, scale, depth + 1, out);
    if right[0] == 0.0 {
        out.push(m);
    }
    isolate(p, &right, m, u1, scale, depth + 1, out);
}

/// The one sign change of `p` in `(a, b)`; `rising` when `p(a) < 0`.
fn bisect(p: &[f64], mut a: f64, mut b: f64, rising: bool) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if !(m > a && m < b) {
            break;
        }
        let v = poly::eval(p, m);
        if v == 0.0 {
            return m;
        }
        if (v < 0.0) == rising {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::super::crit::critical_points;
    use super::*;

    #[test]
    fn degree_fifteen_with_known_roots() {
        let rs: Vec<f64> = (0..15).map(|k| (k as f64 + 0.5) / 16.0).collect();
        let mut c = vec![1.0];
        for &r in &rs {
            let mut n = vec![0.0; c.len() + 1];
            for (i, &ci) in c.iter().enumerate() {
                n[i] -= r * ci;
                n[i + 1] += ci;
            }
            c = n;
        }
        let got = roots_unit(&c);
        assert_eq!(got.len(), 15, "{got:?}");
        let fixed: [f64; 16] = c.clone().try_into().unwrap();
        let crit = critical_points(&fixed);
        assert_eq!(crit.len, 15);
        for (k, ((t, dir), r)) in crit.iter().zip(&rs).enumerate() {
            // Newton stops at the noise level: here a few 1e-7 wide.
            assert!((t - r).abs() < 1e-6, "{t} vs {r}");
            // Leading coefficient 1, odd degree: negative at 0, rising first.
            assert_eq!(dir, if k % 2 == 0 { 1 } else { -1 });
        }
        for (g, r) in got.iter().zip(&rs) {
            // Fifteen roots 1/16 apart: ill-conditioned in power form (Wilkinson).
            assert!((g - r).abs() < 1e-7, "{g} vs {r}");
        }
    }
}
