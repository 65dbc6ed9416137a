//! Pairwise separation of a swarm of vehicles flying paths at constant
//! speeds from a common start: which pairs need the certified search of
//! [`crate::separation::timed_separation`], found without visiting pairs one
//! by one.
//!
//! Broad phase over space-time boxes: each vehicle's flight is cut at common
//! times `k dt` into windows; over a window the vehicle stays in the union of
//! the control-point boxes of the Bézier pieces (de Casteljau halvings of its
//! segments) whose arc-length range meets the window's (`speed * time`). Two
//! vehicles can come within `cutoff` only in a window where their boxes are
//! within `cutoff`, so a sweep over each window's boxes, sorted by their
//! lower x, lists every such pair (and only pairs close in space and time).
//! The window is about `cutoff` of flight long at the top speed, so a box is
//! a few cutoffs wide and the sweep meets only near neighbours.

use crate::geometry::Aabb;
use crate::path::Path;
use crate::C;

/// Windows at most (a long flight with a tiny cutoff gets wider windows),
/// and vehicle-windows at most (the boxes' memory: 40 bytes each).
const MAX_WINDOWS: usize = 2048;
const MAX_BOXES: usize = 1 << 22;
/// De Casteljau halvings at most per segment.
const MAX_LEVELS: u32 = 12;

/// A vehicle's space-time boxes: `boxes[k]` holds it over window `k`
/// (`None` once it has landed, or for windows it never reaches).
struct Windows {
    boxes: Vec<Option<Aabb>>,
}

fn union(a: Option<Aabb>, b: &Aabb) -> Option<Aabb> {
    Some(match a {
        None => *b,
        Some(a) => Aabb {
            min: C::new(a.min.re.min(b.min.re), a.min.im.min(b.min.im)),
            max: C::new(a.max.re.max(b.max.re), a.max.im.max(b.max.im)),
        },
    })
}

/// Halves a Bézier quintic's control polygon at t = 1/2.
fn split(cp: &[C; 6]) -> ([C; 6], [C; 6]) {
    let mut left = [C::new(0.0, 0.0); 6];
    let mut right = [C::new(0.0, 0.0); 6];
    let mut w = *cp;
    for r in 0..6 {
        left[r] = w[0];
        right[5 - r] = w[5 - r];
        for i in 0..5 - r {
            w[i] = (w[i] + w[i + 1]) * 0.5;
        }
    }
    (left, right)
}

/// The windows of one vehicle. Each segment is halved `levels` times
/// (pieces of about one window of flight); a piece's box goes to every
/// window its arc-length range meets, padded by `pad` (m) against the
/// rounding of arc lengths, and the box itself by `grow` (m) against the
/// rounding of the halvings.
fn windows(path: &Path, speed: f64, dt: f64, count: usize, grow: f64) -> Windows {
    let mut boxes = vec![None; count];
    let step = speed * dt; // arc length per window
    let pad = 1e-9 * path.length().max(step);
    for (i, seg) in path.segments().iter().enumerate() {
        let start = path.segment_start(i);
        let len = seg.length();
        let levels = ((len / step).max(1.0).log2().ceil() as u32 + 1).min(MAX_LEVELS);
        let pieces = 1usize << levels;
        // Breadth-first halvings: the pieces of the last level, in order.
        let mut cur = vec![seg.control_points()];
        for _ in 0..levels {
            cur = cur
                .iter()
                .flat_map(|cp| {
                    let (l, r) = split(cp);
                    [l, r]
                })
                .collect();
        }
        let mut s_end = start; // arc length at the piece's start (t = 0 exactly)
        for (p, cp) in cur.iter().enumerate() {
            let s_next = start + seg.arc_length((p + 1) as f64 / pieces as f64);
            let (s0, s1) = (s_end - pad, s_next + pad);
            s_end = s_next;
            let b = Aabb::of_points(cp).inflated(grow);
            let k0 = ((s0 / step).floor().max(0.0) as usize).min(count - 1);
            let k1 = ((s1 / step).floor().max(0.0) as usize).min(count - 1);
            for slot in &mut boxes[k0..=k1] {
                *slot = union(*slot, &b);
            }
        }
    }
    Windows { boxes }
}

/// Pairs `(i, j)`, `i < j`, sorted, of vehicles that may come within
/// `cutoff` (m) of each other at the same time; every pair whose closest
/// approach over the common flight time is at most `cutoff` is listed.
/// `speeds[i]` (m/s) is positive and finite, as the timed search requires.
pub fn candidate_pairs(paths: &[Path], speeds: &[f64], cutoff: f64) -> Vec<(usize, usize)> {
    let n = paths.len();
    if n < 2 {
        return Vec::new();
    }
    let flight = |i: usize| paths[i].length() / speeds[i];
    let horizon = (0..n).map(flight).fold(0.0, f64::max);
    let top = speeds.iter().fold(0.0f64, |m, v| m.max(*v));
    let scale = paths.iter().map(|p| p.length() + p.segments()[0].p0.norm()).fold(1.0, f64::max);
    // A window of about one cutoff of flight at the top speed (and at most
    // MAX_WINDOWS of them); pieces a window long.
    let windows_max = MAX_WINDOWS.min(MAX_BOXES / n).max(1);
    let dt = (cutoff.max(1e-6 * scale) / top).max(horizon / windows_max as f64);
    let count = if horizon > 0.0 { (horizon / dt).floor() as usize + 2 } else { 1 };
    let grow = 1e-12 * scale;
    let all: Vec<Windows> =
        crate::batch::map_indexed_with(n, 16, 4, |i| windows(&paths[i], speeds[i], dt, count, grow));
    // Space-time boxes closer than this are candidates (the box distance's
    // rounding and the growth above are far below it).
    let reach = cutoff * (1.0 + 1e-12) + 4.0 * grow;
    let mut pairs: Vec<(usize, usize)> = Vec::new();
    let mut active: Vec<(Aabb, usize)> = Vec::with_capacity(n);
    for k in 0..count {
        active.clear();
        active.extend((0..n).filter_map(|i| all[i].boxes[k].map(|b| (b, i))));
        active.sort_unstable_by(|a, b| a.0.min.re.total_cmp(&b.0.min.re).then(a.1.cmp(&b.1)));
        for (x, &(a, i)) in active.iter().enumerate() {
            for &(b, j) in &active[x + 1..] {
                if b.min.re > a.max.re + reach {
                    break; // sorted by lower x: no later box is within reach
                }
                if a.distance(&b) <= reach {
                    pairs.push((i.min(j), i.max(j)));
                }
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hermite::{from_poses, Pose, Select};
    use crate::separation::{timed_separation, Flight};

    fn path(a: (f64, f64, f64), b: (f64, f64, f64)) -> Path {
        let (s, g) = (Pose::new(a.0, a.1, a.2).unwrap(), Pose::new(b.0, b.1, b.2).unwrap());
        Path::new(vec![from_poses(&s, &g, None, None, Select::Rotation).unwrap()]).unwrap()
    }

    #[test]
    fn every_pair_within_the_cutoff_is_a_candidate() {
        // Crossing lanes at mixed speeds: some pairs meet, some cross the
        // same place at different times, some are far apart.
        let mut paths = Vec::new();
        let mut speeds = Vec::new();
        for i in 0..14 {
            let f = i as f64;
            let (y0, y1) = (3.0 * f, 40.0 - 2.5 * f);
            paths.push(path((0.0, y0, 0.1 * (f - 7.0)), (60.0 + f, y1, -0.05 * f)));
            speeds.push(5.0 + 1.3 * (i % 5) as f64);
        }
        let cutoff = 4.0;
        let cand = candidate_pairs(&paths, &speeds, cutoff);
        let mut near = 0;
        let mut pruned_close_in_space = 0;
        for i in 0..paths.len() {
            for j in i + 1..paths.len() {
                let fa = Flight { path: &paths[i], s0: 0.0, speed: speeds[i] };
                let fb = Flight { path: &paths[j], s0: 0.0, speed: speeds[j] };
                let d = timed_separation(fa, fb, 1e-9, 2_000_000).unwrap().distance;
                let listed = cand.binary_search(&(i, j)).is_ok();
                if d <= cutoff {
                    near += 1;
                    assert!(listed, "pair ({i}, {j}) at {d} m not listed");
                }
                if !listed && paths[i].control_box().distance(&paths[j].control_box()) <= cutoff {
                    pruned_close_in_space += 1;
                }
            }
        }
        assert!(near >= 3, "{near}");
        // The point of the space-time boxes: pairs close in space only.
        assert!(pruned_close_in_space >= 10, "{pruned_close_in_space}");
        assert!(cand.windows(2).all(|w| w[0] < w[1]));
    }
}
