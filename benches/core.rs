//! Criterion benchmarks of phfast-core.
//!
//! Run: `cd rust/phfast-core && cargo bench --bench core` (about 30-40 s;
//! add `-- --quick` for a faster, rougher pass).
//!
//! - `single/*`: one pose pair / one curve on the calling thread.
//! - `batch/*`: the `batch` module over many curves (rayon above
//!   `batch::PARALLEL_THRESHOLD`; results are per batch, the reported
//!   throughput is per element).
//!
//! Data: deterministic pseudo-random pose pairs (coordinates in [-100, 100],
//! headings in [-2pi, 2pi], tangent magnitudes = chord), the same
//! distribution as the property tests.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use phfast_core::batch::{self, Magnitudes};
use phfast_core::kernel::{self, MetricsOut};
use phfast_core::{from_poses, hermite_all, PlanarPH, Pose, Select, C};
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
    fn pose(&mut self) -> Pose {
        let tau = std::f64::consts::TAU;
        Pose::new(self.uniform(-100.0, 100.0), self.uniform(-100.0, 100.0), self.uniform(-tau, tau)).unwrap()
    }
}

fn pose_pairs(n: usize, seed: u64) -> (Vec<Pose>, Vec<Pose>) {
    let mut rng = Rng(seed);
    let mut starts = Vec::with_capacity(n);
    let mut goals = Vec::with_capacity(n);
    while starts.len() < n {
        let (s, g) = (rng.pose(), rng.pose());
        if (g.position() - s.position()).norm() > 1e-6 {
            starts.push(s);
            goals.push(g);
        }
    }
    (starts, goals)
}

fn quick<'a>(c: &'a mut Criterion, name: &str) -> criterion::BenchmarkGroup<'a, criterion::measurement::WallTime> {
    let mut g = c.benchmark_group(name);
    g.sample_size(20).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_millis(1500));
    g
}

fn bench_single(c: &mut Criterion) {
    let start = Pose::new(0.0, 0.0, 0.3).unwrap();
    let goal = Pose::new(10.0, 4.0, -0.8).unwrap();
    let curve = from_poses(&start, &goal, None, None, Select::Rotation).unwrap();
    let (p0, p5) = (start.position(), goal.position());
    let chord = (p5 - p0).norm();
    let (d0, d1) = (start.direction() * chord, goal.direction() * chord);

    let mut g = quick(c, "single");
    g.throughput(Throughput::Elements(1));
    g.bench_function("from_poses+length+max_curvature", |b| {
        b.iter(|| {
            let c = from_poses(black_box(&start), black_box(&goal), None, None, Select::Rotation).unwrap();
            black_box((c.length(), c.max_curvature()))
        })
    });
    g.bench_function("from_poses", |b| {
        b.iter(|| from_poses(black_box(&start), black_box(&goal), None, None, Select::Rotation).unwrap())
    });
    g.bench_function("from_poses_energy_select", |b| {
        b.iter(|| from_poses(black_box(&start), black_box(&goal), None, None, Select::Energy).unwrap())
    });
    g.bench_function("hermite_all", |b| {
        b.iter(|| hermite_all(black_box(p0), black_box(p5), black_box(d0), black_box(d1)).unwrap())
    });
    g.bench_function("length", |b| b.iter(|| black_box(&curve).length()));
    g.bench_function("max_curvature", |b| b.iter(|| black_box(&curve).max_curvature()));
    g.bench_function("bending_energy", |b| b.iter(|| black_box(&curve).bending_energy()));
    g.bench_function("rotation_index", |b| b.iter(|| black_box(&curve).rotation_index()));
    g.bench_function("point", |b| b.iter(|| black_box(&curve).point(black_box(0.37))));
    g.finish();
}

/// A candidate of regularity ~5e-3 (one of `hermite_all` of random data):
/// the energy quadrature of such curves is the slow path of `Select::Energy`.
fn bench_near_singular_energy(c: &mut Criterion) {
    let near = PlanarPH::new(
        C::new(-92.91032779729272, -79.25344354655535),
        [
            C::new(3.9895450960883694, 0.0),
            C::new(-23.17551990006241, -18.250464950168766),
            C::new(3.243414509679488, 2.3230868240604625),
        ],
    )
    .unwrap();
    let mut g = quick(c, "single");
    g.sample_size(10);
    g.bench_function("bending_energy_near_singular", |b| b.iter(|| black_box(&near).bending_energy()));
    g.finish();
}

fn bench_batch(c: &mut Criterion) {
    let n = 100_000;
    let (starts, goals) = pose_pairs(n, 42);
    let curves = batch::poses_batch(&starts, &goals, Magnitudes::Chord, Magnitudes::Chord, Select::Rotation).unwrap();

    let mut g = quick(c, "batch");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    g.throughput(Throughput::Elements(n as u64));
    g.bench_with_input(BenchmarkId::new("poses_batch+lengths+max_curvatures", n), &n, |b, _| {
        b.iter(|| {
            let cs = batch::poses_batch(
                black_box(&starts),
                black_box(&goals),
                Magnitudes::Chord,
                Magnitudes::Chord,
                Select::Rotation,
            )
            .unwrap();
            let l = batch::lengths(&cs);
            let k = batch::max_curvatures(&cs);
            black_box((cs, l, k))
        })
    });
    g.bench_with_input(BenchmarkId::new("poses_metrics_fused", n), &n, |b, _| {
        let zero = curves[0];
        let (mut cs, mut l, mut k, mut t) = (vec![zero; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        b.iter(|| {
            let out =
                MetricsOut { curves: &mut cs, lengths: &mut l, max_curvatures: &mut k, max_curvature_params: &mut t };
            kernel::poses_metrics_rows(
                black_box(&starts),
                black_box(&goals),
                Magnitudes::Chord,
                Magnitudes::Chord,
                Select::Rotation,
                0..n,
                out,
            )
            .unwrap();
            black_box(k[n - 1])
        })
    });
    g.bench_with_input(BenchmarkId::new("poses_batch", n), &n, |b, _| {
        b.iter(|| {
            batch::poses_batch(
                black_box(&starts),
                black_box(&goals),
                Magnitudes::Chord,
                Magnitudes::Chord,
                Select::Rotation,
            )
            .unwrap()
        })
    });
    g.bench_with_input(BenchmarkId::new("lengths", n), &n, |b, _| b.iter(|| batch::lengths(black_box(&curves))));
    g.bench_with_input(BenchmarkId::new("max_curvatures", n), &n, |b, _| {
        b.iter(|| batch::max_curvatures(black_box(&curves)))
    });
    g.bench_with_input(BenchmarkId::new("max_curvature_rates", n), &n, |b, _| {
        b.iter(|| batch::max_curvature_rates(black_box(&curves)))
    });
    g.bench_with_input(BenchmarkId::new("rotation_indices", n), &n, |b, _| {
        b.iter(|| batch::rotation_indices(black_box(&curves)))
    });
    g.finish();

    // Sampling: 1 000 parameters on 10 000 curves (10^7 points, 160 MB out).
    let (m, nc) = (1_000, 10_000);
    let ts: Vec<f64> = (0..m).map(|j| j as f64 / (m - 1) as f64).collect();
    let sub = &curves[..nc];
    let mut out = vec![0.0f64; 2 * nc * m];
    let mut g = quick(c, "batch");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    g.throughput(Throughput::Elements((nc * m) as u64));
    g.bench_function(BenchmarkId::new("sample_points_1000x10000", nc * m), |b| {
        b.iter(|| {
            batch::sample_points(black_box(sub), black_box(&ts), &mut out);
            black_box(out[out.len() - 1])
        })
    });
    g.finish();

    // Select::Energy on random data: ~15 % of pairs have a nearly singular
    // candidate whose energy quadrature is slow, so this is measured on a
    // small batch (single-threaded below the parallel threshold).
    let ns = 100;
    let mut g = quick(c, "batch");
    g.sample_size(10).measurement_time(Duration::from_secs(3));
    g.throughput(Throughput::Elements(ns as u64));
    g.bench_with_input(BenchmarkId::new("poses_batch_energy_select", ns), &ns, |b, _| {
        b.iter(|| {
            batch::poses_batch(
                black_box(&starts[..ns]),
                black_box(&goals[..ns]),
                Magnitudes::Chord,
                Magnitudes::Chord,
                Select::Energy,
            )
            .unwrap()
        })
    });
    g.finish();

    // Bending energies of 10 000 selected curves (adaptive quadrature each).
    let ne = 10_000;
    let mut g = quick(c, "batch");
    g.sample_size(10).measurement_time(Duration::from_secs(2));
    g.throughput(Throughput::Elements(ne as u64));
    g.bench_with_input(BenchmarkId::new("bending_energies", ne), &ne, |b, _| {
        b.iter(|| batch::bending_energies(black_box(&curves[..ne])))
    });
    g.finish();
}

criterion_group!(benches, bench_single, bench_near_singular_energy, bench_batch);
criterion_main!(benches);
