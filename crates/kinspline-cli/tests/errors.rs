//! The catalogue of bad inputs (docs/errors.md): every class with its exit code and message,
//! and no output left behind. The documentation is checked against this table, so neither can
//! drift: each row's message must appear in docs/errors.md.

use std::path::Path;

use assert_cmd::Command;

const GOOD: &str = "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,0.8,0.6,0,0,1,0,0\n2,0.6,0.8,0,0,2,1,0\n";

/// What a case runs on.
enum Input {
    /// A pose table for `interpolate --step 0.1`.
    Keys(String),
    /// `interpolate --at` with this query file on the good keys.
    Queries(&'static str),
    /// A C3D file for `markers --cluster A1,A2,A3`, built by `c3d()` and then altered.
    C3d(fn(&mut Vec<u8>)),
    /// A TRC file for `markers`.
    Trc(String),
    /// A BVH file for `bvh`.
    Bvh(String),
    /// A special case set up by name.
    Special(&'static str),
}

struct Case {
    class: &'static str,
    input: Input,
    code: i32,
    message: &'static str,
}

fn c3d() -> Vec<u8> {
    let frames: Vec<Vec<Option<[f32; 3]>>> =
        (0..5).map(|f| vec![Some([f as f32, 0.0, 0.0]), Some([0.0, 1.0, 0.0]), Some([0.0, 0.0, 1.0])]).collect();
    kinspline_io::c3d::write_c3d(&["A1", "A2", "A3"], 100.0, "mm", &frames)
}

/// Sets both frame counts of the C3D file `c3d()` writes: the header's last frame and
/// POINT:FRAMES (the reader follows the parameter; the header alone gives only a warning).
fn set_frames(b: &mut [u8], n: u16) {
    b[8..10].copy_from_slice(&n.to_le_bytes());
    let at = b.windows(6).position(|w| w == b"FRAMES").unwrap() + 10; // name, offset, type, 0 dims
    b[at..at + 2].copy_from_slice(&n.to_le_bytes());
}

fn trc(frames_in_header: usize) -> String {
    format!("PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t{frames_in_header}\t3\tmm\t100\t1\t2\nFrame#\tTime\tA1\t\t\tA2\t\t\tA3\t\t\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\n\n1\t0\t0\t0\t0\t1\t0\t0\t0\t1\t0\n2\t0.01\t0\t0\t0\t1\t0\t0\t0\t1\t1\n")
}

fn cases() -> Vec<Case> {
    let k = |s: &str| Input::Keys(s.to_string());
    let h = "time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n";
    vec![
        Case { class: "empty file", input: k(""), code: 1, message: "keys.csv: empty file (expected a header and at least two rows)" },
        Case { class: "header only", input: k("time,qw,qx,qy,qz,x,y,z\n"), code: 1, message: "keys.csv: header only: no data rows (at least two keys are needed)" },
        Case { class: "missing column", input: k("time,qw,qx,qy,x,y,z\n0,1,0,0,0,0,0\n"), code: 1, message: "keys.csv:1: missing column(s) qz" },
        Case { class: "missing parameter column", input: k("t,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n"), code: 1, message: "keys.csv:1: missing column 'time' (the parameter; columns are: t,qw,qx,qy,qz,x,y,z)" },
        Case { class: "duplicated column", input: k("time,qw,qx,qy,qz,x,y,z,y\n0,1,0,0,0,0,0,0,0\n"), code: 1, message: "keys.csv:1:9: column 'y': duplicated column (also column 7)" },
        Case { class: "ragged row", input: k(&format!("{h}1,1,0,0,0,0,0\n")), code: 1, message: "keys.csv:3: row has 7 fields but the header has 8" },
        Case { class: "text in a number column", input: k(&format!("{h}1,1,0,0,0,abc,0,0\n")), code: 1, message: "keys.csv:3:6: column 'x': 'abc' is not a number" },
        Case { class: "empty cell", input: k(&format!("{h}1,1,0,0,0,,0,0\n")), code: 1, message: "keys.csv:3:6: column 'x': missing value" },
        Case { class: "NaN", input: k(&format!("{h}1,1,0,0,0,0,NaN,0\n")), code: 1, message: "keys.csv:3:7: column 'y': 'NaN' is not a finite number" },
        Case { class: "±Inf", input: k(&format!("{h}1,1,0,0,0,0,0,-inf\n")), code: 1, message: "keys.csv:3:8: column 'z': '-inf' is not a finite number" },
        Case { class: "number too large to square", input: k(&format!("{h}1,1,0,0,0,1e200,0,0\n")), code: 1, message: "keys.csv:3:6: column 'x': '1e200' is too large (limit 1e150: its square must be finite)" },
        Case { class: "NaN parameter", input: k(&format!("{h}nan,1,0,0,0,0,0,0\n")), code: 1, message: "keys.csv:3:1: column 'time': 'nan' is not a finite number" },
        Case {
            class: "non-monotonic parameter",
            input: k(&format!("{h}1,1,0,0,0,0,0,0\n0.5,1,0,0,0,0,0,0\n")),
            code: 1,
            message: "keys.csv:4:1: column 'time': time 0.5 is smaller than the previous row's 1 (row 3), but the values increase from row 2: the parameter must be monotonic (strictly increasing or strictly decreasing)",
        },
        Case { class: "duplicated parameter", input: k(&format!("{h}0,1,0,0,0,0,0,0\n")), code: 1, message: "keys.csv:3:1: column 'time': time 0 repeats the previous row's 0 (row 2): values must strictly increase or strictly decrease" },
        Case {
            class: "delimiter not recognised",
            input: k("time qw qx qy qz x y z\n0 1 0 0 0 0 0 0\n1 1 0 0 0 1 0 0\n"),
            code: 1,
            message: "keys.csv:1: missing column 'time' (the parameter; columns are: time qw qx qy qz x y z); the header is one column split at ',': is the delimiter another? (',', ';', tab are detected; give --delimiter)",
        },
        Case { class: "fewer than two keys", input: k(h), code: 1, message: "keys.csv:2: the table has only one row; at least two keys are needed" },
        Case { class: "zero quaternion", input: k(&format!("{h}1,0,0,0,0,0,0,0\n")), code: 1, message: "keys.csv:3:2: column 'qw': zero quaternion" },
        Case { class: "non-unit quaternion", input: k(&format!("{h}1,0.5,0,0,0,0,0,0\n")), code: 1, message: "keys.csv:3:2: column 'qw': quaternion norm 0.500000 is not 1 (tolerance 1e-3)" },
        Case {
            class: "non-orthonormal matrix",
            input: k("time,r11,r12,r13,r21,r22,r23,r31,r32,r33,x,y,z\n0,1,0,0,0,1,0,0,0,1,0,0,0\n1,1,0.2,0,0,1,0,0,0,1,0,0,0\n"),
            code: 1,
            message: "keys.csv:3:2: column 'r11': matrix is not a rotation: ‖RᵀR − I‖ = 2.857e-1 exceeds 1e-3",
        },
        Case {
            class: "reflecting matrix",
            input: k("time,r11,r12,r13,r21,r22,r23,r31,r32,r33,x,y,z\n0,1,0,0,0,1,0,0,0,1,0,0,0\n1,1,0,0,0,1,0,0,0,-1,0,0,0\n"),
            code: 1,
            message: "keys.csv:3:2: column 'r11': rotation matrix has determinant -1.000000 ≤ 0 (a reflection or degenerate)",
        },
        Case {
            class: "homogeneous matrix with a bad last row",
            input: k("time,m11,m12,m13,m14,m21,m22,m23,m24,m31,m32,m33,m34,m41,m42,m43,m44\n0,1,0,0,0,0,1,0,0,0,0,1,0,0,0,0,1\n1,1,0,0,0,0,1,0,0,0,0,1,0,0,0,1,1\n"),
            code: 1,
            message: "keys.csv:3:14: column 'm41': the last row of a homogeneous matrix must be 0,0,0,1",
        },
        Case {
            class: "two consecutive keys 180° apart",
            input: k(&format!("{h}1,0,0,0,1,0,0,0\n")),
            code: 1,
            message: "keys.csv:3: the rotation from row 2 to row 3 is 180.0000° (a half turn): the way round is undetermined; add a pose in between",
        },
        Case { class: "query outside the range", input: Input::Queries("time\n0.5\n7\n"), code: 1, message: "q.csv:3: query 7 is outside the range [0, 2] (use --clamp or --skip-outside)" },
        Case { class: "text in the query file", input: Input::Queries("time\n0.5\nsoon\n"), code: 1, message: "q.csv:3:1: column 'time': 'soon' is not a number" },
        Case { class: "query file names a body the keys lack", input: Input::Special("query-body"), code: 1, message: "q.csv:3: body 'c' is not in keys.csv (its bodies: a, b)" },
        Case { class: "ham: reference index past the last pose", input: Input::Special("ham-reference"), code: 2, message: "keys.csv: --reference index:5000 is past the last pose (it has 3 poses: index:0 to index:2)" },
        Case { class: "C3D: wrong parameter block pointer", input: Input::C3d(|b| b[0] = 200), code: 1, message: "trial.c3d: parameter block pointer 200 points past the end of the file" },
        Case {
            class: "C3D: frame count past the end of the file",
            input: Input::C3d(|b| set_frames(b, 900)),
            code: 1,
            message: "trial.c3d: 900 frames of 48 bytes from byte 1024 need 44224 bytes, but the file has 1536 (truncated, or a wrong frame count)",
        },
        Case {
            class: "C3D: unknown processor type",
            input: Input::C3d(|b| b[512 + 3] = 7),
            code: 1,
            message: "trial.c3d: unknown processor type 7 at byte 515 (expected 84 Intel, 85 DEC or 86 MIPS); is the parameter block pointer (2) right?",
        },
        Case { class: "C3D: truncated", input: Input::C3d(|b| b.truncate(100)), code: 1, message: "trial.c3d: too short for a C3D header (100 bytes, need 512)" },
        Case { class: "TRC: a row with more values than the markers", input: Input::Trc(trc(2).replace("\t1\t0\n2\t", "\t1\t0\t5\n2\t")), code: 1, message: "trial.trc:7: row has 12 fields; 3 markers need 11" },
        Case {
            class: "fill-markers: a cluster label not in the file",
            input: Input::Special("fill-label"),
            code: 1,
            message: "trial.c3d: cluster A1,A2,B9: marker 'B9' is not in the file (markers: A1,A2,A3)",
        },
        Case {
            class: "fill-markers: fewer than three cluster markers ever visible",
            input: Input::Special("fill-two-visible"),
            code: 1,
            message: "trial.c3d: cluster A1,A2,A3: no frame has three of the cluster's 3 markers (at most 2 are visible together): a pose needs three",
        },
        Case { class: "fill-markers: output equal to the input", input: Input::Special("fill-overwrite"), code: 2, message: "./trial.c3d: refusing to overwrite an input file; choose another output" },
        Case { class: "two clusters with one body name", input: Input::Special("dupname"), code: 2, message: "clusters 1 and 2 would both be body 'a': give each cluster its own --name" },
        Case {
            class: "BVH: bad channel count",
            input: Input::Bvh("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 7 Xposition Yposition Zposition Zrotation Yrotation Xrotation Xrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.01\n0 0 0 0 0 0 0\n".into()),
            code: 1,
            message: "motion.bvh:5: joint Hips: channel count 7 must be 1 to 6",
        },
        Case { class: "missing input file", input: Input::Special("missing"), code: 3, message: "nothere.csv: cannot read: No such file or directory (os error 2)" },
        Case { class: "input is a directory", input: Input::Special("directory"), code: 3, message: ": is a directory" },
        Case { class: "unreadable input path", input: Input::Special("notdir"), code: 3, message: "keys.csv/inner.csv: cannot read: Not a directory (os error 20)" },
        Case { class: "output equal to an input", input: Input::Special("overwrite"), code: 2, message: "keys.csv: refusing to overwrite an input file; choose another output" },
        Case { class: "output in a missing directory", input: Input::Special("nodir"), code: 3, message: "no/such/out.csv: cannot write: No such file or directory (os error 2)" },
        Case { class: "write error mid-way (disk full, file size limit)", input: Input::Special("efbig"), code: 3, message: "out.csv: cannot write: File too large (os error 27)" },
        Case {
            class: "one body of a multi-body table fails",
            input: k("body,time,qw,qx,qy,qz,x,y,z\na,0,1,0,0,0,0,0,0\na,1,1,0,0,0,1,0,0\nb,0,1,0,0,0,0,0,0\nb,1,0,1,0,0,0,0,0\nc,0,1,0,0,0,0,0,0\nc,1,1,0,0,0,2,0,0\n"),
            code: 1,
            message: "1 of 3 bodies failed:\n  keys.csv:5: the rotation from row 4 to row 5 is 180.0000° (a half turn): the way round is undetermined; add a pose in between (body 'b')\n(the other 2 are fine: --keep-going writes them)",
        },
        Case {
            class: "ham: both ends as the reference",
            input: Input::Special("ham-ends"),
            code: 2,
            message: "keys.csv: --reference ends averages the helical translations of a spline (interpolate); ham reports the axes from one pose: use first, identity or index:N",
        },
        Case { class: "unknown option (usage)", input: Input::Special("usage"), code: 2, message: "unexpected argument '--frobnicate'" },
        Case { class: "plot: empty window", input: Input::Special("plot-empty-window"), code: 2, message: "--from 2 --to 1: the window is empty (--from must be below --to)" },
        Case { class: "plot: window after the last key", input: Input::Special("plot-late-window"), code: 2, message: "--from 50 is at or after the last key (2): nothing to draw" },
        Case { class: "plot: window with no key (ham, path)", input: Input::Special("plot-keyless-window"), code: 2, message: "--from 1.2 --to 1.4: no key in the window; widen it" },
        Case { class: "plot: text too large for the figure", input: Input::Special("plot-dpi-small"), code: 2, message: "--dpi 300 makes a 1200x900 figure 4 × 3 in, too small for its text (11¼ pt labels): use at least --size 2344x1758 at 300 dpi, or leave out --dpi (the text then scales with the figure)" },
        Case { class: "plot: resolution out of range", input: Input::Special("plot-dpi"), code: 2, message: "'10': the resolution must be 50 to 2400 dots per inch" },
    ]
}

/// Runs one case in a fresh directory; returns (exit code, stderr, files left in the directory).
fn run(case: &Case) -> (i32, String, Vec<String>) {
    let d = tempfile::tempdir().unwrap();
    let p = |n: &str| d.path().join(n).display().to_string();
    let mut cmd = Command::cargo_bin("kinspline").unwrap();
    cmd.current_dir(d.path());
    match &case.input {
        Input::Keys(s) => {
            std::fs::write(d.path().join("keys.csv"), s).unwrap();
            cmd.args(["interpolate", "keys.csv", "--step", "0.1", "-o", "out.csv"]);
        }
        Input::Queries(q) => {
            std::fs::write(d.path().join("keys.csv"), GOOD).unwrap();
            std::fs::write(d.path().join("q.csv"), q).unwrap();
            cmd.args(["interpolate", "keys.csv", "--at", "q.csv", "-o", "out.csv"]);
        }
        Input::C3d(alter) => {
            let mut b = c3d();
            alter(&mut b);
            std::fs::write(d.path().join("trial.c3d"), b).unwrap();
            cmd.args(["markers", "trial.c3d", "--cluster", "A1,A2,A3", "-o", "out.csv"]);
        }
        Input::Trc(s) => {
            std::fs::write(d.path().join("trial.trc"), s).unwrap();
            cmd.args(["markers", "trial.trc", "--cluster", "A1,A2,A3", "-o", "out.csv"]);
        }
        Input::Bvh(s) => {
            std::fs::write(d.path().join("motion.bvh"), s).unwrap();
            cmd.args(["bvh", "motion.bvh", "-o", "out.csv"]);
        }
        Input::Special(what) => {
            std::fs::write(d.path().join("keys.csv"), GOOD).unwrap();
            match *what {
                "missing" => cmd.args(["interpolate", "nothere.csv", "--step", "0.1", "-o", "out.csv"]),
                "directory" => cmd.args(["interpolate", &p(""), "--step", "0.1", "-o", "out.csv"]),
                "notdir" => cmd.args(["interpolate", "keys.csv/inner.csv", "--step", "0.1", "-o", "out.csv"]),
                "overwrite" => cmd.args(["interpolate", "keys.csv", "--step", "0.1", "-o", "./keys.csv"]),
                "nodir" => cmd.args(["interpolate", "keys.csv", "--step", "0.1", "-o", "no/such/out.csv"]),
                "usage" => cmd.args(["interpolate", "keys.csv", "--frobnicate"]),
                "query-body" => {
                    let two = "body,time,qw,qx,qy,qz,x,y,z\na,0,1,0,0,0,0,0,0\na,1,1,0,0,0,1,0,0\nb,0,1,0,0,0,0,0,0\nb,1,1,0,0,0,2,0,0\n";
                    std::fs::write(d.path().join("keys.csv"), two).unwrap();
                    std::fs::write(d.path().join("q.csv"), "body,time\na,0.5\nc,0.5\n").unwrap();
                    cmd.args(["interpolate", "keys.csv", "--at", "q.csv", "-o", "out.csv"])
                }
                "ham-reference" => cmd.args(["ham", "keys.csv", "--reference", "index:5000", "-o", "out.csv"]),
                "ham-ends" => cmd.args(["ham", "keys.csv", "--reference", "ends", "-o", "out.csv"]),
                "plot-empty-window" => {
                    cmd.args(["plot", "velocity", "keys.csv", "--from", "2", "--to", "1", "-o", "out.svg"])
                }
                "plot-late-window" => cmd.args(["plot", "velocity", "keys.csv", "--from", "50", "-o", "out.svg"]),
                "plot-keyless-window" => {
                    cmd.args(["plot", "path", "keys.csv", "--from", "1.2", "--to", "1.4", "-o", "out.svg"])
                }
                "plot-dpi" => cmd.args(["plot", "ham", "keys.csv", "--dpi", "10", "-o", "out.svg"]),
                "plot-dpi-small" => cmd.args(["plot", "ham", "keys.csv", "--dpi", "300", "-o", "out.svg"]),
                "fill-label" | "fill-overwrite" => {
                    std::fs::write(d.path().join("trial.c3d"), c3d()).unwrap();
                    let (cluster, out) =
                        if *what == "fill-label" { ("A1,A2,B9", "out.c3d") } else { ("A1,A2,A3", "./trial.c3d") };
                    cmd.args(["fill-markers", "trial.c3d", "--cluster", cluster, "-o", out])
                }
                "fill-two-visible" => {
                    let frames: Vec<Vec<Option<[f32; 3]>>> =
                        (0..5).map(|f| vec![Some([f as f32, 0.0, 0.0]), Some([0.0, 1.0, 0.0]), None]).collect();
                    let b = kinspline_io::c3d::write_c3d(&["A1", "A2", "A3"], 100.0, "mm", &frames);
                    std::fs::write(d.path().join("trial.c3d"), b).unwrap();
                    cmd.args(["fill-markers", "trial.c3d", "--cluster", "A1,A2,A3", "-o", "out.c3d"])
                }
                "dupname" => {
                    std::fs::write(d.path().join("trial.c3d"), c3d()).unwrap();
                    cmd.args(["markers", "trial.c3d", "--cluster", "A1,A2,A3", "--name", "a"]).args([
                        "--cluster",
                        "A2,A3,A1",
                        "--name",
                        "a",
                        "-o",
                        "out.csv",
                    ])
                }
                "efbig" => {
                    // A 1-block (512-byte) file size limit with SIGXFSZ ignored: the write fails
                    // with EFBIG mid-way through the output.
                    let bin = assert_cmd::cargo::cargo_bin("kinspline");
                    let mut c = Command::new("sh");
                    c.current_dir(d.path()).arg("-c").arg(format!(
                        "trap '' XFSZ; ulimit -f 1; exec '{}' interpolate keys.csv --step 0.001 -o out.csv",
                        bin.display()
                    ));
                    cmd = c;
                    &mut cmd
                }
                other => panic!("unknown special case {other}"),
            };
        }
    }
    let out = cmd.output().unwrap();
    let mut files: Vec<String> =
        std::fs::read_dir(d.path()).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
    files.sort();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned(), files)
}

#[test]
fn every_catalogue_entry_fails_cleanly_and_is_documented() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/errors.md")).unwrap();
    for case in cases() {
        let (code, stderr, files) = run(&case);
        assert_eq!(code, case.code, "{}: exit code (stderr: {stderr})", case.class);
        assert!(stderr.contains(case.message), "{}: message\n  want: {}\n  got:  {stderr}", case.class, case.message);
        assert!(!stderr.contains("panicked"), "{}: panic", case.class);
        assert!(
            !files.iter().any(|f| f == "out.csv" || f == "out.svg" || f == "out.c3d" || f.ends_with(".partial")),
            "{}: output left behind: {files:?}",
            case.class
        );
        let first_line = case.message.lines().next().unwrap();
        assert!(
            doc.contains(case.class) && doc.contains(first_line),
            "docs/errors.md lacks '{}' with its message",
            case.class
        );
    }
}

/// `cargo test -p kinspline-cli --test errors -- --ignored --nocapture catalogue` prints the
/// table of docs/errors.md from the real runs.
#[test]
#[ignore]
fn catalogue() {
    println!("| class | command | exit code | message (standard error) |\n|---|---|---|---|");
    for case in cases() {
        let (code, stderr, _) = run(&case);
        let cmd = match case.input {
            Input::Special("ham-reference") => "ham",
            Input::Special("plot-empty-window") | Input::Special("plot-late-window") => "plot velocity",
            Input::Special("plot-keyless-window") => "plot path",
            Input::Special("plot-dpi") | Input::Special("plot-dpi-small") => "plot ham",
            Input::Special("dupname") => "markers",
            Input::Special("fill-label" | "fill-two-visible" | "fill-overwrite") => "fill-markers",
            Input::Keys(_) | Input::Special(_) => "interpolate",
            Input::Queries(_) => "interpolate --at",
            Input::C3d(_) | Input::Trc(_) => "markers",
            Input::Bvh(_) => "bvh",
        };
        let msg = stderr.trim_end().replace('\n', "<br>").replace('|', "\\|");
        println!("| {} | `{cmd}` | {code} | `{msg}` |", case.class);
    }
}
