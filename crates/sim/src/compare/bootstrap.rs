//! The median of paired differences with a 95 % percentile bootstrap
//! confidence interval (Efron & Tibshirani 1993, ch. 13), seeded.
//!
//! A bootstrap resample draws `n` of the `n` values with replacement and
//! keeps its median; the interval is the 2.5 % and 97.5 % quantiles of
//! [`RESAMPLES`] such medians (linear interpolation, numpy's default).
//!
//! Only the order statistics of the drawn *indices* decide a resample's
//! median, so they are drawn directly instead of drawing `n` indices and
//! selecting: with `U(1) ≤ … ≤ U(n)` the order statistics of `n` uniforms
//! on `[0, 1)`, index `⌊n·U⌋` is uniform on `0..n` and monotone in `U`, so
//! the `k`-th smallest drawn index is `⌊n·U(k)⌋`. By Rényi's representation
//! `U(k) = S_k / S_{n+1}` with `S_j` the sum of `j` independent `Exp(1)`
//! variables, so the two middle order statistics come from three gamma
//! variates, `G_k`, `E`, `G_{n−k}` (`S_k = G_k`, `S_{k+1} = G_k + E`,
//! `S_{n+1} = G_k + E + G_{n−k}`). Each resample costs O(1) instead of
//! O(n), and its median has exactly the distribution of the plain
//! resampling's (a unit test checks it against every resample of a small
//! set). The gamma variates come from `statrs` (Marsaglia & Tsang 2000).

use rand::Rng;
use rand::distr::Distribution;
use statrs::distribution::Gamma;

use crate::summary::quantile_sorted;

/// Bootstrap resamples per interval.
pub const RESAMPLES: usize = 10_000;

/// The median of some values and its bootstrap interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MedianCi {
    /// The sample median (mean of the two middle values for even n).
    pub median: f64,
    /// The 2.5 % and 97.5 % quantiles of the resampled medians.
    pub ci95: [f64; 2],
}

/// The median of `values` with its 95 % bootstrap interval from
/// `resamples` resamples drawn with `rng`; `None` for no values.
///
/// ```
/// use indoorsim_sim::compare::bootstrap::{RESAMPLES, median_ci};
/// use indoorsim_sim::{StreamId, stream_rng};
/// let values = [3.0, -1.0, 4.0, 1.0, 5.0, 9.0, 2.0, 6.0];
/// let ci = median_ci(&values, RESAMPLES, &mut stream_rng(0, StreamId::Bootstrap)).unwrap();
/// assert_eq!(ci.median, 3.5);
/// assert!(ci.ci95[0] <= ci.median && ci.median <= ci.ci95[1]);
/// assert!(-1.0 <= ci.ci95[0] && ci.ci95[1] <= 9.0);
/// assert!(median_ci(&[], RESAMPLES, &mut stream_rng(0, StreamId::Bootstrap)).is_none());
/// ```
pub fn median_ci(values: &[f64], resamples: usize, rng: &mut impl Rng) -> Option<MedianCi> {
    if values.is_empty() {
        return None;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let median = quantile_sorted(&sorted, 0.5);
    let sampler = MiddleOrderStatistics::new(sorted.len());
    let mut medians: Vec<f64> = (0..resamples)
        .map(|_| {
            let (lower, upper) = sampler.sample(rng);
            midpoint(sorted[lower], sorted[upper])
        })
        .collect();
    medians.sort_by(f64::total_cmp);
    let ci95 = if medians.is_empty() {
        [median, median]
    } else {
        [quantile_sorted(&medians, 0.025), quantile_sorted(&medians, 0.975)]
    };
    Some(MedianCi { median, ci95 })
}

/// The mean of two middle values as [`quantile_sorted`] computes it.
fn midpoint(lower: f64, upper: f64) -> f64 {
    lower + 0.5 * (upper - lower)
}

/// Draws the two middle order statistics (0-based indices) of `n` indices
/// drawn uniformly with replacement from `0..n`: the same index twice for
/// odd `n`.
struct MiddleOrderStatistics {
    n: usize,
    /// `Gamma(k)` for `S_k`, `k` the lower middle rank (1-based).
    below: Gamma,
    /// `Gamma(n + 1 − k)` for odd `n` (`S_{n+1} − S_k`), else `Gamma(n − k)`
    /// (`S_{n+1} − S_{k+1}`).
    above: Gamma,
    /// `Exp(1)` as `Gamma(1)`, the gap `S_{k+1} − S_k` (even `n` only).
    gap: Option<Gamma>,
}

impl MiddleOrderStatistics {
    fn new(n: usize) -> Self {
        let gamma = |shape: usize| Gamma::new(shape as f64, 1.0).expect("a shape of at least 1");
        let k = n.div_ceil(2);
        if n % 2 == 1 {
            Self { n, below: gamma(k), above: gamma(n + 1 - k), gap: None }
        } else {
            Self { n, below: gamma(k), above: gamma(n - k), gap: Some(gamma(1)) }
        }
    }

    fn sample(&self, rng: &mut impl Rng) -> (usize, usize) {
        let below = self.below.sample(rng);
        let gap = self.gap.as_ref().map_or(0.0, |g| g.sample(rng));
        let total = below + gap + self.above.sample(rng);
        let index = |s: f64| ((self.n as f64 * (s / total)) as usize).min(self.n - 1);
        (index(below), index(below + gap))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed::{StreamId, stream_rng};

    /// Exact probabilities of each resample median of `values`, by
    /// enumerating all `n^n` resamples.
    fn exact_median_distribution(values: &[f64]) -> Vec<(f64, f64)> {
        let n = values.len();
        let total = n.pow(n as u32);
        let mut counts: Vec<(f64, usize)> = Vec::new();
        for code in 0..total {
            let mut resample: Vec<f64> = (0..n).map(|i| values[code / n.pow(i as u32) % n]).collect();
            resample.sort_by(f64::total_cmp);
            let median = quantile_sorted(&resample, 0.5);
            match counts.iter_mut().find(|(m, _)| *m == median) {
                Some((_, c)) => *c += 1,
                None => counts.push((median, 1)),
            }
        }
        counts.into_iter().map(|(m, c)| (m, c as f64 / total as f64)).collect()
    }

    #[test]
    fn median_ci_resampled_medians_follow_the_plain_bootstrap_distribution() {
        for values in [&[1.0, 2.0, 3.0, 10.0, 20.0][..], &[1.0, 2.0, 4.0, 8.0][..], &[0.0, 0.0, 5.0, 7.0, 7.0, 9.0][..]]
        {
            let exact = exact_median_distribution(values);
            let mut sorted = values.to_vec();
            sorted.sort_by(f64::total_cmp);
            let sampler = MiddleOrderStatistics::new(values.len());
            let mut rng = stream_rng(11, StreamId::Bootstrap);
            let draws = 200_000;
            let mut seen: Vec<f64> = Vec::with_capacity(draws);
            for _ in 0..draws {
                let (lower, upper) = sampler.sample(&mut rng);
                assert!(lower <= upper && upper < values.len());
                seen.push(midpoint(sorted[lower], sorted[upper]));
            }
            for (median, probability) in &exact {
                let frequency = seen.iter().filter(|m| *m == median).count() as f64 / draws as f64;
                let sigma = (probability * (1.0 - probability) / draws as f64).sqrt();
                assert!(
                    (frequency - probability).abs() <= 5.0 * sigma + 1e-12,
                    "{values:?}: median {median} drawn {frequency}, exact {probability}"
                );
            }
            assert!(seen.iter().all(|m| exact.iter().any(|(e, _)| e == m)), "only reachable medians");
        }
    }

    #[test]
    fn median_ci_is_seeded_and_handles_tiny_samples() {
        let values: Vec<f64> = (0..40).map(|i| f64::from(i * 7 % 13) - 6.0).collect();
        let a = median_ci(&values, RESAMPLES, &mut stream_rng(3, StreamId::Bootstrap)).unwrap();
        let b = median_ci(&values, RESAMPLES, &mut stream_rng(3, StreamId::Bootstrap)).unwrap();
        assert_eq!(a, b);
        assert!(a.ci95[0] <= a.median && a.median <= a.ci95[1], "{a:?}");
        let one = median_ci(&[2.5], RESAMPLES, &mut stream_rng(0, StreamId::Bootstrap)).unwrap();
        assert_eq!(one, MedianCi { median: 2.5, ci95: [2.5, 2.5] });
        let zeros = median_ci(&[0.0; 9], RESAMPLES, &mut stream_rng(0, StreamId::Bootstrap)).unwrap();
        assert_eq!(zeros, MedianCi { median: 0.0, ci95: [0.0, 0.0] });
        let none = median_ci(&[1.0, 3.0], 0, &mut stream_rng(0, StreamId::Bootstrap)).unwrap();
        assert_eq!(none, MedianCi { median: 2.0, ci95: [2.0, 2.0] });
    }
}
