//! Oracle tests of the clearance queries (dense sampling).

use super::*;
use crate::clearance_polys::CurvePolys;
use crate::hermite::{hermite_select, Select};

fn curve() -> PlanarPH {
    hermite_select(C::new(0.0, 0.0), C::new(10.0, 0.0), C::new(10.0, 10.0), C::new(10.0, -10.0), Select::Rotation)
        .unwrap()
}

fn dense_min(c: &PlanarPH, s: &Shape) -> f64 {
    (0..=200_000).map(|i| s.distance_to_point(c.point(i as f64 / 200_000.0))).fold(f64::INFINITY, f64::min)
}

#[test]
fn circle_clearance_matches_dense_sampling() {
    let c = curve();
    for (cx, cy, r) in [(5.0, 8.0, 1.0), (5.0, -3.0, 2.0), (12.0, 1.0, 0.5), (-3.0, -4.0, 1.5)] {
        let s = Shape::circle(C::new(cx, cy), r).unwrap();
        let got = clearance(&c, &s);
        let dense = dense_min(&c, &s);
        assert!(got.distance <= dense + 1e-12, "{got:?} vs {dense}");
        assert!(got.distance >= dense - 1e-6, "{got:?} vs {dense}");
        assert!(!got.intersects);
    }
    let hit = clearance(&c, &Shape::circle(C::new(5.0, 2.0), 1.0).unwrap());
    assert!(hit.intersects && hit.distance == 0.0);
    assert!(((hit.point - C::new(5.0, 2.0)).norm() - 1.0).abs() < 1e-9);
}

#[test]
fn polygon_clearance_matches_dense_sampling() {
    let c = curve();
    let squares = [(5.0, 8.0), (5.0, -3.0), (12.0, 1.0), (0.0, 5.0)];
    for (x, y) in squares {
        let s = Shape::rectangle(C::new(x, y), 2.0, 1.0, 0.3).unwrap();
        let got = clearance(&c, &s);
        let dense = dense_min(&c, &s);
        assert!(got.distance <= dense + 1e-12, "{got:?} vs {dense}");
        assert!(got.distance >= dense - 1e-6, "{got:?} vs {dense}");
        let inflated = clearance(&c, &s.inflated(0.1).unwrap());
        assert!((inflated.distance - (got.distance - 0.1).max(0.0)).abs() < 1e-12);
    }
    let hit = clearance(&c, &Shape::rectangle(C::new(5.0, 2.5), 1.0, 1.0, 0.0).unwrap());
    assert!(hit.intersects);
    // The first crossing lies on the boundary.
    let s = Shape::rectangle(C::new(5.0, 2.5), 1.0, 1.0, 0.0).unwrap();
    if let Shape::Polygon { polygon, .. } = &s {
        assert!(polygon.boundary_distance(hit.point) < 1e-9);
    }
}

#[test]
fn lower_bound_never_exceeds_the_clearance() {
    let c = curve();
    for (x, y) in [(5.0, 8.0), (5.0, -3.0), (12.0, 1.0), (0.0, 5.0), (5.0, 2.5), (30.0, 30.0)] {
        for s in [Shape::rectangle(C::new(x, y), 2.0, 1.0, 0.3).unwrap(), Shape::circle(C::new(x, y), 1.0).unwrap()] {
            let lb = clearance_lower_bound(&c, &s);
            let exact = clearance(&c, &s).distance;
            assert!(lb <= exact + 1e-12, "{lb} > {exact}");
            let up = clearance_up_to(&c, &s, 0.5);
            if exact <= 0.5 {
                assert_eq!(up.distance, exact);
            } else {
                assert!(up.distance > 0.5 && up.distance <= exact + 1e-12);
            }
        }
    }
}

#[test]
fn first_contact_is_first() {
    let c = curve();
    let s = Shape::circle(C::new(5.0, 3.8), 1.0).unwrap();
    let (t, p) = first_contact(&c, &s, 0.5).unwrap();
    assert!((s.distance_to_point(p) - 0.5).abs() < 1e-9);
    for i in 0..1000 {
        let u = t * i as f64 / 1000.0;
        assert!(s.distance_to_point(c.point(u)) > 0.5 - 1e-9);
    }
    assert!(first_contact(&c, &Shape::circle(C::new(50.0, 4.0), 1.0).unwrap(), 0.5).is_none());
    let r = Shape::rectangle(C::new(5.0, 3.0), 1.0, 1.0, 0.0).unwrap();
    let (t, p) = first_contact(&c, &r, 0.2).unwrap();
    assert!((r.distance_to_point(p) - 0.2).abs() < 1e-9, "{t} {p}");
}

/// SplitMix64 in [0, 1).
fn rng(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

fn random_curve(s: &mut u64, origin: f64) -> PlanarPH {
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * rng(s);
    let p0 = C::new(origin + u(-5.0, 5.0), u(-5.0, 5.0));
    let p5 = p0 + C::from_polar(u(3.0, 20.0), u(-3.0, 3.0));
    let (d0, d1) = (C::from_polar(u(3.0, 20.0), u(-3.0, 3.0)), C::from_polar(u(3.0, 20.0), u(-3.0, 3.0)));
    hermite_select(p0, p5, d0, d1, Select::Rotation).unwrap()
}

/// The least distance from the curve to `v` by dense sampling refined by
/// golden sections around every sampled local minimum (an independent
/// brute force: no polynomials).
fn brute_point_min(c: &PlanarPH, v: C) -> f64 {
    let n = 4000;
    let d: Vec<f64> = (0..=n).map(|i| (c.point(i as f64 / n as f64) - v).norm()).collect();
    let mut best = d[0].min(d[n]);
    for i in 1..n {
        if d[i] <= d[i - 1] && d[i] <= d[i + 1] {
            let (mut a, mut b) = ((i - 1) as f64 / n as f64, (i + 1) as f64 / n as f64);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..200 {
                let (x, y) = (b - g * (b - a), a + g * (b - a));
                if (c.point(x) - v).norm() <= (c.point(y) - v).norm() {
                    b = y;
                } else {
                    a = x;
                }
            }
            best = best.min((c.point(0.5 * (a + b)) - v).norm());
        }
    }
    best
}

#[test]
fn point_minimum_matches_refined_brute_force() {
    let mut s = 99u64;
    for case in 0..300 {
        let origin = if case % 3 == 0 { 500.0 } else { 0.0 };
        let c = random_curve(&mut s, origin);
        let cp = CurvePolys::new(&c);
        // Points near the curve (down to 1e-7 m off it) and far from it.
        let t0 = rng(&mut s);
        let gap = [1e-7, 1e-3, 0.5, 5.0, 40.0][case % 5];
        let v = c.point(t0) + c.normal(t0) * gap * if case % 2 == 0 { 1.0 } else { -1.0 };
        let mut best = ((c.point(0.0) - v).norm(), 0.0);
        cp.offer(1.0, v, &mut best);
        cp.point_min(v, &mut best);
        let brute = brute_point_min(&c, v);
        let tol = 1e-12 * brute + 4e-15 * (origin + 30.0);
        assert!(best.0 <= brute + tol && best.0 >= brute - tol, "case {case}: {} vs {brute}", best.0);
        assert!(((c.point(best.1) - v).norm() - best.0).abs() <= 1e-15 * (origin + 30.0));
        let lb = cp.point_lower_bound(v);
        assert!(lb <= best.0, "case {case}: bound {lb} above {}", best.0);
    }
}

#[test]
fn six_point_hull_equals_the_general_hull() {
    let mut s = 5u64;
    for case in 0..2000 {
        let pts: [C; 6] = std::array::from_fn(|_| {
            let (x, y) = (rng(&mut s), rng(&mut s));
            // Repeated and collinear points in some cases.
            if case % 4 == 0 {
                C::new((x * 3.0).floor(), (y * 3.0).floor())
            } else {
                C::new(x, y)
            }
        });
        let (h, n) = crate::hull::hull6(&pts);
        assert_eq!(&h[..n], crate::hull::convex_hull(&pts).as_slice(), "case {case}");
    }
}

#[test]
fn cutoff_bound_equals_the_full_bound_above_the_cutoff() {
    let mut s = 17u64;
    for case in 0..400 {
        let c = random_curve(&mut s, 0.0);
        let q = C::new(30.0 * rng(&mut s) - 15.0, 30.0 * rng(&mut s) - 15.0);
        let shape = if case % 2 == 0 {
            Shape::circle(q, 0.5 + rng(&mut s)).unwrap()
        } else {
            Shape::rectangle(q, 1.0 + rng(&mut s), 2.0, rng(&mut s)).unwrap()
        };
        let lb = clearance_lower_bound(&c, &shape);
        for cutoff in [0.0, 0.5, 2.0, 8.0] {
            let up = clearance_up_to(&c, &shape, cutoff);
            if lb > cutoff {
                assert_eq!(up.distance, lb, "case {case}");
            } else {
                assert_eq!(up, clearance(&c, &shape), "case {case}");
            }
        }
    }
}

#[test]
fn point_minima_at_halving_points_are_found() {
    // A loop whose squared distance to its own point at t = 1/2 has its zero
    // exactly at the first halving point, with a single maximum in the right
    // half: that piece's interior end was never offered (case c's example
    // obstacle, centred on the curve, was reported clear by 1.65 m).
    let c = PlanarPH::new(
        C::new(0.0, 0.0),
        [
            C::new(2.7386127875258306, 1.5811388300841895),
            C::new(1.889583462902083, 6.252602495527441),
            C::new(2.7386127875258306, -1.5811388300841895),
        ],
    )
    .unwrap();
    let hit = clearance(&c, &Shape::circle(c.point(0.5), 1.6).unwrap());
    assert!(hit.intersects, "{hit:?}");
    // Random curves and points on or next to them at dyadic parameters (the
    // halving points), against dense sampling.
    let mut s: u64 = 17;
    let mut rnd = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
    };
    for i in 0..400 {
        let w = [C::new(3.0 * rnd(), 3.0 * rnd()), C::new(6.0 * rnd(), 6.0 * rnd()), C::new(3.0 * rnd(), 3.0 * rnd())];
        let Ok(c) = PlanarPH::new(C::new(rnd(), rnd()), w) else { continue };
        let t = [0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875][i % 7];
        let v = c.point(t) + C::new(rnd(), rnd()) * if i % 2 == 0 { 0.0 } else { 0.3 };
        let cp = CurvePolys::new(&c);
        let mut best = ((cp.cp[0] - v).norm(), 0.0);
        cp.offer(1.0, v, &mut best);
        cp.point_min(v, &mut best);
        let dense = (0..=20_000).map(|k| (c.point(k as f64 / 20_000.0) - v).norm()).fold(f64::INFINITY, f64::min);
        // (a minimum at distance 0 is located to rounding: 1e-9 m on curves of ~10 m)
        assert!(best.0 <= dense + 1e-9, "curve {:?}, v {v}: {best:?} vs dense {dense}", c.w);
    }
}

#[test]
fn a_minimum_exactly_at_a_halving_point_is_found() {
    // The circle's centre is the curve point at t = 1/2, where the search
    // halves [0, 1]: both halves are settled at that end (found by
    // phfast.plots.case_example("c"), whose obstacle sits on the path).
    let c = crate::hermite::from_poses(
        &crate::hermite::Pose::new(0.0, 0.0, std::f64::consts::FRAC_PI_3).unwrap(),
        &crate::hermite::Pose::new(0.0, 10.0, 5.0 * std::f64::consts::FRAC_PI_3).unwrap(),
        None,
        None,
        Select::Rotation,
    )
    .unwrap();
    let centre = c.point(0.5);
    let hit = clearance(&c, &Shape::circle(centre, 1.6).unwrap());
    assert!(hit.intersects, "{hit:?}");
    let near = clearance(&c, &Shape::circle(centre + c.normal(0.5) * 0.5, 0.25).unwrap());
    assert!((near.distance - 0.25).abs() < 1e-12 && (near.t - 0.5).abs() < 1e-9, "{near:?}");
    let mut best = ((c.point(0.0) - centre).norm(), 0.0);
    CurvePolys::new(&c).point_min(centre, &mut best);
    assert!(best.0 < 1e-12 && (best.1 - 0.5).abs() < 1e-9, "{best:?}");
}
