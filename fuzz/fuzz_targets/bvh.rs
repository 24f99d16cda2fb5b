//! Any bytes as a BVH file; a successful read gives every joint's poses.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(b) = kinspline_io::bvh::read_bvh(data, "fuzz.bvh") {
        for j in &b.joints {
            let _ = b.joint_poses(&j.name);
        }
    }
});
