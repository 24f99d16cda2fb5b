//! Issue 15: a cluster hidden throughout a gap is bridged relative to another body of the trial
//! where that is clearly better (`fill_cluster_among`), and by its own poses where it is not. On
//! motions the test makes itself: a "hand" on a slow "wrist" hinge carried by a fast "forearm".

use kinspline_io::marker_fill::{
    default_spline, fill_cluster, fill_cluster_among, ClusterFill, FillOptions, Reference,
};
use kinspline_io::markers::{track_partial_cluster, MarkerTrial};
use kinspline_io::relative_bridge::{choose_reference, relative_track};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

const RATE: f64 = 100.0;
const FRAMES: usize = 600;

/// Four markers in body coordinates (mm), the same for both clusters.
fn cluster() -> [Vector3<f64>; 4] {
    [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(90.0, 0.0, 10.0),
        Vector3::new(15.0, 70.0, 0.0),
        Vector3::new(30.0, 25.0, 50.0),
    ]
}

/// The forearm: half a metre of swing and a turn of ±1.2 rad at about 1 Hz (a propulsion
/// stroke), which a spline through its own poses cannot carry across 40 frames.
fn forearm(t: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(500.0 * (6.0 * t).sin(), 300.0 * (6.0 * t).cos(), 900.0 + 100.0 * (12.0 * t).sin()),
        UnitQuaternion::from_euler_angles(1.2 * (6.0 * t).sin(), 0.4 * (6.0 * t).cos(), 0.3 * t),
    )
}

/// The hand: on a hinge 250 mm along the forearm, flexing slowly (±0.3 rad at 0.2 Hz).
fn hand(t: f64) -> Isometry3<f64> {
    let wrist = Isometry3::from_parts(
        Translation3::new(250.0, 0.0, 0.0),
        UnitQuaternion::from_scaled_axis(Vector3::z() * 0.3 * (1.3 * t).sin()),
    );
    forearm(t) * wrist
}

/// Another body that moves on its own (the other side's wheel, turning steadily).
fn wheel(t: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(-600.0, 200.0 * t, 300.0),
        UnitQuaternion::from_scaled_axis(Vector3::new(0.2, 1.0, 0.0).normalize() * 2.0 * t),
    )
}

/// A body's pose at a time (s).
type Motion = fn(f64) -> Isometry3<f64>;

/// A trial of the hand (`H0`…`H3`), the forearm (`F0`…`F3`) and the wheel (`W0`…`W3`), the hand
/// hidden in the frames `hidden`; the three clusters' labels.
fn trial(hidden: &std::ops::Range<usize>) -> (MarkerTrial, [Vec<String>; 3]) {
    trial_of(FRAMES, hidden)
}

/// [`trial`] of `frames` frames.
fn trial_of(frames: usize, hidden: &std::ops::Range<usize>) -> (MarkerTrial, [Vec<String>; 3]) {
    let bodies: [(&str, Motion); 3] = [("H", hand), ("F", forearm), ("W", wheel)];
    let labels = bodies.map(|(p, _)| (0..4).map(|k| format!("{p}{k}")).collect::<Vec<_>>());
    let positions = (0..frames)
        .map(|f| {
            let t = f as f64 / RATE;
            bodies
                .iter()
                .enumerate()
                .flat_map(|(b, (_, pose))| {
                    let pose = pose(t);
                    cluster().map(move |c| (b > 0 || !hidden.contains(&f)).then(|| (pose * Point3::from(c)).coords))
                })
                .collect()
        })
        .collect();
    let trial = MarkerTrial {
        labels: labels.concat(),
        rate: RATE,
        units: "mm".into(),
        times: (0..frames).map(|f| f as f64 / RATE).collect(),
        positions,
        warnings: Vec::new(),
    };
    (trial, labels)
}

/// The mean distance of the filled samples from the hand's true markers.
fn error(fill: &ClusterFill) -> f64 {
    let e: Vec<f64> = fill
        .samples
        .iter()
        .map(|s| ((hand(s.frame as f64 / RATE) * Point3::from(cluster()[s.marker])).coords - s.position).norm())
        .collect();
    e.iter().sum::<f64>() / e.len() as f64
}

fn reference(trial: &MarkerTrial, name: &str, labels: &[String]) -> Reference {
    Reference { name: name.into(), track: track_partial_cluster(trial, labels, None).unwrap() }
}

#[test]
fn a_hidden_hand_is_bridged_relative_to_the_forearm_that_carries_it() {
    let gap = 300..340;
    let (t, [h, f, w]) = trial(&gap);
    let options = FillOptions { max_gap_frames: 40, blend_ends: true, reference_frame: None };
    let references = [reference(&t, "wheel", &w), reference(&t, "forearm", &f)];
    let among = fill_cluster_among(&t, &h, &references, &options, &default_spline).unwrap();
    let alone = fill_cluster(&t, &h, &options, &default_spline).unwrap();
    assert_eq!((among.samples.len(), alone.samples.len()), (4 * gap.len(), 4 * gap.len()));
    let [choice] = &among.relative[..] else { panic!("one gap length: {:?}", among.relative) };
    assert_eq!((choice.choice.length, choice.choice.reference, choice.gaps, choice.of), (40, Some(1), 1, 1));
    assert!(choice.choice.runs >= 5, "{choice:?}");
    assert!(choice.choice.relative_error < 0.1 * choice.choice.own_error, "{choice:?}");
    // The hidden runs' verdict holds on the gap itself.
    let (e_among, e_alone) = (error(&among), error(&alone));
    assert!(e_among < 0.1 * e_alone, "relative to the forearm {e_among} mm, the hand alone {e_alone} mm");
    assert!(alone.relative.is_empty());
}

#[test]
fn a_body_that_moves_on_its_own_is_not_a_reference() {
    let gap = 300..340;
    let (t, [h, _, w]) = trial(&gap);
    let options = FillOptions { max_gap_frames: 40, blend_ends: true, reference_frame: None };
    let among = fill_cluster_among(&t, &h, &[reference(&t, "wheel", &w)], &options, &default_spline).unwrap();
    let alone = fill_cluster(&t, &h, &options, &default_spline).unwrap();
    let [choice] = &among.relative[..] else { panic!("one gap length: {:?}", among.relative) };
    assert_eq!((choice.choice.reference, choice.gaps), (None, 0), "{choice:?}");
    assert!(choice.choice.runs >= 5 && choice.choice.relative_error >= choice.choice.own_error, "{choice:?}");
    assert_eq!(among.samples, alone.samples, "the hand's own bridge, unchanged");
}

#[test]
fn the_racing_hand_hidden_for_forty_frames_follows_the_forearm() {
    // The Optotrak wheelchair-racing trial (70 Hz): the right glove's cluster hidden for 40
    // frames (0.57 s of the propulsion stroke) at three places, filled with the right forearm's
    // cluster given beside it and alone. The fill study (docs/validation.md) pools 87 such gaps:
    // 44 mm together against 376 mm alone.
    let Some(dir) = kinspline_io::shared_data_dir() else { return };
    let file = "kineticstoolkit/kinematics_racing_propulsion.c3d";
    let bytes = std::fs::read(dir.join(file)).unwrap();
    let truth = kinspline_io::markers::read_markers(&bytes, file, None).unwrap();
    let labels = |base: &str| (1..=3).map(|i| format!("{base}{i}")).collect::<Vec<_>>();
    let (glove, forearm) = (labels("GloveR"), labels("ForearmR"));
    let markers: Vec<usize> = glove.iter().map(|l| truth.index_of(l).unwrap()).collect();
    // Three places 150 frames or more apart where the glove is complete from two frames before
    // to two after (its own single-frame gaps would lengthen a hidden one).
    let complete = |f: usize| markers.iter().all(|&m| truth.positions[f][m].is_some());
    let mut gaps: Vec<std::ops::Range<usize>> = Vec::new();
    for s in 100..truth.positions.len() - 42 {
        if gaps.len() < 3 && gaps.last().map_or(true, |g| s >= g.start + 150) && (s - 2..s + 42).all(complete) {
            gaps.push(s..s + 40);
        }
    }
    assert_eq!(gaps.len(), 3, "{gaps:?}");
    let mut hidden = truth.clone();
    for g in &gaps {
        for f in g.clone() {
            for &m in &markers {
                hidden.positions[f][m] = None;
            }
        }
    }
    let options = FillOptions { max_gap_frames: 40, blend_ends: true, reference_frame: None };
    let error = |fill: &ClusterFill| {
        let e: Vec<f64> = fill
            .samples
            .iter()
            .filter(|s| gaps.iter().any(|g| g.contains(&s.frame)))
            .map(|s| (s.position - truth.positions[s.frame][s.marker].unwrap()).norm())
            .collect();
        assert_eq!(e.len(), 3 * 40 * 3, "every hidden sample filled");
        e.iter().sum::<f64>() / e.len() as f64
    };
    let together =
        fill_cluster_among(&hidden, &glove, &[reference(&hidden, "ForearmR", &forearm)], &options, &default_spline)
            .unwrap();
    let alone = fill_cluster(&hidden, &glove, &options, &default_spline).unwrap();
    let chosen = together.relative.iter().find(|r| r.choice.length == 40).expect("the gaps' length");
    assert_eq!((chosen.choice.reference, chosen.gaps), (Some(0), 3), "{chosen:?}");
    let (e_together, e_alone) = (error(&together), error(&alone));
    assert!(e_together < 0.25 * e_alone, "together {e_together} m, alone {e_alone} m");
}

#[test]
fn a_short_trial_scores_a_long_gap_on_shorter_runs() {
    // 320 frames hold three non-overlapping runs of 80 frames (fewer than the five places the
    // choice needs) and seven of 40: the 80-frame gaps are chosen on 40-frame runs.
    let (t, [h, f, _]) = trial_of(320, &(0..0));
    let hand = track_partial_cluster(&t, &h, None).unwrap();
    let forearm = [reference(&t, "forearm", &f)];
    let relatives = [relative_track(&hand, &forearm[0].track)];
    let options = kinspline::SplineOptions::time_aware();
    let choice = choose_reference(&t, &hand, &forearm, &relatives, 80, &options);
    assert_eq!((choice.length, choice.scored_length, choice.reference), (80, 40, Some(0)), "{choice:?}");
    assert!(choice.runs >= 5 && choice.relative_error < 0.1 * choice.own_error, "{choice:?}");
    // With room for five runs of 80 frames they are scored at their own length.
    let (t, [h, f, _]) = trial_of(600, &(0..0));
    let hand = track_partial_cluster(&t, &h, None).unwrap();
    let forearm = [reference(&t, "forearm", &f)];
    let relatives = [relative_track(&hand, &forearm[0].track)];
    let choice = choose_reference(&t, &hand, &forearm, &relatives, 80, &options);
    assert_eq!((choice.scored_length, choice.reference), (80, Some(0)), "{choice:?}");
}
