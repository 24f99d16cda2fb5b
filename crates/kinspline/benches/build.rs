//! Build time against the number of keys, 10² to 10⁷ (tangents, the C² solve, HAM
//! decomposition, Eq. 6 tables). Run: `cargo bench -p kinspline --bench build`.

mod common;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use kinspline::{KinematicSpline, SplineOptions};

fn build(c: &mut Criterion) {
    let mut g = c.benchmark_group("build");
    g.sample_size(10);
    for n in [100usize, 1_000, 10_000, 100_000, 1_000_000, 10_000_000] {
        let (times, poses) = common::keys(n);
        g.throughput(Throughput::Elements(n as u64));
        // The paper preset's Eq. 6 tables cost ~20 µs per key (docs/performance.md): measured up
        // to 10⁴ keys only, where one build already takes about a second.
        if n <= 10_000 {
            g.bench_with_input(BenchmarkId::new("paper", n), &n, |b, _| {
                b.iter(|| black_box(KinematicSpline::new(&times, &poses, &SplineOptions::paper()).unwrap()))
            });
        }
        for (name, o) in [
            ("time-aware", SplineOptions::time_aware()),
            ("c2", SplineOptions::c2()),
            ("screw", SplineOptions::screw()),
        ] {
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| black_box(KinematicSpline::new(&times, &poses, &o).unwrap()))
            });
        }
        if n <= 1_000_000 {
            g.bench_with_input(BenchmarkId::new("default (with the automatic choice)", n), &n, |b, _| {
                b.iter(|| black_box(KinematicSpline::auto(&times, &poses).unwrap()))
            });
        }
    }
    g.finish();
}

criterion_group!(benches, build);
criterion_main!(benches);
