//! Issue 16, "a researcher's first afternoon without surprises": one test per numbered item,
//! on tables the tests write (and, where the issue found the problem, on the shared OptiTrack
//! sprint). Items 10 (the default's choice line) and 12 (figures) are tested elsewhere.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn kinspline() -> Command {
    Command::cargo_bin("kinspline").unwrap()
}

/// A smooth motion (mm, rad).
fn pose(t: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(20.0 * t.sin(), 5.0 * t, -3.0 * t * t),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.6 * t.sin(), 0.3 * t, -0.2 * (2.0 * t).cos())),
    )
}

/// One CSV row of a pose: `t,qw,qx,qy,qz,x,y,z`.
fn row(t: f64, p: &Isometry3<f64>) -> String {
    let (q, d) = (p.rotation, p.translation.vector);
    format!("{t},{},{},{},{},{},{},{}", q.w, q.i, q.j, q.k, d.x, d.y, d.z)
}

const HEADER: &str = "time,qw,qx,qy,qz,x,y,z";

fn table(times: &[f64]) -> String {
    let mut s = format!("{HEADER}\n");
    for &t in times {
        s.push_str(&row(t, &pose(t)));
        s.push('\n');
    }
    s
}

struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

fn run(dir: &Path, args: &[&str]) -> Run {
    let o = kinspline().current_dir(dir).args(args).output().unwrap();
    Run {
        code: o.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&o.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&o.stderr).into_owned(),
    }
}

fn ok(dir: &Path, args: &[&str]) -> Run {
    let r = run(dir, args);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    r
}

/// (header, rows) of a CSV text.
fn parse(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    (header, lines.map(|l| l.split(',').map(String::from).collect()).collect())
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name} in {header:?}"))
}

fn numbers(rows: &[Vec<String>], c: usize) -> Vec<f64> {
    rows.iter().map(|r| r[c].parse().unwrap()).collect()
}

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().unwrap()
}

fn write(d: &Path, name: &str, content: &str) -> PathBuf {
    let p = d.join(name);
    std::fs::write(&p, content).unwrap();
    p
}

/// 100 Hz keys on [0, 1] and [3, 4]: one 2 s gap between rows 102 and 103.
fn gappy_keys() -> String {
    let times: Vec<f64> = (0..=100).chain(300..=400).map(|i| i as f64 / 100.0).collect();
    table(&times)
}

// 1. Long gaps are reported, and can be left empty or flagged.
#[test]
fn item1_long_gaps_are_warned_and_can_be_left_empty_or_marked() {
    let d = dir();
    write(d.path(), "keys.csv", &gappy_keys());
    let bridged = ok(d.path(), &["interpolate", "keys.csv", "--rate", "100"]);
    assert!(
        bridged.stderr.contains(
            "keys.csv: 1 gap(s) longer than 10 × the median key spacing 0.01: 2 from 1 to 3 (rows 102–103); bridged"
        ),
        "{}",
        bridged.stderr
    );
    let (h, all) = parse(&bridged.stdout);
    let t = col(&h, "time");
    let inside = |r: &Vec<String>| (1.0 + 1e-9..3.0 - 1e-9).contains(&r[t].parse::<f64>().unwrap());
    assert_eq!(all.iter().filter(|r| inside(r)).count(), 199);

    // --max-gap leaves the gap's queries out.
    let empty = ok(d.path(), &["interpolate", "keys.csv", "--rate", "100", "--max-gap", "0.5"]);
    assert!(empty.stderr.contains("longer than --max-gap 0.5: 2 from 1 to 3 (rows 102–103); left empty"));
    let (_, rows) = parse(&empty.stdout);
    assert_eq!(rows.len(), all.len() - 199);
    assert!(!rows.iter().any(inside));

    // --keep-gaps writes them as NaN; --gap-column flags exactly those rows.
    let kept =
        ok(d.path(), &["interpolate", "keys.csv", "--rate", "100", "--max-gap", "0.5", "--keep-gaps", "--gap-column"]);
    let (h, rows) = parse(&kept.stdout);
    assert_eq!(rows.len(), all.len());
    let (x, gap) = (col(&h, "x"), col(&h, "gap"));
    for r in &rows {
        assert_eq!(r[gap] == "1", inside(r), "{r:?}");
        assert_eq!(r[x] == "NaN", inside(r), "{r:?}");
    }
    // Without --max-gap the column tells bridged rows from supported ones.
    let marked = ok(d.path(), &["interpolate", "keys.csv", "--rate", "100", "--gap-column"]);
    let (h, rows) = parse(&marked.stdout);
    let gap = col(&h, "gap");
    assert_eq!(rows.iter().filter(|r| r[gap] == "1").count(), 199);
    assert!(rows.iter().all(|r| r[col(&h, "x")] != "NaN"));
}

/// The sprint's `SWL` cluster (OptiTrack, 120 Hz) as poses, if the shared data are there.
fn sprint_swl(d: &Path) -> Option<PathBuf> {
    let data = kinspline_io::shared_data_dir()?;
    let c3d = data.join("kineticstoolkit/kinematics_basket_sprint.c3d");
    let out = d.join("swl.csv");
    let cluster = "SWL:Marker1,SWL:Marker2,SWL:Marker3,SWL:Marker4";
    // Complete frames only: the poses issue 14's gaps were measured on.
    ok(d, &["markers", c3d.to_str().unwrap(), "--cluster", cluster, "--complete-only", "-o", out.to_str().unwrap()]);
    Some(out)
}

#[test]
fn item1_the_sprints_six_second_gap_is_reported_and_not_invented() {
    let d = dir();
    let Some(swl) = sprint_swl(d.path()) else { return };
    let swl = swl.to_str().unwrap();
    let (h, keys) = parse(&std::fs::read_to_string(swl).unwrap());
    let measured = numbers(&keys, col(&h, "y"));
    let (lo, hi) = measured.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let bridged = ok(d.path(), &["interpolate", swl, "--rate", "120"]);
    assert!(bridged.stderr.contains("5.9 from 18.1 to 24"), "{}", bridged.stderr);
    let empty = ok(d.path(), &["interpolate", swl, "--rate", "120", "--max-gap", "0.5"]);
    let (h, rows) = parse(&empty.stdout);
    let y = numbers(&rows, col(&h, "y"));
    let margin = 0.1 * (hi - lo);
    assert!(y.iter().all(|v| (lo - margin..=hi + margin).contains(v)), "y leaves [{lo}, {hi}]");
}

/// 100 Hz poses with frames 20..30 (10 frames) and 50..61 (11 frames) missing, with `rms`
/// and `frame` columns as `kinspline markers` writes them.
fn series_with_gaps() -> String {
    let mut s = format!("{HEADER},rms,frame\n");
    for f in (0..100).filter(|f| !(20..30).contains(f) && !(50..61).contains(f)) {
        let t = f as f64 / 100.0;
        s.push_str(&format!("{},0.0{},{f}\n", row(t, &pose(t)), f % 7));
    }
    s
}

// 2. fill: gaps counted in missing frames, frames or seconds, rounded limits, other columns
// kept, a warning when a fill leaves the measured range.
#[test]
fn item2_fill_counts_missing_frames_and_keeps_frame_and_rms() {
    let d = dir();
    write(d.path(), "poses.csv", &series_with_gaps());
    for limit in [None, Some("10f"), Some("0.1")] {
        let mut args = vec!["fill", "poses.csv"];
        if let Some(l) = limit {
            args.extend(["--max-gap", l]);
        }
        let r = ok(d.path(), &args);
        assert!(
            r.stderr.contains("gap of 11 frames (0.11) from 0.49 to 0.61 (rows 41–42) exceeds --max-gap 10 frames"),
            "{limit:?}: {}",
            r.stderr
        );
        assert!(r.stderr.contains("10 frames filled, 11 in gaps over the limit"), "{}", r.stderr);
        let (h, rows) = parse(&r.stdout);
        assert_eq!(&h[h.len() - 3..], ["rms", "frame", "filled"]);
        let (frame, rms, filled) = (col(&h, "frame"), col(&h, "rms"), col(&h, "filled"));
        let frames: Vec<i64> = rows.iter().map(|r| r[frame].parse().unwrap()).collect();
        let want: Vec<i64> = (0..100).filter(|f| !(50..61).contains(f)).collect();
        assert_eq!(frames, want, "the filled rows carry their frame numbers");
        for r in &rows {
            assert_eq!(r[filled] == "1", r[rms].is_empty(), "{r:?}");
        }
    }
    // 9 frames allowed: the 10-frame gap is refused too.
    let r = ok(d.path(), &["fill", "poses.csv", "--max-gap", "9f"]);
    assert!(r.stderr.contains("gap of 10 frames (0.1) from 0.19 to 0.3 (rows 21–22) exceeds --max-gap 9 frames"));
}

#[test]
fn item2_a_fill_that_leaves_the_measured_range_is_warned() {
    // A smooth motion's fill stays inside: no warning.
    let d = dir();
    write(d.path(), "poses.csv", &series_with_gaps());
    let r = ok(d.path(), &["fill", "poses.csv"]);
    assert!(!r.stderr.contains("measured range"), "{}", r.stderr);
    // Filled times are on the frames as written (0.21, not 0.21000000000000002).
    let (h, rows) = parse(&r.stdout);
    assert!(rows.iter().any(|r| r[col(&h, "time")] == "0.21"));
    assert!(rows.iter().all(|r| r[col(&h, "time")].len() <= 4), "two decimals at most");
    // The sprint's 707-frame gap of the wheel cluster, filled on purpose, leaves y's range.
    let Some(swl) = sprint_swl(d.path()) else { return };
    let r = ok(d.path(), &["fill", swl.to_str().unwrap(), "--max-gap", "800f"]);
    assert!(r.stderr.contains("the fill from 18.1 to 24 leaves the measured range of y by"), "{}", r.stderr);
}

// 3. --step and --rate times are written as the user wrote them.
#[test]
fn item3_step_and_rate_times_do_not_drift() {
    let d = dir();
    let times: Vec<f64> = (0..=56).map(|i| i as f64 / 10.0).collect();
    write(d.path(), "keys.csv", &table(&times));
    let r = ok(d.path(), &["interpolate", "keys.csv", "--step", "0.1"]);
    let (h, rows) = parse(&r.stdout);
    let t = col(&h, "time");
    let texts: Vec<&str> = rows.iter().map(|r| r[t].as_str()).collect();
    assert_eq!(texts.len(), 57);
    for (i, s) in texts.iter().enumerate() {
        assert_eq!(s.parse::<f64>().unwrap(), i as f64 / 10.0, "row {i}");
        assert!(s.split('.').nth(1).map_or(0, str::len) <= 1, "row {i}: {s}");
    }
    assert!(texts.contains(&"0.3") && texts.contains(&"5.6"));
    // --rate R: i / R exactly.
    let r = ok(d.path(), &["interpolate", "keys.csv", "--rate", "3"]);
    let (h, rows) = parse(&r.stdout);
    let got = numbers(&rows, col(&h, "time"));
    assert!(got.iter().enumerate().all(|(i, &v)| v == i as f64 / 3.0), "{got:?}");
}

// 4. Scalar-last quaternions under scalar-first labels get one warning.
#[test]
fn item4_scalar_last_quaternions_are_warned_once() {
    let d = dir();
    let mut s = format!("body,{HEADER}\n");
    for body in ["a", "b"] {
        for i in 0..10 {
            let t = i as f64 / 10.0;
            let q = UnitQuaternion::from_euler_angles(0.01 * t, 0.3 * t, 1.2 * t);
            // x, y, z, w written under qw, qx, qy, qz.
            s.push_str(&format!("{body},{t},{},{},{},{},0,0,{t}\n", q.i, q.j, q.k, q.w));
        }
    }
    write(d.path(), "last.csv", &s);
    let r = ok(d.path(), &["interpolate", "last.csv", "--step", "0.05"]);
    assert_eq!(r.stderr.matches("probably scalar-last").count(), 1, "{}", r.stderr);
    write(d.path(), "keys.csv", &table(&[0.0, 0.4, 0.9, 1.5]));
    assert!(!ok(d.path(), &["interpolate", "keys.csv", "--step", "0.1"]).stderr.contains("scalar-last"));
    assert!(ok(d.path(), &["ham", "last.csv"]).stderr.contains("probably scalar-last"));
}

// 5. Semicolons (with decimal commas) and tabs are read like commas.
#[test]
fn item5_semicolon_decimal_comma_and_tab_tables_read_as_csv() {
    let d = dir();
    let csv = table(&[0.0, 0.4, 0.9, 1.5, 1.8, 2.5]);
    write(d.path(), "keys.csv", &csv);
    write(d.path(), "keys-excel.csv", &csv.replace(',', ";").replace('.', ","));
    write(d.path(), "keys.tsv", &csv.replace(',', "\t"));
    write(d.path(), "q.csv", "time\n0.25\n1.75\n");
    write(d.path(), "q-excel.csv", "time;note\n0,25;a\n1,75;b\n");
    let want = ok(d.path(), &["interpolate", "keys.csv", "--at", "q.csv"]).stdout;
    assert_eq!(ok(d.path(), &["interpolate", "keys-excel.csv", "--at", "q-excel.csv"]).stdout, want);
    assert_eq!(ok(d.path(), &["interpolate", "keys.tsv", "--at", "q.csv"]).stdout, want);
    let given = ["interpolate", "keys-excel.csv", "--at", "q.csv", "--delimiter", ";", "--decimal-comma"];
    assert_eq!(ok(d.path(), &given).stdout, want);
    // A delimiter given wrongly: the message says what the header looked like.
    let r = run(d.path(), &["interpolate", "keys-excel.csv", "--at", "q.csv", "--delimiter", "tab"]);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("the header is one column split at tab"), "{}", r.stderr);
}

/// Keys of a CT-like series by flexion angle, from `from` to `to` in steps of 15°.
fn flexion_series(angles: &[f64]) -> String {
    let mut s = String::from("flexion_deg,qw,qx,qy,qz,x,y,z\n");
    for &a in angles {
        s.push_str(&format!("{}\n", row(a, &pose(a / 60.0))));
    }
    s
}

// 6. A strictly decreasing parameter is interpolated in the caller's order.
#[test]
fn item6_a_decreasing_parameter_is_accepted_and_kept_in_order() {
    let d = dir();
    let up: Vec<f64> = (0..=9).map(|k| -75.0 + 15.0 * k as f64).collect();
    let down: Vec<f64> = up.iter().rev().copied().collect();
    write(d.path(), "up.csv", &flexion_series(&up));
    write(d.path(), "down.csv", &flexion_series(&down));
    let args = |f: &'static str| ["interpolate", f, "--by", "flexion_deg", "--step", "5", "--preset", "paper"];
    let (h, inc) = parse(&ok(d.path(), &args("up.csv")).stdout);
    let (_, dec) = parse(&ok(d.path(), &args("down.csv")).stdout);
    let a = numbers(&dec, col(&h, "flexion_deg"));
    assert_eq!((a[0], a[1], *a.last().unwrap(), a.len()), (60.0, 55.0, -75.0, 28));
    let mut reversed = inc.clone();
    reversed.reverse();
    for (r, s) in dec.iter().zip(&reversed) {
        for c in 0..r.len() {
            let (x, y): (f64, f64) = (r[c].parse().unwrap(), s[c].parse().unwrap());
            assert!((x - y).abs() < 1e-9, "{r:?} vs {s:?}");
        }
    }
    // ham takes it too, rows in the file's order.
    let (h, ham) = parse(&ok(d.path(), &["ham", "down.csv", "--by", "flexion_deg"]).stdout);
    assert_eq!(numbers(&ham, col(&h, "flexion_deg")), down);
    // Non-monotonic stays an error.
    write(d.path(), "zigzag.csv", &flexion_series(&[0.0, 15.0, 10.0]));
    let r = run(d.path(), &["interpolate", "zigzag.csv", "--by", "flexion_deg", "--step", "1"]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.contains("zigzag.csv:4:1: column 'flexion_deg'") && r.stderr.contains("monotonic"),
        "{}",
        r.stderr
    );
}

/// Bodies `a` (the motion) and `b` (the motion shifted by 100 mm in x), keys on [0, 2.5].
fn two_bodies() -> String {
    let mut s = format!("body,{HEADER}\n");
    for (body, dx) in [("a", 0.0), ("b", 100.0)] {
        for t in [0.0, 0.4, 0.9, 1.5, 1.8, 2.5] {
            s.push_str(&format!("{body},{}\n", row(t, &(Isometry3::translation(dx, 0.0, 0.0) * pose(t)))));
        }
    }
    s
}

// 7. A body column in the --at file: each row asks one body.
#[test]
fn item7_at_with_a_body_column_asks_each_row_of_its_body() {
    let d = dir();
    write(d.path(), "keys.csv", &two_bodies());
    write(d.path(), "q.csv", "body,time\na,0.5\nb,1.0\nb,2.0\na,2.25\n");
    let (h, rows) = parse(&ok(d.path(), &["interpolate", "keys.csv", "--at", "q.csv"]).stdout);
    let asked: Vec<(String, f64)> =
        rows.iter().map(|r| (r[col(&h, "body")].clone(), r[col(&h, "time")].parse().unwrap())).collect();
    let want: Vec<(String, f64)> =
        [("a", 0.5), ("a", 2.25), ("b", 1.0), ("b", 2.0)].iter().map(|(b, t)| (b.to_string(), *t)).collect();
    assert_eq!(asked, want);
    // b's row is a's shifted by 100 in x, at the same time.
    let x = col(&h, "x");
    write(d.path(), "qa.csv", "body,time\na,1.0\n");
    let (_, a_at_1) = parse(&ok(d.path(), &["interpolate", "keys.csv", "--at", "qa.csv"]).stdout);
    let (xa, xb): (f64, f64) = (a_at_1[0][x].parse().unwrap(), rows[2][x].parse().unwrap());
    assert!((xb - xa - 100.0).abs() < 1e-9, "{xa} {xb}");
    // Keys without bodies cannot honour it: refused.
    write(d.path(), "single.csv", &table(&[0.0, 1.0, 2.0]));
    let r = run(d.path(), &["interpolate", "single.csv", "--at", "q.csv"]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.contains("q.csv has a body column but single.csv has none"), "{}", r.stderr);
}

// 8. --keep-going holds for every per-body failure.
#[test]
fn item8_keep_going_writes_the_good_bodies_whatever_fails_in_the_others() {
    let d = dir();
    let good =
        |b: &str| (0..6).map(|i| format!("{b},{}\n", row(i as f64 * 0.5, &pose(i as f64 * 0.5)))).collect::<String>();
    let one_row = format!("one,{}\n", row(0.0, &pose(0.0)));
    let repeated =
        format!("rep,{}\nrep,{}\nrep,{}\n", row(0.0, &pose(0.0)), row(0.5, &pose(0.5)), row(0.5, &pose(0.5)));
    let bad_number = format!("text,{}\ntext,0.5,1,0,0,0,abc,0,0\n", row(0.0, &pose(0.0)));
    let keys = format!("body,{HEADER}\n{}{one_row}{repeated}{bad_number}{}", good("a"), good("z"));
    write(d.path(), "keys.csv", &keys);
    let r = run(d.path(), &["interpolate", "keys.csv", "--step", "0.25", "--keep-going", "-o", "out.csv"]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("3 of 5 bodies failed"), "{}", r.stderr);
    for fragment in
        ["body 'one' has only one row", "repeats the previous row's 0.5 of body 'rep'", "'abc' is not a number"]
    {
        assert!(r.stderr.contains(fragment), "{fragment}: {}", r.stderr);
    }
    let (h, rows) = parse(&std::fs::read_to_string(d.path().join("out.csv")).unwrap());
    let bodies: std::collections::BTreeSet<&str> = rows.iter().map(|r| r[col(&h, "body")].as_str()).collect();
    assert_eq!(bodies.into_iter().collect::<Vec<_>>(), ["a", "z"]);
    assert_eq!(rows.len(), 2 * 11);
    // Without --keep-going: nothing written, every failure listed, the hint given.
    std::fs::remove_file(d.path().join("out.csv")).unwrap();
    let r = run(d.path(), &["interpolate", "keys.csv", "--step", "0.25", "-o", "out.csv"]);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("(the other 2 are fine: --keep-going writes them)"), "{}", r.stderr);
    assert!(!d.path().join("out.csv").exists());
    // A query outside one body's range fails that body only.
    write(
        d.path(),
        "short.csv",
        &format!("body,{HEADER}\n{}b,{}\nb,{}\n", good("a"), row(0.0, &pose(0.0)), row(1.0, &pose(1.0))),
    );
    write(d.path(), "q.csv", "time\n0.5\n2\n");
    let r = run(d.path(), &["interpolate", "short.csv", "--at", "q.csv", "--keep-going", "-o", "out.csv"]);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("q.csv:3: query 2 is outside the range [0, 1] of body 'b'"), "{}", r.stderr);
    let (_, rows) = parse(&std::fs::read_to_string(d.path().join("out.csv")).unwrap());
    assert_eq!(rows.len(), 2);
}

/// A gold standard of 31 poses of a body named `name`.
fn gold(name: &str) -> String {
    let mut s = format!("body,{HEADER}\n");
    for i in 0..31 {
        let t = i as f64 / 30.0;
        s.push_str(&format!("{name},{}\n", row(t, &pose(3.0 * t))));
    }
    s
}

// 9. validate --json - carries only the JSON on standard output.
#[test]
fn item9_validate_json_to_stdout_is_only_json() {
    let d = dir();
    write(d.path(), "gold.csv", &gold("arm"));
    let r = ok(d.path(), &["validate", "gold.csv", "--decimate", "3", "--json", "-"]);
    let json: serde_json::Value = serde_json::from_str(&r.stdout).expect("standard output is JSON");
    assert_eq!(json["bodies"][0]["body"], "arm");
    assert!(r.stderr.contains("configuration"), "the table goes to standard error: {}", r.stderr);
}

// 11. Names: safe plot file names, `--only default`, ham's reference checked first, markers'
// labels listed.
#[test]
fn item11_names_files_and_listings() {
    let d = dir();
    write(d.path(), "gold.csv", &gold("boite:gauche_ext"));
    let r = ok(d.path(), &["validate", "gold.csv", "--decimate", "3", "--only", "default,paper", "--plot", "plots"]);
    assert!(r.stdout.contains("auto") && r.stdout.contains("paper"), "{}", r.stdout);
    for f in ["errors-boite_gauche_ext.png", "ham-boite_gauche_ext.svg"] {
        assert!(d.path().join("plots").join(f).exists(), "{f}");
    }
    write(d.path(), "poses.csv", &table(&[0.0, 0.5, 1.0]));
    let r = run(d.path(), &["ham", "poses.csv", "--reference", "index:5000", "-o", "-"]);
    assert_eq!(r.code, 2);
    assert_eq!(r.stdout, "", "nothing written before the error");
    assert!(
        r.stderr.contains("poses.csv: --reference index:5000 is past the last pose (it has 3 poses"),
        "{}",
        r.stderr
    );
    // markers without --cluster lists the labels.
    let frames: Vec<Vec<Option<[f32; 3]>>> = (0..4)
        .map(|f| vec![Some([f as f32 + 1.0, 0.0, 0.0]), if f == 0 { None } else { Some([0.0, 1.0, 0.0]) }])
        .collect();
    std::fs::write(d.path().join("t.c3d"), kinspline_io::c3d::write_c3d(&["Arm:M1", "Arm:M2"], 100.0, "mm", &frames))
        .unwrap();
    let r = ok(d.path(), &["markers", "t.c3d"]);
    assert_eq!(r.stdout, "label,present_percent\nArm:M1,100.0\nArm:M2,75.0\n");
    assert!(r.stderr.contains("give --cluster"), "{}", r.stderr);
}

#[test]
fn item11_markers_lists_the_sprints_labels() {
    let Some(data) = kinspline_io::shared_data_dir() else { return };
    let c3d = data.join("kineticstoolkit/kinematics_basket_sprint.c3d");
    let r = ok(Path::new("."), &["markers", c3d.to_str().unwrap()]);
    assert_eq!(r.stdout.lines().count(), 27, "a header and 26 markers");
    assert!(r.stdout.contains("\nArmL:Marker1,") && r.stdout.contains("\nSWL:Marker4,"));
}
