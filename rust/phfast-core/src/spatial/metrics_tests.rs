use super::*;
use crate::spatial::quat::{cross3, dot3, norm3};

fn curves() -> Vec<SpatialPH> {
    let mut s: u64 = 99;
    let mut rnd = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut out = Vec::new();
    for i in 0..40 {
        let scale = 10f64.powi((i % 9) as i32 - 3);
        let q = |r: &mut dyn FnMut() -> f64| Quat::new(r(), r(), r(), r()).scale(scale.sqrt());
        let a = [q(&mut rnd), q(&mut rnd), q(&mut rnd)];
        out.push(SpatialPH::new([rnd() * scale, rnd() * scale, rnd() * scale], a).unwrap());
    }
    out
}

/// Curvature and torsion from the derivatives of the Bezier form.
fn classic(c: &SpatialPH, t: f64) -> (f64, f64) {
    let (d1, d2, d3) = (c.derivative(t, 1), c.derivative(t, 2), c.derivative(t, 3));
    let x = cross3(d1, d2);
    (norm3(x) / norm3(d1).powi(3), dot3(x, d3) / dot3(x, x))
}

#[test]
fn curvature_and_torsion_match_the_classic_formulas() {
    for c in curves() {
        let s = Shape::new(&c);
        for i in 0..=16 {
            let t = i as f64 / 16.0;
            let (k, tau) = classic(&c, t);
            assert!((s.curvature(t) - k).abs() <= 1e-9 * k.abs().max(1.0 / c.length()), "{k} {}", s.curvature(t));
            assert!((s.torsion(t) - tau).abs() <= 1e-8 * tau.abs().max(1.0 / c.length()), "{tau} {}", s.torsion(t));
        }
    }
}

fn dense_max(f: impl Fn(f64) -> f64) -> f64 {
    let n = 4000;
    let mut best = (f(0.0), 0.0);
    for i in 1..=n {
        let t = i as f64 / n as f64;
        let v = f(t);
        if v > best.0 {
            best = (v, t);
        }
    }
    // Golden-section refinement around the best sample.
    let (mut a, mut b) = ((best.1 - 1.0 / n as f64).max(0.0), (best.1 + 1.0 / n as f64).min(1.0));
    let g = 0.5 * (5f64.sqrt() - 1.0);
    while b - a > 1e-13 {
        let (x1, x2) = (b - g * (b - a), a + g * (b - a));
        if f(x1) > f(x2) {
            b = x2;
        } else {
            a = x1;
        }
    }
    best.0.max(f(0.5 * (a + b)))
}

#[test]
fn maxima_are_never_below_dense_sampling() {
    for c in curves() {
        let s = Shape::new(&c);
        let checks: [(f64, f64); 3] = [
            (s.max_curvature().0, dense_max(|t| s.curvature(t))),
            (s.max_torsion().0, dense_max(|t| s.torsion(t).abs())),
            (s.max_climb_angle().0, dense_max(|t| s.climb_angle(t).abs())),
        ];
        for (exact, dense) in checks {
            assert!(exact >= dense * (1.0 - 1e-9), "{exact} < {dense}");
            assert!(exact <= dense * (1.0 + 1e-9), "{exact} >> {dense}");
        }
    }
}

#[test]
fn energy_matches_quadrature_of_the_classic_curvature() {
    for c in curves().into_iter().take(12) {
        let s = Shape::new(&c);
        let (e, _) = s.bending_energy_with_error(ENERGY_REL_TOL);
        let q = quadrature::integrate(
            |t| {
                let (k, _) = classic(&c, t);
                k * k * norm3(c.derivative(t, 1))
            },
            0.0,
            1.0,
            1e-12,
            0.0,
            8000,
        );
        assert!((e - q.value).abs() <= 1e-9 * e, "{e} vs {}", q.value);
    }
}

#[test]
fn climb_bound_check_agrees_with_the_max_angle() {
    for c in curves() {
        let s = Shape::new(&c);
        let (g, _) = s.max_climb_angle();
        assert!(s.climb_excess(g * 1.001 + 1e-9).0 <= 0.0);
        if g > 1e-6 {
            assert!(s.climb_excess(g * 0.999).0 > 0.0);
        }
    }
}

#[test]
fn the_torsion_numerator_has_degree_six() {
    // The full triple product of the power forms, degree 9 slots: the
    // terms of degree 7 to 9 that Shape drops are rounding noise.
    for c in curves() {
        let s = Shape::new(&c);
        let h = s.h;
        let d2: [[f64; 4]; 3] = h.map(|x| derivative(&x));
        let d3: [[f64; 3]; 3] = d2.map(|x| derivative(&x));
        let mut full = [0.0f64; 10];
        for (i, j, l) in [(1, 2, 0), (2, 0, 1), (0, 1, 2)] {
            let (a, b): ([f64; 8], [f64; 8]) = (mul_into(&h[i], &d2[j]), mul_into(&h[j], &d2[i]));
            let x: [f64; 8] = std::array::from_fn(|k| a[k] - b[k]);
            let y: [f64; 10] = mul_into(&x, &d3[l]);
            for k in 0..10 {
                full[k] += y[k];
            }
        }
        let scale = h.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs())).powi(3);
        for (k, v) in full.iter().enumerate() {
            if k >= 7 {
                assert!(v.abs() <= 1e-12 * scale, "degree {k}: {v} (scale {scale})");
            } else {
                assert_eq!(*v, s.n[k]);
            }
        }
        assert!(s.n.iter().any(|v| v.abs() > 1e-6 * scale), "a test curve that twists");
    }
}

#[test]
fn maxima_of_interpolants_are_never_below_dense_sampling() {
    // The default rule's curves between random poses (the batch's data).
    let mut seed = 5u64;
    let mut r = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
    };
    for _ in 0..150 {
        let a = crate::spatial::Pose3::new(r() * 50.0, r() * 50.0, r() * 20.0, r() * 3.2, r() * 1.2).unwrap();
        let b = crate::spatial::Pose3::new(r() * 50.0, r() * 50.0, r() * 20.0, r() * 3.2, r() * 1.2).unwrap();
        let (c, _) = crate::spatial::from_poses3(&a, &b, None, None, crate::spatial::Angles::Cubic).unwrap();
        let s = Shape::new(&c);
        for (exact, dense) in [
            (s.max_curvature().0, dense_max(|t| s.curvature(t))),
            (s.max_torsion().0, dense_max(|t| s.torsion(t).abs())),
        ] {
            assert!(exact >= dense * (1.0 - 1e-9) && exact <= dense * (1.0 + 1e-9), "{exact} vs {dense}");
        }
    }
}

#[test]
fn a_torsion_peak_where_n_changes_sign_twice_inside_a_bracket() {
    // The batch benchmark's row 16188: N < 0 at both ends of [0, 1], > 0 at
    // the torsion peak (an inflection's neighbourhood, max |tau| 64.977 1/m
    // at t = 0.647); a filter judging N by a bracket's ends reported 4.0e-5.
    let s = [-7.057548645822763, -20.078582500999165, 23.329705909654948, 1.6228080145639345, 0.7736488479993255];
    let g = [-21.596917928961755, 42.36072549269409, 25.818065240337063, 1.790521521298254, 0.09164292089363846];
    let a = crate::spatial::Pose3::new(s[0], s[1], s[2], s[3], s[4]).unwrap();
    let b = crate::spatial::Pose3::new(g[0], g[1], g[2], g[3], g[4]).unwrap();
    let (c, _) = crate::spatial::from_poses3(&a, &b, None, None, crate::spatial::Angles::Cubic).unwrap();
    let sh = Shape::new(&c);
    let (exact, t) = sh.max_torsion();
    let dense = dense_max(|t| sh.torsion(t).abs());
    assert!((exact - dense).abs() <= 1e-9 * dense && (t - 0.647).abs() < 1e-3, "{exact} at {t} vs {dense}");
}
