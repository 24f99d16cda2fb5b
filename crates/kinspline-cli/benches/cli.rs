//! The whole command on a generated large table: a 10⁶-row pose table read, interpolated to
//! 5× the rows (`--per-segment 5`) and written as CSV, timed end to end with its peak memory
//! (`/usr/bin/time`, when the machine has it). Run: `cargo bench -p kinspline-cli --bench cli`.

use std::io::Write;
use std::process::Command;
use std::time::Instant;

const ROWS: usize = 1_000_000;

fn main() {
    let bin = env!("CARGO_BIN_EXE_kinspline");
    let dir = tempfile::tempdir().unwrap();
    let keys = dir.path().join("keys.csv");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&keys).unwrap());
    writeln!(f, "time,qw,qx,qy,qz,x,y,z").unwrap();
    for i in 0..ROWS {
        let t = i as f64 / 200.0;
        let q = nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::new(
            0.9 * (1.3 * t).sin(),
            0.4 * (0.7 * t).cos(),
            0.1,
        ));
        writeln!(
            f,
            "{t},{},{},{},{},{},{},{}",
            q.w,
            q.i,
            q.j,
            q.k,
            300.0 * (0.8 * t).sin(),
            12.0 * t,
            50.0 * (1.7 * t).cos()
        )
        .unwrap();
    }
    drop(f);
    // Output on the disk (the temporary directory) and, where the machine has it, in memory
    // (/dev/shm, tmpfs): the first includes the disk's own write speed, which the last line
    // measures by copying the same output with an fsync.
    let mut targets = vec![("disk", dir.path().join("out.csv"))];
    let shm = std::path::Path::new("/dev/shm");
    if shm.is_dir() {
        targets.push(("memory (tmpfs)", shm.join(format!("kinspline-bench-{}.csv", std::process::id()))));
    }
    let disk_output = targets[0].1.clone();
    for (place, out) in &targets {
        for preset in ["default", "c2", "time-aware", "paper"] {
            let args = [
                "interpolate",
                keys.to_str().unwrap(),
                "--per-segment",
                "5",
                "--preset",
                preset,
                "-o",
                out.to_str().unwrap(),
            ];
            let timed = std::path::Path::new("/usr/bin/time").exists();
            // Earlier runs' output still being written back would take CPU from this one: flush
            // it first (outside the timing).
            let _ = Command::new("sync").status();
            let start = Instant::now();
            let o = if timed {
                Command::new("/usr/bin/time").arg("-f").arg("%M").arg(bin).args(args).output().unwrap()
            } else {
                Command::new(bin).args(args).output().unwrap()
            };
            let secs = start.elapsed().as_secs_f64();
            assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
            let rows = std::fs::read_to_string(out).unwrap().lines().count() - 1;
            let rss = if timed {
                String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("").trim().to_string()
            } else {
                "n/a".into()
            };
            println!(
                "output on {place:<14} preset {preset:<10} {ROWS} keys -> {rows} rows in {secs:.2} s: {:.2} M output rows/s, peak RSS {rss} kB",
                rows as f64 / secs / 1e6
            );
        }
    }
    // The disk's floor: the same bytes copied to a new file on it and synced.
    let _ = Command::new("sync").status();
    let copy = dir.path().join("copy.csv");
    let start = Instant::now();
    std::fs::copy(&disk_output, &copy).unwrap();
    std::fs::File::open(&copy).unwrap().sync_all().unwrap();
    let bytes = std::fs::metadata(&copy).unwrap().len();
    println!(
        "disk floor: copying the {:.0} MB output and syncing it takes {:.2} s",
        bytes as f64 / 1e6,
        start.elapsed().as_secs_f64()
    );
    if let Some((_, shm_out)) = targets.get(1) {
        let _ = std::fs::remove_file(shm_out);
    }
}
