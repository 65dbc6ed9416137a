//! Real-root isolation in Bernstein form (Descartes' rule of signs with
//! de Casteljau bisection) and the refinement of the isolated roots, for
//! [`super::roots_in`].

use super::{eval, Roots, MAX_DEGREE, PASCAL};

pub(super) fn bernstein_roots(p: &[f64], lo: f64, hi: f64, out: &mut Roots) {
    // Monomorphised per degree so the small loops unroll and the arrays
    // copied at each subdivision (and the `L = 2 K` slots for the isolated
    // roots, set up at each call) are exactly as long as needed.
    match p.len() {
        4 => bernstein_roots_n::<4, 8>(p, lo, hi, out),
        5 => bernstein_roots_n::<5, 10>(p, lo, hi, out),
        6 => bernstein_roots_n::<6, 12>(p, lo, hi, out),
        7 => bernstein_roots_n::<7, 14>(p, lo, hi, out),
        8 => bernstein_roots_n::<8, 16>(p, lo, hi, out),
        9 => bernstein_roots_n::<9, 18>(p, lo, hi, out),
        10 => bernstein_roots_n::<10, 20>(p, lo, hi, out),
        11 => bernstein_roots_n::<11, 22>(p, lo, hi, out),
        12 => bernstein_roots_n::<12, 24>(p, lo, hi, out),
        _ => bernstein_roots_n::<{ MAX_DEGREE + 1 }, { 2 * MAX_DEGREE + 2 }>(p, lo, hi, out),
    }
}

/// `K` = degree + 1 coefficients, `L` = 2 K item slots.
fn bernstein_roots_n<const K: usize, const L: usize>(p: &[f64], lo: f64, hi: f64, out: &mut Roots) {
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
    let mut pending = Pending::<L>::new();
    if b[0] == 0.0 {
        pending.push(Item::At(0.0));
    }
    isolate(&q, &b, 0.0, 1.0, scale, 0, &mut pending);
    if b[n] == 0.0 {
        pending.push(Item::At(1.0));
    }
    let mut found = Roots::new();
    for x in refine_all::<K, L>(&q, &pending) {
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
fn isolate<const K: usize, const L: usize>(
    qs: &[f64; K],
    bb: &[f64; K],
    u0: f64,
    u1: f64,
    scale: f64,
    depth: u32,
    found: &mut Pending<L>,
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
        found.push(Item::Bracket { a: u0, b: u1, rising: first < 0.0, guess: polygon_crossing(bb, u0, u1) });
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
    Bracket { a: f64, b: f64, rising: bool, guess: f64 },
}

/// Where the control polygon of `bb` on `[u0, u1]` first crosses zero: a
/// start for Newton far closer to the root than the ends' secant (the
/// polygon converges to the polynomial quadratically under subdivision).
/// NaN when it does not cross.
fn polygon_crossing<const K: usize>(bb: &[f64; K], u0: f64, u1: f64) -> f64 {
    let n = (K - 1) as f64;
    for k in 0..K - 1 {
        let (p, q) = (bb[k], bb[k + 1]);
        if (p < 0.0) != (q < 0.0) && p != q {
            let s = (k as f64 + p / (p - q)) / n;
            return u0 + (u1 - u0) * s;
        }
    }
    f64::NAN
}

/// Items in the order isolation finds them. Disjoint open brackets and
/// exact points each hold a distinct root and clusters at least two, so
/// there are at most `1.5 n` (+2 end points) of them for degree `n`: `L =
/// 2 (n + 1)` slots hold them all.
struct Pending<const L: usize> {
    items: [Item; L],
    len: usize,
}

impl<const L: usize> Pending<L> {
    fn new() -> Self {
        Pending { items: [Item::At(0.0); L], len: 0 }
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
/// shrinking bracket (bisection whenever Newton would leave it), until a
/// step no longer moves `x` or `|p(x)|` is at Horner's rounding-noise level
/// (then no f64 evaluation can place the root better); all
/// brackets advance in lockstep, so that their independent evaluations
/// overlap (each bracket takes exactly the steps it would alone).
fn refine_all<const K: usize, const L: usize>(p: &[f64; K], pending: &Pending<L>) -> impl Iterator<Item = f64> {
    let items = &pending.items[..pending.len];
    let mut lanes = [Lane { a: 0.0, b: 0.0, x: 0.0, rising: false, done: true }; L];
    let mut out = [0.0f64; L];
    let mut active = 0;
    for (i, item) in items.iter().enumerate() {
        match *item {
            Item::At(x) => out[i] = x,
            Item::Bracket { a, b, rising, guess } => {
                // A start hugging an end (one end value near zero) would
                // let round-off steer Newton onto that end: the control
                // polygon's crossing, else the secant, else the middle.
                let margin = 1e-3 * (b - a);
                let inside = |x: f64| x > a + margin && x < b - margin;
                let mut x = guess;
                if !inside(x) {
                    let (fa, fb) = (horner(p, a), horner(p, b));
                    x = if fb != fa { a - fa * (b - a) / (fb - fa) } else { 0.5 * (a + b) };
                }
                if !inside(x) {
                    x = 0.5 * (a + b);
                }
                lanes[i] = Lane { a, b, x, rising, done: false };
                active += 1;
            }
        }
    }
    let lanes = &mut lanes[..items.len()];
    // Horner's rounding bound: |computed - exact| <= 2 n eps sum |c_i| |x|^i.
    let abs = p.map(f64::abs);
    let noise = 2.0 * (K - 1) as f64 * f64::EPSILON;
    let mut vals = [(0.0f64, 0.0f64); L];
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
            // At the rounding-noise level of p at x the sign of f says
            // nothing more: x is a root to within what f64 can tell, and
            // further steps would only wander inside the noise band.
            if f.abs() <= noise * horner(&abs, x.abs()) {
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
