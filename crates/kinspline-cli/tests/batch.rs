//! `kinspline interpolate` on several key tables with `--output-dir`: one output per input,
//! each the bytes of the single-file run; folders; a bad file among good ones; the refusals
//! made before anything is written.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn pose(t: f64, k: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(20.0 * t.sin(), 5.0 * k * t, -3.0 * t * t),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.6 * t.sin(), 0.3 * k * t, -0.2 * (2.0 * t).cos())),
    )
}

const TIMES: [f64; 7] = [0.0, 0.4, 0.9, 1.5, 1.8, 2.5, 3.0];

/// A quaternion table of the motion `k` (with a `body` column when `bodies` are named), fields
/// split at `sep`.
fn table(k: f64, bodies: &[&str], sep: &str) -> String {
    let mut cols = vec!["time", "qw", "qx", "qy", "qz", "x", "y", "z"];
    if !bodies.is_empty() {
        cols.insert(0, "body");
    }
    let mut s = cols.join(sep) + "\n";
    for (j, body) in bodies.iter().map(Some).chain(bodies.is_empty().then_some(None)).enumerate() {
        for &t in &TIMES {
            let p = pose(t, k + j as f64);
            let (q, d) = (p.rotation, p.translation.vector);
            let mut v: Vec<String> = [t, q.w, q.i, q.j, q.k, d.x, d.y, d.z].iter().map(|x| x.to_string()).collect();
            if let Some(b) = body {
                v.insert(0, b.to_string());
            }
            s.push_str(&(v.join(sep) + "\n"));
        }
    }
    s
}

/// The messages of the refusals, each a row of docs/errors.md (checked below).
const NEEDS_DIR: &str =
    "kinspline: 2 inputs need --output-dir DIR (one output each, named after its input); -o writes one output\n";
const CONFLICT: &str = "error: the argument '--output <OUTPUT>' cannot be used with '--output-dir <DIR>'";
const STDIN_AMONG: &str =
    "kinspline: - (standard input) can only be the only input, not one of 2: name the files instead\n";
const STDIN_TO_DIR: &str =
    "kinspline: - (standard input) has no file name to name an output in --output-dir by: use -o\n";
const EMPTY_FOLDER: &str =
    "kinspline: empty: no pose tables in the folder (files ending in .csv or .tsv; subfolders are not read)\n";
const SHARED_OUTPUT: &str = "kinspline: a.csv and tabs/a.tsv would both be written to out/a.csv (an output is named \
                             after its input without the extension): rename one, or give it another --output-dir\n";
const ONTO_INPUT: &str =
    "kinspline: in/./a.csv: refusing to overwrite the input in/a.csv; choose another --output-dir\n";
const NO_FOLDER: &str = "kinspline: out: cannot create the folder: File exists (os error 17)\n";
const SOME_FAILED: &str = "kinspline: wrote 2 of 4 files to out; failed: b.csv, missing.csv\n";
const FOLDER_ALONE: &str = "kinspline: trials: is a directory (its pose tables need --output-dir DIR)\n";

/// A table with text in a number column: row 3, column 6 (`x`).
const BAD: &str = "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,1,0,0,0,abc,0,0\n2,1,0,0,0,2,0,0\n";

struct Dir(tempfile::TempDir);

impl Dir {
    fn new() -> Self {
        Dir(tempfile::tempdir().unwrap())
    }
    fn file(&self, name: &str, content: &str) -> PathBuf {
        let p = self.0.path().join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, content).unwrap();
        p
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.path().join(name)
    }
    /// `kinspline ARGS` run in the directory (so that messages name files as given).
    fn run(&self, args: &[&str]) -> Run {
        let out = Command::cargo_bin("kinspline").unwrap().current_dir(self.0.path()).args(args).output().unwrap();
        Run { code: out.status.code().unwrap(), stdout: out.stdout, stderr: String::from_utf8(out.stderr).unwrap() }
    }
    /// The names in a folder, sorted (none if it does not exist).
    fn names(&self, folder: &str) -> Vec<String> {
        let Ok(entries) = std::fs::read_dir(self.path(folder)) else { return Vec::new() };
        let mut v: Vec<String> = entries.map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        v.sort();
        v
    }
}

struct Run {
    code: i32,
    stdout: Vec<u8>,
    stderr: String,
}

/// The single-file run of `keys` with `options`: its output and its standard error.
fn single(d: &Dir, keys: &str, options: &[&str]) -> (Vec<u8>, String) {
    let r = d.run(&[&["interpolate", keys], options, &["-o", "-"]].concat());
    assert_eq!(r.code, 0, "{keys}: {}", r.stderr);
    (r.stdout, r.stderr)
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn several_files_give_one_output_each_the_bytes_of_the_single_file_run() {
    let d = Dir::new();
    d.file("walk.csv", &table(1.0, &[], ","));
    d.file("two.csv", &table(2.0, &["a", "b"], ","));
    d.file("data/run.tsv", &table(0.5, &[], "\t"));
    d.file("q.csv", "time\n0.25\n1\n2.75\n");
    for options in [&["--rate", "40", "--velocities", "--explain"][..], &["--at", "q.csv", "--rotation-form", "matrix"]]
    {
        let _ = std::fs::remove_dir_all(d.path("out"));
        let inputs = ["walk.csv", "two.csv", "data/run.tsv"];
        let r = d.run(&[&["interpolate"], &inputs[..], options, &["--output-dir", "out"]].concat());
        assert_eq!(r.code, 0, "{}", r.stderr);
        assert_eq!(d.names("out"), ["run.csv", "two.csv", "walk.csv"]);
        // Each output and each file's messages are the single-file run's, in input order.
        let mut stderr = String::new();
        for (input, output) in inputs.iter().zip(["walk.csv", "two.csv", "run.csv"]) {
            let (bytes, messages) = single(&d, input, options);
            assert!(read(&d.path("out").join(output)) == bytes, "{input} → out/{output} differs from the single run");
            stderr.push_str(&messages);
        }
        assert_eq!(r.stderr, stderr + "kinspline: wrote 3 files to out\n");
    }
    // --quiet leaves out the choices and the closing line.
    let r = d.run(&["interpolate", "walk.csv", "two.csv", "--rate", "40", "--output-dir", "out", "-q"]);
    assert_eq!((r.code, r.stderr.as_str()), (0, ""));
}

#[test]
fn a_folder_gives_its_pose_tables_sorted_by_name_and_not_its_subfolders() {
    let d = Dir::new();
    d.file("trials/b.csv", &table(1.0, &[], ","));
    d.file("trials/a.TSV", &table(2.0, &[], "\t"));
    d.file("trials/notes.txt", "not a table\n");
    d.file("trials/.hidden.csv", "not a table\n");
    d.file("trials/deeper/c.csv", &table(3.0, &[], ","));
    d.file("extra.csv", &table(4.0, &[], ","));
    let r = d.run(&["interpolate", "trials/", "extra.csv", "--rate", "20", "--output-dir", "dense"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(d.names("dense"), ["a.csv", "b.csv", "extra.csv"]);
    assert!(read(&d.path("dense/a.csv")) == single(&d, "trials/a.TSV", &["--rate", "20"]).0);
    let order: Vec<&str> = r.stderr.lines().map(|l| l.split(':').nth(1).unwrap().trim()).collect();
    assert_eq!(order, ["trials/a.TSV", "trials/b.csv", "extra.csv", "wrote 3 files to dense"]);
    // A folder with no pose table is an error naming it; nothing is created.
    d.file("empty/notes.txt", "");
    let r = d.run(&["interpolate", "empty", "--rate", "20", "--output-dir", "none"]);
    assert_eq!((r.code, r.stderr.as_str()), (2, EMPTY_FOLDER));
    assert!(!d.path("none").exists());
}

#[test]
fn a_bad_file_is_reported_as_alone_and_the_others_are_written() {
    let d = Dir::new();
    d.file("a.csv", &table(1.0, &[], ","));
    d.file("b.csv", BAD);
    d.file("c.csv", &table(2.0, &[], ","));
    let alone = d.run(&["interpolate", "b.csv", "--rate", "10", "-o", "b-out.csv"]);
    assert_eq!(alone.code, 1);
    assert_eq!(alone.stderr, "kinspline: b.csv:3:6: column 'x': 'abc' is not a number\n");
    let r = d.run(&["interpolate", "a.csv", "b.csv", "missing.csv", "c.csv", "--rate", "10", "--output-dir", "out"]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert_eq!(d.names("out"), ["a.csv", "c.csv"], "the good files written, no partial file left");
    let (a_out, a_messages) = single(&d, "a.csv", &["--rate", "10"]);
    let (c_out, c_messages) = single(&d, "c.csv", &["--rate", "10"]);
    assert_eq!(
        r.stderr,
        [
            &a_messages,
            &alone.stderr,
            "kinspline: missing.csv: cannot read: No such file or directory (os error 2)\n",
            &c_messages,
            SOME_FAILED,
        ]
        .concat()
    );
    assert!(read(&d.path("out/a.csv")) == a_out && read(&d.path("out/c.csv")) == c_out);
}

#[test]
fn messages_that_do_not_name_the_file_get_its_name() {
    let d = Dir::new();
    d.file("a.csv", &table(1.0, &[], ","));
    d.file("q.csv", "time\n0.5\n7\n");
    let r = d.run(&["interpolate", "a.csv", "--at", "q.csv", "--output-dir", "out", "-q"]);
    assert_eq!(r.code, 1);
    assert_eq!(
        r.stderr,
        "kinspline: a.csv: q.csv:3: query 7 is outside the range [0, 3] (use --clamp or --skip-outside)\n\
         kinspline: wrote 0 of 1 files to out; failed: a.csv\n"
    );
}

#[test]
fn two_inputs_onto_one_output_are_refused_before_anything_is_written() {
    let d = Dir::new();
    d.file("a.csv", &table(1.0, &[], ","));
    d.file("b.csv", &table(1.0, &[], ","));
    d.file("tabs/a.tsv", &table(2.0, &[], "\t"));
    let r = d.run(&["interpolate", "a.csv", "b.csv", "tabs", "--rate", "10", "--output-dir", "out"]);
    assert_eq!((r.code, r.stderr.as_str()), (2, SHARED_OUTPUT));
    assert!(!d.path("out").exists(), "nothing written, not even the folder");
}

#[test]
fn several_inputs_need_an_output_folder() {
    let d = Dir::new();
    d.file("a.csv", &table(1.0, &[], ","));
    d.file("b.csv", &table(1.0, &[], ","));
    let r = d.run(&["interpolate", "a.csv", "b.csv", "--rate", "10"]);
    assert_eq!((r.code, r.stderr.as_str()), (2, NEEDS_DIR));
    let r = d.run(&["interpolate", "a.csv", "b.csv", "--rate", "10", "-o", "x.csv", "--output-dir", "out"]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.starts_with(CONFLICT), "{}", r.stderr);
    // A folder alone is still not a file.
    std::fs::create_dir(d.path("trials")).unwrap();
    let r = d.run(&["interpolate", "trials", "--rate", "10", "-o", "x.csv"]);
    assert_eq!((r.code, r.stderr.as_str()), (3, FOLDER_ALONE));
    assert_eq!(d.names("."), ["a.csv", "b.csv", "trials"]);
}

#[test]
fn an_output_onto_an_input_is_refused() {
    let d = Dir::new();
    let a = d.file("in/a.csv", &table(1.0, &[], ","));
    d.file("in/b.tsv", &table(2.0, &[], "\t"));
    let before = read(&a);
    for inputs in [&["in/a.csv"][..], &["in/b.tsv", "in/a.csv"], &["in"]] {
        let r = d.run(&[&["interpolate"], inputs, &["--rate", "10", "--output-dir", "in/."]].concat());
        assert_eq!((r.code, r.stderr.as_str()), (2, ONTO_INPUT), "{inputs:?}");
        assert_eq!(d.names("in"), ["a.csv", "b.tsv"], "nothing written");
    }
    assert!(read(&a) == before);
}

#[test]
fn standard_input_is_only_a_single_input() {
    let d = Dir::new();
    d.file("a.csv", &table(1.0, &[], ","));
    let r = d.run(&["interpolate", "a.csv", "-", "--rate", "10", "--output-dir", "out"]);
    assert_eq!((r.code, r.stderr.as_str()), (2, STDIN_AMONG));
    let r = d.run(&["interpolate", "-", "--rate", "10", "--output-dir", "out"]);
    assert_eq!((r.code, r.stderr.as_str()), (2, STDIN_TO_DIR));
    assert!(!d.path("out").exists());
}

#[test]
fn an_output_folder_that_cannot_be_made_is_a_file_system_error() {
    let d = Dir::new();
    d.file("a.csv", &table(1.0, &[], ","));
    d.file("out", "a file where the folder should be");
    let r = d.run(&["interpolate", "a.csv", "--rate", "10", "--output-dir", "out"]);
    assert_eq!((r.code, r.stderr.as_str()), (3, NO_FOLDER));
}

#[test]
fn docs_errors_md_carries_every_batch_message() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/errors.md")).unwrap();
    for m in [
        NEEDS_DIR,
        CONFLICT,
        STDIN_AMONG,
        STDIN_TO_DIR,
        EMPTY_FOLDER,
        SHARED_OUTPUT,
        ONTO_INPUT,
        NO_FOLDER,
        SOME_FAILED,
        FOLDER_ALONE,
    ] {
        let m = m.trim_end().replace('|', "\\|");
        assert!(doc.contains(&format!("`{m}`")), "docs/errors.md lacks `{m}`");
    }
}
