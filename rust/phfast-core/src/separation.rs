//! Separation between paths: in space, and in time between vehicles flying
//! them at constant speeds; clearance against moving obstacles in time.
//!
//! All three are certified branch-and-bound searches: every pruned region
//! has a lower bound above the best distance found minus `tol`, so the
//! returned distance (attained by an actual pair of points) is within `tol`
//! of the true minimum.
//! - In space, a sub-curve lies in the convex hull of its Bézier control
//!   points, hence in a strip around its chord as wide as the farthest
//!   control point; the bound of a pair of sub-curves is the distance between
//!   their chords less both half-widths. (Plain arithmetic on purpose: a
//!   convex-hull routine with tolerances may shave the thin hulls of small
//!   pieces and break the bound.)
//! - In time, `f(tau) = |pa(tau) - pb(tau)|^2` has `|f''| <= 2 (V^2 + D A)`
//!   with `A = va^2 kappa_a + vb^2 kappa_b` (at constant speed the
//!   acceleration is `v^2 kappa`), `D` the distance bound and `V` the
//!   relative speed bound on the interval (the relative speed at an end plus
//!   `A h`, at most `va + vb`), so on an interval of length `h`,
//!   `f >= min(f(a), f(b)) - |f''| h^2 / 8`. The local `V` keeps flat cases
//!   (parallel vehicles at equal speeds) from needing tiny intervals.
//! - Against a moving obstacle the distance is Lipschitz with constant
//!   `v + v_obstacle`, giving the Piyavskii bound `(g(a) + g(b) - L h) / 2`.

use crate::error::{invalid, PhResult};
use crate::geometry::Shape;
use crate::geometry::{point_segment, segments_intersect};
use crate::path::Path;
use crate::C;
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// Closest approach in space between two paths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Separation {
    pub distance: f64,
    /// Arc lengths (m) along each path where it is reached.
    pub s_a: f64,
    pub s_b: f64,
    pub point_a: C,
    pub point_b: C,
    /// False if the node budget ran out before `tol` was met.
    pub certified: bool,
}

/// Closest approach in time between two vehicles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimedSeparation {
    pub distance: f64,
    /// Time (s) of closest approach, from the common start.
    pub time: f64,
    pub point_a: C,
    pub point_b: C,
    pub certified: bool,
}

/// The speeds the timed searches accept (m/s): beyond them the flight
/// times (length / speed) leave the range where the time bounds are sharp.
pub const MIN_SPEED: f64 = 1e-6;
pub const MAX_SPEED: f64 = 1e6;

/// A vehicle flying a path at constant speed: it is at arc length
/// `s0 + speed * tau` at time `tau` (clamped to the path's end).
#[derive(Debug, Clone, Copy)]
pub struct Flight<'a> {
    pub path: &'a Path,
    pub s0: f64,
    pub speed: f64,
}

impl Flight<'_> {
    pub fn position(&self, tau: f64) -> C {
        self.path.point_at_length(self.s0 + self.speed * tau)
    }
    /// Position and velocity (m/s) at time `tau`.
    pub fn state(&self, tau: f64) -> (C, C) {
        let s = self.s0 + self.speed * tau;
        let l = self.path.locate(s);
        let c = &self.path.segments()[l.segment];
        (c.point(l.t), c.tangent(l.t) * self.speed)
    }
    /// Time left until the end of the path (s).
    pub fn remaining_time(&self) -> f64 {
        ((self.path.length() - self.s0) / self.speed).max(0.0)
    }
    fn check(&self, name: &str) -> PhResult<()> {
        if !(self.speed.is_finite() && (MIN_SPEED..=MAX_SPEED).contains(&self.speed)) {
            return invalid(format!("{name} speed must lie in [{MIN_SPEED:e}, {MAX_SPEED:e}] m/s, got {}", self.speed));
        }
        if !(self.s0.is_finite() && self.s0 >= 0.0 && self.s0 <= self.path.length()) {
            return invalid(format!(
                "{name} start arc length must lie in [0, {}], got {}",
                self.path.length(),
                self.s0
            ));
        }
        Ok(())
    }
}

/// Min-heap entry: (lower bound, payload index).
#[derive(PartialEq)]
struct Entry(f64, usize);
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0) // reversed: smallest bound first
    }
}

/// A piece of a path segment as a Bézier curve.
#[derive(Clone)]
struct Piece {
    segment: usize,
    t0: f64,
    t1: f64,
    cp: [C; 6],
}

impl Piece {
    fn split(&self) -> (Piece, Piece) {
        let mut left = [C::new(0.0, 0.0); 6];
        let mut right = [C::new(0.0, 0.0); 6];
        let mut w = self.cp;
        for r in 0..6 {
            left[r] = w[0];
            right[5 - r] = w[5 - r];
            for i in 0..5 - r {
                w[i] = (w[i] + w[i + 1]) * 0.5;
            }
        }
        let m = 0.5 * (self.t0 + self.t1);
        (
            Piece { segment: self.segment, t0: self.t0, t1: m, cp: left },
            Piece { segment: self.segment, t0: m, t1: self.t1, cp: right },
        )
    }
    fn extent(&self) -> f64 {
        self.cp.iter().map(|p| (p - self.cp[0]).norm()).fold(0.0, f64::max)
    }
    /// The chord `(P0, P5)` and the half-width of a strip around it that
    /// holds every control point (hence the whole piece).
    fn strip(&self) -> (C, C, f64) {
        let (a, b) = (self.cp[0], self.cp[5]);
        let w = self.cp[1..5].iter().map(|&p| point_segment(p, a, b).0).fold(0.0, f64::max);
        (a, b, w)
    }
}

/// Lower bound on the distance between two pieces: chord-to-chord distance
/// less both strip half-widths (robust arithmetic; tightens as h^2).
fn piece_bound(a: &Piece, b: &Piece) -> f64 {
    let (a0, a1, wa) = a.strip();
    let (b0, b1, wb) = b.strip();
    (segment_distance(a0, a1, b0, b1) - wa - wb).max(0.0)
}

fn segment_distance(a: C, b: C, c: C, d: C) -> f64 {
    if segments_intersect(a, b, c, d) {
        return 0.0;
    }
    point_segment(a, c, d).0.min(point_segment(b, c, d).0).min(point_segment(c, a, b).0).min(point_segment(d, a, b).0)
}

/// Minimum distance in space between two paths, within `tol` (m).
pub fn path_distance(a: &Path, b: &Path, tol: f64, max_nodes: usize) -> PhResult<Separation> {
    if !(tol.is_finite() && tol > 0.0) {
        return invalid(format!("tol must be finite and > 0, got {tol}"));
    }
    let pieces = |p: &Path| -> Vec<Piece> {
        p.segments()
            .iter()
            .enumerate()
            .map(|(i, c)| Piece { segment: i, t0: 0.0, t1: 1.0, cp: c.control_points() })
            .collect()
    };
    let mut store: Vec<(Piece, Piece)> = Vec::new();
    let mut heap = BinaryHeap::new();
    let mut best = (f64::INFINITY, (0usize, 0.0), (0usize, 0.0), C::new(0.0, 0.0), C::new(0.0, 0.0));
    let update = |pa: &Piece, pb: &Piece, best: &mut (f64, (usize, f64), (usize, f64), C, C)| {
        for (ia, ta) in [(0, pa.t0), (5, pa.t1)] {
            for (ib, tb) in [(0, pb.t0), (5, pb.t1)] {
                let d = (pa.cp[ia] - pb.cp[ib]).norm();
                if d < best.0 {
                    *best = (d, (pa.segment, ta), (pb.segment, tb), pa.cp[ia], pb.cp[ib]);
                }
            }
        }
    };
    for pa in pieces(a) {
        for pb in pieces(b) {
            update(&pa, &pb, &mut best);
            let lb = piece_bound(&pa, &pb);
            heap.push(Entry(lb, store.len()));
            store.push((pa.clone(), pb));
        }
    }
    let mut certified = true;
    let mut nodes = 0;
    while let Some(Entry(lb, idx)) = heap.pop() {
        if lb >= best.0 - tol {
            break;
        }
        nodes += 1;
        if nodes > max_nodes {
            certified = false;
            break;
        }
        let (pa, pb) = store[idx].clone();
        // Split the piece with the larger extent (both when similar).
        let (ea, eb) = (pa.extent(), pb.extent());
        let lefts: Vec<Piece> = if ea >= 0.5 * eb {
            let (l, r) = pa.split();
            vec![l, r]
        } else {
            vec![pa.clone()]
        };
        let rights: Vec<Piece> = if eb >= 0.5 * ea {
            let (l, r) = pb.split();
            vec![l, r]
        } else {
            vec![pb.clone()]
        };
        for x in &lefts {
            for y in &rights {
                update(x, y, &mut best);
                let lb = piece_bound(x, y);
                if lb < best.0 - tol {
                    heap.push(Entry(lb, store.len()));
                    store.push((x.clone(), y.clone()));
                }
            }
        }
    }
    let (d, (sa, ta), (sb, tb), pa, pb) = best;
    Ok(Separation {
        distance: d,
        s_a: a.segment_start(sa) + a.segments()[sa].arc_length(ta),
        s_b: b.segment_start(sb) + b.segments()[sb].arc_length(tb),
        point_a: pa,
        point_b: pb,
        certified,
    })
}

/// Minimum distance between two vehicles over their common flight time
/// `[0, min(remaining times)]`, within `tol` (m).
pub fn timed_separation(a: Flight, b: Flight, tol: f64, max_evals: usize) -> PhResult<TimedSeparation> {
    timed_separation_with(a, b, tol, max_evals, a.path.max_curvature().0, b.path.max_curvature().0)
}

/// [`timed_separation`] given each path's maximum curvature (1/m, as
/// `Path::max_curvature().0`): a swarm computes it once per path, not per
/// pair. The same arithmetic, so the same bits.
pub fn timed_separation_with(
    a: Flight,
    b: Flight,
    tol: f64,
    max_evals: usize,
    kappa_a: f64,
    kappa_b: f64,
) -> PhResult<TimedSeparation> {
    a.check("first vehicle")?;
    b.check("second vehicle")?;
    if !(tol.is_finite() && tol > 0.0) {
        return invalid(format!("tol must be finite and > 0, got {tol}"));
    }
    let horizon = a.remaining_time().min(b.remaining_time());
    let v = a.speed + b.speed;
    let acc = a.speed * a.speed * kappa_a + b.speed * b.speed * kappa_b;
    // f = |pa - pb|^2 and |d/dtau (pa - pb)| at a time.
    let f = |tau: f64| {
        let (pa, va) = a.state(tau);
        let (pb, vb) = b.state(tau);
        ((pa - pb).norm_sqr(), (va - vb).norm())
    };
    let (f0, g0) = f(0.0);
    let mut best = (f0, 0.0);
    if horizon == 0.0 {
        return Ok(finish(&a, &b, best, true));
    }
    // Lower bound of f on [ta, tb]: f'' = 2 (|D'|^2 + D.D'') with |D'| at most
    // the relative speed at an end plus the relative acceleration bound times
    // h (and never more than va + vb), |D''| <= acc, |D| <= dmax.
    let bound = |ta: f64, tb: f64, fa: f64, fb: f64, ga: f64, gb: f64| {
        let h = tb - ta;
        let dmax = fa.max(fb).sqrt() + 0.5 * v * h;
        let vloc = (ga.min(gb) + acc * h).min(v);
        let m2 = 2.0 * (vloc * vloc + dmax * acc);
        fa.min(fb) - m2 * h * h / 8.0
    };
    type Iv = (f64, f64, f64, f64, f64, f64);
    let mut store: Vec<Iv> = Vec::new();
    let mut heap = BinaryHeap::new();
    let n0 = 64;
    let mut prev = (0.0, f0, g0);
    for k in 1..=n0 {
        let tau = horizon * k as f64 / n0 as f64;
        let (ft, gt) = f(tau);
        if ft < best.0 {
            best = (ft, tau);
        }
        heap.push(Entry(bound(prev.0, tau, prev.1, ft, prev.2, gt), store.len()));
        store.push((prev.0, tau, prev.1, ft, prev.2, gt));
        prev = (tau, ft, gt);
    }
    let mut evals = n0;
    let mut certified = true;
    while let Some(Entry(lb, idx)) = heap.pop() {
        // Compare in distance: sqrt(lb) >= sqrt(best) - tol.
        let dbest = best.0.sqrt();
        if lb.max(0.0).sqrt() >= dbest - tol {
            break;
        }
        if evals >= max_evals {
            certified = false;
            break;
        }
        let (ta, tb, fa, fb, ga, gb) = store[idx];
        let tm = 0.5 * (ta + tb);
        if !(tm > ta && tm < tb) {
            continue;
        }
        let (fm, gm) = f(tm);
        evals += 1;
        if fm < best.0 {
            best = (fm, tm);
        }
        for iv in [(ta, tm, fa, fm, ga, gm), (tm, tb, fm, fb, gm, gb)] {
            let lb = bound(iv.0, iv.1, iv.2, iv.3, iv.4, iv.5);
            if lb.max(0.0).sqrt() < best.0.sqrt() - tol {
                heap.push(Entry(lb, store.len()));
                store.push(iv);
            }
        }
    }
    Ok(finish(&a, &b, best, certified))
}

fn finish(a: &Flight, b: &Flight, best: (f64, f64), certified: bool) -> TimedSeparation {
    let (pa, pb) = (a.position(best.1), b.position(best.1));
    TimedSeparation { distance: (pa - pb).norm(), time: best.1, point_a: pa, point_b: pb, certified }
}

/// A piecewise-linear timed trajectory of translations `(time, offset)`,
/// times increasing; constant before the first and after the last.
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    knots: Vec<(f64, C)>,
}

impl Trajectory {
    pub fn new(knots: Vec<(f64, C)>) -> PhResult<Trajectory> {
        if knots.is_empty() {
            return invalid("a trajectory needs at least one (time, position) way-point");
        }
        for (i, (t, p)) in knots.iter().enumerate() {
            if !(t.is_finite() && p.re.is_finite() && p.im.is_finite()) {
                return invalid(format!("trajectory way-point {i} must be finite"));
            }
            if i > 0 && !(*t > knots[i - 1].0) {
                return invalid(format!("trajectory times must increase strictly (way-point {i})"));
            }
        }
        Ok(Trajectory { knots })
    }
    /// Constant velocity `velocity` (m/s) from offset 0 at time 0.
    pub fn constant_velocity(velocity: C, horizon: f64) -> PhResult<Trajectory> {
        Trajectory::new(vec![(0.0, C::new(0.0, 0.0)), (horizon.max(1e-9), velocity * horizon.max(1e-9))])
    }
    pub fn offset(&self, tau: f64) -> C {
        let k = &self.knots;
        if tau <= k[0].0 {
            return k[0].1;
        }
        for w in k.windows(2) {
            if tau <= w[1].0 {
                let u = (tau - w[0].0) / (w[1].0 - w[0].0);
                return w[0].1 + (w[1].1 - w[0].1) * u;
            }
        }
        k[k.len() - 1].1
    }
    pub fn max_speed(&self) -> f64 {
        self.knots.windows(2).map(|w| (w[1].1 - w[0].1).norm() / (w[1].0 - w[0].0)).fold(0.0, f64::max)
    }
}

/// Closest approach between a vehicle and a moving obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingClearance {
    pub distance: f64,
    pub time: f64,
    pub point: C,
    pub intersects: bool,
    pub certified: bool,
}

/// Minimum over the flight `[0, remaining time]` of the distance between
/// the vehicle and `shape` moved by `traj.offset(tau)`, within `tol` (m).
pub fn moving_clearance(
    fl: Flight,
    shape: &Shape,
    traj: &Trajectory,
    tol: f64,
    max_evals: usize,
) -> PhResult<MovingClearance> {
    fl.check("vehicle")?;
    if !(tol.is_finite() && tol > 0.0) {
        return invalid(format!("tol must be finite and > 0, got {tol}"));
    }
    let horizon = fl.remaining_time();
    let lip = fl.speed + traj.max_speed();
    let g = |tau: f64| shape.distance_to_point(fl.position(tau) - traj.offset(tau));
    let mut best = (g(0.0), 0.0);
    let mut store: Vec<(f64, f64, f64, f64)> = Vec::new();
    let mut heap = BinaryHeap::new();
    let bound = |ta: f64, tb: f64, ga: f64, gb: f64| (0.5 * (ga + gb - lip * (tb - ta))).max(0.0);
    let n0 = 128;
    let mut prev = (0.0, best.0);
    // Knot times of the trajectory are natural breakpoints.
    let mut times: Vec<f64> = (1..=n0).map(|k| horizon * k as f64 / n0 as f64).collect();
    times.extend(traj.knots.iter().map(|k| k.0).filter(|t| *t > 0.0 && *t < horizon));
    times.sort_by(|a, b| a.total_cmp(b));
    for &tau in &times {
        let gt = g(tau);
        if gt < best.0 {
            best = (gt, tau);
        }
        heap.push(Entry(bound(prev.0, tau, prev.1, gt), store.len()));
        store.push((prev.0, tau, prev.1, gt));
        prev = (tau, gt);
    }
    let mut evals = times.len();
    let mut certified = true;
    while let Some(Entry(lb, idx)) = heap.pop() {
        if best.0 == 0.0 || lb >= best.0 - tol {
            break;
        }
        if evals >= max_evals {
            certified = false;
            break;
        }
        let (ta, tb, ga, gb) = store[idx];
        let tm = 0.5 * (ta + tb);
        if !(tm > ta && tm < tb) {
            continue;
        }
        let gm = g(tm);
        evals += 1;
        if gm < best.0 {
            best = (gm, tm);
        }
        for (x, y, gx, gy) in [(ta, tm, ga, gm), (tm, tb, gm, gb)] {
            let lb = bound(x, y, gx, gy);
            if lb < best.0 - tol {
                heap.push(Entry(lb, store.len()));
                store.push((x, y, gx, gy));
            }
        }
    }
    let p = fl.position(best.1);
    Ok(MovingClearance { distance: best.0, time: best.1, point: p, intersects: best.0 == 0.0, certified })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hermite::{from_poses, Pose, Select};

    fn path(a: (f64, f64, f64), b: (f64, f64, f64)) -> Path {
        let (s, g) = (Pose::new(a.0, a.1, a.2).unwrap(), Pose::new(b.0, b.1, b.2).unwrap());
        Path::new(vec![from_poses(&s, &g, None, None, Select::Rotation).unwrap()]).unwrap()
    }

    #[test]
    fn spatial_distance_matches_brute_force() {
        let a = path((0.0, 0.0, 0.3), (10.0, 2.0, -0.2));
        let b = path((0.0, 5.0, -0.4), (10.0, 4.0, 0.5));
        let sep = path_distance(&a, &b, 1e-9, 100_000).unwrap();
        assert!(sep.certified);
        let n = 2000;
        let pa: Vec<C> = (0..=n).map(|i| a.point_at_length(a.length() * i as f64 / n as f64)).collect();
        let pb: Vec<C> = (0..=n).map(|i| b.point_at_length(b.length() * i as f64 / n as f64)).collect();
        let mut brute = f64::INFINITY;
        for x in &pa {
            for y in &pb {
                brute = brute.min((x - y).norm());
            }
        }
        assert!(sep.distance <= brute + 1e-12, "{} vs {}", sep.distance, brute);
        assert!(sep.distance >= brute - 1e-3, "{} vs {}", sep.distance, brute);
        assert!(((sep.point_a - sep.point_b).norm() - sep.distance).abs() < 1e-12);
        // Crossing paths have distance ~0.
        let c = path((0.0, 5.0, -0.6), (10.0, -2.0, -0.6));
        let x = path_distance(&a, &c, 1e-9, 100_000).unwrap();
        assert!(x.distance < 1e-8, "{x:?}");
    }

    #[test]
    fn timed_separation_matches_dense_sampling() {
        let a = path((0.0, 0.0, 0.0), (10.0, 0.0, 0.0));
        let b = path((10.0, 1.0, std::f64::consts::PI), (0.0, 1.0, std::f64::consts::PI));
        let fa = Flight { path: &a, s0: 0.0, speed: 1.0 };
        let fb = Flight { path: &b, s0: 0.0, speed: 1.0 };
        let sep = timed_separation(fa, fb, 1e-9, 1_000_000).unwrap();
        assert!(sep.certified);
        assert!((sep.distance - 1.0).abs() < 1e-9, "{sep:?}");
        assert!((sep.time - 5.0).abs() < 1e-3);
        // Random-ish curved pair against dense sampling.
        let c = path((0.0, 0.0, 0.5), (20.0, 3.0, -0.5));
        let d = path((0.0, 6.0, -0.5), (20.0, 2.0, 0.3));
        let (fc, fd) = (Flight { path: &c, s0: 0.0, speed: 2.0 }, Flight { path: &d, s0: 0.0, speed: 2.2 });
        let sep = timed_separation(fc, fd, 1e-9, 1_000_000).unwrap();
        let horizon = fc.remaining_time().min(fd.remaining_time());
        let dense = (0..=100_000)
            .map(|i| {
                let t = horizon * i as f64 / 100_000.0;
                (fc.position(t) - fd.position(t)).norm()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(sep.distance <= dense + 1e-12 && sep.distance >= dense - 1e-6, "{} vs {}", sep.distance, dense);
    }

    #[test]
    fn moving_obstacle_clearance() {
        let a = path((0.0, 0.0, 0.0), (20.0, 0.0, 0.0));
        let fl = Flight { path: &a, s0: 0.0, speed: 2.0 };
        // A disk crossing the x axis at x = 10 at t = 5 s (when the vehicle is there).
        let disk = Shape::circle(C::new(10.0, -10.0), 1.0).unwrap();
        let traj = Trajectory::constant_velocity(C::new(0.0, 2.0), 10.0).unwrap();
        let m = moving_clearance(fl, &disk, &traj, 1e-6, 1_000_000).unwrap();
        assert!(m.intersects, "{m:?}");
        // Later by 2 s: it passes behind the vehicle.
        let traj2 = Trajectory::new(vec![(0.0, C::new(0.0, -4.0)), (10.0, C::new(0.0, 16.0))]).unwrap();
        let m2 = moving_clearance(fl, &disk, &traj2, 1e-6, 1_000_000).unwrap();
        let dense = (0..=200_000)
            .map(|i| {
                let t = 10.0 * i as f64 / 200_000.0;
                disk.distance_to_point(fl.position(t) - traj2.offset(t))
            })
            .fold(f64::INFINITY, f64::min);
        assert!(!m2.intersects);
        assert!(m2.distance <= dense + 1e-12 && m2.distance >= dense - 1e-5, "{} vs {}", m2.distance, dense);
    }
}
