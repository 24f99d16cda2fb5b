//! Times the sorted walk with queries spaced further and further apart (from many queries per
//! segment to one every thousand segments), 10⁴ keys, one thread, into a reused buffer (a
//! profiling aid for the walk's `WALK_LINEAR_STEPS`):
//! `cargo run --release -p kinspline --example walk_profile`.
#[path = "../benches/common.rs"]
mod common;

use kinspline::{KinematicSpline, SplineOptions};
use nalgebra::Isometry3;

/// Queries evaluated per timing (whatever the spacing), so that each line times the same work.
const QUERIES_PER_TIMING: usize = 200_000;

fn main() {
    let (t, p) = common::keys(10_000);
    let s = KinematicSpline::new(&t, &p, &SplineOptions::c2()).unwrap();
    let (a, b) = s.range();
    let segments = s.segments() as f64;
    for gap in [0.01, 0.25, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0, 64.0, 128.0, 256.0, 1000.0] {
        // One batch of queries `gap` segments apart over the whole range, evaluated batch
        // after batch until QUERIES_PER_TIMING queries are done.
        let count = ((segments / gap) as usize).max(2);
        let q: Vec<f64> = (0..count).map(|k| a + (b - a) * (k as f64 + 0.5) / count as f64).collect();
        let mut out = vec![Isometry3::identity(); count];
        let calls = QUERIES_PER_TIMING.div_ceil(count);
        let mut best = f64::INFINITY;
        for _ in 0..7 {
            let start = std::time::Instant::now();
            for _ in 0..calls {
                s.poses_into(&q, &mut out).unwrap();
                std::hint::black_box(&out);
            }
            best = best.min(start.elapsed().as_secs_f64() / (calls * count) as f64);
        }
        println!("gap {gap:>7} segments: {:6.1} ns per query (best of 7)", best * 1e9);
    }
}
