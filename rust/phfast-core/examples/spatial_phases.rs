//! Instruction budget of the spatial batch row, phase by phase (run under
//! `valgrind --tool=callgrind`, one phase count per run):
//! `cargo run --release -p phfast-core --example spatial_phases -- PHASE N`,
//! PHASE 0 = poses only, 1 = + from_poses3, 2 = + Shape::new, 3 = + length,
//! 4 = + max curvature, 5 = + max torsion.

use phfast_core::spatial::{from_poses3, Angles, Pose3, Shape};
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let phase: u32 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(5);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(100);
    let mut s = 12345u64;
    let mut r = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64) / ((1u64 << 53) as f64) * 2.0 - 1.0
    };
    let mut acc = 0.0;
    for _ in 0..n {
        let a = Pose3::new(r() * 50.0, r() * 50.0, r() * 20.0, r() * 3.2, r() * 0.9).unwrap();
        let b = Pose3::new(r() * 50.0, r() * 50.0, r() * 20.0, r() * 3.2, r() * 0.9).unwrap();
        let (a, b) = (black_box(a), black_box(b));
        if phase == 0 {
            acc += a.x + b.x;
            continue;
        }
        let Ok((c, _)) = from_poses3(&a, &b, None, None, Angles::Cubic) else { continue };
        let c = black_box(c);
        if phase == 1 {
            acc += c.a[0].w;
            continue;
        }
        let sh = black_box(Shape::new(&c));
        if phase >= 3 {
            acc += c.length();
        }
        if phase >= 4 {
            acc += sh.max_curvature().0;
        }
        if phase >= 5 {
            acc += sh.max_torsion().0;
        }
        acc += sh.k2;
    }
    println!("{acc}");
}
