//! The query grids of `interpolate --rate`, `--step` and `--per-segment`, with times that join
//! with other tables written at the same decimal precision.

/// Grid points within this fraction of a step past the last key still count (rounding).
const GRID_SLACK: f64 = 1e-6;

/// Above this many decimals a value is not rounded: 10⁻¹⁵ is below the resolution of f64 for
/// values of order one, so rounding could only move the value.
const MAX_ROUNDED_DECIMALS: u32 = 15;

/// A `--step` value with the number of decimals it was written with.
#[derive(Clone, Copy, Debug)]
pub struct Step {
    /// The step.
    pub value: f64,
    /// Decimals as written (`0.10` has two).
    pub decimals: u32,
}

/// `--step`: a positive number; its decimals as written.
pub fn parse_step(s: &str) -> Result<Step, String> {
    let value: f64 = s.trim().parse().map_err(|_| format!("'{s}' is not a number"))?;
    if !(value.is_finite() && value > 0.0) {
        return Err(format!("{value} must be a positive number"));
    }
    let decimals = if s.contains(['e', 'E']) {
        decimals_of(value)
    } else {
        s.trim().split_once('.').map_or(0, |(_, d)| d.len() as u32)
    };
    Ok(Step { value, decimals })
}

/// The decimals of `v`'s shortest round-trip text (as a table would have written it).
pub fn decimals_of(v: f64) -> u32 {
    let s = format!("{v}");
    s.split_once('.').map_or(0, |(_, d)| d.len() as u32)
}

/// `x` rounded to `decimals` decimals: the nearest f64 to that decimal, so that it prints as
/// written (`0.30000000000000004` → `0.3`). Left alone beyond [`MAX_ROUNDED_DECIMALS`] or
/// where the scaled value leaves f64's integer range.
pub fn round_to(x: f64, decimals: u32) -> f64 {
    if decimals > MAX_ROUNDED_DECIMALS {
        return x;
    }
    let p = 10f64.powi(decimals as i32); // exact for these powers
    let y = x * p;
    if y.abs() >= 2f64.powi(52) {
        return x;
    }
    y.round() / p // one correctly rounded division: the f64 nearest the decimal
}

/// Points every `step` from `first` (the body's first key as written, `lo` or `hi`) towards
/// the other end, each `first ± i·step` rounded to the decimals of the step and of `first`.
pub fn step_grid(lo: f64, hi: f64, first: f64, step: Step) -> Vec<f64> {
    let decimals = step.decimals.max(decimals_of(first));
    let sign = if first == hi && hi > lo { -1.0 } else { 1.0 };
    let count = ((hi - lo) / step.value + GRID_SLACK).floor() as usize;
    (0..=count).map(|i| round_to(first + sign * i as f64 * step.value, decimals).clamp(lo, hi)).collect()
}

/// Points at `rate` per parameter unit from `first`: `(n₀ ± i) / rate` when `first` is the
/// frame `n₀ = first·rate` of that rate (so `i / rate` exactly from 0), else `first ± i / rate`.
pub fn rate_grid(lo: f64, hi: f64, first: f64, rate: f64) -> Vec<f64> {
    let sign = if first == hi && hi > lo { -1.0 } else { 1.0 };
    let count = ((hi - lo) * rate + GRID_SLACK).floor() as usize;
    let n0 = first * rate;
    let on_grid = n0 == n0.round() && n0.abs() < 2f64.powi(52);
    (0..=count)
        .map(|i| {
            let t = if on_grid { (n0 + sign * i as f64) / rate } else { first + sign * i as f64 / rate };
            t.clamp(lo, hi)
        })
        .collect()
}

/// `n` equal steps in every segment between the knots, the knots included, in the order of
/// the keys as written (`reversed`: the file lists them decreasing).
pub fn per_segment(knots: &[f64], n: usize, reversed: bool) -> Vec<f64> {
    let mut g: Vec<f64> =
        knots.windows(2).flat_map(|w| (0..n).map(move |j| w[0] + (w[1] - w[0]) * j as f64 / n as f64)).collect();
    g.push(knots[knots.len() - 1]);
    if reversed {
        g.reverse();
    }
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_times_print_as_written() {
        let g = step_grid(0.0, 5.6, 0.0, parse_step("0.1").unwrap());
        assert_eq!(g.len(), 57);
        assert!(g.iter().all(|t| decimals_of(*t) <= 1), "{g:?}");
        assert_eq!(format!("{}", g[3]), "0.3");
        let down = step_grid(-75.0, 60.0, 60.0, parse_step("2.5").unwrap());
        assert_eq!((down[0], down[1], *down.last().unwrap()), (60.0, 57.5, -75.0));
        assert_eq!(parse_step("0.10").unwrap().decimals, 2);
        assert!(parse_step("-1").is_err() && parse_step("0").is_err());
    }

    #[test]
    fn rate_times_are_frame_over_rate() {
        let g = rate_grid(0.0, 1.0, 0.0, 120.0);
        assert_eq!(g.len(), 121);
        assert!(g.iter().enumerate().all(|(i, &t)| t == i as f64 / 120.0));
        let h = rate_grid(0.5, 1.0, 0.5, 100.0);
        assert!(h.iter().enumerate().all(|(i, &t)| t == (50 + i) as f64 / 100.0));
    }
}
