//! Evaluation throughput: 10⁴ keys, 10⁶ query values spread over the range, per configuration,
//! sorted and random queries, one and two threads. Run: `cargo bench -p kinspline --bench evaluate`.

mod common;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use kinspline::KinematicSpline;

const KEYS: usize = 10_000;
const QUERIES: usize = 1_000_000;

fn evaluation(c: &mut Criterion) {
    let (times, poses) = common::keys(KEYS);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
    let mut g = c.benchmark_group("evaluate 10^6 poses, 10^4 keys");
    g.throughput(Throughput::Elements(QUERIES as u64));
    g.sample_size(10);
    for (name, o) in common::configurations(&times, &poses) {
        let s = KinematicSpline::new(&times, &poses, &o).unwrap();
        for sorted in [true, false] {
            let q = common::queries(&times, QUERIES, sorted);
            let order = if sorted { "sorted" } else { "random" };
            g.bench_with_input(BenchmarkId::new(format!("{name} {order} 1 thread"), QUERIES), &q, |b, q| {
                b.iter(|| one.install(|| black_box(s.poses(q).unwrap())))
            });
            g.bench_with_input(BenchmarkId::new(format!("{name} {order} 2 threads"), QUERIES), &q, |b, q| {
                b.iter(|| two.install(|| black_box(s.poses_par(q).unwrap())))
            });
        }
        let q = common::queries(&times, QUERIES, true);
        let mut buffer = vec![nalgebra::Isometry3::identity(); QUERIES];
        g.bench_with_input(
            BenchmarkId::new(format!("{name} sorted 1 thread, into a reused buffer"), QUERIES),
            &q,
            |b, q| {
                b.iter(|| one.install(|| s.poses_into(q, &mut buffer).unwrap()));
                black_box(&buffer);
            },
        );
        g.bench_with_input(
            BenchmarkId::new(format!("{name} sorted, with velocities, 1 thread"), QUERIES),
            &q,
            |b, q| b.iter(|| black_box(s.samples(q).unwrap())),
        );
    }
    g.finish();
}

criterion_group!(benches, evaluation);
criterion_main!(benches);
