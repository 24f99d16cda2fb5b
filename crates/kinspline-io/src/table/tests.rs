//! Tests of reading and writing pose tables.

use nalgebra::{Isometry3, Vector3};

use super::read::PARALLEL_MIN_BYTES;
use super::write::{push_float, push_short};
use super::*;

fn read(s: &str) -> Result<PoseTable, ReadError> {
    read_pose_table(s.as_bytes(), "t.csv", &TableOptions::default())
}

/// The error of a reading expected to fail (without printing a large table if it did not).
fn failure(r: Result<PoseTable, ReadError>) -> ReadError {
    match r {
        Err(e) => e,
        Ok(_) => panic!("the table was read without an error"),
    }
}

/// A table large enough to be split (two bodies interleaved, CRLF line ends).
fn large_table(rows: usize) -> String {
    let mut s = String::from("time,body,qw,qx,qy,qz,x,y,z\r\n");
    for i in 0..rows {
        let (h, body) = (0.001 * (i / 2) as f64, if i % 2 == 0 { "a" } else { "b" });
        let (c, sn) = (h.cos(), h.sin());
        s.push_str(&format!("{},{body},{c},{sn},0,0,{},{},{}\r\n", i / 2, 10.0 * h, -h, 1e3 * h));
    }
    s
}

#[test]
fn parallel_reading_equals_the_sequential_reading() {
    let text = large_table(40_000);
    assert!(text.len() > 2 * PARALLEL_MIN_BYTES);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(3).build().unwrap();
    let parallel = pool.install(|| read(&text)).unwrap();
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let sequential = one.install(|| read(&text)).unwrap();
    assert_eq!(parallel.bodies.len(), 2);
    for (p, q) in parallel.bodies.iter().zip(&sequential.bodies) {
        assert_eq!((&p.name, &p.times, &p.poses, &p.rows), (&q.name, &q.times, &q.poses, &q.rows));
    }
    assert_eq!(parallel.bodies[1].rows[19_999], 40_001);
    // An error in the last third is reported as the sequential reading reports it.
    let bad = text.replacen("\n15000,a,", "\n15000,a,x", 1);
    let e = failure(pool.install(|| read(&bad)));
    assert_eq!(e, failure(one.install(|| read(&bad))));
    assert_eq!((e.row, e.column.as_ref().map(|c| c.0)), (Some(30_002), Some(3)), "{e}");
    // A body whose parameter turns back across a piece boundary: 'c' at 5 and 6 in the
    // first rows, at 1 in the last.
    let back = text.replacen("\r\n", "\r\n5,c,1,0,0,0,0,0,0\r\n6,c,1,0,0,0,0,0,0\r\n", 1) + "1,c,1,0,0,0,0,0,0\r\n";
    let e = failure(pool.install(|| read(&back)));
    assert_eq!(e, failure(one.install(|| read(&back))));
    assert_eq!(e.row, Some(40_004), "{e}");
    // Decreasing throughout is a body like any other, read in parallel as in sequence.
    let down = text.replacen("\r\n", "\r\n6,c,1,0,0,0,0,0,0\r\n", 1) + "1,c,1,0,0,0,0,0,0\r\n";
    let (p, q) = (pool.install(|| read(&down)).unwrap(), one.install(|| read(&down)).unwrap());
    let c = |t: &PoseTable| t.bodies.iter().find(|b| b.name.as_deref() == Some("c")).cloned().unwrap();
    assert_eq!((c(&p).times, c(&p).rows, c(&p).reversed), (vec![1.0, 6.0], vec![40_003, 2], true));
    assert_eq!((c(&q).times, c(&q).rows), (c(&p).times, c(&p).rows));
}

#[test]
fn delimiters_are_detected_and_decimal_commas_read() {
    assert_eq!(detect_delimiter(b"time;qw;qx\n0,5;1;0\n"), b';');
    assert_eq!(detect_delimiter(b"time\tqw\tqx\n"), b'\t');
    assert_eq!(detect_delimiter(b"\"a;b\",time,qw\n"), b',');
    assert_eq!(detect_delimiter(b"time\n"), b',');
    let t = read("time;qw;qx;qy;qz;x;y;z\n0;1;0;0;0;0,5;0;0\n1,5;1;0;0;0;1;0;0\n").unwrap();
    assert_eq!(t.delimiter, b';');
    assert_eq!(t.bodies[0].times, vec![0.0, 1.5]);
    assert_eq!(t.bodies[0].poses[0].translation.vector.x, 0.5);
}

#[test]
fn per_body_errors_fail_one_body_and_keep_the_others() {
    let text = "body,time,qw,qx,qy,qz,x,y,z\na,0,1,0,0,0,0,0,0\nb,0,1,0,0,0,0,0,0\na,1,1,0,0,0,0,0,0\nb,0,1,0,0,0,0,0,0\nc,0,1,0,0,0,0,0,0\nb,2,1,0,0,0,x,0,0\n";
    assert_eq!(failure(read(text)).row, Some(5));
    let opts = TableOptions { per_body_errors: true, ..TableOptions::default() };
    let t = read_pose_table(text.as_bytes(), "t.csv", &opts).unwrap();
    let error = |n: &str| t.bodies.iter().find(|b| b.name.as_deref() == Some(n)).unwrap().error.clone();
    assert_eq!(error("a"), None);
    assert_eq!(error("b").unwrap().row, Some(5), "the first error of b, not the later bad number");
    assert!(error("c").unwrap().message.contains("only one row"));
}

#[test]
fn short_copies_write_every_length() {
    for n in 0..=30 {
        let s: Vec<u8> = (0..n).map(|k| b'a' + (k % 26) as u8).collect();
        let mut out = b"x,".to_vec();
        push_short(&mut out, &s);
        assert_eq!(&out[2..], &s[..], "length {n}");
    }
}

#[test]
fn reads_quaternions_in_any_column_order_with_bom_and_crlf() {
    let t = read("\u{feff}x,qw,time,y,qx,z,qy,qz,note\r\n1,1,0,2,0,3,0,0,a\r\n1,0.7071068,1,2,0.7071068,3,0,0,b\r\n")
        .unwrap();
    assert_eq!(t.form, RotationForm::Quaternion);
    let b = &t.bodies[0];
    assert_eq!(b.times, vec![0.0, 1.0]);
    assert_eq!(b.rows, vec![2, 3]);
    assert!((b.poses[1].rotation.angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-6);
    assert_eq!(b.poses[0].translation.vector, Vector3::new(1.0, 2.0, 3.0));
}

#[test]
fn errors_name_row_and_column() {
    let e = read("time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,1,0,abc,0,0,0,0\n").unwrap_err();
    assert_eq!((e.row, e.column.clone()), (Some(3), Some((4, "qy".into()))));
    assert_eq!(e.to_string(), "t.csv:3:4: column 'qy': 'abc' is not a number");
    let e = read("time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n0,1,0,0,0,0,0,0\n").unwrap_err();
    assert!(e.to_string().starts_with("t.csv:3:1: column 'time': time 0 repeats"), "{e}");
    let e = read("time,qw,qx,qy\n0,1,0,0\n").unwrap_err();
    assert!(e.to_string().contains("missing column(s) qz"), "{e}");
}

#[test]
fn matrices_are_orthonormalised_within_tolerance_and_reflections_refused() {
    let ok =
        "time,r11,r12,r13,r21,r22,r23,r31,r32,r33,x,y,z\n0,1,0,0,0,1,0,0,0,1,0,0,0\n1,1.0001,0,0,0,1,0,0,0,1,0,0,0\n";
    let t = read(ok).unwrap();
    assert_eq!(t.orthonormalised, 1);
    let bad = "time,r11,r12,r13,r21,r22,r23,r31,r32,r33,x,y,z\n0,1,0,0,0,1,0,0,0,1,0,0,0\n1,-1,0,0,0,1,0,0,0,1,0,0,0\n";
    let e = read(bad).unwrap_err();
    assert!(e.to_string().contains("determinant"), "{e}");
    assert_eq!(e.row, Some(3));
}

/// `push_float` appends exactly Żmij's text (every length, after any prefix), which reads
/// back to the same number.
fn check_appended(v: f64, prefix: usize) {
    let mut out = vec![b'x'; prefix];
    push_float(&mut out, v);
    let want = if v.is_finite() { zmij::Buffer::new().format_finite(v).to_string() } else { format!("{v}") };
    assert!(out[..prefix].iter().all(|&b| b == b'x'), "{v}: prefix kept");
    assert_eq!(std::str::from_utf8(&out[prefix..]).unwrap(), want, "{v}");
    if v.is_finite() {
        assert_eq!(want.parse::<f64>().unwrap(), v);
    }
}

#[test]
fn numbers_of_every_length_are_appended_exactly() {
    let values = [0.0, -0.0, 1.0, 0.5, -2.5, 12.345, 0.001, 1e-7, 123456.0, 0.1, 1.0 / 3.0, -1e300, 5e-324];
    for (k, v) in values.into_iter().chain([f64::NAN, f64::INFINITY]).enumerate() {
        for prefix in [0, 1, 7, 8, 23, 24 + k] {
            check_appended(v, prefix);
        }
    }
}

proptest::proptest! {
    #[test]
    fn any_number_is_appended_exactly(bits in proptest::prelude::any::<u64>(), prefix in 0usize..40) {
        check_appended(f64::from_bits(bits), prefix);
    }
}

#[test]
fn round_trip_precision() {
    let pose = Isometry3::new(Vector3::new(0.1, 1.0 / 3.0, -2e-17), Vector3::new(0.3, -0.2, 0.1));
    let mut buf = Vec::new();
    let rows = [
        WriteRow { body: Some("cap,itate"), t: 0.1 + 0.2, pose: &pose, velocity: None },
        WriteRow { body: Some("cap,itate"), t: 1.0, pose: &pose, velocity: None },
    ];
    write_pose_table(&mut buf, "time", RotationForm::Quaternion, true, false, rows).unwrap();
    let t = read(std::str::from_utf8(&buf).unwrap()).unwrap();
    assert_eq!(t.bodies[0].name.as_deref(), Some("cap,itate"));
    assert_eq!(t.bodies[0].times[0], 0.1 + 0.2);
    assert_eq!(t.bodies[0].poses[0].translation.vector, pose.translation.vector);
    assert!((t.bodies[0].poses[0].rotation.coords - pose.rotation.coords).norm() < 1e-16);
}
