//! The readers on the files of issue 19 ("Reading files faithfully") and issue 15 item 6: small
//! repro files in `tests/data/` (generated files, see `tests/data/README.md`) and larger cases
//! written here by the project's own C3D writer.

use std::path::Path;

use kinspline_io::bvh::read_bvh;
use kinspline_io::c3d::{read_c3d, C3d, Storage};
use kinspline_io::c3d_write::{replace_points, write_new_c3d, NewC3d, PointSample};
use kinspline_io::markers::{default_body_names, read_markers, read_trc, track_cluster};
use kinspline_io::read_column;
use nalgebra::Vector3;

fn data(name: &str) -> Vec<u8> {
    std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)).unwrap()
}

fn c3d(name: &str) -> C3d {
    read_c3d(&data(name), name).unwrap()
}

/// The repro files all hold the same 5 frames of 3 markers; `nul_pad.c3d` as the reference
/// (float storage, every header word consistent).
fn reference_points() -> Vec<Vec<Option<Vector3<f64>>>> {
    let c = c3d("nul_pad.c3d");
    (0..c.frames).map(|f| (0..3).map(|p| c.point(f, p)).collect()).collect()
}

fn assert_reference_points(c: &C3d, tolerance: f64) {
    let want = reference_points();
    assert_eq!(c.frames, want.len());
    for (f, row) in want.iter().enumerate() {
        for (p, w) in row.iter().enumerate() {
            // The files differ only in which samples are flagged missing (nul_pad.c3d has a
            // gap in B); every sample both hold must agree.
            let a = c.point(f, p).unwrap_or_else(|| panic!("frame {f} point {p} missing"));
            if let Some(b) = w {
                assert!((a - b).norm() <= tolerance, "frame {f} point {p}: {a} vs {b}");
            }
        }
    }
}

fn warned(c: &C3d, parts: &[&str]) {
    assert!(
        c.warnings.iter().any(|w| parts.iter().all(|p| w.contains(p))),
        "no warning with {parts:?} in {:?}",
        c.warnings
    );
}

// Item 1: the frame count.

#[test]
fn point_frames_decides_over_a_shorter_header_range() {
    let c = c3d("hdr_fewer.c3d");
    assert_eq!(c.frames, 5);
    assert_reference_points(&c, 0.0);
    warned(&c, &["POINT:FRAMES 5", "header", "1..3"]);
}

#[test]
fn point_frames_decides_over_a_longer_header_range() {
    let c = c3d("hdr_more.c3d");
    assert_eq!(c.frames, 5);
    assert_reference_points(&c, 0.0);
    warned(&c, &["POINT:FRAMES 5", "header", "1..10"]);
}

fn long_trial(frames: usize) -> Vec<u8> {
    let points: Vec<Vec<Option<[f32; 3]>>> =
        (0..frames).map(|f| vec![Some([f as f32, 1.0, 2.0]), Some([0.0, (f % 1000) as f32, 3.0])]).collect();
    let spec = NewC3d::float(&["A", "B"], 240.0, "mm");
    write_new_c3d(&spec, &points).unwrap()
}

#[test]
fn a_long_trial_keeps_every_frame_from_the_trial_group() {
    let b = long_trial(70_000);
    // The writer stores the count as Vicon does: header 1..65535, POINT:FRAMES 65535.
    assert_eq!((u16::from_le_bytes([b[6], b[7]]), u16::from_le_bytes([b[8], b[9]])), (1, 65535));
    let c = read_c3d(&b, "long.c3d").unwrap();
    assert_eq!((c.frames, c.first_frame), (70_000, 1));
    assert_eq!(c.point(69_999, 0), Some(Vector3::new(69_999.0, 1.0, 2.0)));
    assert_eq!(c.point(65_535, 1), Some(Vector3::new(0.0, 535.0, 3.0)));
    warned(&c, &["TRIAL:ACTUAL_START_FIELD", "70000", "65535"]);
    // Rewriting samples (what a gap filler does) keeps the file's frame range and every frame.
    let s = PointSample { frame: 69_998, point: 1, value: Some([5.0, 6.0, 7.0]), residual: 0.0 };
    let rewritten = read_c3d(&replace_points(&b, &c, &[s]).unwrap(), "long.c3d").unwrap();
    assert_eq!(rewritten.frames, 70_000);
    assert_eq!(rewritten.point(69_998, 1), Some(Vector3::new(5.0, 6.0, 7.0)));
    assert_eq!(rewritten.point(69_999, 0), c.point(69_999, 0));
    // And so the poses: none left out.
    let t = read_markers(&b, "long.c3d", None).unwrap();
    assert_eq!(t.times.len(), 70_000);
    assert!((t.times[69_999] - 69_999.0 / 240.0).abs() < 1e-9);
}

#[test]
fn a_trial_of_exactly_65535_frames_and_one_below_it() {
    for n in [65_534, 65_535] {
        let c = read_c3d(&long_trial(n), "t.c3d").unwrap();
        assert_eq!(c.frames, n);
        assert!(c.warnings.is_empty(), "{n}: {:?}", c.warnings);
    }
}

// Item 2: POINT:SCALE decides the storage.

#[test]
fn point_scale_decides_float_storage() {
    let c = c3d("hdr_scale_pos.c3d");
    assert!(matches!(c.layout().storage, Storage::Float { .. }));
    assert_reference_points(&c, 0.0);
    warned(&c, &["POINT:SCALE -0.1", "header", "0.1"]);
}

#[test]
fn point_scale_decides_integer_storage() {
    let c = c3d("hdr_scale_neg_param_pos.c3d");
    assert!(matches!(c.layout().storage, Storage::Integer { .. }));
    // Integers in steps of 0.1 mm: within half a step of the float reference.
    assert_reference_points(&c, 0.05 * 3f64.sqrt() + 1e-9);
    warned(&c, &["POINT:SCALE 0.1", "header", "-0.1"]);
}

// Item 3 (and issue 15 item 6): labels padded with NUL or spaces.

#[test]
fn nul_padded_labels_are_trimmed() {
    let c = c3d("nul_pad.c3d");
    assert_eq!(c.labels, ["A", "Bee", "C"]);
    let t = read_markers(&data("nul_pad.c3d"), "nul_pad.c3d", None).unwrap();
    let track = track_cluster(&t, &["A".into(), "Bee".into(), "C".into()], None).unwrap();
    assert_eq!((track.poses.len(), track.missing), (4, 1));
}

#[test]
fn space_padded_labels_are_trimmed() {
    let frames: Vec<Vec<Option<[f32; 3]>>> = (0..2).map(|_| vec![Some([1.0, 2.0, 3.0]); 3]).collect();
    let spec = NewC3d::float(&["  M1", "M2   ", " M3 "], 100.0, "mm");
    let c = read_c3d(&write_new_c3d(&spec, &frames).unwrap(), "pad.c3d").unwrap();
    assert_eq!(c.labels, ["M1", "M2", "M3"]);
}

// Item 4: LABELS2, LABELS3, … and DESCRIPTIONS likewise.

#[test]
fn six_hundred_points_are_named_from_labels_labels2_and_labels3() {
    let names: Vec<String> = (1..=600).map(|i| format!("M{i:03}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let frames: Vec<Vec<Option<[f32; 3]>>> =
        (0..3).map(|f| (0..600).map(|p| Some([p as f32, f as f32, 1.0])).collect()).collect();
    let spec = NewC3d::float(&refs, 100.0, "mm");
    let b = write_new_c3d(&spec, &frames).unwrap();
    // The writer splits them at 255: LABELS, LABELS2, LABELS3 (and none in a fourth).
    let text = String::from_utf8_lossy(&b);
    assert!(text.contains("LABELS2") && text.contains("LABELS3") && !text.contains("LABELS4"));
    let c = read_c3d(&b, "many.c3d").unwrap();
    assert_eq!(c.labels, names);
    assert_eq!(c.point(2, 599), Some(Vector3::new(599.0, 2.0, 1.0)));
}

#[test]
fn descriptions_continue_in_descriptions2() {
    let names: Vec<String> = (1..=300).map(|i| format!("M{i:03}")).collect();
    let descriptions: Vec<String> = (1..=300).map(|i| format!("marker number {i}")).collect();
    let (n, d): (Vec<&str>, Vec<&str>) =
        (names.iter().map(|s| s.as_str()).collect(), descriptions.iter().map(|s| s.as_str()).collect());
    let frames: Vec<Vec<Option<[f32; 3]>>> = vec![(0..300).map(|_| Some([1.0, 1.0, 1.0])).collect()];
    let spec = NewC3d { labels: &n, descriptions: &d, ..NewC3d::float(&n, 100.0, "mm") };
    let b = write_new_c3d(&spec, &frames).unwrap();
    assert!(find(&b, b"DESCRIPTIONS2").is_some());
    let c = read_c3d(&b, "d.c3d").unwrap();
    assert_eq!(c.descriptions, descriptions);
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

// Item 5: a header DATA_START of 0.

#[test]
fn header_data_start_zero_falls_back_to_the_parameter() {
    let c = c3d("hdr_ds_zero.c3d");
    assert_reference_points(&c, 0.0);
    warned(&c, &["POINT:DATA_START 3", "header", "0"]);
}

// Item 6: `--rate` re-times TRC frames from their frame numbers.

#[test]
fn trc_frames_are_retimed_from_their_numbers() {
    let t = read_markers(&data("plain.trc"), "plain.trc", None).unwrap();
    assert_eq!(t.times, [0.0, 0.01, 0.02, 0.03]);
    let t = read_markers(&data("plain.trc"), "plain.trc", Some(50.0)).unwrap();
    assert_eq!(t.times, [0.0, 0.02, 0.04, 0.06]);
    assert_eq!(t.rate, 50.0);
    let track = track_cluster(&t, &["A".into(), "B".into(), "C".into()], None).unwrap();
    assert_eq!(track.times, [0.0, 0.02, 0.06]);
}

// Item 8: rows of a query file are numbered as in a text editor.

#[test]
fn query_rows_count_lines_not_records() {
    let e = read_column(&data("q.csv"), "q.csv", "time").unwrap_err();
    assert_eq!(e.to_string(), "q.csv:7:1: column 'time': 'abc' is not a number");
    let ok = read_column(b"time\n\n0.5\r\n\r\n0.7\n", "q.csv", "time").unwrap();
    assert_eq!(ok, [(0.5, 3), (0.7, 5)]);
}

// Item 7: default body names are unique within a run.

#[test]
fn default_body_names_never_collide() {
    let c = |s: &str| s.split(',').map(String::from).collect::<Vec<_>>();
    let names = default_body_names(&[c("ArmR1,ArmR2,ArmR3"), c("ArmR2,ArmR3,ArmR1")]).unwrap();
    assert_ne!(names[0], names[1], "{names:?}");
    let names = default_body_names(&[c("X:Marker1,X:Marker2,X:Marker3"), c("X:Marker4,X:Marker5,X:Marker6")]).unwrap();
    assert_ne!(names[0], names[1], "{names:?}");
    // Distinct prefixes keep the short name.
    assert_eq!(default_body_names(&[c("ArmR1,ArmR2,ArmR3"), c("Hand1,Hand2,Hand3")]).unwrap(), ["ArmR", "Hand"]);
    // The same cluster twice cannot be told apart: refused, asking for --name.
    let e = default_body_names(&[c("A1,A2,A3"), c("A1,A2,A3")]).unwrap_err();
    assert!(e.contains("--name"), "{e}");
}

// Item 9: Windows-1252 labels, BVH rates and root offsets.

#[test]
fn cp1252_labels_are_decoded_and_said_so() {
    let frames: Vec<Vec<Option<[f32; 3]>>> = vec![vec![Some([1.0, 2.0, 3.0]); 3]];
    let spec = NewC3d::float(&["Xpaule", "Coude", "Poignet"], 100.0, "mm");
    let mut b = write_new_c3d(&spec, &frames).unwrap();
    let at = find(&b, b"Xpaule").unwrap();
    b[at] = 0xC9; // 'É' in Windows-1252 (and Latin-1); not valid UTF-8 on its own
    let c = read_c3d(&b, "fr.c3d").unwrap();
    assert_eq!(c.labels[0], "Épaule");
    warned(&c, &["Windows-1252", "Épaule"]);
}

#[test]
fn bvh_frame_times_from_a_given_rate() {
    let text = "HIERARCHY\nROOT R\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n}\nMOTION\nFrames: 994\nFrame Time: 0.0083333\n"
        .to_string()
        + &"0 0 0\n".repeat(994);
    let b = read_bvh(text.as_bytes(), "r.bvh").unwrap();
    // From the rounded Frame Time, frame 993 is 0.033 ms early against 120 Hz.
    let early = 993.0 / 120.0 - b.frame_times(None)[993];
    assert!((early - 3.31e-5).abs() < 1e-7, "{early}");
    assert_eq!(b.frame_times(Some(120.0))[993], 993.0 / 120.0);
}

#[test]
fn bvh_two_roots_and_a_root_offset_plus_its_position_channels() {
    let b = read_bvh(&data("multi.bvh"), "multi.bvh").unwrap();
    let names: Vec<&str> = b.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["A", "A1", "B"]);
    // Root A: OFFSET 1 2 3 plus channels Zposition 30, Xposition 10, Yposition 20.
    let a = b.joint_poses("A").unwrap();
    assert_eq!(a[0].translation.vector, Vector3::new(11.0, 22.0, 33.0));
    assert_eq!(a[1].translation.vector, Vector3::new(1.0, 2.0, 3.0));
    // Root B has rotation channels only: its translation is its OFFSET.
    assert_eq!(b.joint_poses("B").unwrap()[0].translation.vector, Vector3::new(5.0, 5.0, 5.0));
}

// Issue 15 item 6: TRC files as the field writes them.

fn trc(header_frames: usize, header_markers: usize, names: &str, rows: &[&str]) -> String {
    format!(
        "PathFileType\t4\t(X/Y/Z)\tt.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n100\t100\t{header_frames}\t{header_markers}\tmm\t100\t1\t2\nFrame#\tTime\t{names}\n\t\tX1\tY1\tZ1\tX2\tY2\tZ2\tX3\tY3\tZ3\n\n{}\n",
        rows.join("\n")
    )
}

const ROW1: &str = "1\t0\t1\t0\t0\t0\t1\t0\t0\t0\t1";
const ROW2: &str = "2\t0.01\t1\t0\t0\t0\t1\t0\t0\t0\t1";

#[test]
fn trc_rows_ending_with_a_tab_are_read() {
    let s = trc(2, 3, "A\t\t\tB\t\t\tC\t\t\t", &[&format!("{ROW1}\t"), &format!("{ROW2}\t")]);
    let t = read_trc(s.as_bytes(), "t.trc").unwrap();
    assert_eq!(t.times, [0.0, 0.01]);
    assert_eq!(t.positions[1][2], Some(Vector3::new(0.0, 0.0, 1.0)));
}

#[test]
fn trc_labels_are_trimmed() {
    let s = trc(2, 3, " A \t\t\tB  \t\t\t  C\t\t", &[ROW1, ROW2]);
    assert_eq!(read_trc(s.as_bytes(), "t.trc").unwrap().labels, ["A", "B", "C"]);
}

#[test]
fn trc_rows_are_trusted_over_a_disagreeing_frame_count() {
    let s = trc(5, 3, "A\t\t\tB\t\t\tC\t\t", &[ROW1, ROW2]);
    let t = read_trc(s.as_bytes(), "t.trc").unwrap();
    assert_eq!(t.times, [0.0, 0.01]);
    assert!(t.warnings.iter().any(|w| w.contains("NumFrames 5") && w.contains("2 rows")), "{:?}", t.warnings);
}

#[test]
fn trc_names_are_trusted_over_a_disagreeing_marker_count() {
    let s = trc(2, 4, "A\t\t\tB\t\t\tC\t\t", &[ROW1, ROW2]);
    let t = read_trc(s.as_bytes(), "t.trc").unwrap();
    assert_eq!(t.labels, ["A", "B", "C"]);
    assert!(t.warnings.iter().any(|w| w.contains("NumMarkers 4") && w.contains("3")), "{:?}", t.warnings);
}

// Item 9: quoted body names keep their spaces; unquoted ones are trimmed.

#[test]
fn quoted_body_names_keep_their_spaces() {
    use kinspline_io::{read_pose_table, TableOptions};
    let rows = "body,time,qw,qx,qy,qz,x,y,z\n\
                \"a\",0,1,0,0,0,0,0,0\n\"a \",0,1,0,0,0,1,0,0\n a ,1,1,0,0,0,2,0,0\n\
                \"a \",1,1,0,0,0,3,0,0\r\n\"x,\"\" b \",0,1,0,0,0,4,0,0\n\"x,\"\" b \",1,1,0,0,0,5,0,0\n";
    let table = read_pose_table(rows.as_bytes(), "quoted.csv", &TableOptions::default()).unwrap();
    let names: Vec<_> = table.bodies.iter().map(|b| b.name.clone().unwrap()).collect();
    assert_eq!(names, ["a", "a ", "x,\" b "]);
    assert_eq!(table.bodies[0].times, [0.0, 1.0]); // `"a"` and the unquoted ` a ` are one body
    assert_eq!(table.bodies[1].times, [0.0, 1.0]);
}

#[test]
fn body_names_with_edge_spaces_survive_a_write_and_a_read() {
    use kinspline_io::table::format_row;
    use kinspline_io::{read_pose_table, RotationForm, TableOptions, WriteRow};
    use nalgebra::Isometry3;
    let mut text = String::from("body,time,qw,qx,qy,qz,x,y,z\n");
    for (name, t) in [(" a", 0.0), ("a", 0.0), (" a", 1.0), ("a", 1.0)] {
        let pose = Isometry3::identity();
        let mut line = Vec::new();
        format_row(&mut line, RotationForm::Quaternion, &WriteRow { body: Some(name), t, pose: &pose, velocity: None });
        text.push_str(std::str::from_utf8(&line).unwrap());
    }
    let table = read_pose_table(text.as_bytes(), "written.csv", &TableOptions::default()).unwrap();
    let names: Vec<_> = table.bodies.iter().map(|b| b.name.clone().unwrap()).collect();
    assert_eq!(names, [" a", "a"]);
}
