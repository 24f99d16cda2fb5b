//! The real binary on pose tables: every rotation form, multi-body tables, `--by`, stdin/stdout,
//! velocities, the demo, and one test per class of bad input.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use predicates::prelude::*;

fn kinspline() -> Command {
    Command::cargo_bin("kinspline").unwrap()
}

fn pose(t: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(20.0 * t.sin(), 5.0 * t, -3.0 * t * t),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.6 * t.sin(), 0.3 * t, -0.2 * (2.0 * t).cos())),
    )
}

const TIMES: [f64; 6] = [0.0, 0.4, 0.9, 1.5, 1.8, 2.5];

fn quaternion_table(times: &[f64]) -> String {
    let mut s = String::from("time,qw,qx,qy,qz,x,y,z\n");
    for &t in times {
        let p = pose(t);
        let (q, d) = (p.rotation, p.translation.vector);
        s.push_str(&format!("{t},{},{},{},{},{},{},{}\n", q.w, q.i, q.j, q.k, d.x, d.y, d.z));
    }
    s
}

fn matrix_table(times: &[f64], homogeneous: bool) -> String {
    let mut s = if homogeneous {
        String::from("time,")
            + &(1..=4).flat_map(|i| (1..=4).map(move |j| format!("m{i}{j}"))).collect::<Vec<_>>().join(",")
            + "\n"
    } else {
        String::from("time,r11,r12,r13,r21,r22,r23,r31,r32,r33,x,y,z\n")
    };
    for &t in times {
        let p = pose(t);
        let vals: Vec<String> = if homogeneous {
            let m = p.to_homogeneous();
            (0..4).flat_map(|i| (0..4).map(move |j| m[(i, j)])).map(|v| v.to_string()).collect()
        } else {
            let m = p.rotation.to_rotation_matrix();
            let d = p.translation.vector;
            (0..3).flat_map(|i| (0..3).map(move |j| m[(i, j)])).chain([d.x, d.y, d.z]).map(|v| v.to_string()).collect()
        };
        s.push_str(&format!("{t},{}\n", vals.join(",")));
    }
    s
}

struct Dir(tempfile::TempDir);

impl Dir {
    fn new() -> Self {
        Dir(tempfile::tempdir().unwrap())
    }
    fn file(&self, name: &str, content: &str) -> PathBuf {
        let p = self.0.path().join(name);
        std::fs::write(&p, content).unwrap();
        p
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.path().join(name)
    }
    /// Nothing but the given files is in the directory (no partial outputs).
    fn only(&self, names: &[&str]) {
        let mut found: Vec<String> =
            std::fs::read_dir(self.0.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        found.sort();
        let mut want: Vec<String> = names.iter().map(|s| s.to_string()).collect();
        want.sort();
        assert_eq!(found, want);
    }
}

/// Parses an output table into (header, rows of numbers).
fn parse(out: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = out.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(String::from).collect()).collect())
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn run_ok(args: &[&str]) -> String {
    let out = kinspline().args(args).assert().success().get_output().stdout.clone();
    String::from_utf8(out).unwrap()
}

#[test]
fn every_rotation_form_passes_through_the_keys_and_keeps_its_form() {
    let d = Dir::new();
    for (name, content, first_col) in [
        ("q.csv", quaternion_table(&TIMES), "qw"),
        ("r.csv", matrix_table(&TIMES, false), "r11"),
        ("m.csv", matrix_table(&TIMES, true), "m11"),
    ] {
        let keys = d.file(name, &content);
        let out = run_ok(&["interpolate", keys.to_str().unwrap(), "--per-segment", "4"]);
        let (h, rows) = parse(&out);
        assert!(h.contains(&first_col.to_string()), "{name}: {h:?}");
        assert_eq!(rows.len(), 5 * 4 + 1);
        // Every 4th row is a key: its translation equals the key's.
        for (k, &t) in TIMES.iter().enumerate() {
            let row = &rows[4 * k];
            assert_eq!(row[0].parse::<f64>().unwrap(), t);
            let p = pose(t).translation.vector;
            let (x, y, z) = if first_col == "m11" {
                (
                    row[col(&h, "m14")].parse::<f64>().unwrap(),
                    row[col(&h, "m24")].parse::<f64>().unwrap(),
                    row[col(&h, "m34")].parse::<f64>().unwrap(),
                )
            } else {
                (
                    row[col(&h, "x")].parse::<f64>().unwrap(),
                    row[col(&h, "y")].parse::<f64>().unwrap(),
                    row[col(&h, "z")].parse::<f64>().unwrap(),
                )
            };
            assert!((Vector3::new(x, y, z) - p).norm() < 1e-9, "{name} at {t}");
        }
    }
    // Asked-for output form.
    let keys = d.file("q2.csv", &quaternion_table(&TIMES));
    let out = run_ok(&["interpolate", keys.to_str().unwrap(), "--step", "0.5", "--rotation-form", "homogeneous"]);
    assert!(out.starts_with("time,m11,m12"));
}

#[test]
fn multi_body_tables_are_interpolated_per_body_in_long_form() {
    let d = Dir::new();
    let mut s = String::from("body,time,qw,qx,qy,qz,x,y,z\n");
    for (b, times) in [("capitate", &TIMES[..]), ("scaphoid", &[0.1, 0.5, 1.0, 2.0][..])] {
        for &t in times {
            let p = pose(t + if b == "scaphoid" { 1.0 } else { 0.0 });
            let (q, dd) = (p.rotation, p.translation.vector);
            s.push_str(&format!("{b},{t},{},{},{},{},{},{},{}\n", q.w, q.i, q.j, q.k, dd.x, dd.y, dd.z));
        }
    }
    let keys = d.file("bones.csv", &s);
    let out = run_ok(&["interpolate", keys.to_str().unwrap(), "--step", "0.1"]);
    let (h, rows) = parse(&out);
    assert_eq!(h[0], "body");
    let capitate = rows.iter().filter(|r| r[0] == "capitate").count();
    let scaphoid = rows.iter().filter(|r| r[0] == "scaphoid").count();
    assert_eq!((capitate, scaphoid), (26, 20));
    assert_eq!(rows[capitate][1], "0.1", "each body starts at its own first key");
}

#[test]
fn by_a_non_time_column_and_query_file() {
    let d = Dir::new();
    let table = quaternion_table(&[-40.0, -20.0, 0.0, 15.0, 30.0]).replacen("time", "flexion_deg", 1);
    let keys = d.file("ct.csv", &table);
    let queries = d.file("q.csv", "flexion_deg,other\n-30,a\n0,b\n22.5,c\n");
    let out = run_ok(&[
        "interpolate",
        keys.to_str().unwrap(),
        "--by",
        "flexion_deg",
        "--at",
        queries.to_str().unwrap(),
        "--preset",
        "paper",
    ]);
    let (h, rows) = parse(&out);
    assert_eq!(h[0], "flexion_deg");
    assert_eq!(rows.iter().map(|r| r[0].parse::<f64>().unwrap()).collect::<Vec<_>>(), vec![-30.0, 0.0, 22.5]);
}

#[test]
fn stdin_to_stdout() {
    let out = kinspline()
        .args(["interpolate", "-", "--rate", "10", "-o", "-"])
        .write_stdin(quaternion_table(&TIMES))
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let (_, rows) = parse(std::str::from_utf8(&out).unwrap());
    assert_eq!(rows.len(), 26);
}

#[test]
fn velocities_are_added_and_match_finite_differences() {
    let d = Dir::new();
    let keys = d.file("k.csv", &quaternion_table(&TIMES));
    let out = run_ok(&["interpolate", keys.to_str().unwrap(), "--step", "0.001", "--velocities"]);
    let (h, rows) = parse(&out);
    for c in ["wx", "wy", "wz", "vx", "vy", "vz"] {
        col(&h, c);
    }
    let val = |r: &Vec<String>, c: &str| r[col(&h, c)].parse::<f64>().unwrap();
    let k = 1000;
    let fd = (val(&rows[k + 1], "x") - val(&rows[k - 1], "x")) / 0.002;
    assert!((fd - val(&rows[k], "vx")).abs() < 1e-3 * fd.abs().max(1.0), "{fd} {}", val(&rows[k], "vx"));
}

#[test]
fn the_demo_prints_the_comparison_table_and_writes_csvs() {
    let d = Dir::new();
    let dir = d.path("out");
    let out = run_ok(&["demo", "--output", dir.to_str().unwrap()]);
    for label in [
        "rotation error (°)",
        "translation error (mm)",
        "Δφ (°)",
        "Δt_ham (mm)",
        "axis orientation (°)",
        "axis location (mm)",
    ] {
        let line = out.lines().find(|l| l.starts_with(label)).unwrap_or_else(|| panic!("{label} missing:\n{out}"));
        assert_eq!(line.matches('±').count(), 2, "paper and default columns: {line}");
    }
    assert!(out.contains("paper") && out.contains("default"));
    for f in ["gold.csv", "keys.csv", "interpolated-paper.csv", "interpolated-default.csv", "comparison.csv"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    // The written gold and keys are valid pose tables the command reads back.
    run_ok(&["ham", dir.join("gold.csv").to_str().unwrap()]);
}

#[test]
fn ham_columns_and_reference() {
    let d = Dir::new();
    let keys = d.file("k.csv", &quaternion_table(&TIMES));
    let out = run_ok(&["ham", keys.to_str().unwrap(), "--reference", "index:2"]);
    let (h, rows) = parse(&out);
    assert_eq!(h, ["time", "phi_deg", "nx", "ny", "nz", "t_ham", "qlx", "qly", "qlz", "conditioned"]);
    assert_eq!(rows[2][1].parse::<f64>().unwrap(), 0.0);
    assert_eq!(rows[2][9], "0");
    // Both ends are a reference of the spline's helical translation, not of one axis each.
    kinspline()
        .args(["ham", keys.to_str().unwrap(), "--reference", "ends"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--reference ends averages"));
}

#[test]
fn the_helical_translation_on_both_ends_reverses_with_the_keys() {
    let d = Dir::new();
    let keys = d.file("k.csv", &quaternion_table(&TIMES));
    let table = std::fs::read_to_string(&keys).unwrap();
    let mut lines: Vec<&str> = table.lines().collect();
    let header = lines.remove(0);
    // The same keys, last first, against the negated parameter.
    let reversed: Vec<String> = lines
        .iter()
        .rev()
        .map(|l| {
            let (t, rest) = l.split_once(',').unwrap();
            format!("{},{rest}", -t.parse::<f64>().unwrap())
        })
        .collect();
    let back = d.file("r.csv", &format!("{header}\n{}\n", reversed.join("\n")));
    let args = ["--preset", "time-aware", "--translation", "helical", "--sync", "cumulative", "--reference", "ends"];
    let (start, end) = (TIMES[0], TIMES[TIMES.len() - 1]);
    let forward =
        run_ok(&[&["interpolate", keys.to_str().unwrap(), "--step", "0.05"][..], &args[..], &["-o", "-"]].concat());
    let backward =
        run_ok(&[&["interpolate", back.to_str().unwrap(), "--step", "0.05"][..], &args[..], &["-o", "-"]].concat());
    let ((_, f), (_, b)) = (parse(&forward), parse(&backward));
    assert_eq!(f.len(), b.len());
    let mut compared = 0;
    for row in &f {
        let t: f64 = row[0].parse().unwrap();
        // The backward grid starts at −end: compare where both grids hold −t.
        let Some(other) = b.iter().find(|r| (r[0].parse::<f64>().unwrap() + t).abs() < 1e-9) else { continue };
        for c in 1..row.len() {
            let (x, y): (f64, f64) = (row[c].parse().unwrap(), other[c].parse().unwrap());
            assert!((x - y).abs() < 1e-6 * x.abs().max(1.0), "t = {t} (range {start}..{end}), column {c}: {x} vs {y}");
        }
        compared += 1;
    }
    assert!(compared > 10, "{compared} rows compared");
}

/// A bad input: exit code, message fragment naming file:row[:col], and no output left behind.
fn bad(content: &str, args: &[&str], code: i32, fragment: &str) {
    let d = Dir::new();
    let keys = d.file("keys.csv", content);
    let out = d.path("out.csv");
    let mut cmd = kinspline();
    cmd.arg("interpolate").arg(&keys).args(["--step", "0.1"]).args(args).arg("-o").arg(&out);
    cmd.assert().code(code).stderr(predicate::str::contains(fragment));
    d.only(&["keys.csv"]);
}

fn path_of(d: &Path) -> String {
    d.display().to_string()
}

#[test]
fn bad_inputs_get_file_row_column_messages_and_leave_nothing() {
    let good = quaternion_table(&TIMES);
    bad("", &[], 1, "keys.csv: empty file");
    bad("time,qw,qx,qy,qz,x,y,z\n", &[], 1, "header only");
    bad("time,qw,qx,qy,x,y,z\n0,1,0,0,0,0,0\n1,1,0,0,0,0,0\n", &[], 1, "keys.csv:1: missing column(s) qz");
    bad("time,qw,qx,qy,qz,x,y\n0,1,0,0,0,0,0\n1,1,0,0,0,0,0\n", &[], 1, "missing column 'z'");
    bad("qw,qx,qy,qz,x,y,z\n1,0,0,0,0,0,0\n", &[], 1, "missing column 'time'");
    bad("time,qw,qx,qy,qz,x,y,z,x\n0,1,0,0,0,0,0,0,0\n", &[], 1, "keys.csv:1:9: column 'x': duplicated column");
    bad(&good.replacen("\n0.4,", "\n0.4,1,", 1), &[], 1, "keys.csv:3: row has 9 fields but the header has 8");
    bad(&good.replace("\n1.5,", "\n1.5x,"), &[], 1, "keys.csv:5:1: column 'time': '1.5x' is not a number");
    bad(
        "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,1,0,0,0,NaN,0,0\n",
        &[],
        1,
        "keys.csv:3:6: column 'x': 'NaN' is not a finite number",
    );
    bad(
        "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,1,0,0,0,0,inf,0\n",
        &[],
        1,
        "keys.csv:3:7: column 'y': 'inf' is not a finite number",
    );
    bad(
        "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,1,0,0,0,0,0,0\n1,1,0,0,0,0,0,0\n",
        &[],
        1,
        "keys.csv:4:1: column 'time': time 1 repeats",
    );
    bad(
        "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n2,1,0,0,0,0,0,0\n1,1,0,0,0,0,0,0\n",
        &[],
        1,
        "keys.csv:4:1: column 'time': time 1 is smaller than",
    );
    bad(
        "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,0,0,0,0,0,0,0\n",
        &[],
        1,
        "keys.csv:3:2: column 'qw': zero quaternion",
    );
    bad(
        "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,2,0,0,0,0,0,0\n",
        &[],
        1,
        "keys.csv:3:2: column 'qw': quaternion norm 2.000000 is not 1",
    );
    bad(
        "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,0,1,0,0,0,0,0\n",
        &[],
        1,
        "keys.csv:3: the rotation from row 2 to row 3 is 180.0000°",
    );
    let r = "time,r11,r12,r13,r21,r22,r23,r31,r32,r33,x,y,z\n0,1,0,0,0,1,0,0,0,1,0,0,0\n";
    bad(
        &format!("{r}1,1,0,0,0,1,0,0,0,-1,0,0,0\n"),
        &[],
        1,
        "keys.csv:3:2: column 'r11': rotation matrix has determinant",
    );
    bad(&format!("{r}1,1.1,0,0,0,1,0,0,0,1,0,0,0\n"), &[], 1, "keys.csv:3:2: column 'r11': matrix is not a rotation");
    bad("time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n", &[], 1, "only one row");
}

#[test]
fn bom_and_crlf_are_accepted() {
    let d = Dir::new();
    let keys = d.file("k.csv", &format!("\u{feff}{}", quaternion_table(&TIMES).replace('\n', "\r\n")));
    let out = run_ok(&["interpolate", keys.to_str().unwrap(), "--per-segment", "1"]);
    assert_eq!(parse(&out).1.len(), TIMES.len());
}

#[test]
fn queries_outside_the_range_name_the_query_row() {
    let d = Dir::new();
    let keys = d.file("k.csv", &quaternion_table(&TIMES));
    let q = d.file("q.csv", "time\n0.5\n3.0\n");
    let out = d.path("o.csv");
    kinspline()
        .args(["interpolate", keys.to_str().unwrap(), "--at", q.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .assert()
        .code(1)
        .stderr(predicate::str::contains("q.csv:3: query 3 is outside the range [0, 2.5]"));
    assert!(!out.exists());
    // --clamp and --skip-outside are the documented ways round.
    run_ok(&["interpolate", keys.to_str().unwrap(), "--at", q.to_str().unwrap(), "--clamp"]);
    let s = run_ok(&["interpolate", keys.to_str().unwrap(), "--at", q.to_str().unwrap(), "--skip-outside"]);
    assert_eq!(parse(&s).1.len(), 1);
}

#[test]
fn file_system_errors_and_overwriting_an_input() {
    let d = Dir::new();
    let keys = d.file("k.csv", &quaternion_table(&TIMES));
    let before = std::fs::read(&keys).unwrap();
    kinspline()
        .args(["interpolate", &path_of(&keys), "--step", "0.1", "-o", &path_of(&keys)])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("refusing to overwrite an input"));
    assert_eq!(std::fs::read(&keys).unwrap(), before);
    kinspline()
        .args(["interpolate", &path_of(&d.path("missing.csv")), "--step", "0.1"])
        .assert()
        .code(3)
        .stderr(predicate::str::contains("missing.csv: cannot read"));
    kinspline()
        .args(["interpolate", &path_of(d.0.path()), "--step", "0.1"])
        .assert()
        .code(3)
        .stderr(predicate::str::contains("is a directory"));
    kinspline()
        .args(["interpolate", &path_of(&keys), "--step", "0.1", "-o", &path_of(d.0.path())])
        .assert()
        .code(3)
        .stderr(predicate::str::contains("is a directory"));
    kinspline().args(["interpolate", &path_of(&keys), "--step", "-1"]).assert().code(2);
    kinspline().args(["interpolate", &path_of(&keys)]).assert().code(2);
    d.only(&["k.csv"]);
}

#[test]
fn help_has_examples() {
    for sub in ["interpolate", "ham", "demo"] {
        kinspline().args([sub, "--help"]).assert().success().stdout(predicate::str::contains("Examples:"));
    }
    kinspline().args(["interpolate", "--help"]).assert().stdout(predicate::str::contains("--preset paper"));
}
