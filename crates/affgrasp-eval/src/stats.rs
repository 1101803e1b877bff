//! The small statistics every report uses, with one convention: a statistic over nothing is
//! `None` (JSON null, "–" in Markdown), never 0.

/// `count` of `of` as a rate.
pub fn rate(count: usize, of: usize) -> Option<f64> {
    (of > 0).then(|| count as f64 / of as f64)
}

/// The `q`-quantile (nearest rank) of `values`.
pub fn quantile(values: &[f64], q: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    Some(v[rank - 1])
}

/// The median, the upper one for an even count (the middle element of the sorted values).
pub fn upper_median(values: &[f64]) -> Option<f64> {
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

/// `value` with `digits` decimals, or a dash when there is none.
pub fn fixed(value: Option<f64>, digits: usize) -> String {
    value.map_or("–".to_string(), |x| format!("{x:.digits$}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regression_a_rate_over_nothing_is_none_not_zero() {
        assert_eq!(rate(3, 4), Some(0.75));
        assert_eq!(rate(0, 0), None);
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(fixed(None, 2), "–");
    }

    #[test]
    fn quantiles_are_nearest_rank() {
        let v = [4.0, 1.0, 3.0, 2.0];
        assert_eq!(quantile(&v, 0.5), Some(2.0));
        assert_eq!(quantile(&v, 0.95), Some(4.0));
        assert_eq!(upper_median(&v), Some(3.0));
        assert_eq!(upper_median(&[2.0, 1.0, 3.0]), Some(2.0));
    }
}
