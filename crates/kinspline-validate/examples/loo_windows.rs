//! Where two candidates of the automatic choice differ, window by window along a recording: the
//! rotation error of each at the keys left out one at a time (leave-one-out over every interior
//! key, each predicted from all the others) against its error at the frames held out between
//! the keys (the validation study's protocol, K = 5). Where the two columns disagree in sign,
//! no choice made from the keys, whole-track or per region, picks the better curve at the
//! frames (docs/validation.md, "A box set down").
//!
//! Usage: `loo_windows POSES.csv [A] [B] [KEYS_PER_WINDOW]` (defaults `c2`, `time-aware`, 8),
//! with a pose table as `kinspline markers` writes it; the first body is used. Prints, per
//! window of keys, the summed error of `A` minus that of `B` (degrees: positive where `B` is
//! better) at the left-out keys and at the held-out frames.

use kinspline::selection::auto_candidates;
use kinspline::slerp::angle_between;
use kinspline::{KinematicSpline, SplineOptions};
use kinspline_io::{read_pose_table, TableOptions};
use kinspline_validate::decimate;
use nalgebra::Isometry3;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        return Err("usage: loo_windows POSES.csv [A] [B] [KEYS_PER_WINDOW]".into());
    };
    let candidate = |i: usize, default: &str| -> Result<(String, SplineOptions), String> {
        let name = args.get(i).map_or(default, String::as_str);
        auto_candidates()
            .into_iter()
            .find(|c| c.0 == name)
            .map(|c| (name.to_string(), c.1))
            .ok_or(format!("{name}: not a candidate of the automatic choice"))
    };
    let (a, b) = (candidate(1, "c2")?, candidate(2, "time-aware")?);
    let window: usize = args.get(3).map_or(Ok(8), |w| w.parse())?;
    let table = read_pose_table(&std::fs::read(path)?, path, &TableOptions::default())?;
    let body = table.bodies.first().ok_or("no body")?;
    let (times, poses) = (&body.times, &body.poses);
    let d = decimate(times.len(), 5);
    let kt: Vec<f64> = d.keys.iter().map(|&i| times[i]).collect();
    let kp: Vec<Isometry3<f64>> = d.keys.iter().map(|&i| poses[i]).collect();
    let n = kt.len();

    // Leave-one-out: the difference A − B at each interior key.
    let mut at_keys = vec![0.0; n];
    for (j, slot) in at_keys.iter_mut().enumerate().take(n - 1).skip(1) {
        let (t, p): (Vec<f64>, Vec<Isometry3<f64>>) = (0..n).filter(|&i| i != j).map(|i| (kt[i], kp[i])).unzip();
        let error = |o: &SplineOptions| -> Result<f64, kinspline::Error> {
            let q = KinematicSpline::new(&t, &p, o)?.pose(kt[j])?;
            Ok(angle_between(&q.rotation, &kp[j].rotation).to_degrees())
        };
        *slot = error(&a.1)? - error(&b.1)?;
    }
    // The held-out frames: the difference A − B at each, filed under the key before it.
    let (sa, sb) = (KinematicSpline::new(&kt, &kp, &a.1)?, KinematicSpline::new(&kt, &kp, &b.1)?);
    let mut at_frames = vec![0.0; n];
    let (mut total_a, mut total_b) = (0.0, 0.0);
    for &i in &d.held_out {
        let k = kt.partition_point(|&x| x <= times[i]).clamp(1, n - 1) - 1;
        let ea = angle_between(&sa.pose(times[i])?.rotation, &poses[i].rotation).to_degrees();
        let eb = angle_between(&sb.pose(times[i])?.rotation, &poses[i].rotation).to_degrees();
        at_frames[k] += ea - eb;
        total_a += ea;
        total_b += eb;
    }
    let m = d.held_out.len() as f64;
    println!(
        "{path}: {n} keys, {} held-out frames; mean rotation error at the frames: {} {:.5}°, {} {:.5}°",
        d.held_out.len(),
        a.0,
        total_a / m,
        b.0,
        total_b / m
    );
    println!("| keys | from (parameter) | {} − {} at the left-out keys (°) | at the held-out frames (°) |", a.0, b.0);
    println!("|---|---|---|---|");
    for start in (0..n).step_by(window.max(1)) {
        let end = (start + window).min(n);
        let (keys, frames): (f64, f64) = (at_keys[start..end].iter().sum(), at_frames[start..end].iter().sum());
        println!("| {start}–{} | {:.2} | {keys:+.4} | {frames:+.4} |", end - 1, kt[start]);
    }
    Ok(())
}
