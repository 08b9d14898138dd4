//! The statistics of a run's timings: the median and the 95th percentile, by nearest rank.

/// The median and 95th percentile of `values` (nearest rank); `None` when empty.
pub fn median_p95(values: &[f64]) -> Option<(f64, f64)> {
    if values.is_empty() {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rank = |p: f64| sorted[((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1];
    Some((rank(0.5), rank(0.95)))
}

#[cfg(test)]
mod tests {
    use super::median_p95;

    #[test]
    fn percentiles_use_nearest_rank() {
        assert_eq!(median_p95(&[]), None);
        assert_eq!(median_p95(&[3.0]), Some((3.0, 3.0)));
        let v: Vec<f64> = (1..=20).map(f64::from).collect();
        assert_eq!(median_p95(&v), Some((10.0, 19.0)));
    }
}
