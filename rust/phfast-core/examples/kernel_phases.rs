//! Where the batch kernel's time goes, phase by phase, on one thread.
//!
//! Run: `cargo run --release -p phfast-core --example kernel_phases [N]`
//! (or under `valgrind --tool=callgrind` for instruction counts).
//! Data: the criterion benchmark's pseudo-random pose pairs.

use phfast_core::batch::{self, Magnitudes};
use phfast_core::hermite::{self, Select};
use phfast_core::kernel;
use phfast_core::Pose;
use std::hint::black_box;
use std::time::Instant;

fn next(s: &mut u64) -> f64 {
    *s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *s;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(200_000);
    let mut s = 42u64;
    let tau = std::f64::consts::TAU;
    let pose = |s: &mut u64| {
        Pose::new(-100.0 + 200.0 * next(s), -100.0 + 200.0 * next(s), -tau + 2.0 * tau * next(s)).unwrap()
    };
    let starts: Vec<Pose> = (0..n).map(|_| pose(&mut s)).collect();
    let goals: Vec<Pose> = (0..n).map(|_| pose(&mut s)).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    pool.install(|| {
        let ns = |t: Instant| t.elapsed().as_nanos() as f64 / n as f64;
        let t = Instant::now();
        let all: Vec<_> =
            (0..n).map(|i| hermite::from_poses_all(&starts[i], &goals[i], None, None).unwrap()).collect();
        let t_all = ns(t);
        let t = Instant::now();
        let idx: Vec<usize> = all.iter().map(|a| hermite::select_index(a, Select::Rotation)).collect();
        let t_sel = ns(t);
        black_box(&idx);
        let t = Instant::now();
        let cs = batch::poses_batch(&starts, &goals, Magnitudes::Chord, Magnitudes::Chord, Select::Rotation).unwrap();
        let t_batch = ns(t);
        let t = Instant::now();
        black_box(batch::lengths(&cs));
        let t_len = ns(t);
        let t = Instant::now();
        black_box(batch::max_curvatures(&cs));
        let t_k = ns(t);
        let t = Instant::now();
        let mut out_c = vec![cs[0]; n];
        let (mut l, mut k, mut kp) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let out = kernel::MetricsOut { curves: &mut out_c, lengths: &mut l, max_curvatures: &mut k, max_curvature_params: &mut kp };
        kernel::poses_metrics_rows(&starts, &goals, Magnitudes::Chord, Magnitudes::Chord, Select::Rotation, 0..n, out).unwrap();
        let t_fused = ns(t);
        assert_eq!(out_c, cs);
        let t = Instant::now();
        let rot: Vec<f64> = all.iter().map(|a| a[0].turning().1 + a[1].turning().1 + a[2].turning().1 + a[3].turning().1).collect();
        let t_turn = ns(t);
        black_box(&rot);
        let t = Instant::now();
        let reg: usize = all.iter().map(|a| a.iter().filter(|c| c.is_regular()).count()).sum();
        let t_reg = ns(t);
        black_box(reg);
        println!(
            "per curve (ns): hermite_all {t_all:.0}, select {t_sel:.0}, poses_batch {t_batch:.0}, \
             lengths {t_len:.0}, max_curvatures {t_k:.0}, total {:.0}; 4x turning {t_turn:.0}, 4x is_regular {t_reg:.0}; fused {t_fused:.0}",
            t_batch + t_len + t_k
        );
    });
}
