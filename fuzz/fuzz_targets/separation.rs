//! Separation: spatial distance between two paths (`path_distance`), timed
//! separation of two vehicles (`timed_separation`) and clearance against a
//! moving obstacle (`moving_clearance`).
//!
//! Invariants, when the searches accept their input:
//! - distances finite and >= 0, attained by the reported points (which lie
//!   on the paths at the reported arc lengths / time), times in the horizon;
//! - a certified result is within `tol` of the minimum: at most the sampled
//!   minimum plus `tol` (plus 1e-8 of the scene's scale for round-off);
//! - `path_distance(a, b)` and `path_distance(b, a)` agree within `tol`.
#![no_main]

#[macro_use]
mod common;

use arbitrary::Arbitrary;
use common::{c, finite, sel, ShapeSpec, F, P, RANGE};
use libfuzzer_sys::fuzz_target;
use phfast_core::path::Path;
use phfast_core::separation::{moving_clearance, path_distance, timed_separation, Flight, Trajectory};
use phfast_core::{from_poses, Pose, C};

#[derive(Arbitrary, Debug)]
struct PathSpec {
    /// 2..=4 poses (x, y, heading); consecutive ones joined by `from_poses`.
    poses: Vec<[F; 3]>,
    k: Option<F>,
    sel: u8,
}

impl PathSpec {
    fn build(&self) -> Option<Path> {
        if self.poses.len() < 2 || self.poses.len() > 4 {
            return None;
        }
        let poses: Vec<Pose> = self.poses.iter().map(|p| Pose::new(p[0].0, p[1].0, p[2].0).ok()).collect::<Option<_>>()?;
        let segs = poses
            .windows(2)
            .map(|w| from_poses(&w[0], &w[1], self.k.map(|k| k.0), self.k.map(|k| k.0), sel(self.sel)).ok())
            .collect::<Option<Vec<_>>>()?;
        Path::new(segs).ok()
    }
}

#[derive(Arbitrary, Debug)]
struct Input {
    a: PathSpec,
    b: PathSpec,
    speed_a: F,
    speed_b: F,
    /// Start arc lengths as fractions of the path lengths.
    s0_a: P,
    s0_b: P,
    tol: F,
    obstacle: ShapeSpec,
    /// Way-points (time, offset) of the moving obstacle, 1..=4.
    traj: Vec<(F, [F; 2])>,
}

const BUDGET: usize = 4000;
const SAMPLES: usize = 128;

fn scale_of(p: &Path) -> f64 {
    p.segments().iter().flat_map(|c| c.control_points()).fold(0.0f64, |m, z| m.max(z.re.abs()).max(z.im.abs()))
}

fn samples(p: &Path) -> Vec<C> {
    let l = p.length();
    (0..=SAMPLES).map(|i| p.point_at_length(l * i as f64 / SAMPLES as f64)).collect()
}

fuzz_target!(|input: Input| {
    let (Some(a), Some(b)) = (input.a.build(), input.b.build()) else { return };
    let tol = input.tol.0;
    let scale = scale_of(&a).max(scale_of(&b));
    let round = 1e-8 * scale + 1e-300;
    let (sa, sb) = (samples(&a), samples(&b));
    for (p, z) in [(&a, &sa), (&b, &sb)] {
        check!(p.length().is_finite() && p.length() >= 0.0, "path length {}", p.length());
        check!(z.iter().all(|q| finite(*q)), "path samples not finite: {z:?}");
    }

    // Spatial separation.
    if let Ok(sep) = path_distance(&a, &b, tol, BUDGET) {
        let ctx = || format!("path_distance(tol {tol:e}) = {sep:?}");
        check!(sep.distance.is_finite() && sep.distance >= 0.0, "{}", ctx());
        check!(finite(sep.point_a) && finite(sep.point_b), "{}", ctx());
        check!(((sep.point_a - sep.point_b).norm() - sep.distance).abs() <= round, "points do not attain it: {}", ctx());
        check!(sep.s_a >= 0.0 && sep.s_a <= a.length() * (1.0 + 1e-9) + round, "s_a out of range: {}", ctx());
        check!(sep.s_b >= 0.0 && sep.s_b <= b.length() * (1.0 + 1e-9) + round, "s_b out of range: {}", ctx());
        check!((a.point_at_length(sep.s_a) - sep.point_a).norm() <= 1e-6 * scale + 1e-300, "point_a is not at s_a: {}", ctx());
        check!((b.point_at_length(sep.s_b) - sep.point_b).norm() <= 1e-6 * scale + 1e-300, "point_b is not at s_b: {}", ctx());
        let sampled = sa.iter().flat_map(|p| sb.iter().map(move |q| (p - q).norm())).fold(f64::INFINITY, f64::min);
        if sep.certified {
            check!(sep.distance <= sampled + tol + round, "certified distance {:e} > sampled {sampled:e} + tol: {}", sep.distance, ctx());
        }
        if let Ok(rev) = path_distance(&b, &a, tol, BUDGET) {
            if sep.certified && rev.certified {
                check!(
                    (rev.distance - sep.distance).abs() <= tol + round,
                    "asymmetric: {:e} vs {:e} (tol {tol:e})",
                    sep.distance,
                    rev.distance
                );
            }
        }
    }

    // Timed separation.
    let fa = Flight { path: &a, s0: input.s0_a.0 * a.length(), speed: input.speed_a.0 };
    let fb = Flight { path: &b, s0: input.s0_b.0 * b.length(), speed: input.speed_b.0 };
    if let Ok(ts) = timed_separation(fa, fb, tol, BUDGET) {
        let horizon = fa.remaining_time().min(fb.remaining_time());
        let ctx = || format!("timed_separation(tol {tol:e}) = {ts:?}, horizon {horizon:e}");
        check!(horizon >= 0.0, "{}", ctx());
        check!(ts.distance.is_finite() && ts.distance >= 0.0, "{}", ctx());
        check!(ts.time.is_finite() && ts.time >= 0.0 && ts.time <= horizon, "time out of range: {}", ctx());
        check!(((ts.point_a - ts.point_b).norm() - ts.distance).abs() <= round, "points do not attain it: {}", ctx());
        if horizon.is_finite() {
            let sampled = (0..=SAMPLES)
                .map(|i| {
                    let tau = horizon * i as f64 / SAMPLES as f64;
                    (fa.position(tau) - fb.position(tau)).norm()
                })
                .fold(f64::INFINITY, f64::min);
            check!(sampled.is_finite(), "sampled timed distance {sampled}: {}", ctx());
            if ts.certified {
                check!(ts.distance <= sampled + tol + round, "certified {:e} > sampled {sampled:e} + tol: {}", ts.distance, ctx());
            }
        }
    }

    // Moving obstacle.
    let Some(shape) = input.obstacle.build() else { return };
    if input.traj.is_empty() || input.traj.len() > 4 {
        return;
    }
    let Ok(traj) = Trajectory::new(input.traj.iter().map(|(t, p)| (t.0, c(*p))).collect()) else { return };
    if let Ok(mc) = moving_clearance(fa, &shape, &traj, tol, BUDGET) {
        let horizon = fa.remaining_time();
        let ctx = || format!("moving_clearance(tol {tol:e}) = {mc:?}, horizon {horizon:e}, shape {shape:?}, {traj:?}");
        // Distances overflow legitimately only in scenes beyond RANGE.
        let far = shape.scale().max(scale) > RANGE || input.traj.iter().any(|(_, p)| p[0].0.abs().max(p[1].0.abs()) > RANGE);
        check!(mc.distance >= 0.0 && (mc.distance.is_finite() || far), "{}", ctx());
        check!(mc.time.is_finite() && mc.time >= 0.0 && mc.time <= horizon, "time out of range: {}", ctx());
        check!(finite(mc.point), "{}", ctx());
        check!(mc.intersects == (mc.distance == 0.0), "intersects flag: {}", ctx());
        let g = |tau: f64| shape.distance_to_point(fa.position(tau) - traj.offset(tau));
        let at = g(mc.time);
        let big = round + 1e-8 * shape.scale();
        check!((at - mc.distance).abs() <= big || (far && at == mc.distance), "distance at the reported time is {at:e}: {}", ctx());
        if horizon.is_finite() {
            let sampled = (0..=SAMPLES).map(|i| g(horizon * i as f64 / SAMPLES as f64)).fold(f64::INFINITY, f64::min);
            if mc.certified {
                check!(mc.distance <= sampled + tol + big, "certified {:e} > sampled {sampled:e} + tol: {}", mc.distance, ctx());
            }
        }
    }
});
