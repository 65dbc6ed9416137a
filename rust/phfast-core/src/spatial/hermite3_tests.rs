use super::*;
use crate::hermite::{from_poses, Pose, Select};
use crate::spatial::quat::norm3;

fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
    }
}

fn close(a: V3, b: V3, tol: f64) -> bool {
    norm3(sub3(a, b)) <= tol
}

#[test]
fn interpolates_the_hermite_data_over_scales() {
    let mut r = lcg(7);
    for i in 0..200 {
        let s = 10f64.powi((i % 9) as i32 - 3);
        let v = |r: &mut dyn FnMut() -> f64| [r() * s, r() * s, r() * s];
        let (p0, p5, d0, d1) = (v(&mut r), v(&mut r), v(&mut r), v(&mut r));
        let rule = match i % 3 {
            0 => Angles::Fixed(r() * 3.0, r() * 3.0),
            1 => Angles::Equal,
            _ => Angles::Energy,
        };
        let (c, _) = hermite3(p0, p5, d0, d1, rule).unwrap();
        let tol = 1e-12 * s * 10.0;
        assert!(close(c.point(0.0), p0, tol) && close(c.point(1.0), p5, tol));
        assert!(close(c.derivative(0.0, 1), d0, tol) && close(c.derivative(1.0, 1), d1, tol));
    }
}

#[test]
fn the_family_two_angles_length_by_their_difference_and_the_root_sign() {
    let (p0, p5, d0, d1) = ([0.0, 0.0, 0.0], [10.0, 4.0, 3.0], [8.0, -3.0, 2.0], [2.0, 9.0, -1.0]);
    let get = |a: f64, b: f64| hermite3(p0, p5, d0, d1, Angles::Fixed(a, b)).unwrap().0;
    let base = get(0.3, 1.1);
    // Same difference: same length, but a different curve.
    let shifted = get(0.8, 1.6);
    assert!((base.length() - shifted.length()).abs() < 1e-12 * base.length());
    let (e0, e1) =
        (Shape::new(&base).bending_energy_with_error(1e-12).0, Shape::new(&shifted).bending_energy_with_error(1e-12).0);
    assert!((e0 - e1).abs() > 1e-6 * e0, "the curve depends on both angles");
    // Other difference: other length.
    assert!((get(0.3, 2.1).length() - base.length()).abs() > 1e-6);
    // (phi0 + pi, phi2 + pi) is the other square root alpha -> -alpha.
    let other = get(0.3 + PI, 1.1 + PI);
    let flipped = {
        let a0 = base.a[0];
        let a2 = base.a[2];
        let alpha = base.a[1].scale(4.0) + (a0 + a2).scale(3.0);
        SpatialPH { p0, a: [a0, (-alpha - (a0 + a2).scale(3.0)).scale(0.25), a2] }
    };
    for i in 0..=10 {
        let t = i as f64 / 10.0;
        assert!(close(other.point(t), flipped.point(t), 1e-12));
    }
}

#[test]
fn planar_data_gives_the_four_planar_interpolants_and_energy_picks_the_planar_energy_one() {
    let mut r = lcg(3);
    for _ in 0..30 {
        let (x0, y0, h0) = (r() * 50.0, r() * 50.0, r() * 7.0);
        let (x1, y1, h1) = (r() * 50.0, r() * 50.0, r() * 7.0);
        let z = r() * 10.0;
        let (s3, g3) = (Pose3::new(x0, y0, z, h0, 0.0).unwrap(), Pose3::new(x1, y1, z, h1, 0.0).unwrap());
        let (s2, g2) = (Pose::new(x0, y0, h0).unwrap(), Pose::new(x1, y1, h1).unwrap());
        let planar: Vec<_> = crate::hermite::from_poses_all(&s2, &g2, None, None).unwrap().to_vec();
        for (a, b) in [(0.0, 0.0), (0.0, PI), (PI, 0.0), (PI, PI)] {
            let (c, _) = from_poses3(&s3, &g3, None, None, Angles::Fixed(a, b)).unwrap();
            assert!(c.control_points().iter().all(|p| (p[2] - z).abs() < 1e-12 * (1.0 + z.abs())));
            let hit = planar.iter().any(|p| {
                (p.length() - c.length()).abs() < 1e-12 * c.length()
                    && (0..=8).all(|i| {
                        let t = i as f64 / 8.0;
                        let q = p.point(t);
                        close(c.point(t), [q.re, q.im, z], 1e-10 * c.length())
                    })
            });
            assert!(hit, "({a}, {b}) is not one of the planar interpolants");
        }
        let pe = from_poses(&s2, &g2, None, None, Select::Energy).unwrap();
        let (ce, _) = from_poses3(&s3, &g3, None, None, Angles::Energy).unwrap();
        let shape = Shape::new(&ce);
        let (e3, e2) = (shape.bending_energy_with_error(1e-13).0, pe.bending_energy());
        // Never worse than the planar optimum (to the search's tolerance).
        assert!(e3 <= e2 * (1.0 + 1e-9), "{e3} vs {e2}");
        if (e3 - e2).abs() <= 1e-9 * e2 {
            assert!((ce.length() - pe.length()).abs() <= 1e-9 * pe.length(), "{} vs {}", ce.length(), pe.length());
        }
    }
}

#[test]
fn hostile_input_names_the_argument() {
    let ok = Pose3::new(0.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    let far = Pose3::new(10.0, 0.0, 0.0, 0.0, 0.0).unwrap();
    let msg = |r: PhResult<(SpatialPH, (f64, f64))>| format!("{}", r.unwrap_err());
    assert!(format!("{}", Pose3::new(0.0, 0.0, 0.0, 0.0, FRAC_PI_2).unwrap_err()).contains("pitch"));
    assert!(format!("{}", Pose3::new(0.0, 0.0, f64::NAN, 0.0, 0.0).unwrap_err()).contains("z"));
    assert!(msg(from_poses3(&ok, &ok, None, None, Angles::Energy)).contains("coincide"));
    assert!(msg(from_poses3(&ok, &far, Some(0.0), None, Angles::Energy)).contains("k0"));
    assert!(msg(from_poses3(&ok, &far, None, Some(f64::NAN), Angles::Energy)).contains("k1"));
    let z = [0.0; 3];
    assert!(msg(hermite3(z, [1.0, 0.0, 0.0], z, [1.0, 0.0, 0.0], Angles::Energy)).contains("d0"));
    assert!(msg(hermite3(z, [1.0, 0.0, 0.0], [1.0, 0.0, 0.0], z, Angles::Energy)).contains("d1"));
    // A vertical end derivative is valid Hermite data (only poses exclude it).
    let (c, _) = hermite3(z, [1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 2.0], Angles::Energy).unwrap();
    assert!(close(c.derivative(1.0, 1), [0.0, 0.0, 2.0], 1e-12) && close(c.end_point(), [1.0, 0.0, 0.0], 1e-12));
    assert!(
        msg(hermite3(z, [f64::INFINITY, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0], Angles::Energy)).contains("p5")
    );
    assert!(msg(hermite3(z, [1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0], Angles::Fixed(f64::NAN, 0.0)))
        .contains("angles"));
    assert!(msg(from_poses3(&ok, &far, Some(1e9), Some(1e9), Angles::Equal)).contains("too large"));
}

#[test]
fn the_trig_free_section_agrees_with_atan2_and_solves_a_i_a_star() {
    let mut r = lcg(11);
    let mut worst = 0.0f64;
    for i in 0..20_000 {
        let s = 10f64.powi((i % 41) as i32 - 20);
        // Every octant, and directions close to the branch cuts (d_y -> 0 with d_x < 0, near-vertical).
        let mut d = [r() * s, r() * s, r() * s];
        match i % 7 {
            0 => d[1] = d[1] * 1e-17,
            1 => d[1] = -(d[1].abs()) * 1e-12,
            2 => (d[0], d[1]) = (d[0] * 1e-9, d[1] * 1e-9),
            3 => d[1] = 0.0,
            4 => (d[0], d[1]) = (-d[0].abs(), -0.0),
            _ => {}
        }
        let (q, qt) = (section(d), section_trig(d));
        let n = norm3(d).sqrt();
        let diff = [q.w - qt.w, q.x - qt.x, q.y - qt.y, q.z - qt.z].iter().fold(0.0f64, |m, v| m.max(v.abs())) / n;
        worst = worst.max(diff);
        assert!(diff <= 8.0 * f64::EPSILON, "{d:?}: {q:?} vs {qt:?}");
        let back = q.sandwich(0);
        assert!(close(back, d, 8.0 * f64::EPSILON * norm3(d)), "{d:?} -> {back:?}");
    }
    assert!(worst > 0.0, "the two sections were never compared on rounding-sensitive data");
    // The fallbacks: vertical, zero, beyond the normal range of the squares.
    for d in [[0.0, 0.0, 2.0], [-0.0, 0.0, -3.0], [0.0, 0.0, 0.0], [1e-160, 2e-160, 0.0], [1e150, -1e150, 3e150]] {
        assert_eq!(section(d), section_trig(d), "{d:?}");
    }
}
