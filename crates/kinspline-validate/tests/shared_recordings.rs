//! The validation study on the shared real recordings, as a test: the paper's 30 Hz → 6 Hz
//! protocol at K = 5 on each recording of docs/validation.md, with the default (automatic
//! choice) held to the peers' accuracy and to its own measured accuracy.
//!
//! Provenance: every constant below was measured on 2026-12-13 (the default on the Optotrak
//! forearm and glove again on 2026-12-18, when the adjusted Shoemake candidate joined, and on the
//! Vicon box on 2026-12-24, when the C²/C¹ check joined; the best of each table on 2026-12-24,
//! from the tables of docs/validation.md) with the commands in
//! docs/validation.md (`kinspline validate … --decimate 5` and `python3 scripts/peers.py …`,
//! scipy 1.14.1). Margins: the default must stay within 2 % of scipy (the target), and
//! within 1 % of its own measured error (a regression guard that still tolerates last-digit
//! changes of floating-point evaluation order).

use kinspline::SplineOptions;
use kinspline_io::markers::{read_markers, track_cluster};
use kinspline_io::shared_data_dir;
use kinspline_validate::families::slerp_linear;
use kinspline_validate::study::{compare, STUDY_MIN_ANGLE};
use kinspline_validate::{decimate, Comparison, Configuration};
use nalgebra::Isometry3;

/// The default's mean rotation error (°) on the Vicon box: the time-aware rotation since the
/// C²/C¹ check at the keys' own spacing (stop 36, `selection::END_KEYS`; the C² rotation's
/// 0.036076° before).
const VICON_BOX_MEASURED: f64 = 0.034281;

/// One recording's ledger entry.
struct Ledger {
    name: &'static str,
    /// scipy RotationSpline + CubicSpline: mean rotation error (°), mean translation error.
    scipy: (f64, f64),
    /// The default's measured mean rotation error (°) and translation error.
    measured: (f64, f64),
    /// Whether the recording is gappy or jittered: the default must then beat scipy's rotation.
    irregular: bool,
    /// The best mean rotation error (°) and translation error of every fixed configuration and
    /// peer in the recording's table of docs/validation.md (issue 12's item 2: the default within
    /// 2 % of it), as the table prints them.
    best: (f64, f64),
}

fn study(times: &[f64], poses: &[Isometry3<f64>], config: &Configuration) -> Comparison {
    let d = decimate(times.len(), 5);
    compare(config, times, poses, &d, &poses[0], STUDY_MIN_ANGLE).unwrap()
}

/// Slerp + linear at the held-out frames: mean rotation error (°) and translation error.
fn slerp_linear_study(times: &[f64], poses: &[Isometry3<f64>]) -> (f64, f64) {
    let d = decimate(times.len(), 5);
    let kt: Vec<f64> = d.keys.iter().map(|&i| times[i]).collect();
    let kp: Vec<Isometry3<f64>> = d.keys.iter().map(|&i| poses[i]).collect();
    let (mut r, mut t) = (0.0, 0.0);
    for &i in &d.held_out {
        let p = slerp_linear(&kt, &kp, times[i]);
        r += kinspline::slerp::angle_between(&p.rotation, &poses[i].rotation).to_degrees();
        t += (p.translation.vector - poses[i].translation.vector).norm();
    }
    let n = d.held_out.len() as f64;
    (r / n, t / n)
}

fn check(l: &Ledger, times: &[f64], poses: &[Isometry3<f64>]) {
    let auto = study(times, poses, &Configuration::auto());
    let (r, t) = (auto.rotation_deg.mean, auto.translation.mean);
    println!(
        "{}: default {} rotation {r:.6}° translation {t:.6e} (scipy {:.6}°, {:.6e})",
        l.name, auto.name, l.scipy.0, l.scipy.1
    );
    assert!(r <= l.scipy.0 * 1.02, "{}: rotation {r} vs scipy {}", l.name, l.scipy.0);
    assert!(t <= l.scipy.1 * 1.02, "{}: translation {t} vs scipy {}", l.name, l.scipy.1);
    if l.irregular {
        assert!(
            r < l.scipy.0,
            "{}: on irregular data the default beats scipy's rotation ({r} vs {})",
            l.name,
            l.scipy.0
        );
    }
    assert!(
        r <= l.best.0 * 1.02 && t <= l.best.1 * 1.02,
        "{}: default {r} / {t}, the best configuration or peer {:?}",
        l.name,
        l.best
    );
    assert!(
        r <= l.measured.0 * 1.01 && t <= l.measured.1 * 1.01,
        "{}: regression: {r} {t} vs measured {:?}",
        l.name,
        l.measured
    );
    // Issue 12's floor: never more than 2 % worse than slerp + linear, nor than the paper
    // preset's rotation.
    let floor = slerp_linear_study(times, poses);
    let paper = study(times, poses, &Configuration::fixed("paper", SplineOptions::paper()));
    let paper_rotation = paper.rotation_deg.mean;
    assert!(
        r <= 1.02 * floor.0 && t <= 1.02 * floor.1 && r <= 1.02 * paper_rotation,
        "{}: floor: default {r} / {t}, slerp + linear {floor:?}, paper rotation {paper_rotation}",
        l.name
    );
    // Ledger of a known weakness, so it cannot go stale: the paper's helical translation is
    // less accurate than the direct one on every real recording (axis location amplified at
    // small rotations). If this starts to fail, the helical mode improved: update docs.
    assert!(paper.translation.mean > t, "{}: paper translation {} vs default {t}", l.name, paper.translation.mean);
}

fn racing(cluster: &str) -> Option<(Vec<f64>, Vec<Isometry3<f64>>)> {
    let p = shared_data_dir()?.join("kineticstoolkit/kinematics_racing_propulsion.c3d");
    // 70 Hz: the Optotrak originals' rate (the C3D says 69.9926; docs/validation.md).
    let trial = read_markers(&std::fs::read(p).unwrap(), "racing", Some(70.0)).unwrap();
    let labels: Vec<String> = (1..=3).map(|i| format!("{cluster}{i}")).collect();
    let t = track_cluster(&trial, &labels, None).unwrap();
    Some((t.times, t.poses))
}

#[test]
fn optotrak_racing_clusters() {
    for (cluster, scipy, measured, best) in [
        ("ArmR", (3.8501, 0.00760387), (3.679712, 7.603873e-3), (3.6725, 0.007587)),
        ("ForearmR", (5.6150, 0.0107171), (5.588045, 1.071707e-2), (5.5886, 0.01071)),
        ("GloveR", (9.4611, 0.0206705), (9.184794, 1.990474e-2), (9.1932, 0.01989)),
    ] {
        let Some((t, p)) = racing(cluster) else { return };
        check(&Ledger { name: cluster, scipy, measured, irregular: cluster == "GloveR", best }, &t, &p);
    }
}

#[test]
fn vicon_box() {
    let Some(dir) = shared_data_dir() else { return };
    let trial =
        read_markers(&std::fs::read(dir.join("ezc3d-testfiles/Vicon.c3d")).unwrap(), "Vicon.c3d", None).unwrap();
    let labels: Vec<String> = [
        "gauche_ext",
        "gauche_int",
        "droite_int",
        "droite_ext",
        "avant_gauche",
        "avant_droit",
        "arriere_droit",
        "arriere_gauche",
    ]
    .iter()
    .map(|m| format!("boite:{m}"))
    .collect();
    let t = track_cluster(&trial, &labels, None).unwrap();
    check(
        &Ledger {
            name: "Vicon box",
            scipy: (0.0361, 0.0818858),
            measured: (VICON_BOX_MEASURED, 8.188579e-2),
            irregular: false,
            best: (0.0343, 0.08189),
        },
        &t.times,
        &t.poses,
    );
}

#[test]
fn optitrack_arm_with_gaps() {
    let Some(dir) = shared_data_dir() else { return };
    let trial =
        read_markers(&std::fs::read(dir.join("kineticstoolkit/kinematics_basket_sprint.c3d")).unwrap(), "basket", None)
            .unwrap();
    let labels: Vec<String> = (1..=4).map(|i| format!("ArmL:Marker{i}")).collect();
    let t = track_cluster(&trial, &labels, None).unwrap();
    check(
        &Ledger {
            name: "OptiTrack ArmL",
            scipy: (0.9398, 0.000653215),
            measured: (0.906271, 6.532152e-4),
            irregular: true,
            best: (0.9063, 0.0006531),
        },
        &t.times,
        &t.poses,
    );
}

#[test]
fn cmu_bvh_root() {
    let Some(dir) = shared_data_dir() else { return };
    let b =
        kinspline_io::bvh::read_bvh(&std::fs::read(dir.join("cmu-bvh11/131_01.bvh")).unwrap(), "131_01.bvh").unwrap();
    let poses = b.joint_poses("Hips").unwrap();
    let times: Vec<f64> = (0..poses.len()).map(|i| i as f64 * b.frame_time).collect();
    check(
        &Ledger {
            name: "CMU root",
            scipy: (0.0566, 0.00292577),
            measured: (0.056173, 2.925773e-3),
            irregular: false,
            best: (0.0562, 0.002926),
        },
        &times,
        &poses,
    );
}

#[test]
fn synthetic_motion_with_jittered_timing() {
    use kinspline_validate::synthetic::{add_noise, jittered_times, ROTATION_NOISE, TRANSLATION_NOISE};
    // As `kinspline demo --jitter 0.3` (seeds 2006 for the times, 2005 for the noise).
    let t = jittered_times(30.0, 6.0, 0.3, 2006);
    let p = add_noise(&t, 2005, ROTATION_NOISE, TRANSLATION_NOISE);
    check(
        &Ledger {
            name: "synthetic jittered",
            scipy: (0.1341, 0.233892),
            measured: (0.116868, 2.338918e-1),
            irregular: true,
            best: (0.1169, 0.2339),
        },
        &t,
        &p,
    );
}
