//! Any bytes as a C3D file; a successful read is tracked as a cluster of its first markers.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(trial) = kinspline_io::markers::read_markers(data, "fuzz.c3d", None) else { return };
    if trial.labels.len() >= 3 {
        let labels: Vec<String> = trial.labels[..3].to_vec();
        let _ = kinspline_io::markers::track_cluster(&trial, &labels, None);
    }
});
