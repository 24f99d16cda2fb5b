//! Build time against the number of keys, 10² to 10⁶ (tangents, the C² solve, HAM
//! decomposition, Eq. 6 tables), on one thread and on two. Run:
//! `cargo bench -p kinspline --bench build`; 10⁷ keys: `--bench build_large`.

mod common;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use kinspline::KinematicSpline;

fn build(c: &mut Criterion) {
    let pools = [1, 2].map(|n| (n, rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap()));
    let mut g = c.benchmark_group("build");
    g.sample_size(10);
    for n in [100usize, 1_000, 10_000, 100_000, 1_000_000] {
        let (times, poses) = common::keys(n);
        g.throughput(Throughput::Elements(n as u64));
        for (threads, pool) in &pools {
            for (name, o) in common::fixed_configurations() {
                g.bench_with_input(BenchmarkId::new(format!("{name}, {threads} thread(s)"), n), &n, |b, _| {
                    // The timing loop runs on the pool's thread (not one hand-over per build, whose
                    // wake-up on this virtual machine costs tens of µs).
                    pool.install(|| b.iter(|| black_box(KinematicSpline::new(&times, &poses, &o).unwrap())))
                });
            }
            g.bench_with_input(
                BenchmarkId::new(format!("default (with the automatic choice), {threads} thread(s)"), n),
                &n,
                |b, _| pool.install(|| b.iter(|| black_box(KinematicSpline::auto(&times, &poses).unwrap()))),
            );
        }
    }
    g.finish();
}

criterion_group!(benches, build);
criterion_main!(benches);
