//! The automatic choice's constant with and without the excursion check: the same number of keys
//! evenly spaced (no segment is checked) and with every fifth key a near-repeated value whose
//! pose jumps (a scan at almost the same joint angle in another posture: the check runs around
//! each). Both in one run, side by side, with the leave-one-out scoring alone on the evenly
//! spaced keys: the choice's cost beyond it is the check of plain interpolation at the keys'
//! own spacing (`selection::MID_SEGMENT_BIAS`: runs of two left out, for the chosen parts and
//! plain interpolation) and the passes over the key intervals of its other rules, not timed
//! apart. Run: `cargo bench -p kinspline --bench choice`.

mod common;

use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use kinspline::excursion::uneven_segments;
use kinspline::selection::{auto_candidates, choose, cross_validate};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};

/// `keys(n)` with every fifth key moved to a twentieth of the spacing after the key before it,
/// its orientation turned 8° off the motion.
fn near_repeated(n: usize) -> (Vec<f64>, Vec<Isometry3<f64>>) {
    let (mut times, mut poses) = common::keys(n);
    for i in (5..n).step_by(5) {
        times[i] = times[i - 1] + 0.05 / 200.0;
        let off = UnitQuaternion::from_scaled_axis(Vector3::new(0.0, 8f64.to_radians(), 0.0));
        poses[i] = Isometry3::from_parts(poses[i - 1].translation, off * poses[i - 1].rotation);
    }
    (times, poses)
}

fn choice(c: &mut Criterion) {
    let mut g = c.benchmark_group("choice");
    g.sample_size(10);
    for n in [12usize, 100, 1_000] {
        let even = common::keys(n);
        let near = near_repeated(n);
        assert!(uneven_segments(&even.0, &even.1).is_empty());
        assert!(!uneven_segments(&near.0, &near.1).is_empty());
        g.bench_with_input(BenchmarkId::new("leave-one-out scores alone, evenly spaced", n), &n, |b, _| {
            b.iter(|| black_box(cross_validate(&even.0, &even.1, &auto_candidates()).unwrap()))
        });
        for (name, (t, p)) in [("evenly spaced", &even), ("near-repeated values (checked)", &near)] {
            g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| b.iter(|| black_box(choose(t, p).unwrap())));
        }
    }
    g.finish();
}

criterion_group!(benches, choice);
criterion_main!(benches);
