//! The whole command on generated large tables: a 10⁶-row pose table (one body, then fifty
//! bodies of 20 000 keys) read, interpolated to 5× the rows (`--per-segment 5`) and written as
//! CSV, timed end to end with its peak memory (`/usr/bin/time`, when the machine has it). Run:
//! `cargo bench -p kinspline-cli --bench cli`.

use std::io::Write;
use std::process::Command;
use std::time::Instant;

const ROWS: usize = 1_000_000;

fn main() {
    let bin = env!("CARGO_BIN_EXE_kinspline");
    let dir = tempfile::tempdir().unwrap();
    let keys = dir.path().join("keys.csv");
    write_table(&keys, 1, ROWS);
    // Output on the disk (the temporary directory) and, where the machine has it, in memory
    // (/dev/shm, tmpfs): the first includes the disk's own write speed, which the last line
    // measures by copying the same output with an fsync. Every disk run writes a new file
    // (replacing a 0.7 GB file costs the replacing run ≈ 0.2 s on this machine, measured by
    // hand, which a run writing a new file does not pay); the memory runs' file is removed
    // before each run, outside the timing.
    let shm = std::path::Path::new("/dev/shm");
    let mut places = vec!["disk"];
    if shm.is_dir() {
        places.push("memory (tmpfs)");
    }
    let shm_out = shm.join(format!("kinspline-bench-{}.csv", std::process::id()));
    let disk_output = dir.path().join("out-default.csv");
    for place in places {
        for preset in ["default", "c2", "time-aware", "paper"] {
            let out = if place == "disk" { dir.path().join(format!("out-{preset}.csv")) } else { shm_out.clone() };
            let _ = std::fs::remove_file(&shm_out);
            report(&format!("output on {place:<14}"), preset, interpolate(bin, &keys, preset, &out));
        }
    }
    // Fifty bodies of 20 000 keys each (the same 10⁶ rows): built in parallel, then evaluated
    // body after body, every chunk on both cores.
    let bodies = dir.path().join("bodies.csv");
    write_table(&bodies, BODIES, ROWS / BODIES);
    for preset in ["default", "paper"] {
        // In memory where the machine has it: after the gigabytes above this virtual machine's
        // disk slows down (the disk floor below shows it), and this measures the command.
        let out = if shm.is_dir() { shm_out.clone() } else { dir.path().join(format!("bodies-out-{preset}.csv")) };
        let _ = std::fs::remove_file(&shm_out);
        let place = if shm.is_dir() { "in memory" } else { "on disk" };
        report(&format!("{BODIES} bodies, output {place},"), preset, interpolate(bin, &bodies, preset, &out));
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
    let _ = std::fs::remove_file(&shm_out);
}

/// Bodies of the multi-body table.
const BODIES: usize = 50;

/// A pose table of `bodies` bodies (a `body` column when more than one) of `rows` keys each at
/// 200 Hz: a smooth motion, shifted in phase per body.
fn write_table(path: &std::path::Path, bodies: usize, rows: usize) {
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let multi = bodies > 1;
    writeln!(f, "{}time,qw,qx,qy,qz,x,y,z", if multi { "body," } else { "" }).unwrap();
    for b in 0..bodies {
        let phase = b as f64;
        for i in 0..rows {
            let t = i as f64 / 200.0;
            let q = nalgebra::UnitQuaternion::from_scaled_axis(nalgebra::Vector3::new(
                0.9 * (1.3 * t + phase).sin(),
                0.4 * (0.7 * t).cos(),
                0.1,
            ));
            if multi {
                write!(f, "b{b},").unwrap();
            }
            writeln!(
                f,
                "{t},{},{},{},{},{},{},{}",
                q.w,
                q.i,
                q.j,
                q.k,
                300.0 * (0.8 * t + phase).sin(),
                12.0 * t,
                50.0 * (1.7 * t).cos()
            )
            .unwrap();
        }
    }
}

/// `kinspline interpolate TABLE --per-segment 5 --preset PRESET -o OUT`, timed by [`timed_run`].
fn interpolate(bin: &str, table: &std::path::Path, preset: &str, out: &std::path::Path) -> (f64, usize, String) {
    let args =
        ["interpolate", table.to_str().unwrap(), "--per-segment", "5", "--preset", preset, "-o", out.to_str().unwrap()];
    timed_run(bin, &args)
}

/// One result line: what was run, the preset, rows, seconds, rows per second and peak RSS.
fn report(what: &str, preset: &str, (secs, rows, rss): (f64, usize, String)) {
    println!(
        "{what} preset {preset:<10} {ROWS} keys -> {rows} rows in {secs:.2} s: {:.2} M output rows/s, peak RSS {rss} kB",
        rows as f64 / secs / 1e6
    );
}

/// Runs the command after a `sync` (so that no run pays for the previous one's write-back):
/// seconds, rows written (the output's lines less the header) and the peak RSS in kB (from
/// `/usr/bin/time`, when the machine has it).
fn timed_run(bin: &str, args: &[&str]) -> (f64, usize, String) {
    let timed = std::path::Path::new("/usr/bin/time").exists();
    let _ = Command::new("sync").status();
    let start = Instant::now();
    let o = if timed {
        Command::new("/usr/bin/time").arg("-f").arg("%M").arg(bin).args(args).output().unwrap()
    } else {
        Command::new(bin).args(args).output().unwrap()
    };
    let secs = start.elapsed().as_secs_f64();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = args[args.len() - 1];
    let rows = std::fs::read_to_string(out).unwrap().lines().count() - 1;
    let rss = if timed {
        String::from_utf8_lossy(&o.stderr).lines().last().unwrap_or("").trim().to_string()
    } else {
        "n/a".into()
    };
    (secs, rows, rss)
}
