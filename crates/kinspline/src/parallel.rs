//! Work spread over threads: with the `parallel` feature (rayon) the helpers below run on all
//! threads when there is enough work to pay for it, and on the calling thread otherwise; the
//! functions they are given are pure, so the results are the same either way.

/// Below this many items, per-item build work runs on the calling thread: spreading it costs
/// more than it saves.
#[cfg(feature = "parallel")]
const PARALLEL_BUILD_MIN: usize = 4096;

/// `(0..n).map(f).collect()`, on all threads (rayon) when the `parallel` feature is on and `n`
/// is large. `f` is pure, so the result is the same either way.
pub(crate) fn map_indices<T: Send>(n: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "parallel")]
    return map_blocks(n, PARALLEL_BUILD_MIN, f);
    #[cfg(not(feature = "parallel"))]
    (0..n).map(f).collect()
}

/// [`map_indices`] for items that are themselves blocks of work: on all threads from `min`
/// items up.
pub(crate) fn map_blocks<T: Send>(n: usize, min: usize, f: impl Fn(usize) -> T + Sync + Send) -> Vec<T> {
    #[cfg(feature = "parallel")]
    if n >= min {
        use rayon::prelude::*;
        return (0..n).into_par_iter().map(f).collect();
    }
    #[cfg(not(feature = "parallel"))]
    let _ = min;
    (0..n).map(f).collect()
}

/// `(a(), b())`, the two on different threads when the `parallel` feature is on.
pub(crate) fn join<A: Send, B: Send>(a: impl FnOnce() -> A + Send, b: impl FnOnce() -> B + Send) -> (A, B) {
    #[cfg(feature = "parallel")]
    return rayon::join(a, b);
    #[cfg(not(feature = "parallel"))]
    (a(), b())
}

/// Writes `a[i] = f(i)` for every `i`, in place, on all threads when the `parallel` feature is
/// on and the slice is long (as [`map_indices`], without allocating).
pub(crate) fn fill<A: Send>(a: &mut [A], f: impl Fn(usize) -> A + Sync + Send) {
    #[cfg(feature = "parallel")]
    if a.len() >= PARALLEL_BUILD_MIN {
        use rayon::prelude::*;
        a.par_iter_mut().enumerate().for_each(|(i, x)| *x = f(i));
        return;
    }
    for (i, x) in a.iter_mut().enumerate() {
        *x = f(i);
    }
}
