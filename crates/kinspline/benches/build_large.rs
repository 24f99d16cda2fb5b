//! Build time at 10⁷ keys (the top of the scaling in `docs/performance.md`), too slow for
//! criterion's ten samples per point: the best of three builds per configuration, on one thread
//! and on two. Run: `cargo bench -p kinspline --bench build_large`.

mod common;

use std::time::Instant;

use kinspline::KinematicSpline;

const KEYS: usize = 10_000_000;

fn main() {
    let (times, poses) = common::keys(KEYS);
    println!("| configuration | threads | seconds (best of 3) | µs per key |");
    println!("|---|---|---|---|");
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        let mut configurations: Vec<(String, Option<kinspline::SplineOptions>)> =
            common::fixed_configurations().into_iter().map(|(n, o)| (n.to_string(), Some(o))).collect();
        configurations.push(("default (with the automatic choice)".into(), None));
        for (name, o) in configurations {
            let mut best = f64::INFINITY;
            for _ in 0..3 {
                let start = Instant::now();
                let s = pool.install(|| match &o {
                    Some(o) => KinematicSpline::new(&times, &poses, o).unwrap(),
                    None => KinematicSpline::auto(&times, &poses).unwrap().0,
                });
                best = best.min(start.elapsed().as_secs_f64());
                drop(s);
            }
            println!("| {name} | {threads} | {best:.2} | {:.2} |", best * 1e6 / KEYS as f64);
        }
    }
}
