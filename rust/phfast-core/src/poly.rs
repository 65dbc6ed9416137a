//! Real polynomials in power form and their real roots on an interval.
//!
//! Roots are isolated by the derivative chain: between two consecutive real
//! roots of `p'` the polynomial `p` is monotone, so it has at most one root
//! there, found by a safeguarded Newton iteration (bisection whenever Newton
//! leaves the bracket). This is exact up to floating point: no sampling, no
//! missed roots of odd multiplicity. Even-multiplicity roots are reported when
//! the polynomial touches zero at a critical point (|p| below a tolerance
//! scaled by the coefficients).

/// Highest degree handled (clearance against circles needs degree 9).
pub const MAX_DEGREE: usize = 12;

/// Roots found in an interval, sorted ascending, without duplicates.
#[derive(Debug, Clone, Copy)]
pub struct Roots {
    vals: [f64; MAX_DEGREE],
    len: usize,
}

impl Roots {
    pub const fn new() -> Self {
        Roots { vals: [0.0; MAX_DEGREE], len: 0 }
    }
    pub fn as_slice(&self) -> &[f64] {
        &self.vals[..self.len]
    }
    pub fn len(&self) -> usize {
        self.len
    }
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    fn push(&mut self, x: f64) {
        // Sorted insertion happens naturally (intervals are visited left to
        // right); only guard against a root found twice at a shared end point.
        if self.len > 0 && (x - self.vals[self.len - 1]).abs() <= 4.0 * f64::EPSILON * (1.0 + x.abs()) {
            return;
        }
        if self.len < MAX_DEGREE {
            self.vals[self.len] = x;
            self.len += 1;
        }
    }
}

impl Default for Roots {
    fn default() -> Self {
        Self::new()
    }
}

/// Evaluates `c[0] + c[1] x + ... ` by Horner's rule.
#[inline]
pub fn eval(c: &[f64], x: f64) -> f64 {
    let mut acc = 0.0;
    for &ci in c.iter().rev() {
        acc = acc * x + ci;
    }
    acc
}

/// Value and first derivative at `x`.
#[inline]
pub fn eval_with_derivative(c: &[f64], x: f64) -> (f64, f64) {
    let mut p = 0.0;
    let mut dp = 0.0;
    for &ci in c.iter().rev() {
        dp = dp * x + p;
        p = p * x + ci;
    }
    (p, dp)
}

/// Effective degree: drops leading coefficients that cannot change the
/// polynomial by more than round-off on an interval of half-width `reach`.
fn effective_degree(c: &[f64], reach: f64) -> Option<usize> {
    let scale = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return None; // identically zero
    }
    let mut n = c.len() - 1;
    let mut r = reach.powi(n as i32);
    while n > 0 && c[n].abs() * r <= 1e-15 * scale {
        n -= 1;
        r /= reach;
    }
    Some(n)
}

/// Real roots of `c` (power form, lowest degree first) in the closed
/// interval `[lo, hi]`, sorted. An identically zero polynomial has no
/// isolated roots and yields an empty list.
///
/// Degrees 1 and 2 are solved in closed form (then polished); higher
/// degrees are isolated in Bernstein form on `[lo, hi]` by Descartes' rule of
/// signs (a sub-interval whose Bernstein coefficients change sign once holds
/// exactly one root) with de Casteljau bisection, and each isolated root is
/// refined by safeguarded Newton. Roots of even multiplicity are reported
/// when their cluster shrinks below 1e-12 of the interval with |p| at
/// round-off level.
pub fn roots_in(c: &[f64], lo: f64, hi: f64) -> Roots {
    let mut out = Roots::new();
    if c.is_empty() || !(lo <= hi) {
        return out;
    }
    let reach = lo.abs().max(hi.abs()).max(1.0);
    let Some(n) = effective_degree(c, reach) else { return out };
    assert!(n <= MAX_DEGREE, "polynomial degree above MAX_DEGREE");
    let p = &c[..=n];
    match n {
        0 => {}
        1 => {
            let x = -p[0] / p[1];
            if x >= lo && x <= hi {
                out.push(x);
            }
        }
        2 => quadratic_roots(p, lo, hi, &mut out),
        _ => bernstein_roots(p, lo, hi, &mut out),
    }
    out
}

fn quadratic_roots(p: &[f64], lo: f64, hi: f64, out: &mut Roots) {
    let (c, b, a) = (p[0], p[1], p[2]);
    let disc = b * b - 4.0 * a * c;
    let scale = b * b + (4.0 * a * c).abs();
    let mut rs = [f64::NAN; 2];
    if disc < 0.0 {
        // Complex pair, or a double root lost to round-off.
        if -disc <= 1e-14 * scale {
            rs[0] = -b / (2.0 * a);
        }
    } else {
        let q = -0.5 * (b + b.signum() * disc.sqrt()); // no cancellation
        if q != 0.0 {
            rs[0] = q / a;
            rs[1] = c / q;
        } else {
            rs[0] = 0.0; // b = c = 0
        }
    }
    if rs[1] < rs[0] {
        rs.swap(0, 1);
    }
    for x in rs {
        if x.is_nan() {
            continue;
        }
        // One Newton polish step; keep it only if it improves the residual.
        let (f, df) = eval_with_derivative(p, x);
        let y = if df != 0.0 { x - f / df } else { x };
        let x = if eval(p, y).abs() < f.abs() { y } else { x };
        if x >= lo && x <= hi {
            out.push(x);
        }
    }
}

/// Bernstein coefficients on [0, 1] of the power-form polynomial `c`,
/// expressed in degree `n >= c.len() - 1` (degree elevation included).
pub fn power_to_bernstein(c: &[f64], n: usize) -> Vec<f64> {
    assert!(n <= MAX_DEGREE && c.len() <= n + 1, "degree out of range");
    let mut q = vec![0.0; n + 1];
    q[..c.len()].copy_from_slice(c);
    (0..=n).map(|k| (0..=k).map(|j| PASCAL[k][j] / PASCAL[n][j] * q[j]).sum()).collect()
}

/// Sign changes in a coefficient list, zeros skipped.
fn variations(b: &[f64]) -> usize {
    let mut v = 0;
    let mut last = 0.0f64;
    for &x in b {
        if x != 0.0 {
            if last != 0.0 && (x < 0.0) != (last < 0.0) {
                v += 1;
            }
            last = x;
        }
    }
    v
}

/// Pascal's triangle up to MAX_DEGREE, built at compile time.
const PASCAL: [[f64; MAX_DEGREE + 1]; MAX_DEGREE + 1] = {
    let mut t = [[0.0f64; MAX_DEGREE + 1]; MAX_DEGREE + 1];
    let mut n = 0;
    while n <= MAX_DEGREE {
        t[n][0] = 1.0;
        let mut k = 1;
        while k <= n {
            t[n][k] = t[n - 1][k - 1] + if k < n { t[n - 1][k] } else { 0.0 };
            k += 1;
        }
        n += 1;
    }
    t
};

fn bernstein_roots(p: &[f64], lo: f64, hi: f64, out: &mut Roots) {
    // Monomorphised per degree so the small loops unroll and the arrays
    // copied at each subdivision are exactly as long as needed.
    match p.len() {
        4 => bernstein_roots_n::<4>(p, lo, hi, out),
        5 => bernstein_roots_n::<5>(p, lo, hi, out),
        6 => bernstein_roots_n::<6>(p, lo, hi, out),
        7 => bernstein_roots_n::<7>(p, lo, hi, out),
        8 => bernstein_roots_n::<8>(p, lo, hi, out),
        9 => bernstein_roots_n::<9>(p, lo, hi, out),
        10 => bernstein_roots_n::<10>(p, lo, hi, out),
        11 => bernstein_roots_n::<11>(p, lo, hi, out),
        12 => bernstein_roots_n::<12>(p, lo, hi, out),
        _ => bernstein_roots_n::<{ MAX_DEGREE + 1 }>(p, lo, hi, out),
    }
}

/// `K` = degree + 1 coefficients.
fn bernstein_roots_n<const K: usize>(p: &[f64], lo: f64, hi: f64, out: &mut Roots) {
    let n = K - 1;
    let h = hi - lo;
    // Taylor shift and scale to u in [0, 1]: q(u) = p(lo + h u).
    let mut q = [0.0f64; K];
    q.copy_from_slice(&p[..K]);
    if lo != 0.0 {
        for i in 0..n {
            for j in (i..n).rev() {
                q[j] += lo * q[j + 1];
            }
        }
    }
    if h != 1.0 {
        let mut hk = 1.0;
        for qk in q.iter_mut() {
            *qk *= hk;
            hk *= h;
        }
    }
    // Power -> Bernstein on [0, 1]: b_k = sum_j C(k,j)/C(n,j) q_j.
    let mut qn = [0.0f64; K];
    for j in 0..K {
        qn[j] = q[j] / PASCAL[n][j];
    }
    let mut b = [0.0f64; K];
    for k in 0..K {
        let mut acc = 0.0;
        for j in 0..=k {
            acc += PASCAL[k][j] * qn[j];
        }
        b[k] = acc;
    }
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut pending = Pending::new();
    if b[0] == 0.0 {
        pending.push(Item::At(0.0));
    }
    isolate(&q, &b, 0.0, 1.0, scale, 0, &mut pending);
    if b[n] == 0.0 {
        pending.push(Item::At(1.0));
    }
    let mut found = Roots::new();
    for x in refine_all(&q, &pending) {
        found.push(x);
    }
    found.vals[..found.len].sort_by(|x, y| x.total_cmp(y));
    for &u in found.as_slice() {
        out.push(lo + h * u);
    }
}

/// Recursive Descartes isolation of the roots of the Bernstein polynomial
/// `bb` on `[u0, u1]`; `qs` is the same polynomial in power form on [0, 1],
/// used to refine.
fn isolate<const K: usize>(
    qs: &[f64; K],
    bb: &[f64; K],
    u0: f64,
    u1: f64,
    scale: f64,
    depth: u32,
    found: &mut Pending,
) {
    let n = K - 1;
    let var = variations(bb);
    if var == 0 {
        return;
    }
    // A near-zero end value makes the sign there unreliable (a root at or
    // next to the end): split until the isolated root is away from it.
    let tiny = 1e-12 * scale;
    let end_near_zero = bb[0].abs() <= tiny || bb[n].abs() <= tiny;
    let splittable = u1 - u0 > 1e-9 && depth < 60;
    if var == 1 && (!end_near_zero || !splittable) {
        // Exactly one root in the open interval; the sign just inside the
        // left end is that of the first non-zero coefficient.
        let first = bb.iter().copied().find(|x| *x != 0.0).unwrap_or(0.0);
        found.push(Item::Bracket { a: u0, b: u1, rising: first < 0.0 });
        return;
    }
    if !splittable {
        // A cluster of roots narrower than the resolution: one at its middle
        // if the polynomial is at round-off level there.
        let m = 0.5 * (u0 + u1);
        if eval(qs, m).abs() <= 1e-10 * scale {
            found.push(Item::At(m));
        }
        return;
    }
    // de Casteljau split at the middle.
    let mut left = [0.0f64; K];
    let mut right = [0.0f64; K];
    let mut w = *bb;
    for r in 0..K {
        left[r] = w[0];
        right[n - r] = w[n - r];
        for i in 0..n - r {
            w[i] = 0.5 * (w[i] + w[i + 1]);
        }
    }
    let m = 0.5 * (u0 + u1);
    if left[n] == 0.0 {
        found.push(Item::At(m));
    }
    isolate(qs, &left, u0, m, scale, depth + 1, found);
    isolate(qs, &right, m, u1, scale, depth + 1, found);
}

/// A root found by isolation: exactly, or as the unique root in a bracket.
#[derive(Debug, Clone, Copy)]
enum Item {
    At(f64),
    Bracket { a: f64, b: f64, rising: bool },
}

/// Items in the order isolation finds them. Disjoint open brackets and
/// exact points each hold a distinct root and clusters at least two, so
/// there are at most `1.5 MAX_DEGREE` (+2 end points) of them.
struct Pending {
    items: [Item; 2 * MAX_DEGREE],
    len: usize,
}

impl Pending {
    fn new() -> Self {
        Pending { items: [Item::At(0.0); 2 * MAX_DEGREE], len: 0 }
    }
    fn push(&mut self, item: Item) {
        if self.len < self.items.len() {
            self.items[self.len] = item;
            self.len += 1;
        }
    }
}

/// Per-bracket state of [`refine_all`].
#[derive(Clone, Copy)]
struct Lane {
    a: f64,
    b: f64,
    x: f64,
    rising: bool,
    done: bool,
}

/// The roots of `pending` in order: exact points as they are, each bracket
/// refined to the unique root of `p` in (a, b), where `p` rises through it
/// (`rising`) or falls. Newton steps from the secant point, kept inside a
/// shrinking bracket (bisection whenever Newton would leave it); all
/// brackets advance in lockstep, so that their independent evaluations
/// overlap (each bracket takes exactly the steps it would alone).
fn refine_all<const K: usize>(p: &[f64; K], pending: &Pending) -> impl Iterator<Item = f64> {
    let items = &pending.items[..pending.len];
    let mut lanes = [Lane { a: 0.0, b: 0.0, x: 0.0, rising: false, done: true }; 2 * MAX_DEGREE];
    let mut out = [0.0f64; 2 * MAX_DEGREE];
    let mut active = 0;
    for (i, item) in items.iter().enumerate() {
        match *item {
            Item::At(x) => out[i] = x,
            Item::Bracket { a, b, rising } => {
                let (fa, fb) = (horner(p, a), horner(p, b));
                let mut x = if fb != fa { a - fa * (b - a) / (fb - fa) } else { 0.5 * (a + b) };
                // A secant point hugging an end (one end value near zero)
                // would let round-off steer Newton onto that end: start
                // from the middle instead.
                let margin = 1e-3 * (b - a);
                if !(x > a + margin && x < b - margin) {
                    x = 0.5 * (a + b);
                }
                lanes[i] = Lane { a, b, x, rising, done: false };
                active += 1;
            }
        }
    }
    let lanes = &mut lanes[..items.len()];
    let mut vals = [(0.0f64, 0.0f64); 2 * MAX_DEGREE];
    for _ in 0..100 {
        if active == 0 {
            break;
        }
        for (v, l) in vals.iter_mut().zip(lanes.iter()) {
            if !l.done {
                *v = horner_with_derivative(p, l.x);
            }
        }
        for (i, l) in lanes.iter_mut().enumerate() {
            if l.done {
                continue;
            }
            let (f, df) = vals[i];
            let x = l.x;
            if f == 0.0 {
                (out[i], l.done, active) = (x, true, active - 1);
                continue;
            }
            if (f < 0.0) == l.rising {
                l.a = x;
            } else {
                l.b = x;
            }
            let newton = x - f / df;
            let next = if df != 0.0 && newton > l.a && newton < l.b { newton } else { 0.5 * (l.a + l.b) };
            let tol = 2.0 * f64::EPSILON * x.abs().max(1e-300);
            if (next - x).abs() <= tol || l.b - l.a <= tol {
                (out[i], l.done, active) = (next, true, active - 1);
                continue;
            }
            l.x = next;
        }
    }
    for (i, l) in lanes.iter().enumerate() {
        if !l.done {
            out[i] = l.x;
        }
    }
    out.into_iter().take(items.len())
}

/// [`eval`] of a fixed-size coefficient array (same operations).
#[inline(always)]
fn horner<const K: usize>(c: &[f64; K], x: f64) -> f64 {
    let mut acc = 0.0;
    for &ci in c.iter().rev() {
        acc = acc * x + ci;
    }
    acc
}

/// [`eval_with_derivative`] of a fixed-size coefficient array.
#[inline(always)]
fn horner_with_derivative<const K: usize>(c: &[f64; K], x: f64) -> (f64, f64) {
    let mut p = 0.0;
    let mut dp = 0.0;
    for &ci in c.iter().rev() {
        dp = dp * x + p;
        p = p * x + ci;
    }
    (p, dp)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn from_roots(rs: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &r in rs {
            let mut n = vec![0.0; c.len() + 1];
            for (i, &ci) in c.iter().enumerate() {
                n[i] -= r * ci;
                n[i + 1] += ci;
            }
            c = n;
        }
        c
    }

    #[test]
    fn finds_simple_roots_of_known_polynomials() {
        let rs = [0.05, 0.3, 0.31, 0.7, 0.99];
        let c = from_roots(&rs);
        let got = roots_in(&c, 0.0, 1.0);
        assert_eq!(got.len(), 5, "{:?}", got.as_slice());
        for (g, r) in got.as_slice().iter().zip(rs.iter()) {
            assert!((g - r).abs() < 1e-12, "{g} vs {r}");
        }
    }

    #[test]
    fn ignores_roots_outside_and_complex_roots() {
        // (x^2 + 1)(x - 2)(x - 0.5)
        let c = from_roots(&[2.0, 0.5]);
        let mut q = vec![0.0; c.len() + 2];
        for (i, &ci) in c.iter().enumerate() {
            q[i] += ci;
            q[i + 2] += ci;
        }
        let got = roots_in(&q, 0.0, 1.0);
        assert_eq!(got.as_slice().len(), 1);
        assert!((got.as_slice()[0] - 0.5).abs() < 1e-14);
    }

    #[test]
    fn end_point_and_double_roots() {
        let c = from_roots(&[0.0, 1.0]);
        let got = roots_in(&c, 0.0, 1.0);
        assert_eq!(got.as_slice(), &[0.0, 1.0]);
        let d = from_roots(&[0.25, 0.25]);
        let got = roots_in(&d, 0.0, 1.0);
        assert_eq!(got.len(), 1);
        assert!((got.as_slice()[0] - 0.25).abs() < 1e-7);
    }

    #[test]
    fn brute_force_agreement_on_random_polynomials() {
        // Deterministic LCG so the test is reproducible.
        let mut s: u64 = 12345;
        let mut rnd = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
        };
        for _ in 0..2000 {
            let deg = 1 + ((rnd().abs() * 9.0) as usize).min(8);
            let c: Vec<f64> = (0..=deg).map(|_| rnd()).collect();
            let got = roots_in(&c, 0.0, 1.0);
            // Count sign changes on a fine grid: every one must hold a root.
            let m = 20000;
            let mut prev = eval(&c, 0.0);
            let mut changes = 0;
            for i in 1..=m {
                let x = i as f64 / m as f64;
                let v = eval(&c, x);
                if (prev < 0.0 && v > 0.0) || (prev > 0.0 && v < 0.0) {
                    changes += 1;
                    let lo = (i - 1) as f64 / m as f64;
                    assert!(
                        got.as_slice().iter().any(|r| *r >= lo - 1e-9 && *r <= x + 1e-9),
                        "missed root in [{lo}, {x}] of {c:?}: {:?}",
                        got.as_slice()
                    );
                }
                prev = v;
            }
            assert!(got.len() >= changes);
            for r in got.as_slice() {
                let scale: f64 = c.iter().map(|v| v.abs()).sum();
                assert!(eval(&c, *r).abs() <= 1e-10 * scale, "not a root: {r} of {c:?}");
            }
        }
    }

    #[test]
    fn zero_polynomial_has_no_isolated_roots() {
        assert!(roots_in(&[0.0, 0.0, 0.0], 0.0, 1.0).is_empty());
        assert!(roots_in(&[1.0], 0.0, 1.0).is_empty());
    }
}
