//! Any bytes as a TRC file.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(trial) = kinspline_io::markers::read_trc(data, "fuzz.trc") {
        if trial.labels.len() >= 3 {
            let labels: Vec<String> = trial.labels[..3].to_vec();
            let _ = kinspline_io::markers::track_cluster(&trial, &labels, None);
        }
    }
});
