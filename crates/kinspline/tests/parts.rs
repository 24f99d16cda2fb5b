//! Evaluation into separate quaternion and translation buffers (`poses_into_parts` and its
//! uninitialised and parallel forms): the bits of `poses_into` in every mode, sorted or not,
//! and errors, not panics, for buffers of the wrong length.

mod common;

use std::mem::MaybeUninit;

use common::*;
use kinspline::{Error, KinematicSpline};
use nalgebra::Isometry3;

/// Queries per check: more than two of the parallel forms' chunks (8192 queries), so that they
/// split the work.
const QUERIES: usize = 20_000;

/// `poses_into`'s poses as the two parts the parts forms write.
fn reference(s: &KinematicSpline, q: &[f64]) -> (Vec<[f64; 4]>, Vec<[f64; 3]>) {
    let mut poses = vec![Isometry3::identity(); q.len()];
    s.poses_into(q, &mut poses).unwrap();
    poses
        .iter()
        .map(|p| {
            let (r, d) = (&p.rotation, &p.translation.vector);
            ([r.w, r.i, r.j, r.k], [d.x, d.y, d.z])
        })
        .unzip()
}

/// The uninitialised form's result, read only after it returned `Ok` (it promises that every
/// place is then written).
fn uninit_parts(
    q: &[f64],
    fill: impl Fn(&[f64], &mut [MaybeUninit<[f64; 4]>], &mut [MaybeUninit<[f64; 3]>]) -> Result<(), Error>,
) -> (Vec<[f64; 4]>, Vec<[f64; 3]>) {
    let mut quats: Vec<[f64; 4]> = Vec::with_capacity(q.len());
    let mut trans: Vec<[f64; 3]> = Vec::with_capacity(q.len());
    fill(q, &mut quats.spare_capacity_mut()[..q.len()], &mut trans.spare_capacity_mut()[..q.len()]).unwrap();
    // SAFETY: `Ok` means every one of the first `q.len()` places of both was written.
    unsafe {
        quats.set_len(q.len());
        trans.set_len(q.len());
    }
    (quats, trans)
}

/// Every parts form against `poses_into`, bit for bit (`assert_eq!` on the f64 arrays).
fn check(name: &str, s: &KinematicSpline, q: &[f64]) {
    let want = reference(s, q);
    let mut quats = vec![[0.0; 4]; q.len()];
    let mut trans = vec![[0.0; 3]; q.len()];
    s.poses_into_parts(q, &mut quats, &mut trans).unwrap();
    assert_eq!((&quats, &trans), (&want.0, &want.1), "{name}: poses_into_parts");
    let mut quats = vec![[f64::NAN; 4]; q.len()];
    let mut trans = vec![[f64::NAN; 3]; q.len()];
    s.poses_into_parts_par(q, &mut quats, &mut trans).unwrap();
    assert_eq!((&quats, &trans), (&want.0, &want.1), "{name}: poses_into_parts_par");
    let got = uninit_parts(q, |t, a, b| s.poses_into_parts_uninit(t, a, b));
    assert_eq!(got, want, "{name}: poses_into_parts_uninit");
    let got = uninit_parts(q, |t, a, b| s.poses_into_parts_uninit_par(t, a, b));
    assert_eq!(got, want, "{name}: poses_into_parts_uninit_par");
}

/// Sorted queries over the whole range and the same in a fixed shuffled order.
fn queries(s: &KinematicSpline) -> [Vec<f64>; 2] {
    let (a, b) = s.range();
    let sorted: Vec<f64> = (0..QUERIES).map(|k| a + (b - a) * k as f64 / (QUERIES - 1) as f64).collect();
    // A multiplicative permutation (the stride is coprime with the count).
    let shuffled = (0..QUERIES).map(|k| sorted[(k * 7919) % QUERIES]).collect();
    [sorted, shuffled]
}

#[test]
fn parts_are_the_bits_of_poses_into_in_every_mode_sorted_or_not() {
    let times = uneven_times();
    let keys = keys(&times);
    let mut modes = open_modes();
    modes.push(("auto", kinspline::selection::choose(&times, &keys).unwrap().1));
    for (name, o) in modes {
        let s = build(&times, &keys, &o);
        for q in queries(&s) {
            check(name, &s, &q);
        }
    }
    // Closed curves on a cyclic motion, with queries beyond the period too (they wrap around:
    // outside the range, each is located on its own).
    let period = 2.0 * std::f64::consts::PI;
    let ct: Vec<f64> = (0..7).map(|i| i as f64 * period / 7.0 + 0.05 * (i as f64).sin()).collect();
    let ck: Vec<_> = ct.iter().map(|&t| cyclic(t)).collect();
    for (name, o) in closed_modes(period) {
        let s = build(&ct, &ck, &o);
        for q in queries(&s) {
            check(name, &s, &q);
        }
        let wrapped: Vec<f64> = (0..500).map(|k| -period + 3.0 * period * k as f64 / 499.0).collect();
        check(name, &s, &wrapped);
    }
}

#[test]
fn buffers_of_the_wrong_length_are_errors() {
    let times = uneven_times();
    let s = build(&times, &keys(&times), &kinspline::SplineOptions::default());
    let q = [0.1, 0.2, 0.3];
    for (nq, nd) in [(2, 3), (3, 2), (4, 4), (0, 0)] {
        let outputs = if nq != 3 { nq } else { nd };
        let want = Error::OutputLength { queries: 3, outputs };
        let (mut a, mut b) = (vec![[0.0; 4]; nq], vec![[0.0; 3]; nd]);
        assert_eq!(s.poses_into_parts(&q, &mut a, &mut b), Err(want.clone()), "{nq} {nd}");
        assert_eq!(s.poses_into_parts_par(&q, &mut a, &mut b), Err(want.clone()), "{nq} {nd}");
        let (mut a, mut b) = (vec![MaybeUninit::uninit(); nq], vec![MaybeUninit::uninit(); nd]);
        assert_eq!(s.poses_into_parts_uninit(&q, &mut a, &mut b), Err(want.clone()), "{nq} {nd}");
        assert_eq!(s.poses_into_parts_uninit_par(&q, &mut a, &mut b), Err(want), "{nq} {nd}");
    }
}

#[test]
fn a_bad_query_is_named_by_its_index_in_every_form() {
    let times = uneven_times();
    let s = build(&times, &keys(&times), &kinspline::SplineOptions::default());
    let (a, b) = s.range();
    let mut q: Vec<f64> = (0..QUERIES).map(|k| a + (b - a) * k as f64 / (QUERIES - 1) as f64).collect();
    // In the second parallel chunk: its index must come back absolute.
    let bad = 9_000;
    q[bad] = f64::NAN;
    let want = Err(Error::NanQuery { index: bad });
    let (mut qa, mut da) = (vec![[0.0; 4]; QUERIES], vec![[0.0; 3]; QUERIES]);
    assert_eq!(s.poses_into_parts(&q, &mut qa, &mut da), want);
    assert_eq!(s.poses_into_parts_par(&q, &mut qa, &mut da), want);
    let (mut qu, mut du) = (vec![MaybeUninit::uninit(); QUERIES], vec![MaybeUninit::uninit(); QUERIES]);
    assert_eq!(s.poses_into_parts_uninit(&q, &mut qu, &mut du), want);
    assert_eq!(s.poses_into_parts_uninit_par(&q, &mut qu, &mut du), want);
    q[bad] = b + 1.0;
    assert!(matches!(s.poses_into_parts(&q, &mut qa, &mut da), Err(Error::OutOfRange { .. })));
    assert!(matches!(s.poses_into_parts_par(&q, &mut qa, &mut da), Err(Error::OutOfRange { .. })));
}
