//! Issue 15: a cluster hidden throughout a gap is bridged relative to another body of the trial
//! where that is clearly better (`fill_cluster_among`), and by its own poses where it is not. On
//! motions the test makes itself: a "hand" on a slow "wrist" hinge carried by a fast "forearm".

use kinspline_io::marker_fill::{
    default_spline, fill_cluster, fill_cluster_among, ClusterFill, FillOptions, Reference,
};
use kinspline_io::markers::{track_partial_cluster, MarkerTrial};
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
    let bodies: [(&str, Motion); 3] = [("H", hand), ("F", forearm), ("W", wheel)];
    let labels = bodies.map(|(p, _)| (0..4).map(|k| format!("{p}{k}")).collect::<Vec<_>>());
    let positions = (0..FRAMES)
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
        times: (0..FRAMES).map(|f| f as f64 / RATE).collect(),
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
