//! `kinspline view`: the page is self-contained, input text is data only, bad input fails as in
//! `interpolate`, and the size budget holds 50 bodies × 10⁴ frames and refuses more with advice.
//! (What the page does in a browser is tested by viewer/tests, in headless Chromium.)

use std::fmt::Write as _;
use std::path::Path;

use assert_cmd::Command;

fn kinspline() -> Command {
    Command::cargo_bin("kinspline").expect("the binary is built")
}

/// `bodies` bodies with `keys` keys each: a slow turn about z and a drift, per body a phase.
fn table(bodies: usize, keys: usize, name: impl Fn(usize) -> String) -> String {
    let mut s = String::from("body,time,qw,qx,qy,qz,x,y,z\n");
    for b in 0..bodies {
        for k in 0..keys {
            let t = k as f64 * 0.1;
            let half = 0.5 * (0.3 * t + 0.1 * b as f64);
            let _ = writeln!(s, "{},{t},{},0,0,{},{},{},{}", name(b), half.cos(), half.sin(), t, b, 0.5 * t * t);
        }
    }
    s
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

#[test]
fn the_page_is_one_file_with_the_data_inside() {
    let dir = tempfile::tempdir().unwrap();
    let keys = write(dir.path(), "keys.csv", &table(2, 6, |b| format!("bone{b}")));
    let out = dir.path().join("view.html");
    kinspline().args(["view", &keys, "--per-segment", "4", "-o"]).arg(&out).assert().success();
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert_eq!(html.matches(r#"<script type="application/json" id="kinspline-data">"#).count(), 1);
    for external in ["<script src", "<link", "http://", "https://", "import "] {
        assert!(!html.contains(external), "the page refers to something outside it: {external}");
    }
    // 2 bodies × (5 segments × 4 + 1) frames.
    assert_eq!(html.matches(r#""frameCount":21"#).count(), 2);
    assert!(html.contains(r#""name":"bone1""#));
}

#[test]
fn a_hostile_body_name_is_data_not_markup() {
    let dir = tempfile::tempdir().unwrap();
    let name = "</script><img src=x onerror=alert(1)>";
    let keys = write(dir.path(), "keys.csv", &table(1, 5, |_| name.to_string()));
    let out = dir.path().join("view.html");
    kinspline().args(["view", &keys, "-o"]).arg(&out).assert().success();
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(!html.contains("<img"), "an <img> tag reached the page");
    assert!(html.contains(r#"\u003c/script\u003e\u003cimg src=x onerror=alert(1)\u003e"#));
    // The page's only end-of-script tags are its own: the data, the blob elements, the script.
    let blobs = html.matches(r#"<script type="application/octet-stream" class="kinspline-blob">"#).count();
    assert!(blobs >= 1);
    assert_eq!(html.matches("</script>").count(), 2 + blobs);
}

#[test]
fn bad_input_fails_as_in_interpolate() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n1,1,zero,0,0,1,0,0\n2,1,0,0,0,2,0,0\n", "not a number"),
        ("time,qw,qx,qy,qz,x,y,z\n0,1,0,0,0,0,0,0\n0,1,0,0,0,1,0,0\n2,1,0,0,0,2,0,0\n", "increasing"),
        ("time,qw,qx,qy,qz,x\n0,1,0,0,0,0\n", "column"),
    ];
    for (k, (text, _)) in cases.iter().enumerate() {
        let keys = write(dir.path(), &format!("bad{k}.csv"), text);
        let out = dir.path().join(format!("bad{k}.html"));
        let view = kinspline().args(["view", &keys, "-o"]).arg(&out).output().unwrap();
        let interpolate = kinspline().args(["interpolate", &keys, "--per-segment", "10", "-o", "-"]).output().unwrap();
        assert_eq!(view.status.code(), interpolate.status.code(), "case {k}");
        assert_ne!(view.status.code(), Some(0), "case {k}");
        assert_eq!(String::from_utf8_lossy(&view.stderr), String::from_utf8_lossy(&interpolate.stderr), "case {k}");
        assert!(String::from_utf8_lossy(&view.stderr).contains(&*keys), "case {k}: the message names the file");
        assert!(!out.exists(), "case {k}: an output was left behind");
    }
}

#[test]
fn fifty_bodies_of_ten_thousand_frames_fit_and_more_is_refused_with_advice() {
    let dir = tempfile::tempdir().unwrap();
    // 50 bodies × 101 keys; 100 frames per segment = 10 001 frames per body.
    let keys = write(dir.path(), "big.csv", &table(50, 101, |b| format!("b{b}")));
    let out = dir.path().join("big.html");
    kinspline().args(["view", &keys, "--per-segment", "100", "-o"]).arg(&out).assert().success();
    let size = std::fs::metadata(&out).unwrap().len();
    assert!(size < 30 * 1024 * 1024, "50 × 10⁴ frames make {size} bytes");
    eprintln!("50 bodies × 10 001 frames: {:.1} MB", size as f64 / 1e6);

    let too_big = dir.path().join("too-big.html");
    let refused = kinspline().args(["view", &keys, "--per-segment", "120", "-o"]).arg(&too_big).output().unwrap();
    assert_eq!(refused.status.code(), Some(2));
    let message = String::from_utf8_lossy(&refused.stderr);
    for advice in ["--rate", "--per-segment", "--bodies", "budget", "big.csv"] {
        assert!(message.contains(advice), "the message lacks {advice}: {message}");
    }
    assert!(!too_big.exists());
    // The advice works: fewer bodies.
    kinspline()
        .args(["view", &keys, "--per-segment", "120", "--bodies", "b0,b1,b2,b3,b4", "-o"])
        .arg(&too_big)
        .assert()
        .success();
    let html = std::fs::read_to_string(&too_big).unwrap();
    assert_eq!(html.matches(r#""frameCount":12001"#).count(), 5);
}

#[test]
fn option_errors_name_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let keys = write(dir.path(), "keys.csv", &table(2, 5, |b| format!("bone{b}")));
    let out = dir.path().join("v.html");
    let run = |args: &[&str]| kinspline().arg("view").arg(&keys).args(args).arg("-o").arg(&out).output().unwrap();
    let unknown = run(&["--bodies", "bone7"]);
    assert_eq!(unknown.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&unknown.stderr).contains("no body 'bone7' (bodies: bone0,bone1)"));
    let rate = run(&["--rate=-3"]);
    assert_eq!(rate.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&rate.stderr).contains("--rate -3 must be a positive number"));
    let ghost = run(&["--ghost-every", "0"]);
    assert_eq!(ghost.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&ghost.stderr).contains("--ghost-every must be at least 1"));
    let along_up = run(&["--anterior", "-y"]);
    assert_eq!(along_up.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&along_up.stderr)
        .contains("--anterior -y lies along the up axis y: choose one of x, -x, z, -z"));
    let not_axis = run(&["--anterior", "forward"]);
    assert_eq!(not_axis.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&not_axis.stderr).contains("--anterior forward: not an axis"));
    let markers = run(&["--markers", "missing.c3d", "--cluster", "A,B,C"]);
    assert_eq!(markers.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&markers.stderr).contains("missing.c3d"));
    assert!(!out.exists());
}

#[test]
fn an_input_is_never_overwritten() {
    let dir = tempfile::tempdir().unwrap();
    let text = table(1, 5, |_| "b".into());
    let keys = write(dir.path(), "keys.csv", &text);
    let run = kinspline().args(["view", &keys, "-o", &keys]).output().unwrap();
    assert_ne!(run.status.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&keys).unwrap(), text);
}
