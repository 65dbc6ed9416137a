//! The algebra behind [`crate::spline`]: complex tridiagonal and cyclic
//! solves, and Newton's iteration on the spline's quadratic system.
//!
//! The unknowns `z_1..z_N` are stored 0-based (`x[k] = z_{k+1}`); the two
//! values beyond the ends, `z_0` and `z_{N+1}`, follow from the end
//! conditions ([`Closure`]), which fold into the first and last rows.

use crate::C;

/// A value beyond an end as an affine function of the unknowns next to it:
/// `z_0 = c + near z_1 + far z_2` (and `z_{N+1} = c + near z_N + far z_{N-1}`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine {
    pub c: C,
    pub near: f64,
    pub far: f64,
}

/// How `z_0` and `z_{N+1}` follow from `z_1..z_N`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Closure {
    Open {
        start: Affine,
        end: Affine,
    },
    /// `z_0 = eta z_N`, `z_{N+1} = eta z_1` with `eta = ±1` (`w` and `-w`
    /// have the same hodograph, so either sign closes the curve smoothly).
    Periodic {
        eta: f64,
    },
}

impl Closure {
    /// The open closure for `n` unknowns; `None` when it leaves them
    /// undetermined (`n = 1` with both ends free: `z_0` and `z_2` would each
    /// be defined by the other). For `n = 1` each end's `far` neighbour is
    /// the other end's value: resolved here, so that both depend on `z_1`
    /// only.
    pub fn open(start: Affine, end: Affine, n: usize) -> Option<Closure> {
        if n > 1 {
            return Some(Closure::Open { start, end });
        }
        let den = 1.0 - start.far * end.far;
        if den == 0.0 {
            return None;
        }
        let s = Affine {
            c: (start.c + end.c * start.far) / den,
            near: (start.near + start.far * end.near) / den,
            far: 0.0,
        };
        let e = Affine { c: end.c + s.c * end.far, near: end.near + end.far * s.near, far: 0.0 };
        Some(Closure::Open { start: s, end: e })
    }

    /// `(z_0, z_{N+1})` for the unknowns `x`.
    pub fn extras(&self, x: &[C]) -> (C, C) {
        let n = x.len();
        match *self {
            Closure::Open { start, end } => {
                // One unknown: no second-nearest one (the index saturates, unused).
                let far = |i: usize| if n > 1 { x[i] } else { C::new(0.0, 0.0) };
                (
                    start.c + x[0] * start.near + far(1) * start.far,
                    end.c + x[n - 1] * end.near + far(n.saturating_sub(2)) * end.far,
                )
            }
            Closure::Periodic { eta } => (x[n - 1] * eta, x[0] * eta),
        }
    }

    /// Solves `sum_j A[k][j] z_{k+j-1} = rhs[k]` (row `k` has the
    /// coefficients `lo[k], di[k], up[k]` of `z_k, z_{k+1}, z_{k+2}` in the
    /// 1-based numbering) for `z_1..z_N` with this closure. `affine`: fold
    /// the closure's constants into the right-hand side (a linear system in
    /// `z`); without, the closure's linear part only (a Newton correction).
    pub fn solve(
        &self,
        mut lo: Vec<C>,
        mut di: Vec<C>,
        mut up: Vec<C>,
        mut rhs: Vec<C>,
        affine: bool,
    ) -> Option<Vec<C>> {
        let n = di.len();
        let zero = C::new(0.0, 0.0);
        match *self {
            Closure::Open { start, end } => {
                let (l0, un) = (lo[0], up[n - 1]);
                lo[0] = zero;
                up[n - 1] = zero;
                di[0] += l0 * start.near;
                di[n - 1] += un * end.near;
                if n > 1 {
                    up[0] += l0 * start.far;
                    lo[n - 1] += un * end.far;
                }
                if affine {
                    rhs[0] -= l0 * start.c;
                    rhs[n - 1] -= un * end.c;
                }
                tridiagonal(&lo, &di, &up, rhs)
            }
            Closure::Periodic { eta } => {
                let (l0, un) = (lo[0] * eta, up[n - 1] * eta);
                lo[0] = zero;
                up[n - 1] = zero;
                if n < 3 {
                    // The corners fall on the band (or the diagonal).
                    if n == 1 {
                        di[0] += l0 + un;
                    } else {
                        up[0] += l0;
                        lo[1] += un;
                    }
                    return tridiagonal(&lo, &di, &up, rhs);
                }
                cyclic(&lo, &di, &up, l0, un, rhs)
            }
        }
    }
}

fn mag(z: C) -> f64 {
    z.re.abs() + z.im.abs()
}

/// Solves the tridiagonal system (`lo[k]`, `di[k]`, `up[k]`: row `k`'s
/// coefficients of `x[k-1]`, `x[k]`, `x[k+1]`) by Gaussian elimination with
/// partial pivoting (LAPACK's `gttrf`/`gttrs`): O(n), stable without the
/// diagonal dominance the Thomas algorithm needs. `None` if singular.
pub fn tridiagonal(lo: &[C], di: &[C], up: &[C], b: Vec<C>) -> Option<Vec<C>> {
    let lu = TriLu::new(lo, di, up)?;
    lu.solve(b)
}

/// The LU factors of a tridiagonal matrix with row interchanges.
struct TriLu {
    /// Multipliers of L.
    l: Vec<C>,
    /// U's diagonal and two superdiagonals.
    d: Vec<C>,
    u1: Vec<C>,
    u2: Vec<C>,
    swapped: Vec<bool>,
}

impl TriLu {
    fn new(lo: &[C], di: &[C], up: &[C]) -> Option<TriLu> {
        let n = di.len();
        let zero = C::new(0.0, 0.0);
        let mut l: Vec<C> = (1..n).map(|k| lo[k]).collect();
        let (mut d, mut u1, mut u2) =
            (di.to_vec(), up[..n.saturating_sub(1)].to_vec(), vec![zero; n.saturating_sub(2)]);
        let mut swapped = vec![false; n.saturating_sub(1)];
        for k in 0..n.saturating_sub(1) {
            if mag(d[k]) >= mag(l[k]) {
                if d[k] == zero {
                    return None;
                }
                let f = l[k] / d[k];
                l[k] = f;
                d[k + 1] -= f * u1[k];
            } else {
                // Row k+1 becomes the pivot row.
                let f = d[k] / l[k];
                d[k] = l[k];
                l[k] = f;
                let t = u1[k];
                u1[k] = d[k + 1];
                d[k + 1] = t - f * d[k + 1];
                if k + 2 < n {
                    u2[k] = u1[k + 1];
                    u1[k + 1] = -f * u1[k + 1];
                }
                swapped[k] = true;
            }
        }
        if d.iter().any(|z| *z == zero || !(z.re.is_finite() && z.im.is_finite())) {
            return None;
        }
        Some(TriLu { l, d, u1, u2, swapped })
    }

    fn solve(&self, mut b: Vec<C>) -> Option<Vec<C>> {
        let n = self.d.len();
        for k in 0..n.saturating_sub(1) {
            if self.swapped[k] {
                let t = b[k];
                b[k] = b[k + 1];
                b[k + 1] = t - self.l[k] * b[k];
            } else {
                let t = b[k];
                b[k + 1] -= self.l[k] * t;
            }
        }
        for k in (0..n).rev() {
            let mut v = b[k];
            if k + 1 < n {
                v -= self.u1[k] * b[k + 1];
            }
            if k + 2 < n {
                v -= self.u2[k] * b[k + 2];
            }
            b[k] = v / self.d[k];
        }
        b.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(b)
    }
}

/// Tridiagonal plus the corners `A[0][n-1] = top` and `A[n-1][0] = bottom`
/// (n >= 3), by Sherman–Morrison: `A = T' + u v^T` with `u = (g, 0.., bottom)`,
/// `v = (1, 0.., top / g)`, `T'` the band with `g` taken off `A[0][0]` and
/// `top bottom / g` off `A[n-1][n-1]`; `g = -A[0][0]` keeps `T'` as
/// well-conditioned as the band (Numerical Recipes, `cyclic`).
fn cyclic(lo: &[C], di: &[C], up: &[C], top: C, bottom: C, b: Vec<C>) -> Option<Vec<C>> {
    let n = di.len();
    let g = if di[0] == C::new(0.0, 0.0) { C::new(1.0, 0.0) } else { -di[0] };
    let mut d = di.to_vec();
    d[0] -= g;
    d[n - 1] -= top * bottom / g;
    let lu = TriLu::new(lo, &d, up)?;
    let y = lu.solve(b)?;
    let mut u = vec![C::new(0.0, 0.0); n];
    u[0] = g;
    u[n - 1] = bottom;
    let q = lu.solve(u)?;
    let vdot = |x: &[C]| x[0] + x[n - 1] * top / g;
    let den = C::new(1.0, 0.0) + vdot(&q);
    if mag(den) <= 1e-14 * (1.0 + mag(vdot(&q))) {
        return None;
    }
    let f = vdot(&y) / den;
    let x: Vec<C> = y.iter().zip(&q).map(|(yi, qi)| yi - qi * f).collect();
    x.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(x)
}

/// Newton iteration cap (from the cubic spline's start it takes 4 to 6).
pub const MAX_ITERATIONS: usize = 50;

/// Convergence: every equation's residual below this fraction of the sum of
/// its terms' magnitudes (a few units of rounding above the floor).
pub const RESIDUAL_TOL: f64 = 1e-14;

/// Why the iteration stopped without a solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NewtonFailure {
    Interrupted,
    Singular { iterations: usize },
    NoConvergence { residual: f64, iterations: usize },
}

/// A converged solution: the unknowns, the final relative residual and the
/// iterations taken.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    pub x: Vec<C>,
    pub residual: f64,
    pub iterations: usize,
}

/// The spline's equations `f_k = 3 a^2 + 27 b^2 + 3 c^2 + a c + 13 a b +
/// 13 b c - rhs_k` with `(a, b, c) = (z_k, z_{k+1}, z_{k+2})` (1-based)
/// into `f`; returns the merit `sum |f_k / rhs_k|^2` (fixed weights, so the
/// Newton direction descends on it) and the largest relative residual
/// `|f_k| / (sum of the magnitudes of its terms)`.
fn residuals(x: &[C], rhs: &[C], closure: &Closure, f: &mut [C]) -> (f64, f64) {
    let n = x.len();
    let (zs, ze) = closure.extras(x);
    let (mut merit, mut worst) = (0.0, 0.0f64);
    for k in 0..n {
        let a = if k == 0 { zs } else { x[k - 1] };
        let b = x[k];
        let c = if k + 1 == n { ze } else { x[k + 1] };
        let v = a * (a * 3.0 + b * 13.0 + c) + b * (b * 27.0 + c * 13.0) + c * c * 3.0 - rhs[k];
        // sum of |terms| <= 10|a|^2 + 40|b|^2 + 10|c|^2 (+ |rhs|), within 1.3x;
        // magnitudes as |re| + |im| (within sqrt 2, no hypot in this loop).
        let scale = 10.0 * (a.norm_sqr() + c.norm_sqr()) + 40.0 * b.norm_sqr() + mag(rhs[k]);
        f[k] = v;
        merit += v.norm_sqr() / rhs[k].norm_sqr();
        worst = worst.max(mag(v) / scale);
    }
    if !merit.is_finite() {
        return (f64::INFINITY, f64::INFINITY);
    }
    (merit, worst)
}

/// Solves `f_k(z) = 0` (k = 1..N; see [`residuals`]; `rhs_k = 60 (p_k -
/// p_{k-1})`) by Newton's method from `x`, halving a step until the merit
/// decreases (at most 10 times). `keep_going` is asked before every
/// iteration; `false` stops with [`NewtonFailure::Interrupted`].
pub fn newton(
    mut x: Vec<C>,
    rhs: &[C],
    closure: &Closure,
    keep_going: &mut dyn FnMut() -> bool,
) -> Result<Solution, NewtonFailure> {
    let n = x.len();
    let mut f = vec![C::new(0.0, 0.0); n];
    let (mut merit, mut worst) = residuals(&x, rhs, closure, &mut f);
    let mut trial = x.clone();
    let mut f_trial = f.clone();
    for it in 0..=MAX_ITERATIONS {
        if worst <= RESIDUAL_TOL {
            return Ok(Solution { x, residual: worst, iterations: it });
        }
        if it == MAX_ITERATIONS {
            break;
        }
        if !keep_going() {
            return Err(NewtonFailure::Interrupted);
        }
        let (zs, ze) = closure.extras(&x);
        let (mut lo, mut di, mut up) = (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..n {
            let a = if k == 0 { zs } else { x[k - 1] };
            let b = x[k];
            let c = if k + 1 == n { ze } else { x[k + 1] };
            lo.push(a * 6.0 + b * 13.0 + c);
            di.push((a + c) * 13.0 + b * 54.0);
            up.push(a + b * 13.0 + c * 6.0);
        }
        let minus_f: Vec<C> = f.iter().map(|v| -v).collect();
        let Some(dx) = closure.solve(lo, di, up, minus_f, false) else {
            return Err(NewtonFailure::Singular { iterations: it });
        };
        let mut step = 1.0;
        let mut accepted = false;
        for _ in 0..=10 {
            for k in 0..n {
                trial[k] = x[k] + dx[k] * step;
            }
            let (m, w) = residuals(&trial, rhs, closure, &mut f_trial);
            if m < merit || w <= RESIDUAL_TOL {
                (merit, worst) = (m, w);
                accepted = true;
                break;
            }
            step *= 0.5;
        }
        if !accepted {
            return Err(NewtonFailure::NoConvergence { residual: worst, iterations: it + 1 });
        }
        std::mem::swap(&mut x, &mut trial);
        std::mem::swap(&mut f, &mut f_trial);
    }
    Err(NewtonFailure::NoConvergence { residual: worst, iterations: MAX_ITERATIONS })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(s: &mut u64) -> f64 {
        *s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((*s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
    }

    /// The band `lo, di, up` plus the corners, times `x`.
    fn dense_apply(lo: &[C], di: &[C], up: &[C], top: C, bottom: C, x: &[C]) -> Vec<C> {
        let n = di.len();
        let at = |j: Option<usize>| j.and_then(|j| x.get(j)).copied().unwrap_or_default();
        let mut out: Vec<C> =
            (0..n).map(|k| di[k] * x[k] + lo[k] * at(k.checked_sub(1)) + up[k] * at(Some(k + 1))).collect();
        out[0] += top * x[n - 1];
        out[n - 1] += bottom * x[0];
        out
    }

    #[test]
    fn banded_and_cyclic_solves_invert_their_matrices() {
        let mut s = 11;
        for n in [1usize, 2, 3, 4, 7, 50] {
            for weak_diagonal in [false, true] {
                let mut r = || C::new(lcg(&mut s), lcg(&mut s));
                let lo: Vec<C> = (0..n).map(|_| r()).collect();
                // A weak diagonal forces row interchanges.
                let di: Vec<C> = (0..n).map(|_| if weak_diagonal { r() * 1e-3 } else { r() + 4.0 }).collect();
                let up: Vec<C> = (0..n).map(|_| r()).collect();
                let x: Vec<C> = (0..n).map(|_| r()).collect();
                let zero = C::new(0.0, 0.0);
                let mut lo0 = lo.clone();
                lo0[0] = zero;
                let mut up0 = up.clone();
                up0[n - 1] = zero;
                let b = dense_apply(&lo0, &di, &up0, zero, zero, &x);
                let got = tridiagonal(&lo0, &di, &up0, b).unwrap();
                let err = got.iter().zip(&x).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
                assert!(err < 1e-9, "n {n}: {err}");
                if n >= 3 {
                    let (top, bottom) = (r(), r());
                    let b = dense_apply(&lo0, &di, &up0, top, bottom, &x);
                    let got = cyclic(&lo0, &di, &up0, top, bottom, b).unwrap();
                    let err = got.iter().zip(&x).map(|(a, b)| (a - b).norm()).fold(0.0, f64::max);
                    assert!(err < 1e-8, "cyclic n {n}: {err}");
                }
            }
        }
    }

    #[test]
    fn singular_systems_are_reported() {
        let one = C::new(1.0, 0.0);
        let zero = C::new(0.0, 0.0);
        assert!(tridiagonal(&[zero, one], &[one, one], &[one, zero], vec![one, one]).is_none());
    }

    #[test]
    fn a_single_unknown_resolves_both_ends() {
        let free = Affine { c: C::new(0.0, 0.0), near: 2.0, far: -1.0 };
        let tangent = Affine { c: C::new(2.0, 0.0), near: -1.0, far: 0.0 };
        assert!(Closure::open(free, free, 1).is_none());
        let cl = Closure::open(tangent, free, 1).unwrap();
        // z0 = 2 - z1, z2 = 2 z1 - z0 = 3 z1 - 2.
        let z1 = C::new(0.5, 0.25);
        let (z0, z2) = cl.extras(&[z1]);
        assert!((z0 - (C::new(2.0, 0.0) - z1)).norm() < 1e-15);
        assert!((z2 - (z1 * 3.0 - 2.0)).norm() < 1e-15);
    }
}
