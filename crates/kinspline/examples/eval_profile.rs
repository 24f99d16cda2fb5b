//! Times sorted evaluation per configuration on one thread, 10⁴ keys and 10⁶ queries (a
//! profiling aid; the figures of record come from `cargo bench -p kinspline --bench evaluate`):
//! `cargo run --release -p kinspline --example eval_profile [NAME FILTER]`.
#[path = "../benches/common.rs"]
mod common;
fn main() {
    let (t, p) = common::keys(10_000);
    let q = common::queries(&t, 1_000_000, true);
    let only = std::env::args().nth(1);
    for (name, o) in common::configurations(&t, &p) {
        if only.as_ref().is_some_and(|f| !name.contains(f.as_str())) {
            continue;
        }
        let s = kinspline::KinematicSpline::new(&t, &p, &o).unwrap();
        let mut best = f64::INFINITY;
        for _ in 0..5 {
            let start = std::time::Instant::now();
            let out = s.poses(&q).unwrap();
            best = best.min(start.elapsed().as_secs_f64());
            std::hint::black_box(out);
        }
        println!("{name}: {:.2} M poses/s (best of 5)", q.len() as f64 / best / 1e6);
    }
}
