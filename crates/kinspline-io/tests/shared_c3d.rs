//! The C3D reader on the three shared recordings: frame counts, rates, labels, units and the
//! missing-sample counts documented in `../shared/data/README.md` (checked there against ezc3d).

use kinspline_io::c3d::read_c3d;
use kinspline_io::shared_data_dir;

fn load(rel: &str) -> Option<kinspline_io::c3d::C3d> {
    let dir = shared_data_dir()?;
    let p = dir.join(rel);
    let c = read_c3d(&std::fs::read(&p).unwrap(), &p.display().to_string()).unwrap();
    // Their header, POINT and TRIAL parameters agree (frame range, scale, data start): the
    // reader's choices between sources must not show on files where there is nothing to choose.
    assert!(c.warnings.is_empty(), "{rel}: {:?}", c.warnings);
    Some(c)
}

fn valid(c: &kinspline_io::c3d::C3d) -> usize {
    (0..c.frames).map(|f| (0..c.point_count()).filter(|&p| c.point(f, p).is_some()).count()).sum()
}

#[test]
fn optotrak_racing() {
    let Some(c) = load("kineticstoolkit/kinematics_racing_propulsion.c3d") else { return };
    assert_eq!((c.frames, c.point_count()), (700, 41));
    assert!((c.rate - 69.9926).abs() < 1e-3);
    assert_eq!(c.units, "m");
    // README: 22316 valid samples (ezc3d and c3dio agree).
    assert_eq!(valid(&c), 22316);
    assert!(c.index_of("ArmR1").is_some() && c.index_of("GloveR3").is_some());
}

#[test]
fn optitrack_basket() {
    let Some(c) = load("kineticstoolkit/kinematics_basket_sprint.c3d") else { return };
    assert_eq!((c.frames, c.point_count(), c.rate), (3678, 26, 120.0));
    let total = c.frames * c.point_count();
    // README: 38.8 % of all samples flagged missing (residual −1 with xyz 0).
    let missing = 1.0 - valid(&c) as f64 / total as f64;
    assert!((missing - 0.388).abs() < 0.001, "{missing}");
    assert!(c.index_of("ArmL:Marker1").is_some());
}

#[test]
fn vicon_with_empty_parameters_and_analog_data() {
    let Some(c) = load("ezc3d-testfiles/Vicon.c3d") else { return };
    assert_eq!((c.frames, c.point_count(), c.rate), (580, 51, 100.0));
    assert_eq!(c.units, "mm");
    let box_markers = [
        "boite:gauche_ext",
        "boite:gauche_int",
        "boite:droite_int",
        "boite:droite_ext",
        "boite:avant_gauche",
        "boite:avant_droit",
        "boite:arriere_droit",
        "boite:arriere_gauche",
    ];
    let idx: Vec<usize> = box_markers.iter().map(|m| c.index_of(m).unwrap_or_else(|| panic!("{m}"))).collect();
    // README: all 8 box markers present in 97.1 % of frames.
    let complete = (0..c.frames).filter(|&f| idx.iter().all(|&p| c.point(f, p).is_some())).count();
    assert!(((complete as f64 / c.frames as f64) - 0.971).abs() < 0.002, "{complete}");
}

#[test]
fn cmu_bvh_root_through_gimbal_lock() {
    let Some(dir) = shared_data_dir() else { return };
    let p = dir.join("cmu-bvh11/131_01.bvh");
    let b = kinspline_io::bvh::read_bvh(&std::fs::read(&p).unwrap(), "131_01.bvh").unwrap();
    assert_eq!((b.frames.len(), b.joints.len()), (994, 31));
    assert_eq!(b.joints.iter().map(|j| j.channels.len()).sum::<usize>(), 96);
    let root = b.joint_poses("Hips").unwrap();
    // README: near frame 439 the Euler channels jump by up to 31° per frame while the rotation
    // changes by less than 3°; the poses must not jump.
    let steps: Vec<f64> =
        root.windows(2).map(|w| kinspline::slerp::angle_between(&w[0].rotation, &w[1].rotation).to_degrees()).collect();
    let worst = steps.iter().cloned().fold(0.0, f64::max);
    assert!(worst < 3.0, "largest per-frame rotation {worst}°");
    let euler_jump = b.frames.windows(2).map(|w| (w[1][3] - w[0][3]).abs()).fold(0.0, f64::max);
    assert!(euler_jump > 20.0, "the file does contain the Euler jump ({euler_jump}°)");
}
