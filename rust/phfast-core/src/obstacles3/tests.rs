//! The 3-D clearances against brute force: dense sampling of the curve,
//! golden-section refinement of every sampled local minimum, and point
//! distances written here independently of the crate's.

use super::*;

type Dist = Box<dyn Fn(P3) -> f64>;

fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64)
    }
}

fn seg2(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (ex, ey) = (b.0 - a.0, b.1 - a.1);
    let u = (((p.0 - a.0) * ex + (p.1 - a.1) * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
    (p.0 - a.0 - u * ex).hypot(p.1 - a.1 - u * ey)
}

/// Distance to a polygon region (0 inside), by the even-odd rule and edges.
fn polygon2(v: &[(f64, f64)], p: (f64, f64)) -> f64 {
    let n = v.len();
    let mut inside = false;
    let mut d = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (v[i], v[(i + 1) % n]);
        d = d.min(seg2(p, a, b));
        if (a.1 > p.1) != (b.1 > p.1) && p.0 < a.0 + (p.1 - a.1) * (b.0 - a.0) / (b.1 - a.1) {
            inside = !inside;
        }
    }
    if inside {
        0.0
    } else {
        d
    }
}

fn interval(z: f64, lo: f64, hi: f64) -> f64 {
    (lo - z).max(z - hi).max(0.0)
}

fn sphere_d(c: P3, r: f64) -> Dist {
    Box::new(move |p| (((p[0] - c[0]).powi(2) + (p[1] - c[1]).powi(2) + (p[2] - c[2]).powi(2)).sqrt() - r).max(0.0))
}

fn cylinder_d(c: [f64; 2], r: f64, z0: f64, z1: f64) -> Dist {
    Box::new(move |p| {
        let radial = ((p[0] - c[0]).hypot(p[1] - c[1]) - r).max(0.0);
        radial.hypot(interval(p[2], z0, z1))
    })
}

fn box_d(c: P3, size: P3, yaw: f64) -> Dist {
    Box::new(move |p| {
        let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
        let (x, y) = (dx * yaw.cos() + dy * yaw.sin(), -dx * yaw.sin() + dy * yaw.cos());
        let q = [x, y, p[2] - c[2]];
        let g: Vec<f64> = (0..3).map(|k| (q[k].abs() - 0.5 * size[k]).max(0.0)).collect();
        (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt()
    })
}

fn prism_d(v: Vec<(f64, f64)>, z0: f64, z1: f64) -> Dist {
    Box::new(move |p| polygon2(&v, (p[0], p[1])).hypot(interval(p[2], z0, z1)))
}

fn bezier(cp: &Curve3, t: f64) -> P3 {
    // Bernstein sums (not de Casteljau): independent of the crate's evaluation.
    let b = |i: usize| crate::poly::PASCAL[5][i] * t.powi(i as i32) * (1.0 - t).powi(5 - i as i32);
    let mut p = [0.0; 3];
    for (i, q) in cp.iter().enumerate() {
        for k in 0..3 {
            p[k] += b(i) * q[k];
        }
    }
    p
}

/// (min distance, its t, first t inside or None) by brute force.
fn brute(cp: &Curve3, d: &Dist) -> (f64, f64, Option<f64>) {
    const N: usize = 4000;
    let f = |t: f64| d(bezier(cp, t));
    let vals: Vec<f64> = (0..=N).map(|i| f(i as f64 / N as f64)).collect();
    let mut best = (f64::INFINITY, 0.0);
    for i in 0..=N {
        let lo = if i > 0 { vals[i - 1] } else { f64::INFINITY };
        let hi = if i < N { vals[i + 1] } else { f64::INFINITY };
        if vals[i] <= lo && vals[i] <= hi {
            // Golden section on the bracket around this sampled minimum.
            let (mut a, mut b) = (i.saturating_sub(1) as f64 / N as f64, ((i + 1).min(N)) as f64 / N as f64);
            let g = 0.5 * (5f64.sqrt() - 1.0);
            for _ in 0..90 {
                let (x1, x2) = (b - g * (b - a), a + g * (b - a));
                if f(x1) < f(x2) {
                    b = x2
                } else {
                    a = x1
                }
            }
            for t in [0.5 * (a + b), i as f64 / N as f64] {
                if f(t) < best.0 {
                    best = (f(t), t);
                }
            }
        }
    }
    let first = vals.iter().position(|&v| v == 0.0).map(|i| {
        if i == 0 {
            return 0.0;
        }
        let (mut lo, mut hi) = ((i - 1) as f64 / N as f64, i as f64 / N as f64);
        for _ in 0..60 {
            let m = 0.5 * (lo + hi);
            if f(m) == 0.0 {
                hi = m
            } else {
                lo = m
            }
        }
        hi
    });
    (best.0, best.1, first)
}

fn random_curve(rnd: &mut impl FnMut() -> f64, center: P3, spread: f64) -> Curve3 {
    let mut cp = [[0.0; 3]; 6];
    for p in cp.iter_mut() {
        for k in 0..3 {
            p[k] = center[k] + spread * (2.0 * rnd() - 1.0);
        }
    }
    cp
}

fn shapes_at(s: f64, o: P3) -> Vec<(Shape3, Dist)> {
    let l = vec![(0.0, 0.0), (4.0, 0.0), (4.0, 1.0), (1.0, 1.0), (1.0, 3.0), (0.0, 3.0)];
    let lw: Vec<(f64, f64)> = l.iter().map(|&(x, y)| (o[0] + s * x, o[1] + s * y)).collect();
    let tri = vec![(o[0], o[1]), (o[0] + 3.0 * s, o[1] + 0.5 * s), (o[0] + s, o[1] + 2.0 * s)];
    let c = |v: &[(f64, f64)]| v.iter().map(|&(x, y)| C::new(x, y)).collect::<Vec<_>>();
    vec![
        (Shape3::sphere([o[0], o[1], o[2]], 1.5 * s).unwrap(), sphere_d([o[0], o[1], o[2]], 1.5 * s)),
        (
            Shape3::cylinder([o[0] + s, o[1]], s, o[2] - s, o[2] + 2.0 * s).unwrap(),
            cylinder_d([o[0] + s, o[1]], s, o[2] - s, o[2] + 2.0 * s),
        ),
        (
            Shape3::cuboid([o[0], o[1] + s, o[2]], [2.0 * s, s, 3.0 * s], 0.7).unwrap(),
            box_d([o[0], o[1] + s, o[2]], [2.0 * s, s, 3.0 * s], 0.7),
        ),
        (Shape3::prism(c(&lw), o[2] - s, o[2] + s).unwrap(), prism_d(lw.clone(), o[2] - s, o[2] + s)),
        (Shape3::prism(c(&tri), o[2], o[2] + 0.5 * s).unwrap(), prism_d(tri.clone(), o[2], o[2] + 0.5 * s)),
    ]
}

fn check_against_brute(cp: &Curve3, shape: &Shape3, d: &Dist, what: &str) -> Clearance3 {
    let c = clearance3(cp, shape);
    let tol = scene_tolerance(cp, shape);
    let (bd, _bt, first) = brute(cp, d);
    match first {
        Some(t_in) => {
            assert!(c.intersects && c.distance == 0.0, "{what}: brute force crosses at {t_in}, got {c:?}");
            // The entry: nothing inside before it (sampled), and inside
            // (or within tol) at it; the brute force's entry is no earlier
            // than the sampling step allows.
            assert!(c.t <= t_in + 1e-9, "{what}: entry {} after the brute force's {t_in}", c.t);
            assert!(d(bezier(cp, c.t)) <= 4.0 * tol, "{what}: entry point not at the obstacle");
            let before = (0..200).map(|i| c.t * i as f64 / 200.0).all(|t| d(bezier(cp, t)) > 0.0);
            assert!(before || c.t == 0.0, "{what}: a point inside before the entry {}", c.t);
        }
        None => {
            assert!(!c.intersects || bd <= 4.0 * tol, "{what}: reported crossing, brute force {bd}");
            assert!(c.distance <= bd + tol, "{what}: {} above brute force {bd} (tol {tol})", c.distance);
            assert!(c.distance >= bd - tol, "{what}: {} below brute force {bd} (tol {tol})", c.distance);
            // Realised: the reported point is a curve point at that distance.
            assert!((d(c.point) - c.distance).abs() <= tol, "{what}: point distance {}", d(c.point));
        }
    }
    let lb = clearance3_lower_bound(cp, shape);
    assert!(lb <= c.distance + tol, "{what}: lower bound {lb} above {}", c.distance);
    c
}

#[test]
fn every_shape_against_brute_force_at_three_scales() {
    let mut rnd = lcg(7);
    for (s, o) in [(1.0, [0.0, 0.0, 0.0]), (1e-6, [1e-6, -2e-6, 5e-7]), (1e5, [3e5, -1e5, 2e4])] {
        let mut crossings = 0;
        for (k, (shape, d)) in shapes_at(s, o).iter().enumerate() {
            for n in 0..30 {
                let cp = random_curve(&mut rnd, [o[0] + s, o[1] + s, o[2]], 4.0 * s);
                let c = check_against_brute(&cp, shape, d, &format!("scale {s} shape {k} curve {n}"));
                crossings += c.intersects as usize;
            }
        }
        assert!(crossings > 10 && crossings < 140, "scale {s}: {crossings} crossings of 150: a weak test set");
    }
}

#[test]
fn sphere_exact_equals_branch_and_bound() {
    let mut rnd = lcg(11);
    for n in 0..200 {
        let shape = Shape3::sphere([0.5, -0.2, 0.1], 0.3 + rnd()).unwrap();
        let cp = random_curve(&mut rnd, [1.0, 1.0, 0.5], 3.0);
        let (a, b) = (clearance3(&cp, &shape), clearance3_bnb(&cp, &shape));
        let tol = scene_tolerance(&cp, &shape);
        assert_eq!(a.intersects, b.intersects, "curve {n}: {a:?} vs {b:?}");
        assert!((a.distance - b.distance).abs() <= tol, "curve {n}: {a:?} vs {b:?}");
        if a.intersects {
            assert!((a.t - b.t).abs() <= 1e-6, "curve {n}: entries {} vs {}", a.t, b.t);
        }
    }
}

#[test]
fn tangencies_starts_inside_and_degenerate_curves() {
    let line = |a: P3, b: P3| -> Curve3 {
        std::array::from_fn(|i| {
            let u = i as f64 / 5.0;
            [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1]), a[2] + u * (b[2] - a[2])]
        })
    };
    // A level line grazing the top of a sphere, a cylinder's cap and a box's face.
    let graze = line([-3.0, 0.0, 1.0], [3.0, 0.0, 1.0]);
    for shape in [
        Shape3::sphere([0.0, 0.0, 0.0], 1.0).unwrap(),
        Shape3::cylinder([0.0, 0.0], 1.0, -2.0, 1.0).unwrap(),
        Shape3::cuboid([0.0, 0.0, 0.0], [1.0, 1.0, 2.0], 0.0).unwrap(),
    ] {
        let c = clearance3(&graze, &shape);
        assert!(c.distance <= scene_tolerance(&graze, &shape), "{shape:?}: {c:?}");
        assert!((c.t - 0.5).abs() < 1e-3 || c.intersects, "{c:?}");
    }
    // Just above: the gap itself.
    let above = line([-3.0, 0.0, 1.25], [3.0, 0.0, 1.25]);
    let c = clearance3(&above, &Shape3::cuboid([0.0, 0.0, 0.0], [1.0, 1.0, 2.0], 0.3).unwrap());
    assert!((c.distance - 0.25).abs() <= 1e-9 * 6.0 && !c.intersects, "{c:?}");
    // Starting inside: entry 0.
    let insides = [[0.1, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.5, 0.0], [1.3, 0.8, 0.25]];
    for ((shape, _), start) in shapes_at(1.0, [0.0, 0.0, 0.0]).into_iter().zip(insides) {
        let from_inside = line(start, [5.0, 5.0, 5.0]);
        let c = clearance3(&from_inside, &shape);
        assert!(c.intersects && c.t == 0.0 && c.distance == 0.0, "{shape:?}: {c:?}");
    }
    // A zero-length curve (every control point the same): a point's distance.
    let point = [[2.0, 3.0, 4.0]; 6];
    let s = Shape3::sphere([0.0, 0.0, 0.0], 1.0).unwrap();
    let c = clearance3(&point, &s);
    assert!((c.distance - (29f64.sqrt() - 1.0)).abs() < 1e-12, "{c:?}");
    let b = Shape3::cuboid([0.0, 0.0, 0.0], [2.0, 2.0, 2.0], 0.0).unwrap();
    let c = clearance3(&point, &b);
    assert!((c.distance - (1.0f64 + 4.0 + 9.0).sqrt()).abs() < 1e-12, "{c:?}");
}

#[test]
fn rounding_is_a_minkowski_sum() {
    let mut rnd = lcg(3);
    let base = Shape3::cuboid([0.0, 0.0, 0.0], [2.0, 1.0, 1.0], 0.4).unwrap();
    let grown = base.inflated(0.5).unwrap();
    let d = box_d([0.0, 0.0, 0.0], [2.0, 1.0, 1.0], 0.4);
    let dg: Dist = Box::new(move |p| (d(p) - 0.5).max(0.0));
    for n in 0..30 {
        let cp = random_curve(&mut rnd, [2.0, 2.0, 0.0], 3.0);
        check_against_brute(&cp, &grown, &dg, &format!("rounded box, curve {n}"));
    }
    let s = Shape3::sphere([1.0, 2.0, 3.0], 1.0).unwrap().inflated(0.5).unwrap();
    assert!(matches!(s.solid, Solid::Sphere { radius, .. } if radius == 1.5) && s.rounding == 0.0);
}

#[test]
fn matrix_equals_single_calls_bitwise_on_any_thread_count() {
    let mut rnd = lcg(5);
    let curves: Vec<Curve3> = (0..40).map(|_| random_curve(&mut rnd, [0.0, 0.0, 0.0], 6.0)).collect();
    let shapes: Vec<Shape3> = shapes_at(1.0, [0.0, 0.0, 0.0]).into_iter().map(|(s, _)| s).collect();
    let run = |threads: usize, cutoff: Option<f64>| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| clearance3_matrix(&curves, &shapes, cutoff))
    };
    let one = run(1, None);
    assert_eq!(one.len(), curves.len() * shapes.len());
    for (i, cp) in curves.iter().enumerate() {
        for (j, s) in shapes.iter().enumerate() {
            let c = clearance3(cp, s);
            let m = one[i * shapes.len() + j];
            assert_eq!(c.distance.to_bits(), m.distance.to_bits());
            assert_eq!(c.t.to_bits(), m.t.to_bits());
        }
    }
    let two = run(2, None);
    assert!(one.iter().zip(&two).all(|(a, b)| a.distance.to_bits() == b.distance.to_bits() && a.t == b.t));
    let cut = run(2, Some(0.5));
    let mut skipped = 0;
    for (a, b) in one.iter().zip(&cut) {
        if b.distance.is_infinite() {
            skipped += 1;
            assert!(a.distance > 0.5);
        } else {
            assert_eq!(a.distance.to_bits(), b.distance.to_bits());
        }
    }
    assert!(skipped > 0, "the cutoff skipped nothing");
}

#[test]
fn hostile_shapes_are_refused_naming_the_field() {
    let msg = |r: PhResult<Shape3>| match r {
        Err(crate::PhError::InvalidInput(m)) => m,
        Ok(s) => panic!("accepted {s:?}"),
    };
    assert!(msg(Shape3::sphere([0.0; 3], 0.0)).contains("radius"));
    assert!(msg(Shape3::sphere([f64::NAN, 0.0, 0.0], 1.0)).contains("center[0]"));
    assert!(msg(Shape3::cylinder([0.0; 2], 1.0, 2.0, 2.0)).contains("z_min"));
    assert!(msg(Shape3::cylinder([0.0; 2], -1.0, 0.0, 2.0)).contains("radius"));
    assert!(msg(Shape3::cuboid([0.0; 3], [1.0, 0.0, 1.0], 0.0)).contains("size[1]"));
    assert!(msg(Shape3::cuboid([0.0; 3], [1.0, 1.0, 1.0], f64::INFINITY)).contains("yaw"));
    let collinear = vec![C::new(0.0, 0.0), C::new(1.0, 1.0), C::new(2.0, 2.0)];
    assert!(msg(Shape3::prism(collinear, 0.0, 1.0)).contains("vertices"));
    let sq = vec![C::new(0.0, 0.0), C::new(1.0, 0.0), C::new(1.0, 1.0)];
    assert!(msg(Shape3::prism(sq, 1.0, 0.0)).contains("z_min"));
    assert!(msg(Shape3::sphere([0.0; 3], 1.0).unwrap().inflated(-1.0)).contains("d must be"));
    let mut cp = [[0.0; 3]; 6];
    cp[4][2] = f64::NAN;
    assert!(matches!(check_curve(&cp), Err(crate::PhError::InvalidInput(m)) if m.contains("control_points[4][2]")));
}

#[test]
fn decision_is_the_exact_clearance_rule_at_three_scales() {
    // Thresholds far off, 1e-6 of the scale off, exactly at the certified
    // distance and one ulp above it (only the exact fallback tells those).
    let mut rnd = lcg(21);
    for (s, o) in [(1.0, [0.0, 0.0, 0.0]), (1e-6, [1e-6, -2e-6, 5e-7]), (1e5, [3e5, -1e5, 2e4])] {
        let (mut clear, mut blocked) = (0, 0);
        for (k, (shape, _)) in shapes_at(s, o).iter().enumerate() {
            for n in 0..30 {
                let cp = random_curve(&mut rnd, [o[0] + s, o[1] + s, o[2]], 4.0 * s);
                let c = clearance3(&cp, shape).distance;
                let d = 1e-6 * s.max(c);
                for t in [c - 0.5 * s, c - d, c, c.next_up(), c + d, c + 0.5 * s, 0.0, -s, f64::NEG_INFINITY] {
                    let got = clearance3_at_least(&cp, shape, t);
                    assert_eq!(got, c > 0.0 && c >= t, "scale {s} shape {k} curve {n}: c {c}, threshold {t}");
                    if got {
                        clear += 1;
                    } else {
                        blocked += 1;
                    }
                }
            }
        }
        assert!(clear > 100 && blocked > 100, "scale {s}: {clear} clear, {blocked} blocked");
    }
    let line =
        [[-3.0, 0.0, 1.0], [-1.8, 0.0, 1.0], [-0.6, 0.0, 1.0], [0.6, 0.0, 1.0], [1.8, 0.0, 1.0], [3.0, 0.0, 1.0]];
    let ball = Shape3::sphere([0.0, 0.0, 0.0], 1.0).unwrap();
    assert!(!clearance3_at_least(&line, &ball, f64::NAN) && !clearance3_at_least(&line, &ball, f64::INFINITY));
    let curves: Vec<Curve3> = (0..50).map(|_| random_curve(&mut rnd, [1.0, 1.0, 0.0], 4.0)).collect();
    let shapes: Vec<Shape3> = shapes_at(1.0, [0.0; 3]).into_iter().map(|(s, _)| s).collect();
    let m = clearance3_matrix(&curves, &shapes, None);
    let want: Vec<bool> =
        m.chunks(shapes.len()).map(|r| r.iter().all(|c| c.distance > 0.0 && c.distance >= 0.5)).collect();
    assert_eq!(clearance3_at_least_batch(&curves, &shapes, 0.5), want);
}
