//! Adaptive Gauss–Kronrod (G7/K15) quadrature with an error estimate.
//!
//! Used for the bending energy, whose integrand `4 Im(conj(w) w')^2 / |w|^6`
//! is a rational function that is analytic on [0, 1] for a regular curve but
//! may be sharply peaked near a zero of `w` close to the real segment.
//! The interval is bisected until the Kronrod–Gauss difference of every piece
//! is below its share of the tolerance; the sum of those differences is a
//! (pessimistic) bound on the error and is returned with the value.

// QUADPACK qk15 nodes and weights (abscissae on [-1, 1], symmetric).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];
// Gauss 7-point weights at XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// Result of an adaptive integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integral {
    pub value: f64,
    /// Sum of the |K15 - G7| estimates of the accepted pieces.
    pub error_bound: f64,
    /// False when the piece budget ran out before the tolerance was met.
    pub converged: bool,
}

fn gk15(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let c = 0.5 * (a + b);
    let h = 0.5 * (b - a);
    let fc = f(c);
    let mut k = fc * WGK[7];
    let mut g = fc * WG[3];
    for j in 0..7 {
        let dx = h * XGK[j];
        let s = f(c - dx) + f(c + dx);
        k += WGK[j] * s;
        if j % 2 == 1 {
            g += WG[j / 2] * s;
        }
    }
    (k * h, (k - g).abs() * h)
}

/// Integrates `f` over `[a, b]` to `rel_tol * |value|` (or `abs_tol`,
/// whichever is larger), splitting the worst piece first, at most
/// `max_pieces` pieces.
pub fn integrate(f: impl Fn(f64) -> f64, a: f64, b: f64, rel_tol: f64, abs_tol: f64, max_pieces: usize) -> Integral {
    use std::collections::BinaryHeap;
    // Pieces in a max-heap on their error estimate: the worst is split first.
    #[derive(PartialEq)]
    struct Piece(f64, f64, f64, f64); // (error, a, b, value)
    impl Eq for Piece {}
    impl PartialOrd for Piece {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for Piece {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            self.0.total_cmp(&o.0)
        }
    }
    let (v0, e0) = gk15(&f, a, b);
    let mut total = v0;
    let mut err = e0;
    if err <= abs_tol.max(rel_tol * total.abs()) {
        return Integral { value: v0, error_bound: e0, converged: true };
    }
    let mut heap = BinaryHeap::with_capacity(32);
    heap.push(Piece(e0, a, b, v0));
    let mut converged = true;
    while err > abs_tol.max(rel_tol * total.abs()) {
        if heap.len() >= max_pieces {
            converged = false;
            break;
        }
        let Some(Piece(pe, pa, pb, pv)) = heap.pop() else { break };
        let m = 0.5 * (pa + pb);
        if !(m > pa && m < pb) {
            // Interval too small to split further.
            heap.push(Piece(pe, pa, pb, pv));
            converged = false;
            break;
        }
        let (lv, le) = gk15(&f, pa, m);
        let (rv, re) = gk15(&f, m, pb);
        total += lv + rv - pv;
        err += le + re - pe;
        heap.push(Piece(le, pa, m, lv));
        heap.push(Piece(re, m, pb, rv));
    }
    // Re-sum the pieces to avoid drift from the running updates.
    let value: f64 = heap.iter().map(|p| p.3).sum();
    let error_bound: f64 = heap.iter().map(|p| p.0).sum();
    Integral { value, error_bound, converged }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polynomials_are_exact() {
        // K15 is exact for degree <= 22.
        let r = integrate(|x| x.powi(20) * 21.0, 0.0, 1.0, 1e-15, 0.0, 100);
        assert!((r.value - 1.0).abs() < 1e-14);
    }

    #[test]
    fn peaked_rational_function() {
        // integral of 1/(x^2 + e^2) over [-1, 1] = 2 atan(1/e)/e
        let e: f64 = 1e-3;
        let r = integrate(|x| 1.0 / (x * x + e * e), -1.0, 1.0, 1e-13, 0.0, 2000);
        let exact = 2.0 * (1.0 / e).atan() / e;
        assert!(r.converged);
        assert!(((r.value - exact) / exact).abs() < 1e-12, "{} vs {}", r.value, exact);
    }
}
