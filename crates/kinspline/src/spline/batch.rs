//! Evaluation at many parameters: sorted queries walked segment by segment (no search per
//! query), evaluated [`POSE_LANES`] at a time where they share a segment, on one thread or
//! chunk by chunk on all of them.

use nalgebra::Isometry3;

use super::{KinematicSpline, Sample};
use crate::Error;

/// Queries evaluated together, lane by lane, when they fall on one segment: eight independent
/// chains through the de Casteljau levels keep the floating-point units busy where one chain
/// waits on its own results (measured with `examples/eval_profile.rs`: two and four lanes are
/// slower, sixteen no faster).
const POSE_LANES: usize = 8;

/// Segments the sorted walk steps over one by one before it searches the rest by bisection.
/// Sorted queries mostly stay on their segment or move to the next, where a step is one
/// comparison with a knot in the cache; queries many segments apart (a few queries over many
/// keys) would cost a step per segment skipped. Measured with `examples/walk_profile.rs` (10⁴
/// keys, C², one thread): a step costs ≈ 1.3 ns (one query every 16 segments 61 ns per query,
/// every 64 segments 123 ns, stepping all the way; one query alone ≈ 40 ns) and the bisection
/// ≈ 65–95 ns (105–135 ns per query from 16 to 1000 segments apart), so they break even near
/// 50 steps. 1000 segments apart a query went from 1000 to 121 ns; no spacing got slower by
/// more than the run-to-run noise (±10 %).
const WALK_LINEAR_STEPS: usize = 48;

/// Queries per parallel work item: large enough that the walk's per-chunk binary search and
/// the scheduling cost are negligible, small enough to balance two or more threads.
#[cfg(feature = "parallel")]
pub(super) const PAR_CHUNK: usize = 8192;

impl KinematicSpline {
    /// Poses at many parameters. Sorted queries are walked segment by segment (no search per
    /// query); unsorted ones are located one by one. The error names the query's index.
    pub fn poses(&self, ts: &[f64]) -> Result<Vec<Isometry3<f64>>, Error> {
        let mut out = Vec::with_capacity(ts.len());
        self.emit_poses(ts, |_, p| out.push(p))?;
        Ok(out)
    }

    /// [`KinematicSpline::poses`] written into `out` (one place per query), so that a caller
    /// evaluating batch after batch reuses one buffer instead of allocating each time.
    ///
    /// ```
    /// use kinspline::{KinematicSpline, SplineOptions};
    /// use nalgebra::{Isometry3, Vector3};
    /// let times = [0.0, 1.0, 2.0];
    /// let poses = times.map(|t| Isometry3::new(Vector3::new(t, 0.0, 0.0), Vector3::new(0.0, 0.0, 0.4 * t)));
    /// let spline = KinematicSpline::new(&times, &poses, &SplineOptions::default())?;
    /// let mut out = vec![Isometry3::identity(); 3];
    /// spline.poses_into(&[0.5, 1.0, 1.5], &mut out)?;
    /// assert_eq!(out[1], spline.pose(1.0)?);
    /// # Ok::<(), kinspline::Error>(())
    /// ```
    pub fn poses_into(&self, ts: &[f64], out: &mut [Isometry3<f64>]) -> Result<(), Error> {
        if ts.len() != out.len() {
            return Err(Error::OutputLength { queries: ts.len(), outputs: out.len() });
        }
        self.emit_poses(ts, |k, p| out[k] = p)
    }

    /// Samples (poses with derivatives) at many parameters, as [`KinematicSpline::poses`].
    pub fn samples(&self, ts: &[f64]) -> Result<Vec<Sample>, Error> {
        self.map_queries(ts, |i, s| self.sample_on_segment(i, s))
    }

    /// [`KinematicSpline::poses`] on all threads (rayon), chunk by chunk: the results are
    /// identical to the sequential call, in the same order.
    #[cfg(feature = "parallel")]
    pub fn poses_par(&self, ts: &[f64]) -> Result<Vec<Isometry3<f64>>, Error> {
        self.collect_par(ts, |q, w| self.emit_poses(q, |j, p| w.put(j, p)))
    }

    /// [`KinematicSpline::samples`] on all threads, as [`KinematicSpline::poses_par`].
    #[cfg(feature = "parallel")]
    pub fn samples_par(&self, ts: &[f64]) -> Result<Vec<Sample>, Error> {
        self.collect_par(ts, |q, w| self.walk(q, |j, i, s| w.put(j, self.sample_on_segment(i, s))))
    }

    /// Poses at the queries `ts`, walked in order, given to `emit(query index, pose)` in order,
    /// and evaluated [`POSE_LANES`] at a time where consecutive queries share a segment. On x86-64 processors
    /// with AVX2 the same code runs compiled for AVX2 (four lanes per vector instead of two);
    /// the results are the same bits, since neither build contracts multiplications and
    /// additions into fused ones.
    pub(super) fn emit_poses(&self, ts: &[f64], emit: impl FnMut(usize, Isometry3<f64>)) -> Result<(), Error> {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor supports AVX2, checked on the line above.
            return unsafe { self.emit_poses_avx2(ts, emit) };
        }
        self.emit_poses_portable(ts, emit)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    pub(super) unsafe fn emit_poses_avx2(
        &self,
        ts: &[f64],
        emit: impl FnMut(usize, Isometry3<f64>),
    ) -> Result<(), Error> {
        self.emit_poses_portable(ts, emit)
    }

    /// The walk of [`KinematicSpline::emit_poses`]: every query's pose, in order, to `emit`.
    #[inline(always)]
    pub(super) fn emit_poses_portable(
        &self,
        ts: &[f64],
        mut emit: impl FnMut(usize, Isometry3<f64>),
    ) -> Result<(), Error> {
        let mut cursor = Cursor { seg: None, last: f64::NEG_INFINITY };
        let mut first = 0;
        let mut s = [0.0; POSE_LANES];
        let mut pending = 0;
        let mut seg = 0;
        for (k, &t) in ts.iter().enumerate() {
            let (i, sk) = self.step(&mut cursor, k, t)?;
            if pending > 0 && i != seg {
                self.emit_batch(seg, &s[..pending], first, &mut emit);
                pending = 0;
            }
            if pending == 0 {
                first = k;
                seg = i;
            }
            s[pending] = sk;
            pending += 1;
            if pending == POSE_LANES {
                self.emit_batch(i, &s, first, &mut emit);
                pending = 0;
            }
        }
        if pending > 0 {
            self.emit_batch(seg, &s[..pending], first, &mut emit);
        }
        Ok(())
    }

    /// The poses of up to [`POSE_LANES`] queries on segment `seg` (queries `first..` of the
    /// walk): one alone by the single evaluation, more in four or eight lanes, a partial batch
    /// with the unused lanes repeating its last parameter (their results are dropped). Lanes do
    /// not interact, so the results are the bits of single evaluations; with a few queries per
    /// segment (the command's `--per-segment 5`) this keeps the evaluation in lanes.
    #[inline(always)]
    fn emit_batch(&self, seg: usize, s: &[f64], first: usize, emit: &mut impl FnMut(usize, Isometry3<f64>)) {
        fn padded<const L: usize>(s: &[f64]) -> [f64; L] {
            let mut p = [s[s.len() - 1]; L];
            p[..s.len()].copy_from_slice(s);
            p
        }
        let mut out = [Isometry3::identity(); POSE_LANES];
        match s.len() {
            1 => out[0] = self.pose_on_segment(seg, s[0]),
            2..=4 => self.poses_on_segment(seg, &padded::<4>(s), &mut out[..4]),
            _ => self.poses_on_segment(seg, &padded::<POSE_LANES>(s), &mut out),
        }
        for (l, p) in out.iter().take(s.len()).enumerate() {
            emit(first + l, *p);
        }
    }

    fn map_queries<T>(&self, ts: &[f64], f: impl Fn(usize, f64) -> T) -> Result<Vec<T>, Error> {
        let mut out = Vec::with_capacity(ts.len());
        self.walk(ts, |_, i, s| out.push(f(i, s)))?;
        Ok(out)
    }

    /// Visits every query as (query index, segment, segment parameter). The first query inside
    /// the range is located by binary search; each later one that does not go backwards walks
    /// forward from the previous one's segment, so a sorted batch costs no search per query.
    #[inline(always)]
    fn walk(&self, ts: &[f64], mut visit: impl FnMut(usize, usize, f64)) -> Result<(), Error> {
        let mut cursor = Cursor { seg: None, last: f64::NEG_INFINITY };
        for (k, &t) in ts.iter().enumerate() {
            let (i, s) = self.step(&mut cursor, k, t)?;
            visit(k, i, s);
        }
        Ok(())
    }

    /// One step of [`KinematicSpline::walk`]: query `k` at `t`.
    #[inline(always)]
    fn step(&self, cursor: &mut Cursor, k: usize, t: f64) -> Result<(usize, f64), Error> {
        if t.is_nan() {
            return Err(Error::NanQuery { index: k });
        }
        let (start, end) = self.range();
        let inside = (start..=end).contains(&t);
        match cursor.seg {
            Some(i) if inside && t >= cursor.last => {
                let i = self.advance(i, t);
                cursor.seg = Some(i);
                cursor.last = t;
                Ok((i, self.segment_parameter(i, t)))
            }
            _ => {
                let (i, s) = self.locate(t)?;
                if inside {
                    cursor.seg = Some(i);
                    cursor.last = t;
                }
                Ok((i, s))
            }
        }
    }

    /// The segment of `t` for a walk standing on segment `i` with `t` at or after its start:
    /// [`WALK_LINEAR_STEPS`] steps forward, then a binary search over the knots left (the same
    /// segment as stepping all the way: the knots increase, so those at or before `t` are a
    /// prefix of the rest).
    #[inline(always)]
    fn advance(&self, mut i: usize, t: f64) -> usize {
        let last = self.segments() - 1;
        for _ in 0..WALK_LINEAR_STEPS {
            if i == last || self.knots[i + 1] > t {
                return i;
            }
            i += 1;
        }
        i + self.knots[i + 1..=last].partition_point(|&k| k <= t)
    }

    /// One value per query, chunk by chunk on all threads, each written once, in place, into
    /// uninitialised capacity (no initialising pass over the 56 MB that 10⁶ poses take):
    /// `fill(chunk, writer)` gives the writer its chunk's values in query order.
    #[cfg(feature = "parallel")]
    fn collect_par<T: Send>(
        &self,
        ts: &[f64],
        fill: impl Fn(&[f64], &mut ChunkWriter<'_, T>) -> Result<(), Error> + Sync,
    ) -> Result<Vec<T>, Error> {
        use rayon::prelude::*;
        let mut out: Vec<T> = Vec::with_capacity(ts.len());
        let written: usize = out.spare_capacity_mut()[..ts.len()]
            .par_chunks_mut(PAR_CHUNK)
            .zip(ts.par_chunks(PAR_CHUNK))
            .enumerate()
            .map(|(k, (o, q))| {
                let mut w = ChunkWriter { out: o, count: 0 };
                fill(q, &mut w).map_err(|e| offset_query(e, k * PAR_CHUNK))?;
                Ok(w.count)
            })
            .sum::<Result<usize, Error>>()?;
        // Each chunk's values came in order, once each (checked by `put`), so all are written.
        assert_eq!(written, ts.len(), "every query evaluated once");
        // SAFETY: the first `ts.len()` elements were initialised above (counted).
        unsafe { out.set_len(ts.len()) };
        Ok(out)
    }
}

/// Where a walk over sorted queries stands: the last query's segment (once one fell inside the
/// range) and parameter.
struct Cursor {
    seg: Option<usize>,
    last: f64,
}

/// Where a parallel chunk's values go: its slice of the result's uninitialised capacity and
/// how many of them are written.
#[cfg(feature = "parallel")]
struct ChunkWriter<'a, T> {
    out: &'a mut [std::mem::MaybeUninit<T>],
    count: usize,
}

#[cfg(feature = "parallel")]
impl<T> ChunkWriter<'_, T> {
    /// Writes the value of query `j` of the chunk; queries come in order, once each (what makes
    /// the count a proof of initialisation).
    #[inline(always)]
    fn put(&mut self, j: usize, value: T) {
        assert_eq!(j, self.count, "values are given in query order");
        self.out[j].write(value);
        self.count += 1;
    }
}

/// A query error from a chunk, with the index made absolute.
#[cfg(feature = "parallel")]
pub(super) fn offset_query(e: Error, offset: usize) -> Error {
    match e {
        Error::NanQuery { index } => Error::NanQuery { index: index + offset },
        other => other,
    }
}
