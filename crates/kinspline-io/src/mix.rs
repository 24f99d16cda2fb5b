//! Three predictions of a hidden marker sample combined, `w₀ · p₀ + w₁ · p₁ + w₂ · p₂` with
//! weights that sum to one, and the weights chosen by the least mean error on runs hidden from
//! the trial's own samples: the cross-validated blend behind the fill of a marker's gap where
//! the pose is measured ([`crate::own_track`]). A blend of two predictions whose errors are not
//! fully correlated is more accurate than either; the hidden runs say how much of each, on this
//! trial.

use nalgebra::Vector3;

/// The weights tried: multiples of `1/WEIGHT_STEPS` that sum to one. Steps of 0.05 change the
/// combination's error by far less than the spread between hidden runs.
pub const WEIGHT_STEPS: usize = 20;

/// Weights of three predictions, summing to one.
pub type Weights = [f64; 3];

/// The three predictions' errors (prediction − truth) at each hidden frame of one run.
pub type RunErrors = Vec<[Vector3<f64>; 3]>;

/// The combination of three values (errors or predictions) by `w`.
pub fn combine(w: &Weights, v: &[Vector3<f64>; 3]) -> Vector3<f64> {
    v[0] * w[0] + v[1] * w[1] + v[2] * w[2]
}

/// Every weight triple on the grid of [`WEIGHT_STEPS`], the first prediction alone first.
fn grid() -> impl Iterator<Item = Weights> {
    let n = WEIGHT_STEPS;
    let w = move |steps: usize| steps as f64 / n as f64;
    (0..=n).flat_map(move |i| (0..=n - i).map(move |j| [w(n - i - j), w(j), w(i)]))
}

/// Each run's mean distance between the combined prediction and the truth: the fill's own
/// measure of error (a squared error would let one glitch of a marker decide).
fn run_errors(runs: &[RunErrors], w: &Weights) -> Vec<f64> {
    runs.iter().map(|r| r.iter().map(|e| combine(w, e).norm()).sum::<f64>() / r.len().max(1) as f64).collect()
}

/// The weights on the grid, among those `allowed`, with the least mean error over `runs`, and
/// that error per run. Ties keep the earlier triple, the first prediction alone first (it is
/// always allowed).
pub fn least_error(runs: &[RunErrors], allowed: impl Fn(&Weights) -> bool) -> (Weights, Vec<f64>) {
    let first = [1.0, 0.0, 0.0];
    let mut best = (first, run_errors(runs, &first));
    let mut total: f64 = best.1.iter().sum();
    for w in grid().filter(|w| allowed(w)) {
        let e = run_errors(runs, &w);
        let t: f64 = e.iter().sum();
        if t < total {
            (best, total) = ((w, e), t);
        }
    }
    best
}

/// Each run's error with the weights chosen without it: for every run, the weights on the grid,
/// among those `allowed`, with the least mean error over the other runs ([`least_error`] of
/// them), applied to that run. Weights chosen on the runs they are then scored on always look at
/// least as good as any fixed weights there; scored on a run left out, a blend that only fits the
/// runs' noise loses to the prediction alone.
pub fn held_out_errors(runs: &[RunErrors], allowed: impl Fn(&Weights) -> bool) -> Vec<f64> {
    let per_weights: Vec<Vec<f64>> = grid().filter(|w| allowed(w)).map(|w| run_errors(runs, &w)).collect();
    let totals: Vec<f64> = per_weights.iter().map(|e| e.iter().sum()).collect();
    (0..runs.len())
        .map(|r| {
            let best = (0..per_weights.len())
                .min_by(|&a, &b| (totals[a] - per_weights[a][r]).total_cmp(&(totals[b] - per_weights[b][r])));
            best.map_or(f64::NAN, |i| per_weights[i][r])
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_sums_to_one_and_starts_with_the_first_prediction() {
        let all: Vec<Weights> = grid().collect();
        assert_eq!(all.len(), (WEIGHT_STEPS + 1) * (WEIGHT_STEPS + 2) / 2);
        assert!(all.iter().all(|w| (w.iter().sum::<f64>() - 1.0).abs() < 1e-12 && w.iter().all(|&x| x >= 0.0)));
        assert_eq!(all[0], [1.0, 0.0, 0.0]);
    }

    #[test]
    fn opposite_errors_are_averaged_away() {
        // The first two predictions err by ±1 along x, the third by 3: the half-half blend of
        // the first two is exact.
        let e = [Vector3::new(1.0, 0.0, 0.0), Vector3::new(-1.0, 0.0, 0.0), Vector3::new(3.0, 0.0, 0.0)];
        let runs = vec![vec![e; 4]; 3];
        let (w, per_run) = least_error(&runs, |_| true);
        assert_eq!(w, [0.5, 0.5, 0.0]);
        assert!(per_run.iter().all(|&x| x < 1e-12));
        // Without the second, the first alone is best (the third only adds error).
        assert_eq!(least_error(&runs, |w| w[1] == 0.0).0, [1.0, 0.0, 0.0]);
        // Every run left out in turn: the others choose the half-half blend, exact on it.
        assert!(held_out_errors(&runs, |_| true).iter().all(|&x| x < 1e-12));
    }

    #[test]
    fn each_run_is_scored_with_the_weights_the_others_choose() {
        // Pseudo-random errors of the three predictions on six runs of three frames.
        let e = |r: usize, f: usize, p: usize| {
            let x = ((r * 7 + f * 3 + p * 5) % 11) as f64 / 5.0 - 1.0;
            Vector3::new(x, 0.3 * (p as f64) - 0.2, ((r + p) % 3) as f64 * 0.1)
        };
        let runs: Vec<RunErrors> =
            (0..6).map(|r| (0..3).map(|f| [e(r, f, 0), e(r, f, 1), e(r, f, 2)]).collect()).collect();
        let held = held_out_errors(&runs, |_| true);
        for (r, &h) in held.iter().enumerate() {
            let others: Vec<RunErrors> =
                runs.iter().enumerate().filter(|(i, _)| *i != r).map(|(_, x)| x.clone()).collect();
            let (w, _) = least_error(&others, |_| true);
            let direct = run_errors(&runs[r..=r], &w)[0];
            assert!((h - direct).abs() < 1e-12, "run {r}: {h} against {direct} with {w:?}");
        }
        // Held out, the chosen blend is never better on average than fitted to every run.
        let (_, fitted) = least_error(&runs, |_| true);
        assert!(held.iter().sum::<f64>() >= fitted.iter().sum::<f64>() - 1e-12);
    }
}
