//! Criterion benchmarks of the clearance and separation queries of phfast-core.
//!
//! Run: `cd rust/phfast-core && cargo bench --bench clearance` (about 35 s
//! on 2 cores after compiling; add `-- --quick` for a faster, rougher pass).
//!
//! - `clearance_single/*`: exact clearance of one curve from one obstacle on
//!   the calling thread, a circle and a regular 8-gon, each placed far from
//!   the curve, near it (within 0.3 m, not touching) and crossing it. The
//!   three cases take different code paths (crossing: early exit on the
//!   first boundary crossing; far: most polygon features pruned by bounds).
//! - `clearance_batch/*`: `batch::clearance_matrix` of 100 000 curves x 10
//!   obstacles and `batch::min_clearance` of 10 000 curves x 1 000 obstacles,
//!   without and with a 2 m cutoff (rayon above a curves x obstacles work
//!   estimate; throughput is per curve-obstacle pair).
//! - `separation/timed_separation`: two vehicles on single-segment paths,
//!   certified to 1e-9 of the scene size (the Python default).
//!
//! Data: deterministic pseudo-random "local planner" curves: start uniform in
//! the scene, heading uniform, chord 5-30 m in a direction within 1 rad of the
//! heading, goal heading within 1.5 rad of the start heading, chord-length
//! tangents. Obstacles: alternately circles (radius 2-6 m) and regular 8-gons
//! (circumradius 2-6 m, random rotation).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput};
use phfast_core::batch::{self, Magnitudes};
use phfast_core::clearance::clearance;
use phfast_core::geometry::Shape;
use phfast_core::path::Path;
use phfast_core::separation::{timed_separation, Flight};
use phfast_core::{from_poses, PlanarPH, Pose, Select, C};
use std::f64::consts::{PI, TAU};
use std::hint::black_box;
use std::time::Duration;

/// SplitMix64: small deterministic generator (no extra dependency).
struct Rng(u64);

impl Rng {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// A regular 8-gon of circumradius `r` around `c`, rotated by `phase`.
fn octagon(c: C, r: f64, phase: f64) -> Shape {
    Shape::polygon((0..8).map(|k| c + C::from_polar(r, phase + k as f64 * PI / 4.0)).collect()).unwrap()
}

/// `n` local-planner curves with starts in `[0, extent]^2`.
fn curves(n: usize, extent: f64, seed: u64) -> Vec<PlanarPH> {
    let mut rng = Rng(seed);
    let mut starts = Vec::with_capacity(n);
    let mut goals = Vec::with_capacity(n);
    for _ in 0..n {
        let (x, y, h) = (rng.uniform(0.0, extent), rng.uniform(0.0, extent), rng.uniform(-PI, PI));
        let (chord, dir, dh) = (rng.uniform(5.0, 30.0), h + rng.uniform(-1.0, 1.0), rng.uniform(-1.5, 1.5));
        starts.push(Pose::new(x, y, h).unwrap());
        goals.push(Pose::new(x + chord * dir.cos(), y + chord * dir.sin(), h + dh).unwrap());
    }
    batch::poses_batch(&starts, &goals, Magnitudes::Chord, Magnitudes::Chord, Select::Rotation).unwrap()
}

/// `k` obstacles on a jittered grid over `[0, extent]^2`, circles and 8-gons alternately.
fn obstacles(k: usize, extent: f64, seed: u64) -> Vec<Shape> {
    let mut rng = Rng(seed);
    let side = (k as f64).sqrt().ceil() as usize;
    let cell = extent / side as f64;
    (0..k)
        .map(|i| {
            let (gx, gy) = ((i % side) as f64, (i / side) as f64);
            let c = C::new((gx + rng.uniform(0.25, 0.75)) * cell, (gy + rng.uniform(0.25, 0.75)) * cell);
            let r = rng.uniform(2.0, 6.0);
            if i % 2 == 0 {
                Shape::circle(c, r).unwrap()
            } else {
                octagon(c, r, rng.uniform(0.0, TAU))
            }
        })
        .collect()
}

fn group<'a>(c: &'a mut Criterion, name: &str) -> criterion::BenchmarkGroup<'a, criterion::measurement::WallTime> {
    let mut g = c.benchmark_group(name);
    g.sample_size(20).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_millis(1000));
    g
}

/// The curve of `core.rs`'s single benchmarks: (0, 0, 0.3 rad) to (10, 4, -0.8 rad).
fn single_curve() -> PlanarPH {
    from_poses(&Pose::new(0.0, 0.0, 0.3).unwrap(), &Pose::new(10.0, 4.0, -0.8).unwrap(), None, None, Select::Rotation)
        .unwrap()
}

fn bench_single(c: &mut Criterion) {
    let curve = single_curve();
    // The curve point at t = 0.5 and its left normal place the "near" and
    // "crossing" obstacles relative to the curve itself.
    let (mid, n) = (curve.point(0.5), curve.normal(0.5));
    let r = 1.5;
    let cases: [(&str, C); 3] =
        [("far", C::new(5.0, 25.0)), ("near", mid + n * (r + 0.3)), ("crossing", mid + n * 0.4)];
    let mut g = group(c, "clearance_single");
    g.throughput(Throughput::Elements(1));
    for (label, centre) in cases {
        let circle = Shape::circle(centre, r).unwrap();
        // circumradius chosen so that the 8-gon's inradius is r: "near" stays near
        let oct = octagon(centre, r / (PI / 8.0).cos(), 0.1);
        for (kind, shape) in [("circle", &circle), ("octagon", &oct)] {
            let got = clearance(&curve, shape);
            match label {
                "crossing" => assert!(got.intersects, "{kind} {label}: {got:?}"),
                "near" => assert!(!got.intersects && got.distance < 0.31, "{kind} {label}: {got:?}"),
                _ => assert!(got.distance > 10.0, "{kind} {label}: {got:?}"),
            }
            g.bench_function(format!("{kind}_{label}"), |b| b.iter(|| clearance(black_box(&curve), black_box(shape))));
        }
    }
    g.finish();
}

fn bench_batch(c: &mut Criterion) {
    // 100 000 curves x 10 obstacles in a 100 m x 100 m scene.
    let (n, k) = (100_000, 10);
    let cs = curves(n, 100.0, 7);
    let shapes = obstacles(k, 100.0, 11);
    let m = batch::clearance_matrix(&cs[..n / 10], &shapes, None);
    let hits = m.iter().filter(|c| c.intersects).count();
    eprintln!(
        "clearance_matrix scene: {:.1} % of pairs intersect (first {} curves)",
        100.0 * hits as f64 / m.len() as f64,
        n / 10
    );
    // Flat sampling: 10 samples of one call each (~1.3 s per call on 2 cores).
    let mut g = group(c, "clearance_batch");
    g.sampling_mode(SamplingMode::Flat).sample_size(10).measurement_time(Duration::from_secs(12));
    g.throughput(Throughput::Elements((n * k) as u64));
    g.bench_with_input(BenchmarkId::new("clearance_matrix_100000x10", n * k), &n, |b, _| {
        b.iter(|| batch::clearance_matrix(black_box(&cs), black_box(&shapes), None))
    });
    g.finish();

    // 10 000 curves x 1 000 obstacles in a 1 km x 1 km scene (~32 m grid).
    let (n, k) = (10_000, 1_000);
    let cs = curves(n, 1000.0, 13);
    let shapes = obstacles(k, 1000.0, 17);
    let mut g = group(c, "clearance_batch");
    g.sampling_mode(SamplingMode::Flat).sample_size(10).measurement_time(Duration::from_secs(4));
    g.throughput(Throughput::Elements((n * k) as u64));
    g.bench_with_input(BenchmarkId::new("min_clearance_10000x1000", n * k), &n, |b, _| {
        b.iter(|| batch::min_clearance(black_box(&cs), black_box(&shapes), None))
    });
    // The feasibility form (cutoff = a 2 m safety distance): never slower.
    g.bench_with_input(BenchmarkId::new("min_clearance_10000x1000_cutoff2", n * k), &n, |b, _| {
        b.iter(|| batch::min_clearance(black_box(&cs), black_box(&shapes), Some(2.0)))
    });
    g.finish();
}

fn bench_separation(c: &mut Criterion) {
    // Two vehicles whose single-segment paths cross; they pass close in time.
    let a = Path::new(vec![single_curve()]).unwrap();
    let b = Path::new(vec![from_poses(
        &Pose::new(2.0, 6.0, -0.9).unwrap(),
        &Pose::new(9.0, -3.0, -0.2).unwrap(),
        None,
        None,
        Select::Rotation,
    )
    .unwrap()])
    .unwrap();
    let scale = |p: &Path| p.length() + p.segments()[0].p0.norm();
    let tol = 1e-9 * scale(&a).max(scale(&b)).max(1.0);
    let fa = Flight { path: &a, s0: 0.0, speed: 10.0 };
    let fb = Flight { path: &b, s0: 0.0, speed: 12.0 };
    let got = timed_separation(fa, fb, tol, 2_000_000).unwrap();
    assert!(got.certified);
    let mut g = group(c, "separation");
    g.throughput(Throughput::Elements(1));
    g.bench_function("timed_separation_1seg_x_1seg", |bch| {
        bch.iter(|| timed_separation(black_box(fa), black_box(fb), tol, 2_000_000).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench_single, bench_batch, bench_separation);
criterion_main!(benches);
