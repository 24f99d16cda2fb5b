//! Times one build per configuration at N keys (a profiling aid):
//! `cargo run --release -p kinspline --example build_profile -- 100000 [CONFIGURATION]`.
#[path = "../benches/common.rs"]
mod common;
use kinspline::{SplineOptions, Synchronisation, TranslationMode};
fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(100_000);
    let (t, p) = common::keys(n);
    let paper = SplineOptions::paper();
    for (name, o) in [
        ("paper", paper),
        ("paper without Eq. 6", SplineOptions { synchronisation: Synchronisation::Off, ..paper }),
        ("paper, direct translation", SplineOptions { translation: TranslationMode::Direct, ..paper }),
        ("time-aware", SplineOptions::time_aware()),
        ("c2", SplineOptions::c2()),
    ] {
        if std::env::args().nth(2).is_some_and(|f| f != name) {
            continue;
        }
        let mut e = f64::INFINITY;
        for _ in 0..3 {
            let start = std::time::Instant::now();
            let s = kinspline::KinematicSpline::new(&t, &p, &o).unwrap();
            e = e.min(start.elapsed().as_secs_f64());
            drop(s);
        }
        println!("{name}: {n} keys in {e:.3} s ({:.3} µs/key, best of 3)", e * 1e6 / n as f64);
    }
}
