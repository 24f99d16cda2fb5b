//! Memory per key of a built spline: the bytes a `KinematicSpline` keeps allocated, counted by
//! a global allocator wrapper, divided by the number of keys; and the peak while it is built
//! (the spline and the build's temporaries). Run:
//! `cargo bench -p kinspline --bench memory`.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

use kinspline::{KinematicSpline, SplineOptions};

struct Counting;

static LIVE: AtomicIsize = AtomicIsize::new(0);
static PEAK: AtomicIsize = AtomicIsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let live = LIVE.fetch_add(l.size() as isize, Ordering::Relaxed) + l.size() as isize;
        PEAK.fetch_max(live, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        LIVE.fetch_sub(l.size() as isize, Ordering::Relaxed);
        // SAFETY: forwarded unchanged to the system allocator.
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn main() {
    println!("| configuration | keys | bytes per key (spline only) | peak while building, bytes per key |");
    println!("|---|---|---|---|");
    for n in [1_000usize, 100_000, 1_000_000] {
        let (times, poses) = common::keys(n);
        let (auto_name, auto) = kinspline::selection::choose(&times, &poses).unwrap();
        for (name, o) in [
            (format!("default ({auto_name})"), auto),
            ("paper".into(), SplineOptions::paper()),
            ("time-aware".into(), SplineOptions::time_aware()),
            ("c2".into(), SplineOptions::c2()),
            ("screw".into(), SplineOptions::screw()),
        ] {
            let before = LIVE.load(Ordering::Relaxed);
            PEAK.store(before, Ordering::Relaxed);
            let s = KinematicSpline::new(&times, &poses, &o).unwrap();
            let after = LIVE.load(Ordering::Relaxed);
            let peak = PEAK.load(Ordering::Relaxed);
            let per_key = |b: isize| (b - before) as f64 / n as f64;
            println!("| {name} | {n} | {:.0} | {:.0} |", per_key(after), per_key(peak));
            drop(s);
        }
    }
}
