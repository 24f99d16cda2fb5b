//! Pose-table reading and writing throughput (10⁵ rows, quaternion form).
//! Run: `cargo bench -p kinspline-io --bench csv`.

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use kinspline_io::{read_pose_table, write_pose_table, RotationForm, TableOptions, WriteRow};
use nalgebra::{Isometry3, Vector3};

const ROWS: usize = 100_000;

fn poses() -> Vec<(f64, Isometry3<f64>)> {
    (0..ROWS)
        .map(|i| {
            let t = i as f64 / 200.0;
            (
                t,
                Isometry3::new(
                    Vector3::new(300.0 * t.sin(), 12.0 * t, -5.0),
                    Vector3::new(0.9 * (1.3 * t).sin(), 0.4 * t.cos(), 0.1),
                ),
            )
        })
        .collect()
}

fn table_bytes(p: &[(f64, Isometry3<f64>)]) -> Vec<u8> {
    let mut out = Vec::new();
    write_pose_table(
        &mut out,
        "time",
        RotationForm::Quaternion,
        false,
        false,
        p.iter().map(|(t, x)| WriteRow { body: None, t: *t, pose: x, velocity: None }),
    )
    .unwrap();
    out
}

fn csv(c: &mut Criterion) {
    let p = poses();
    let bytes = table_bytes(&p);
    let mut g = c.benchmark_group("pose table, 10^5 rows");
    g.throughput(Throughput::Elements(ROWS as u64));
    g.sample_size(10);
    g.bench_function("read", |b| {
        b.iter(|| black_box(read_pose_table(&bytes, "bench.csv", &TableOptions::default()).unwrap()))
    });
    g.bench_function("write", |b| b.iter(|| black_box(table_bytes(&p))));
    g.finish();
}

criterion_group!(benches, csv);
criterion_main!(benches);
