//! Long gaps between keys: spans with nothing measured in them that a spline would bridge by
//! invention (a body out of view for seconds), found by a stated rule and reported.

/// A key spacing longer than this many times the body's median spacing is a gap. Ten: a
/// spacing of up to ten frames (nine missing) is what marker gap fillers commonly bridge
/// without a model (`kinspline fill`'s default limit is of the same size), while a body's
/// irregular but deliberate sampling (CT scans at chosen angles) rarely varies its spacing by
/// more than a few times.
pub const GAP_FACTOR: f64 = 10.0;

/// At most this many gaps are listed one by one in a warning; the rest are counted.
const LISTED_GAPS: usize = 5;

/// A gap: the open span between two consecutive keys, and the keys' rows in the file.
#[derive(Clone, Debug, PartialEq)]
pub struct Gap {
    /// Parameter of the key before the gap.
    pub from: f64,
    /// Parameter of the key after it.
    pub to: f64,
    /// File rows of the two keys.
    pub rows: (usize, usize),
}

/// The median spacing of increasing `times` (at least two).
pub fn median_spacing(times: &[f64]) -> f64 {
    let mut d: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
    d.sort_by(f64::total_cmp);
    let n = d.len();
    if n % 2 == 1 {
        d[n / 2]
    } else {
        0.5 * (d[n / 2 - 1] + d[n / 2])
    }
}

/// The spacings of increasing `times` longer than `limit`, in order.
pub fn find_gaps(times: &[f64], rows: &[usize], limit: f64) -> Vec<Gap> {
    (0..times.len().saturating_sub(1))
        .filter(|&i| times[i + 1] - times[i] > limit)
        .map(|i| Gap { from: times[i], to: times[i + 1], rows: (rows[i], rows[i + 1]) })
        .collect()
}

/// Whether `t` lies strictly inside one of `gaps` (ordered, disjoint).
pub fn in_gap(gaps: &[Gap], t: f64) -> bool {
    let i = gaps.partition_point(|g| g.to <= t);
    gaps.get(i).is_some_and(|g| g.from < t && t < g.to)
}

/// `v` with at most six significant decimals, for messages.
pub fn short(v: f64) -> String {
    let s = format!("{v:.6}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.') } else { &s };
    if s == "-0" {
        "0".into()
    } else {
        s.to_string()
    }
}

/// The gaps in words: the first few with where and how long, then how many more and the
/// longest.
pub fn describe(gaps: &[Gap]) -> String {
    let one = |g: &Gap| {
        format!("{} from {} to {} (rows {}–{})", short(g.to - g.from), short(g.from), short(g.to), g.rows.0, g.rows.1)
    };
    let mut s: Vec<String> = gaps.iter().take(LISTED_GAPS).map(one).collect();
    if gaps.len() > LISTED_GAPS {
        let longest = gaps.iter().max_by(|a, b| (a.to - a.from).total_cmp(&(b.to - b.from))).expect("not empty");
        s.push(format!("and {} more (the longest {})", gaps.len() - LISTED_GAPS, one(longest)));
    }
    s.join("; ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_are_spacings_over_the_limit_and_membership_is_open() {
        let t = [0.0, 1.0, 2.0, 30.0, 31.0, 32.0, 60.0];
        assert_eq!(median_spacing(&t), 1.0);
        let g = find_gaps(&t, &[2, 3, 4, 5, 6, 7, 8], GAP_FACTOR * median_spacing(&t));
        assert_eq!(g.len(), 2);
        assert_eq!((g[0].from, g[0].to, g[0].rows), (2.0, 30.0, (4, 5)));
        assert!(in_gap(&g, 15.0) && in_gap(&g, 59.0));
        assert!(!in_gap(&g, 2.0) && !in_gap(&g, 30.0) && !in_gap(&g, 31.5) && !in_gap(&g, 60.0));
        assert_eq!(short(5.899999999999999), "5.9");
        assert_eq!(short(-0.0000001), "0");
    }
}
