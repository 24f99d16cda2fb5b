//! Any bytes as a pose table: read, build every body's default spline, evaluate it.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(table) = kinspline_io::read_pose_table(data, "fuzz.csv", &kinspline_io::TableOptions::default()) else { return };
    for b in &table.bodies {
        for o in [kinspline::SplineOptions::default(), kinspline::SplineOptions::paper(), kinspline::SplineOptions::screw()] {
            if let Ok(s) = kinspline::KinematicSpline::new(&b.times, &b.poses, &o) {
                let (a, z) = s.range();
                for k in 0..=8 {
                    let t = a + (z - a) * k as f64 / 8.0;
                    let _ = s.sample(t);
                }
            }
        }
    }
});
