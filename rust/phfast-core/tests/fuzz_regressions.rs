//! Every crash the fuzz targets (fuzz/) found, as a named test: each input is
//! the minimal reproduction from the fuzz run, and the assertion is the
//! invariant it violated (or the refusal that now replaces a wrong answer).

use phfast_core::batch;
use phfast_core::clearance::{clearance, first_contact};
use phfast_core::geometry::Shape;
use phfast_core::hermite::{from_poses, Pose, Select};
use phfast_core::offset::RationalOffset;
use phfast_core::path::Path;
use phfast_core::quintic::{PlanarPH, SINGULAR_RATIO};
use phfast_core::separation::{self, Flight};
use phfast_core::C;

fn c(re: f64, im: f64) -> C {
    C::new(re, im)
}

fn curve(p0: C, w: [C; 3]) -> PlanarPH {
    PlanarPH::new(p0, w).unwrap()
}

#[test]
fn tangent_of_a_large_generator_is_a_unit_vector() {
    // |w| > ~1.2e77 used to give tangent 0 (|w^2|^2 overflowed).
    let q = curve(c(0.0, 0.0), [c(0.0, 1e50), c(0.0, 0.0), c(0.0, 0.0)]);
    for t in [0.0, 0.3, 1.0] {
        let u = q.tangent(t);
        assert!((u.norm() - 1.0).abs() < 1e-12, "tangent({t}) = {u}");
    }
}

#[test]
fn tangent_where_the_generator_underflows_is_a_unit_vector() {
    // w0 = 0: w(5e-324) is subnormal and lost its direction.
    let q = curve(c(-1.0, -std::f64::consts::PI), [c(0.0, 0.0), c(std::f64::consts::TAU, 17.0), c(1e-100, 98.25)]);
    let u = q.tangent(5e-324);
    assert!((u.norm() - 1.0).abs() < 1e-12, "{u}");
    let a1 = c(std::f64::consts::TAU, 17.0);
    let want = (a1 / a1.norm()) * (a1 / a1.norm());
    assert!((u - want).norm() < 1e-12, "{u} vs {want}");
}

#[test]
fn generators_too_large_for_the_metrics_are_refused() {
    // length inf, arc_length NaN and a NaN second derivative at |w| = 1e154.
    assert!(PlanarPH::new(c(0.0, 0.0), [c(0.0, 1e154), c(0.0, 0.0), c(0.0, 1e154)]).is_err());
    assert!(PlanarPH::new(c(0.0, 0.0), [c(1.0, 0.0), c(1.0, 0.0), c(1e154, 0.0)]).is_err());
    // Curves at ~1e300 (clearance reported 1e300 where it was 7.4e298).
    assert!(PlanarPH::new(c(1e300, 0.0), [c(1.0, 0.0), c(0.0, 0.0), c(1.0, 0.0)]).is_err());
}

#[test]
fn a_sub_path_too_short_to_represent_is_refused() {
    let p = Path::new(vec![curve(c(0.0, 0.0), [c(1.0, 0.0), c(1.0, 1.0), c(1.0, 0.0)])]).unwrap();
    assert!(p.sub_path(0.0, 1e-320).is_err());
    let piece = p.sub_path(0.0, 1e-3).unwrap();
    assert!(piece.max_curvature().0.is_finite());
}

#[test]
fn a_cusp_hidden_by_a_subnormal_component_is_found() {
    // w(0.5) = 0 up to a subnormal: regularity used to report 1.0.
    let q = curve(c(0.0, 0.0), [c(5e-324, -1.0), c(-0.0, 1.0), c(-0.0, -1.0)]);
    assert!(q.regularity() <= SINGULAR_RATIO, "{}", q.regularity());
    assert!(!q.is_regular());
    let q = curve(c(1.5707963267948966, 1.9375), [c(2.2250738585072014e-308, -1.0), c(0.0, 1.0), c(0.0, -1.0)]);
    assert!(!q.is_regular());
}

#[test]
fn shapes_beyond_the_supported_magnitude_are_refused() {
    // min_clearance returned None for a circle at 1e155 (box squares overflowed).
    assert!(Shape::circle(c(1e155, 0.0), 1.0).is_err());
    let q = from_poses(
        &Pose::new(0.0, 0.0, 0.0).unwrap(),
        &Pose::new(1.0, 0.0, 0.0).unwrap(),
        None,
        None,
        Select::Rotation,
    )
    .unwrap();
    let far = Shape::circle(c(1e99, 0.0), 1.0).unwrap();
    let got = batch::min_clearance(&[q], &[far.clone()], None);
    let (_, cl) = got[0].expect("one shape: always a result");
    assert!((cl.distance - clearance(&q, &far).distance).abs() <= 1e-15 * 1e99);
}

#[test]
fn first_contact_finds_the_crossing_the_reach_roots_miss() {
    // 171 km from the origin, fast near its end: clearance said "intersects",
    // first_contact said None.
    let q = curve(c(0.0, 171052.0), [c(413.6, 0.0), c(417.8, -506.6), c(108.7, -399.0)]);
    let disk = Shape::circle(q.point(0.9999), 1.0).unwrap();
    assert!(clearance(&q, &disk).intersects);
    let (t, p) = first_contact(&q, &disk, 0.0).expect("a contact");
    // Within first_contact's tolerance: 1e-9 of the scene's extent (the
    // curve spans about 2.1e5 m).
    assert!(disk.distance_to_point(p) <= 1e-9 * 3e5, "{}", disk.distance_to_point(p));
    assert!(t < 0.9999);
    // And no earlier sample is inside.
    for i in 0..2000 {
        let s = t * i as f64 / 2000.0;
        assert!(disk.distance_to_point(q.point(s)) > 0.0, "inside at {s} before {t}");
    }
}

#[test]
fn first_contact_tolerance_is_relative_to_the_scene() {
    // A 1e-20 m scene: an absolute 1e-9 tolerance accepted a contact 2e-27 away.
    let q =
        curve(c(1e-20, 0.0), [c(1e-10, 5e-31), c(-1.9764235376052367e-31, 3.1622776601683795e-10), c(-1e-10, -0.0)]);
    let dot = Shape::circle(c(1e-300, 1e-300), 1e-300).unwrap();
    if let Some((_, p)) = first_contact(&q, &dot, 0.0) {
        assert!(dot.distance_to_point(p) <= 1e-8 * 1e-20, "{}", dot.distance_to_point(p));
    }
}

#[test]
fn distance_to_a_non_finite_point_is_nan_not_a_panic() {
    let r = Shape::rectangle(c(0.0, 0.0), 1.0, 1.0, 0.0).unwrap();
    assert!(r.distance_to_point(c(f64::NAN, 0.0)).is_nan());
    assert!(r.distance_to_point(c(f64::INFINITY, 0.0)).is_nan());
}

#[test]
fn tiny_polygons_have_exact_distances() {
    // parry's absolute tolerances made this 0.
    let r = Shape::rectangle(c(1e-100, 1e-100), 1e-100, 1e-100, 0.0).unwrap();
    let d = r.distance_to_point(c(1e-90, 0.0));
    let want = ((1e-90f64 - 1.5e-100).powi(2) + (0.5e-100f64).powi(2)).sqrt();
    assert!((d - want).abs() <= 1e-12 * want, "{d} vs {want}");
}

#[test]
fn speeds_outside_the_supported_range_are_refused() {
    // Speeds of 1e-310 gave false certificates (7.07 certified, true 0).
    let a = Path::new(vec![from_poses(
        &Pose::new(0.0, 0.0, 0.0).unwrap(),
        &Pose::new(10.0, 0.0, 0.0).unwrap(),
        None,
        None,
        Select::Rotation,
    )
    .unwrap()])
    .unwrap();
    let half_pi = std::f64::consts::FRAC_PI_2;
    let b = Path::new(vec![from_poses(
        &Pose::new(5.0, -5.0, half_pi).unwrap(),
        &Pose::new(5.0, 5.0, half_pi).unwrap(),
        None,
        None,
        Select::Rotation,
    )
    .unwrap()])
    .unwrap();
    for speed in [1e-310, 1e-7, 1e7] {
        let fa = Flight { path: &a, s0: 0.0, speed };
        let fb = Flight { path: &b, s0: 0.0, speed };
        assert!(separation::timed_separation(fa, fb, 1e-6, 100_000).is_err(), "speed {speed}");
    }
    let fa = Flight { path: &a, s0: 0.0, speed: 1.0 };
    let fb = Flight { path: &b, s0: 0.0, speed: 1.0 };
    let s = separation::timed_separation(fa, fb, 1e-9, 100_000).unwrap();
    assert!(s.certified && s.distance < 1e-6, "{s:?}");
}

#[test]
fn the_offset_of_a_nearly_stopping_curve_is_refused() {
    // point(1) was 0.5389 where the curve point is 0.53333.
    let q = curve(c(0.0, 0.0), [c(1.0, 0.0), c(1.0, 0.0), c(1e-7, 0.0)]);
    assert!(RationalOffset::new(&q, 0.0).is_err());
    let ok = curve(c(0.0, 0.0), [c(1.0, 0.0), c(1.0, 0.0), c(1e-2, 0.0)]);
    let off = RationalOffset::new(&ok, 0.5).unwrap();
    let want = ok.point(1.0) + ok.normal(1.0) * 0.5;
    assert!((off.point(1.0) - want).norm() < 1e-9, "{} vs {want}", off.point(1.0));
}

#[test]
fn a_tiny_tangent_magnitude_keeps_its_direction() {
    // k0 ~ 1e-160: |d0|^2 underflowed in the complex square root, the start
    // tangent came out 3.9e-6 rad off.
    let s = Pose::new(-1.0, 65.75, std::f64::consts::FRAC_PI_2).unwrap();
    let g = Pose::new(3.0, 60.0, 1.0).unwrap();
    let q = from_poses(&s, &g, Some(2.4e-160), None, Select::Rotation).unwrap();
    let u = q.tangent(0.0);
    assert!((u - c(0.0, 1.0)).norm() < 1e-12, "{u}");
}

#[test]
fn a_polygon_with_subnormal_coordinates_builds() {
    // parry's BVH build panicked (index out of bounds) on these vertices.
    let v = vec![
        c(-32.125, -32.1875),
        c(-28.1875, -32.1875),
        c(1e-300, -5e-324),
        c(17.8125, -5e-324),
        c(1.8557060125e-314, 0.0),
    ];
    match Shape::polygon(v) {
        Ok(s) => assert!(s.distance_to_point(c(100.0, 100.0)).is_finite()),
        Err(e) => assert!(format!("{e}").contains("polygon")),
    }
}

#[test]
fn an_offset_distance_beyond_the_supported_magnitude_is_refused() {
    // d = f64::MAX gave non-finite offset points.
    let q = curve(c(1.76e-77, 1e-20), [c(1e-10, 5e-31), c(1.0000000000000002e-10, -1e-30), c(1e-10, 5e-31)]);
    assert!(RationalOffset::new(&q, f64::MAX).is_err());
}

#[test]
fn a_nearly_straight_curve_has_its_exact_max_curvature() {
    // Generators parallel but for one ulp, and slow mid-curve (speed ratio
    // ~5e-4): the cancelling cross products gave max_curvature 1.0e-14 where
    // the exact value (mpmath, 60 digits, golden section) is 7.8355e-13.
    let q = curve(
        c(1e-20, 1e-300),
        [
            c(4.815340071064556, 4.815340071064555),
            c(-5.530579909625889, -5.5305799096258905),
            c(7.119515432949071, 7.119515432949071),
        ],
    );
    let (kmax, t) = q.max_curvature();
    let exact_max = 7.835488012962384e-13; // at t = 0.4802972416567418
    assert!((kmax - exact_max).abs() <= 1e-9 * exact_max, "max {kmax:e} at {t}");
    let k = q.curvature(0.48000305180437935);
    let exact = 7.834896717008383e-13;
    assert!((k - exact).abs() <= 1e-9 * exact, "{k:e}");
}

#[test]
fn first_contact_is_the_first_for_a_fast_far_curve() {
    // 171 km from the origin, fast mid-curve: the reach roots reported the
    // contact at t = 0.98971 while t = 0.98828 was already 1.11 m from the
    // diamond (margin 2 m).
    let q = curve(
        c(0.0, 171052.13989257813),
        [
            c(1.4142135623730951, 0.0),
            c(798.7820628721977, -800.8520838869105),
            c(1.4125390742266677, -0.06879944609419722),
        ],
    );
    let diamond = Shape::polygon(vec![
        c(3.325444263372824, 1.5068494097214606),
        c(2.4931505902785394, 3.325444263372824),
        c(0.6745557366271759, 2.4931505902785394),
        c(1.5068494097214606, 0.6745557366271759),
    ])
    .unwrap();
    let margin = 2.0;
    let (t, p) = first_contact(&q, &diamond, margin).expect("a contact");
    assert!(t < 0.98828125, "t = {t}");
    // The scene spans ~3.4e5 m: first_contact's tolerance is 1e-9 of it.
    let tol = 1e-9 * 3.5e5;
    assert!((diamond.distance_to_point(p) - margin).abs() <= tol, "{}", diamond.distance_to_point(p));
    for i in 0..20_000 {
        let s = t * i as f64 / 20_000.0;
        assert!(diamond.distance_to_point(q.point(s)) > margin - tol, "within the margin at {s} before {t}");
    }
}

#[test]
fn the_hull_bound_holds_for_a_vertical_curve_from_minus_zero() {
    // p0 = (-0, -0) sorted before the other control points on x = +0: the
    // hull lost its far end and the "lower bound" 82.0669 exceeded the
    // clearance 82.0625.
    let q = curve(
        c(-0.0, -0.0),
        [
            c(7.4309319738509245, -7.4309319738509245),
            c(-16.616069029707358, 16.616069029707358),
            c(-7.4309319738509245, 7.4309319738509245),
        ],
    );
    let disk = Shape::circle(c(100.125, -0.9375), 18.0625).unwrap();
    let exact = clearance(&q, &disk).distance;
    assert!((exact - 82.0625).abs() < 1e-12, "{exact}");
    let lb = phfast_core::clearance::clearance_lower_bound(&q, &disk);
    assert!(lb <= exact, "lower bound {lb} > clearance {exact}");
}

#[test]
fn an_ill_conditioned_curve_has_its_true_clearance() {
    // Speed varies by ~1e21 over the curve (regularity ~6e-11): the roots
    // lost the close approach at t ~ 0.999 (5.5e6 m from the diamond) and
    // the clearance said 1e12 m, the end point's distance.
    let q = curve(
        c(1e20, 1.5707963267948966),
        [
            c(98255.38144116364, 0.0),
            c(-73690.37074968091, -27386127874.940857),
            c(-1.5537739740300374, -0.6435942529055826),
        ],
    );
    let diamond = Shape::polygon(vec![
        c(1000000000001.3254, 0.0068494097214606975),
        c(1000000000000.4932, 1.825444263372824),
        c(999999999998.6746, 0.9931505902785394),
        c(999999999999.5068, -0.8254442633728241),
    ])
    .unwrap();
    let near = diamond.distance_to_point(q.point(0.9989994985909572));
    let cl = clearance(&q, &diamond);
    assert!(cl.distance <= near, "clearance {} above the distance {near} of a curve point", cl.distance);
    assert!((diamond.distance_to_point(cl.point) - cl.distance).abs() <= 1e-6 * cl.distance.max(1.0));
}

#[test]
fn polygon_vertex_at_min_positive_overflows_parry_binning() {
    // The exploratory run's find: edge centres (-55.2, 0) and (-55.2, 1.1e-308)
    // made parry's binned BVH build divide by a spread of 1.1e-308 (8 / it is
    // inf) and index out of bounds. Coordinates below 1e-270 m now read as 0:
    // the sliver is refused by phfast's own test, and parry never panics.
    let v = vec![
        c(-0.0, -0.0),
        c(-110.4375, 0.0),
        c(-0.0, f64::MIN_POSITIVE),
        c(51.875, 18.0625),
        c(100.125, -15.875244140625),
    ];
    let e = Shape::polygon(v).unwrap_err().to_string();
    assert!(e.contains("self-intersecting"), "{e}");
}

// ---------------------------------------------------------------------------
// The spatial targets (fuzz/fuzz_targets/spatial.rs, clearance3.rs).
// ---------------------------------------------------------------------------

use phfast_core::spatial::{Quat, Shape as Shape3d, SpatialPH};

#[test]
fn a_stationary_end_point_is_singular() {
    // The fuzz input: A(t) = A0 (1-t)^2, so the speed |A|^2 is exactly 0 at
    // t = 1; `regular_speed` evaluates sigma(1) from the power form (1 - 4 +
    // 6 - 4 + 1, rounded) instead of |A2|^2 = 0 and calls it regular.
    let q = Quat::new(-49.0625, -35.125, 258048.01000976563, 0.0);
    let c = SpatialPH::new([-1.0, -0.0625, 0.0], [q, Quat::default(), Quat::default()]).unwrap();
    assert!(!Shape3d::new(&c).is_regular(), "speed at t = 1: {}", c.speed(1.0));
    // What it does to a curve that twists: A2 = 0 gives a finite max |tau|
    // (1.49e31 1/m), its reverse (A0 = 0) the documented +inf.
    let c = SpatialPH::new([0.0; 3], [Quat::new(1.0, 0.3, 0.2, 0.1), Quat::new(0.2, 1.0, 0.5, 0.3), Quat::default()])
        .unwrap();
    let (fwd, back) = (Shape3d::new(&c).max_torsion().0, Shape3d::new(&c.reversed()).max_torsion().0);
    assert_eq!(fwd, back, "max |tau| {fwd:e} forwards, {back:e} reversed");
    assert!(!Shape3d::new(&c).is_regular());
}

#[test]
fn climb_angle_near_vertical_loses_half_the_digits() {
    // The fuzz input (a near-vertical start): max |gamma| is 1.5707963118937354
    // forwards and pi/2 (the ratio rounded to 1) reversed, 1.5e-8 rad apart:
    // an ulp of z'/sigma next to 1 is sqrt(2 eps) rad of asin.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let c = SpatialPH::new(
        [4.9375, -1.0, 30.0],
        [
            q(0.6571250845199127, -3.8447777304828024, 0.6571250845964121, 3.844777730930393),
            q(-0.416929546838293, -4.101541750016751, 3.2387310093356163, 9.88124127912085),
            q(3.421982748792161, -3.286062281290562, -2.02989086579038, -1.9492640082900494),
        ],
    )
    .unwrap();
    let (fwd, back) = (Shape3d::new(&c).max_climb_angle().0, Shape3d::new(&c.reversed()).max_climb_angle().0);
    assert!((fwd - back).abs() <= 1e-12, "max |gamma| {fwd} forwards, {back} reversed");
}

#[test]
fn tangent_at_a_stationary_end_is_the_limit_direction() {
    // The fuzz input: A(t) = A0 (1-t)^2, a straight, nearly horizontal line
    // stopping at t = 1. The tangent there came from the power-form
    // hodograph's derivatives, rounding noise: max |gamma| pi/2, reversed 1.2e-60.
    let a0 = Quat::new(-7.586999999999998e-62, -0.0625, -0.0625, 0.0);
    let c = SpatialPH::new([-8.625, -0.0625, 9.9375], [a0, Quat::default(), Quat::default()]).unwrap();
    let d = a0.sandwich(0);
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    for t in [0.0, 0.5, 1.0] {
        let u = c.tangent(t);
        let err = (0..3).map(|k| (u[k] - d[k] / n).abs()).fold(0.0, f64::max);
        assert!(err <= 1e-15, "tangent({t}) = {u:?}, the line's direction {:?}", d.map(|x| x / n));
    }
    let (fwd, back) = (Shape3d::new(&c).max_climb_angle().0, Shape3d::new(&c.reversed()).max_climb_angle().0);
    assert!(fwd < 1e-50 && back < 1e-50, "max |gamma| {fwd:e} forwards, {back:e} reversed (the line is level)");
    // The same at t = 0, and where A' vanishes too (A = A2 t^2).
    let r = SpatialPH::new([0.0; 3], [Quat::default(), Quat::default(), Quat::new(0.3, 0.2, -0.4, 1.0)]).unwrap();
    let w = Quat::new(0.3, 0.2, -0.4, 1.0).sandwich(0);
    let nw = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
    let u = r.tangent(0.0);
    assert!((0..3).all(|k| (u[k] - w[k] / nw).abs() <= 1e-15), "{u:?} vs {w:?}");
}

#[test]
fn torsion_of_a_straight_line_is_zero() {
    // The fuzz input: A(t) = A0 (1-t)^2 traces a straight line (r' is
    // A0 i A0* times (1-t)^4). max_torsion says 0 (planar to round-off) but
    // torsion(0.5) = 3.9e24 1/m: r' x r'' is rounding noise, not 0, and the
    // ratio of two noises is returned.
    let a0 = Quat::new(-49.0625, 1e-12, 41.8125, 7.9683e-320);
    let c = SpatialPH::new([-1.0, -0.0625, 0.0], [a0, Quat::default(), Quat::default()]).unwrap();
    let s = Shape3d::new(&c);
    assert_eq!(s.max_torsion().0, 0.0);
    for t in [0.0, 0.25, 0.5, 0.75] {
        assert!(s.torsion(t).abs() <= 1e-9, "torsion({t}) = {:e} on a straight line", s.torsion(t));
    }
}

#[test]
fn climb_angle_near_vertical_loses_half_the_digits_2() {
    // The second fuzz input: pi/2 forwards, 1.5707962349379698 reversed
    // (9.2e-8 rad): the hodograph's cancellation costs more than an ulp.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let c = SpatialPH::new(
        [1e20, 1.20054025580605e-309, 4.9375],
        [
            q(-3940547851.064748, -5871293098.774895, 3940547847.928872, -5871293097.770748),
            q(-2361376402.112773, 10792281244.013477, 392382152.6489887, -22082045877.384117),
            q(7455826437.638229, -4287415195.898918, -4422732402.149665, -2543257983.132128),
        ],
    )
    .unwrap();
    let (fwd, back) = (Shape3d::new(&c).max_climb_angle().0, Shape3d::new(&c.reversed()).max_climb_angle().0);
    assert!((fwd - back).abs() <= 1e-12, "max |gamma| {fwd} forwards, {back} reversed");
}

#[test]
fn climb_angle_next_to_a_stationary_end_is_noise() {
    // The fuzz input: A(t) = A0 (1-t)^2, a straight line climbing at
    // 3.8e-4 rad, stopping at t = 1. max |gamma| is pi/2: at the roots of
    // the climb polynomial next to t = 1 the power-form z' is rounding noise
    // and the speed ~1e-20 (the reverse, A0 = 0, gives the right 3.8e-4).
    let a0 = Quat::new(-49.0625, 45.8125, 258048.05639648438, 0.0);
    let c = SpatialPH::new([-1.0, -0.0625, 0.0], [a0, Quat::default(), Quat::default()]).unwrap();
    let d = a0.sandwich(0);
    let want = (d[2] / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()).asin().abs();
    let got = Shape3d::new(&c).max_climb_angle().0;
    assert!((got - want).abs() <= 1e-12, "max |gamma| {got}, the line climbs at {want}");
}

#[test]
fn a_small_torsion_is_exact_to_the_bending_scale() {
    // The fuzz input (a nearly planar curve): max |tau| 4.3130811022e-10
    // forwards, 4.3130811125e-10 reversed, 2.4e-9 apart relatively: the
    // triple product cancels, so the torsion is exact to 1e-9 of the
    // bending (max kappa + 1 / length), not of itself (the target's rule).
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let c = SpatialPH::new(
        [3.141592653589793, -4082.1982421875, 0.8125],
        [
            q(16.622174720666877, -28.0401091094746, 28.021602589646363, 47.26991547376161),
            q(80.82347533833342, -0.01711535693167987, 0.01710347109886291, 80.89562950302617),
            q(47.253672103734985, 28.048985602002453, -28.030473681458975, 16.638418089128937),
        ],
    )
    .unwrap();
    let s = Shape3d::new(&c);
    let (fwd, back) = (s.max_torsion().0, Shape3d::new(&c.reversed()).max_torsion().0);
    let tol = 1e-9 * (s.max_curvature().0 + 1.0 / c.length());
    assert!(fwd > 4e-10 && (fwd - back).abs() <= tol, "max |tau| {fwd:e} forwards, {back:e} reversed, tol {tol:e}");
}

#[test]
fn max_climb_angle_misses_an_interior_maximum() {
    // The fuzz input: A2 = 0 (the curve stops at t = 1). max |gamma| is
    // 1.4545e-5 (at t = 0) but |climb_angle(0.5)| = 1.6516e-5, and r' from
    // the Bernstein-form generator, sampled on [0, 1), climbs more.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let c = SpatialPH::new(
        [-0.0625, -0.0625, -0.0625],
        [q(63.0, -0.0625, -0.0625, 63.9375), q(-0.0625, 0.0, 0.0, 0.0), Quat::default()],
    )
    .unwrap();
    // The independent climb: r' = A i A* from the Bernstein-form generator.
    let climb = |t: f64| {
        let a = c.a_at(t);
        (a.sandwich(0)[2] / a.norm_sqr()).clamp(-1.0, 1.0).asin().abs()
    };
    let sampled = (0..1000).map(|i| climb(i as f64 / 1000.0)).fold(0.0, f64::max);
    let (g, t) = Shape3d::new(&c).max_climb_angle();
    assert!(g >= sampled * (1.0 - 1e-9), "max |gamma| {g:e} at {t}, sampled {sampled:e}");
}

#[test]
fn max_torsion_differs_from_the_reversed_curves() {
    // The fuzz input (a regular curve, a sharp torsion peak): max |tau|
    // 8.9856e4 1/m forwards, 9.0394e4 reversed; the denser of the two must
    // be at least the sampled maximum, refined by golden section.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let pi = std::f64::consts::PI;
    let c = SpatialPH::new(
        [-pi, -pi, -0.0],
        [q(33.125, -pi, -pi, -pi), q(-pi, 43.875, 28.0625, 28.0625), q(0.125, 0.0, 0.0, 0.0)],
    )
    .unwrap();
    let s = Shape3d::new(&c);
    let f = |t: f64| s.torsion(t).abs();
    let n = 100_000;
    let i = (0..=n).max_by(|&a, &b| f(a as f64 / n as f64).total_cmp(&f(b as f64 / n as f64))).unwrap();
    let (mut lo, mut hi) = (((i as f64 - 1.0) / n as f64).max(0.0), ((i as f64 + 1.0) / n as f64).min(1.0));
    for _ in 0..200 {
        let (m1, m2) = (lo + (hi - lo) * 0.382, lo + (hi - lo) * 0.618);
        if f(m1) < f(m2) {
            lo = m1
        } else {
            hi = m2
        }
    }
    let sampled = f(0.5 * (lo + hi)).max(f(i as f64 / n as f64));
    let (fwd, back) = (s.max_torsion().0, Shape3d::new(&c.reversed()).max_torsion().0);
    assert!(fwd >= sampled * (1.0 - 1e-9), "max |tau| {fwd:e}, sampled {sampled:e} (reversed: {back:e})");
    assert!(back >= sampled * (1.0 - 1e-9), "reversed max |tau| {back:e}, sampled {sampled:e}");
}

#[test]
fn sphere_clearance_misses_the_minimum_of_a_long_curve() {
    // The fuzz input: a curve reaching 1e9 m passes 0.086 m from a 1e-20 m
    // ball near t = 0.99992 (the branch and bound's point); the exact
    // (polynomial roots) answer is 2.36 m, 2.3 x the 1 m scene tolerance
    // above a point of the curve.
    use phfast_core::obstacles3::{clearance3, clearance3_bnb, curve_point, scene_tolerance, Shape3};
    let e = 1e-20;
    let cp = [[e, e, -61.3125], [e, e, e], [e, -61.25, 1e-300], [e, 1e9, e], [e, e, e], [e, -61.25, e]];
    let ball = Shape3::sphere([e, e, e], e).unwrap();
    let (exact, bnb) = (clearance3(&cp, &ball), clearance3_bnb(&cp, &ball));
    let tol = scene_tolerance(&cp, &ball);
    let at = ball.distance_to_point(curve_point(&cp, bnb.t));
    assert!(at < 0.1, "the branch and bound's point is {at} m away");
    assert!(exact.distance <= at + tol, "exact {exact:?}, a curve point {at} m away, tol {tol}");
}

#[test]
fn distance_to_a_tiny_sphere_underflows_to_zero() {
    // The fuzz input: a ball of radius 1.6e-314 m at z = 7.07e-258 m, the
    // point at the origin. The local frame's scale came from |p - c|^2,
    // which underflowed to 0: scale 1 and a distance of 0 (touching).
    use phfast_core::obstacles3::{clearance3, Shape3};
    let z = 7.066891876647628e-258;
    let ball = Shape3::sphere([0.0, 0.0, z], 1.6143761117e-314).unwrap();
    let d = ball.distance_to_point([0.0; 3]);
    assert!((d - z).abs() <= 1e-12 * z, "distance {d:e}, expected {z:e}");
    // The clearance of a curve through the origin, the same.
    let cp = [[0.0, -z, 0.0], [0.0, -z / 2.0, 0.0], [0.0; 3], [0.0; 3], [0.0, z / 2.0, 0.0], [0.0, z, 0.0]];
    let c = clearance3(&cp, &ball);
    assert!(!c.intersects && (c.distance - z).abs() <= 1e-6 * z, "{c:?}");
}

#[test]
fn first_entry_of_a_flat_box_beyond_the_tolerance() {
    // The fuzz input: a box 1.6e-107 m thin; the crossing is reported at a
    // point 7.876e-8 m from it, the scene tolerance (the documented bound
    // of the first entry's distance) being 7.385e-8 m.
    use phfast_core::obstacles3::{clearance3, scene_tolerance, Shape3};
    let e = 1e-20;
    let cp = [[e, e, e], [-41.25, e, e], [e, -61.25, -1.0], [1e-12, e, e], [e, e, e], [e, -61.25, e]];
    let b =
        Shape3::cuboid([6.283185307179586, -61.25, e], [41.9375, 28.5, 2.0 * 7.988266617489626e-108], 10.75).unwrap();
    let c = clearance3(&cp, &b);
    let tol = scene_tolerance(&cp, &b);
    assert!(c.intersects, "{c:?}");
    let here = b.distance_to_point(c.point);
    assert!(here <= tol, "the first entry {c:?} is {here:e} m away, tol {tol:e}");
}

#[test]
fn distance_from_a_nan_point_to_a_prism_is_nan_not_a_panic() {
    // The fuzz input: a rounded triangular prism probed at (NaN, -112.5,
    // -112.5); parry2d's polyline projection unwrapped a None.
    use phfast_core::obstacles3::Shape3;
    let tri = vec![c(-112.5, -112.5), c(-112.5, 31.5), c(31.0625, -61.875)];
    let prism = Shape3::prism(tri, -127470.0556640625, -80.9375).unwrap().inflated(31.0625).unwrap();
    assert!(prism.distance_to_point([f64::NAN, -112.5, -112.5]).is_nan());
    assert!(prism.distance_to_point([f64::INFINITY, 0.0, 0.0]).is_nan());
    let poly = phfast_core::geometry::PolygonShape::new(vec![c(0.0, 0.0), c(1.0, 0.0), c(0.0, 1.0)]).unwrap();
    assert!(poly.distance_to_point(c(f64::NAN, 0.5)).is_nan());
}

#[test]
fn max_climb_angle_differs_from_the_reversed_curves() {
    // The fuzz input (the seeded CI exploration's, FUZZ_SEED=1): A1 = 1e9
    // beside |A0| ~ 47 and |A2| = 0.125. max |gamma| 1.476239 forwards,
    // 1.476133 reversed; both against the climb sampled from the
    // Bernstein-form generator, refined by golden section.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let pi = std::f64::consts::PI;
    let c = SpatialPH::new(
        [-pi, -pi, -0.0],
        [q(0.0, 33.125, -pi, 33.125), q(-pi, 1e9, -pi, 1e-162), q(-0.125, 0.0, 0.0, 0.0)],
    )
    .unwrap();
    let climb = |t: f64| {
        let a = c.a_at(t);
        let d = a.sandwich(0);
        d[2].atan2(d[0].hypot(d[1])).abs()
    };
    let n = 100_000;
    let i = (0..=n).max_by(|&a, &b| climb(a as f64 / n as f64).total_cmp(&climb(b as f64 / n as f64))).unwrap();
    let (mut lo, mut hi) = (((i as f64 - 1.0) / n as f64).max(0.0), ((i as f64 + 1.0) / n as f64).min(1.0));
    for _ in 0..200 {
        let (m1, m2) = (lo + (hi - lo) * 0.382, lo + (hi - lo) * 0.618);
        if climb(m1) < climb(m2) {
            lo = m1
        } else {
            hi = m2
        }
    }
    let sampled = climb(0.5 * (lo + hi)).max(climb(i as f64 / n as f64));
    let (fwd, back) = (Shape3d::new(&c).max_climb_angle().0, Shape3d::new(&c.reversed()).max_climb_angle().0);
    for (what, g) in [("forwards", fwd), ("reversed", back)] {
        assert!((g - sampled).abs() <= 1e-9, "max |gamma| {g} {what}, sampled {sampled} (at t = {})", 0.5 * (lo + hi));
    }
}

#[test]
fn max_curvature_differs_from_the_reversed_curves() {
    // The seeded CI exploration's next find: |A0| = 2.5e5 beside |A2| = pi.
    // max kappa 0.57316 1/m forwards, 0.57893 reversed; both against the
    // curvature sampled densely and refined by golden section.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let pi = std::f64::consts::PI;
    let c = SpatialPH::new(
        [-pi, -pi, -pi],
        [q(-pi, 250386.0771484375, -0.0, -pi), q(-pi, -24.0625, -pi, -pi), q(pi, 0.0, 0.0, 0.0)],
    )
    .unwrap();
    let s = Shape3d::new(&c);
    let f = |t: f64| s.curvature(t);
    let n = 100_000;
    let i = (0..=n).max_by(|&a, &b| f(a as f64 / n as f64).total_cmp(&f(b as f64 / n as f64))).unwrap();
    let (mut lo, mut hi) = (((i as f64 - 1.0) / n as f64).max(0.0), ((i as f64 + 1.0) / n as f64).min(1.0));
    for _ in 0..200 {
        let (m1, m2) = (lo + (hi - lo) * 0.382, lo + (hi - lo) * 0.618);
        if f(m1) < f(m2) {
            lo = m1
        } else {
            hi = m2
        }
    }
    let sampled = f(0.5 * (lo + hi)).max(f(i as f64 / n as f64));
    let (fwd, back) = (s.max_curvature().0, Shape3d::new(&c.reversed()).max_curvature().0);
    for (what, k) in [("forwards", fwd), ("reversed", back)] {
        assert!(k >= sampled * (1.0 - 1e-9), "max kappa {k} {what}, sampled {sampled} (at t = {})", 0.5 * (lo + hi));
    }
}

#[test]
fn max_curvature_of_a_peak_near_an_end_to_6e_9() {
    // The seeded CI exploration's third find (input in fuzz/open/spatial/,
    // not replayed by the gate until fixed): max kappa 9104.246213 1/m
    // forwards, 9104.246266 reversed (5.8e-9 relative; the rule is 1e-9).
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let pi = std::f64::consts::PI;
    let c = SpatialPH::new(
        [-pi, -33.1875, 33.75],
        [q(-pi, -pi, -pi, 33.0625), q(-1.0, -60.0625, -pi, -pi), q(0.125, 0.0, 0.0, 0.0)],
    )
    .unwrap();
    let (fwd, back) = (Shape3d::new(&c).max_curvature().0, Shape3d::new(&c.reversed()).max_curvature().0);
    assert!((fwd - back).abs() <= 1e-9 * fwd.max(back), "max kappa {fwd} forwards, {back} reversed");
}

#[test]
fn curvature_next_to_a_slow_end_within_the_maximum() {
    // The fuzz input (|A2| ~ 1e-6 against |A0|, |A1| ~ 10): the maximum is
    // taken over two halves, the half at t = 1 in its own power form; the
    // pointwise curvature there read 1.2e-9 above it while g = vec(A* A')
    // came from the whole curve's power form (now from A, A' in Bernstein form).
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let c = SpatialPH::new(
        [0.0, -42.1875, 0.0625],
        [
            q(3.399752225764223, -3.6017960524453927, 3.3997522257642223, 3.6017960524453922),
            q(8.432922917520397, 10.862415098799222, -10.25308838608585, 8.93407869834164),
            q(5.438031487080527e-7, 8.392128070133388e-7, 0.0, 0.0),
        ],
    )
    .unwrap();
    let s = Shape3d::new(&c);
    let (kmax, _) = s.max_curvature();
    for t in [0.0, 0.5, 1.0] {
        assert!(s.curvature(t) <= kmax * (1.0 + 1e-9), "curvature({t}) = {:e} above {kmax:e}", s.curvature(t));
    }
    let back = Shape3d::new(&c.reversed()).max_curvature().0;
    assert!((kmax - back).abs() <= 1e-9 * kmax, "{kmax:e} forwards, {back:e} reversed");
}

#[test]
#[ignore = "open in obstacles3/search.rs: the branch and bound's budget runs out 4e13 m from a needle box"]
fn far_needle_box_budget_out_reports_the_lower_bound() {
    // The fuzz input (fuzz/open/clearance3/): a curve 1e9 m long, a box
    // 1e9 x 1e-20 x 1e-20 m centred 4.1e13 m away. The tolerance is 4.1 m
    // (1e-13 of the coordinates); the search runs out of nodes and returns
    // its certified lower bound, 4 189 m below the distance of its point
    // (never overstated, as documented, but not within the tolerance).
    use phfast_core::obstacles3::{clearance3, scene_tolerance, Shape3};
    let e = 1e-20;
    let cp = [[1e-300, e, e], [1e9, e, e], [e, e, e], [-61.25, e, e], [0.5, e, e], [-61.3125, e, e]];
    let b = Shape3::cuboid([0.0, -41248865910784.0, -61.25], [1e9, 1e-20, 1e-20], 1e-20).unwrap();
    let c = clearance3(&cp, &b);
    let here = b.distance_to_point(c.point);
    let tol = scene_tolerance(&cp, &b);
    assert!((here - c.distance).abs() <= tol, "{c:?}: its point is {here:e} m away, tol {tol:e}");
}

#[test]
fn max_torsion_of_a_sharp_peak_where_the_power_form_cancels() {
    // The fuzz input: a sharp turn (curvature 516 1/m) with a torsion peak at
    // t = 0.87636 where the degree-13 power form's terms cancel (its rounding
    // bound 1.5e-5 above its values): the root came out at 0.87628 and max
    // |tau| 9e-6 low forwards (the reversed curve had it right). The root's
    // value is now probed within its parameter uncertainty and the curve
    // taken in halves when it could move.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let pi = std::f64::consts::PI;
    let c = SpatialPH::new(
        [-pi, -pi, -pi],
        [q(1.125, -pi, -pi, -pi), q(-pi, 1.125, -0.0625, -0.0625), q(0.9375, 0.0, 0.0, 0.0)],
    )
    .unwrap();
    let (fwd, back) = (Shape3d::new(&c).max_torsion().0, Shape3d::new(&c.reversed()).max_torsion().0);
    assert!((fwd - back).abs() <= 1e-9 * fwd, "max |tau| {fwd:e} forwards, {back:e} reversed");
    assert!((fwd - 942.3107108853).abs() <= 1e-9 * fwd, "{fwd}");
}

#[test]
fn torsion_next_to_a_slow_end_within_the_maximum() {
    // The fuzz input (|A2| ~ 1e-6): torsion(1) from the whole curve's power
    // form read 1.57e19 1/m, above the maximum over the halves (4.8e18);
    // r', r'', r''' now come from A, A', A'' in Bernstein form.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let c = SpatialPH::new(
        [0.0, -42.1875, 0.0625],
        [
            q(3.540178622206745, -3.470475818836641, 3.3217671096075154, 3.680072058505),
            q(8.279870020503953, 10.798939258291782, -10.217779240712517, 8.839601495267818),
            q(5.360334572794392e-7, 8.441967381345723e-7, 0.0, 0.0),
        ],
    )
    .unwrap();
    let s = Shape3d::new(&c);
    let (tmax, _) = s.max_torsion();
    for t in [0.0, 0.5, 1.0] {
        assert!(s.torsion(t).abs() <= tmax * (1.0 + 1e-9), "torsion({t}) = {:e} above {tmax:e}", s.torsion(t));
    }
}

#[test]
fn twist_at_a_slow_end_is_not_planar() {
    // The fuzz input: |A1| = 1.2e5 against |A0| = 6.3, |A2| = 0.56. The
    // torsion at t = 1 is 2 681 542 1/m (mpmath, from the generator); the
    // half at that end was judged planar by a global scale (its torsion
    // numerator small against sigma^3) and max |tau| read 1 710.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let pi = std::f64::consts::PI;
    let c = SpatialPH::new(
        [-pi, -pi, -pi],
        [q(-pi, -pi, -pi, -pi), q(-pi, 119314.0771484375, -0.0, -pi), q(-0.5625, 0.0, 0.0, 0.0)],
    )
    .unwrap();
    let s = Shape3d::new(&c);
    let (tmax, _) = s.max_torsion();
    assert!((tmax - 2681542.03567).abs() <= 1e-5 * tmax, "max |tau| {tmax:e}");
    assert!(s.torsion(1.0).abs() <= tmax * (1.0 + 1e-9));
}

#[test]
#[ignore = "open in spatial/metrics.rs: a twist confined to the last 1e-9 of t (generator norms 1e10 apart)"]
fn twist_in_the_last_1e_9_of_a_generator_1e10_apart() {
    // The fuzz input (fuzz/open/spatial/): |A1| = 1e9 against |A2| = 0.125;
    // the speed spans 1e19 and the curve twists only within 1e-9 of t = 1:
    // torsion(1) = -4330.37 1/m (mpmath, from the generator), max |tau|
    // reads 5.8e-5 (at t = 0). The halves of spatial/ends.rs are not enough
    // at this dynamic range.
    let q = |w, x, y, z| Quat::new(w, x, y, z);
    let pi = std::f64::consts::PI;
    let c = SpatialPH::new(
        [-pi, -pi, -0.0],
        [q(0.0, 33.125, -pi, 33.125), q(-pi, 1e9, -1.0, 1e-162), q(1e-12, 0.125, 0.0, 0.0)],
    )
    .unwrap();
    let s = Shape3d::new(&c);
    let (tmax, _) = s.max_torsion();
    assert!(tmax >= 4330.0, "max |tau| {tmax:e}, torsion(1) = {:e}", s.torsion(1.0));
}

#[test]
#[ignore = "open in obstacles3/search.rs: a crossing's first entry past the search budget on a 1.6e-107 m slab"]
fn first_entry_of_a_flat_box_past_the_search_budget() {
    // The seeded CI exploration's find (fuzz/open/clearance3/): like
    // first_entry_of_a_flat_box_beyond_the_tolerance, a box 1.6e-107 m thin
    // (GJK's bounds are useless against it); the first-entry search runs out
    // of nodes and its point is 9.6e-8 m from the box, the tolerance 8.7e-8 m.
    use phfast_core::obstacles3::{clearance3, scene_tolerance, Shape3};
    let e = 1e-20;
    let cp =
        [[e, -61.8125, -1.0], [6.283185307179586, e, -61.25], [2.0, e, -1.0], [1e-12, e, e], [e, e, e], [e, -61.25, e]];
    let b =
        Shape3::cuboid([6.283185307179586, -61.25, e], [41.9375, 28.5, 2.0 * 7.988266617489626e-108], 10.75).unwrap();
    let c = clearance3(&cp, &b);
    let tol = scene_tolerance(&cp, &b);
    assert!(c.intersects, "{c:?}");
    let here = b.distance_to_point(c.point);
    assert!(here <= tol, "the first entry {c:?} is {here:e} m away, tol {tol:e}");
}
