//! Points of PH quintics at many parameters, written straight into the
//! caller's buffer (the binding hands over the memory of its numpy array).
//!
//! One formula for every caller: the degree-5 Bernstein basis at `t`
//! ([`bernstein5_at`]) dotted with the control points, the six terms added
//! in order from 0.0. A point's bits therefore depend only on its curve and
//! its `t`: not on the batch it is part of, the tiling, the instruction set
//! (the AVX2 copy of the kernel does the same operations in the same order,
//! and Rust never fuses a multiply and an add) or the thread count.
//!
//! The work is tiled so that the basis is computed once per parameter per
//! group of curves (a tile of 256 parameters, 12 KiB, stays in L1) and
//! split into rayon tasks of about [`TASK_POINTS`] points.

use crate::quintic::PlanarPH;
use rayon::prelude::*;

/// Parameters per tile.
const TILE: usize = 256;
/// Points per rayon task (a few tens of microseconds of work).
pub const TASK_POINTS: usize = 1 << 15;
/// Fewer points than this are computed on the calling thread.
pub const PARALLEL_POINTS: usize = 1 << 15;

/// The degree-5 Bernstein basis `B_k(t)`, `k = 0..5`.
#[inline(always)]
pub fn bernstein5_at(t: f64) -> [f64; 6] {
    let s = 1.0 - t;
    let (t2, s2) = (t * t, s * s);
    [s2 * s2 * s, 5.0 * t * s2 * s2, 10.0 * t2 * s2 * s, 10.0 * t2 * t * s2, 5.0 * t2 * t2 * s, t2 * t2 * t]
}

/// Bernstein basis of degree 5 at each parameter: `(M, 6)` row-major.
pub fn bernstein5(ts: &[f64]) -> Vec<[f64; 6]> {
    ts.iter().map(|&t| bernstein5_at(t)).collect()
}

/// Points of every curve at every parameter, written to `out` as
/// `(N, M, 2)` row-major: `out[2 (i M + j)..][..2]` is `r_i(ts[j])` (m).
///
/// # Panics
/// If `out.len() != 2 N M`.
pub fn sample_points(curves: &[PlanarPH], ts: &[f64], out: &mut [f64]) {
    let (n, m) = (curves.len(), ts.len());
    assert_eq!(out.len(), 2 * n * m, "sample_points: out must hold 2 * {n} * {m} values");
    if n == 0 || m == 0 {
        return;
    }
    if n * m < PARALLEL_POINTS {
        return block(curves, ts, out);
    }
    // Groups of whole curves per task; one curve with more parameters than
    // a task holds is split along its parameters.
    let per = (TASK_POINTS / m).max(1);
    out.par_chunks_mut(2 * m * per).zip(curves.par_chunks(per)).for_each(|(o, cs)| {
        if m > TASK_POINTS {
            o.par_chunks_mut(2 * TASK_POINTS).zip(ts.par_chunks(TASK_POINTS)).for_each(|(o, t)| block(cs, t, o));
        } else {
            block(cs, ts, o);
        }
    });
}

/// [`sample_points`] on the calling thread: with AVX2 where the CPU has it.
fn block(curves: &[PlanarPH], ts: &[f64], out: &mut [f64]) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { block_avx2(curves, ts, out) };
    }
    block_body(curves, ts, out)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn block_avx2(curves: &[PlanarPH], ts: &[f64], out: &mut [f64]) {
    block_body(curves, ts, out)
}

/// The basis of up to [`TILE`] parameters, one row per `k` (so that the dot
/// products vectorise across parameters).
struct Tile {
    b: [[f64; TILE]; 6],
}

#[inline(always)]
fn block_body(curves: &[PlanarPH], ts: &[f64], out: &mut [f64]) {
    let m = ts.len();
    if let [c] = curves {
        // One curve: nothing to share the basis with, so compute it inline.
        let cp = c.control_points();
        return dot_fused(ts, &cp.map(|z| z.re), &cp.map(|z| z.im), out);
    }
    let mut tile = Tile { b: [[0.0; TILE]; 6] };
    for (k, tc) in ts.chunks(TILE).enumerate() {
        let len = tc.len();
        let [b0, b1, b2, b3, b4, b5] = &mut tile.b;
        let (b0, b1, b2, b3, b4, b5) =
            (&mut b0[..len], &mut b1[..len], &mut b2[..len], &mut b3[..len], &mut b4[..len], &mut b5[..len]);
        for j in 0..len {
            let [v0, v1, v2, v3, v4, v5] = bernstein5_at(tc[j]);
            (b0[j], b1[j], b2[j], b3[j], b4[j], b5[j]) = (v0, v1, v2, v3, v4, v5);
        }
        let j0 = k * TILE;
        for (i, c) in curves.iter().enumerate() {
            let cp = c.control_points();
            let start = 2 * (i * m + j0);
            dot_tile(&tile, len, &cp.map(|z| z.re), &cp.map(|z| z.im), &mut out[start..start + 2 * len]);
        }
    }
}

/// One point from its basis: the six terms added in order from 0.0.
#[inline(always)]
fn dot(b: [f64; 6], xs: &[f64; 6], ys: &[f64; 6]) -> (f64, f64) {
    let mut x = 0.0;
    let mut y = 0.0;
    for k in 0..6 {
        x += b[k] * xs[k];
        y += b[k] * ys[k];
    }
    (x, y)
}

/// `out[2j], out[2j + 1] = sum_k B_k(t_j) (xs[k], ys[k])`, for `j < len`.
#[inline(always)]
fn dot_tile(tile: &Tile, len: usize, xs: &[f64; 6], ys: &[f64; 6], out: &mut [f64]) {
    let [b0, b1, b2, b3, b4, b5] = &tile.b;
    let (b0, b1, b2, b3, b4, b5) = (&b0[..len], &b1[..len], &b2[..len], &b3[..len], &b4[..len], &b5[..len]);
    let out = &mut out[..2 * len];
    for j in 0..len {
        let (x, y) = dot([b0[j], b1[j], b2[j], b3[j], b4[j], b5[j]], xs, ys);
        out[2 * j] = x;
        out[2 * j + 1] = y;
    }
}

/// [`dot_tile`] with the basis computed on the fly.
#[inline(always)]
fn dot_fused(ts: &[f64], xs: &[f64; 6], ys: &[f64; 6], out: &mut [f64]) {
    let out = &mut out[..2 * ts.len()];
    for j in 0..ts.len() {
        let (x, y) = dot(bernstein5_at(ts[j]), xs, ys);
        out[2 * j] = x;
        out[2 * j + 1] = y;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hermite::{self, Select};
    use crate::C;

    fn curves(n: usize) -> Vec<PlanarPH> {
        (0..n)
            .map(|i| {
                let a = i as f64 * 0.37;
                hermite::hermite_select(
                    C::new(a.cos() * 40.0, -3.0 + a),
                    C::new(4.0 + a, 1.0 - 2.0 * a.sin()),
                    C::new(2.0, 3.0 + a.cos()),
                    C::new(1.0 + a.sin(), -2.0),
                    Select::Rotation,
                )
                .unwrap()
            })
            .collect()
    }

    /// The basis dot product written out, one point at a time.
    fn reference(c: &PlanarPH, t: f64) -> (f64, f64) {
        let b = bernstein5_at(t);
        let cp = c.control_points();
        let (mut x, mut y) = (0.0, 0.0);
        for k in 0..6 {
            x += b[k] * cp[k].re;
            y += b[k] * cp[k].im;
        }
        (x, y)
    }

    #[test]
    fn every_tiling_and_split_gives_the_same_bits_as_one_point_at_a_time() {
        // Sizes across the tile edge, the serial/parallel edge and the
        // split-one-curve case.
        for (n, m) in [(1, 1), (3, 255), (3, 257), (2, 40_000), (1, 100_000), (70, 1000)] {
            let cs = curves(n);
            let ts: Vec<f64> = (0..m).map(|j| ((j * 7919) % m) as f64 / m as f64).collect();
            let mut out = vec![f64::NAN; 2 * n * m];
            sample_points(&cs, &ts, &mut out);
            for (i, c) in cs.iter().enumerate() {
                for j in (0..m).step_by(1 + m / 300) {
                    let (x, y) = reference(c, ts[j]);
                    let k = 2 * (i * m + j);
                    assert_eq!((out[k].to_bits(), out[k + 1].to_bits()), (x.to_bits(), y.to_bits()), "{n}x{m} {i} {j}");
                }
            }
            assert!(out.iter().all(|v| v.is_finite()), "every value written ({n}x{m})");
            let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
            let mut serial = vec![0.0; out.len()];
            one.install(|| sample_points(&cs, &ts, &mut serial));
            assert!(serial.iter().zip(&out).all(|(a, b)| a.to_bits() == b.to_bits()), "{n}x{m} threads");
        }
    }

    #[test]
    fn the_generic_kernel_equals_the_dispatched_one() {
        let cs = curves(5);
        let ts: Vec<f64> = (0..700).map(|j| j as f64 / 699.0).collect();
        let (mut a, mut b) = (vec![0.0; 2 * 5 * 700], vec![1.0; 2 * 5 * 700]);
        block(&cs, &ts, &mut a);
        block_body(&cs, &ts, &mut b);
        assert!(a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits()));
    }

    #[test]
    fn points_match_de_casteljau_and_the_ends_are_exact() {
        let cs = curves(20);
        let ts: Vec<f64> = (0..=64).map(|j| j as f64 / 64.0).collect();
        let mut out = vec![0.0; 2 * 20 * ts.len()];
        sample_points(&cs, &ts, &mut out);
        for (i, c) in cs.iter().enumerate() {
            let cp = c.control_points();
            let scale = cp.iter().map(|z| z.norm()).fold(0.0, f64::max);
            for (j, &t) in ts.iter().enumerate() {
                let p = c.point(t);
                let k = 2 * (i * ts.len() + j);
                assert!((out[k] - p.re).abs() <= 1e-14 * scale && (out[k + 1] - p.im).abs() <= 1e-14 * scale);
            }
            let last = 2 * (i * ts.len() + ts.len() - 1);
            assert_eq!((out[2 * i * ts.len()], out[2 * i * ts.len() + 1]), (cp[0].re, cp[0].im));
            assert_eq!((out[last], out[last + 1]), (cp[5].re, cp[5].im));
        }
    }
}
