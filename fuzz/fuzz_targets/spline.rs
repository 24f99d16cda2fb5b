//! The spline builder and evaluator on arbitrary floats (non-finite included): keys from raw
//! f64s (quaternions taken as given, unnormalised, so the validation is exercised), options
//! from the first byte, queries from the rest.
#![no_main]
use kinspline::{Closure, EndCondition, KinematicSpline, RotationMode, SplineOptions, Synchronisation, TranslationMode};
use libfuzzer_sys::fuzz_target;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

fuzz_target!(|data: &[u8]| {
    if data.len() < 2 {
        return;
    }
    let sel = data[0];
    let floats: Vec<f64> = data[1..].chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect();
    let n = (floats.len() / 9).min(64);
    if n < 2 {
        return;
    }
    let mut times = Vec::new();
    let mut poses = Vec::new();
    for k in 0..n {
        let f = &floats[9 * k..9 * k + 9];
        times.push(f[0]);
        let q = Quaternion::new(f[1], f[2], f[3], f[4]);
        // Keys as a reader would give them: normalised when possible, raw otherwise.
        let q = if q.norm().is_finite() && q.norm() > 0.0 && sel & 1 == 0 { UnitQuaternion::new_normalize(q) } else { UnitQuaternion::new_unchecked(q) };
        poses.push(Isometry3::from_parts(Translation3::new(f[5], f[6], f[7]), q));
    }
    let rotation = [RotationMode::Shoemake, RotationMode::TimeAware, RotationMode::C2][(sel as usize >> 1) % 3];
    let translation = [TranslationMode::Helical, TranslationMode::Direct, TranslationMode::Screw][(sel as usize >> 3) % 3];
    let synchronisation = [Synchronisation::Off, Synchronisation::ArcFraction, Synchronisation::CumulativeArc { time_weight: 0.05 }][(sel as usize >> 5) % 3];
    let ends = if sel & 0x80 != 0 { EndCondition::Natural } else { EndCondition::NotAKnot };
    let closure = if sel & 0x40 != 0 && sel & 0x20 != 0 { Closure::Closed { period: Some(floats[8]) } } else { Closure::Open };
    let o = SplineOptions { rotation, translation, synchronisation, ends, closure, ..SplineOptions::paper() };
    if let Ok(s) = KinematicSpline::new(&times, &poses, &o) {
        let queries: Vec<f64> = floats.iter().skip(9 * n).copied().take(32).collect();
        let _ = s.poses(&queries);
        let _ = s.samples(&queries);
        let (a, z) = s.range();
        let _ = s.sample(0.5 * (a + z));
        let _ = kinspline::continuity::report(&s);
    }
    let _ = kinspline::selection::choose(&times, &poses);
});
