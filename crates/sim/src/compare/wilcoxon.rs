//! The Wilcoxon signed-rank test of paired differences, two-sided, exactly
//! as `scipy.stats.wilcoxon(d)` computes it with its default arguments
//! (`zero_method="wilcox"`, `correction=False`, `method="auto"`; checked
//! against scipy 1.17 by `crates/py/tests/test_compare.py`).
//!
//! 1. Drop the zero differences; rank the `m` remaining `|d|` from 1, ties
//!    sharing their average rank.
//! 2. `R+` = sum of the ranks of the positive differences, `R−` of the
//!    negative ones.
//! 3. The p-value, by scipy's `method="auto"` rule, where `n` counts every
//!    pair, zeros included:
//!    * `n ≤ 50`, no ties and no zeros: the **exact** null distribution of
//!      `R+` (each of the `2^m` sign patterns equally likely),
//!      `p = 2 · min(P(R+ ≤ r), P(R+ ≥ r))`;
//!    * `n ≤ 13` with ties or zeros: the exact **permutation** test over all
//!      sign flips of the tied ranks (what scipy's `PermutationMethod` does
//!      deterministically for `2^n ≤ 9999`), the same two-sided formula;
//!    * otherwise the **normal** approximation without continuity
//!      correction: `z = (R+ − m(m+1)/4) / σ`,
//!      `σ² = (m(m+1)(2m+1) − Σ(t³ − t)/2) / 24` over the tie groups `t`,
//!      `p = 2 · Φ(−|z|)`.
//! 4. With no nonzero difference the test has nothing to say: `p = 1`
//!    (scipy returns NaN or 1 depending on the branch).
//!
//! Reference: Wilcoxon, F. (1945), "Individual comparisons by ranking
//! methods", *Biometrics Bulletin* 1(6); the effect size is Kerby's (2014)
//! matched-pairs rank-biserial correlation, `(R+ − R−) / (R+ + R−)`.

use statrs::distribution::{ContinuousCDF, Normal};

use super::TestMethod;

/// Largest pair count for the exact null distribution (scipy's `auto`).
const EXACT_MAX_PAIRS: usize = 50;
/// Largest pair count for the exact permutation test with ties or zeros.
const PERMUTATION_MAX_PAIRS: usize = 13;

/// The outcome of [`signed_rank`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignedRank {
    /// Differences > 0.
    pub positive: u64,
    /// Differences < 0.
    pub negative: u64,
    /// Differences = 0 (dropped before ranking).
    pub zeros: u64,
    /// Sum of the ranks of the positive differences.
    pub r_plus: f64,
    /// Sum of the ranks of the negative differences.
    pub r_minus: f64,
    /// How the p-value was computed ([`TestMethod::None`] without a nonzero difference).
    pub method: TestMethod,
    /// Two-sided p-value, in `[0, 1]`.
    pub p_value: f64,
}

impl SignedRank {
    /// scipy's two-sided statistic `min(R+, R−)`; `None` without a nonzero difference.
    pub fn statistic(&self) -> Option<f64> {
        (self.positive + self.negative > 0).then(|| self.r_plus.min(self.r_minus))
    }

    /// The matched-pairs rank-biserial correlation `(R+ − R−) / (R+ + R−)`
    /// in `[−1, 1]`: +1 when every nonzero difference is positive; `None`
    /// without a nonzero difference.
    pub fn rank_biserial(&self) -> Option<f64> {
        let total = self.r_plus + self.r_minus;
        (total > 0.0).then(|| (self.r_plus - self.r_minus) / total)
    }
}

/// The two-sided Wilcoxon signed-rank test of `differences` (finite
/// values, any order; see the module docs for the rule).
///
/// ```
/// use indoorsim_sim::compare::{TestMethod, wilcoxon::signed_rank};
/// // Ranks 1..5, all positive: R+ = 15, exact p = 2 / 2^5.
/// let test = signed_rank(&[1.0, 2.0, 3.0, 4.0, 5.0]);
/// assert_eq!((test.r_plus, test.r_minus, test.method), (15.0, 0.0, TestMethod::Exact));
/// assert_eq!(test.p_value, 0.0625);
/// assert_eq!(test.rank_biserial(), Some(1.0));
/// // Nothing but zeros: no evidence either way.
/// let none = signed_rank(&[0.0, 0.0]);
/// assert_eq!((none.p_value, none.method, none.statistic()), (1.0, TestMethod::None, None));
/// ```
pub fn signed_rank(differences: &[f64]) -> SignedRank {
    let n = differences.len();
    let mut nonzero: Vec<f64> = differences.iter().copied().filter(|d| *d != 0.0).collect();
    nonzero.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
    let ranked = Ranked::of(&nonzero);
    let m = nonzero.len();
    let positive = nonzero.iter().filter(|d| **d > 0.0).count() as u64;
    let zeros = (n - m) as u64;
    let base = SignedRank {
        positive,
        negative: m as u64 - positive,
        zeros,
        r_plus: ranked.r_plus,
        r_minus: ranked.r_minus,
        method: TestMethod::None,
        p_value: 1.0,
    };
    if m == 0 {
        return base;
    }
    let (method, p_value) = if n > EXACT_MAX_PAIRS {
        (TestMethod::Normal, normal_p(&ranked, m))
    } else if !ranked.has_ties && zeros == 0 {
        (TestMethod::Exact, exact_p(m, ranked.r_plus))
    } else if n <= PERMUTATION_MAX_PAIRS {
        (TestMethod::Permutation, permutation_p(&ranked))
    } else {
        (TestMethod::Normal, normal_p(&ranked, m))
    };
    SignedRank { method, p_value, ..base }
}

/// The ranks of nonzero differences sorted by `|d|`.
struct Ranked {
    /// Twice each average rank (an integer: tied ranks are multiples of ½).
    doubled: Vec<u64>,
    /// Whether each difference is positive, in the same order.
    is_positive: Vec<bool>,
    r_plus: f64,
    r_minus: f64,
    /// Σ (t³ − t) over the tie groups.
    tie_term: f64,
    has_ties: bool,
}

impl Ranked {
    fn of(sorted: &[f64]) -> Self {
        let mut ranked = Ranked {
            doubled: Vec::with_capacity(sorted.len()),
            is_positive: sorted.iter().map(|d| *d > 0.0).collect(),
            r_plus: 0.0,
            r_minus: 0.0,
            tie_term: 0.0,
            has_ties: false,
        };
        let mut start = 0;
        while start < sorted.len() {
            let end = start + sorted[start..].iter().take_while(|d| d.abs() == sorted[start].abs()).count();
            let t = (end - start) as u64;
            // Ranks start+1 ..= end share their average, (start + 1 + end) / 2.
            let doubled = (start + 1 + end) as u64;
            ranked.doubled.extend(std::iter::repeat_n(doubled, t as usize));
            let t = t as f64;
            ranked.tie_term += t * t * t - t;
            ranked.has_ties |= end - start > 1;
            start = end;
        }
        for (doubled, positive) in ranked.doubled.iter().zip(&ranked.is_positive) {
            let rank = *doubled as f64 / 2.0;
            if *positive {
                ranked.r_plus += rank;
            } else {
                ranked.r_minus += rank;
            }
        }
        ranked
    }
}

/// How many of the `2^k` sign patterns of `weights` give each positive-rank
/// sum `s` (index `s`); counts fit `u64` for up to 63 weights.
fn sign_pattern_counts(weights: impl IntoIterator<Item = u64>) -> Vec<u64> {
    let mut counts = vec![1u64];
    for w in weights {
        let w = w as usize;
        let mut next = vec![0u64; counts.len() + w];
        for (s, c) in counts.iter().enumerate() {
            next[s] += c;
            next[s + w] += c;
        }
        counts = next;
    }
    counts
}

/// `2 · min(P(S ≤ observed), P(S ≥ observed))`, at most 1, for the
/// equally likely sign patterns counted by `counts`.
fn two_sided_from_counts(counts: &[u64], observed: usize) -> f64 {
    let total: u64 = counts.iter().sum();
    let at_most: u64 = counts[..=observed].iter().sum();
    let at_least: u64 = counts[observed..].iter().sum();
    (2.0 * at_most.min(at_least) as f64 / total as f64).min(1.0)
}

/// Exact p-value for `m ≤ 50` distinct ranks `1..=m` and an integer `R+`.
fn exact_p(m: usize, r_plus: f64) -> f64 {
    let counts = sign_pattern_counts(1..=m as u64);
    two_sided_from_counts(&counts, r_plus as usize)
}

/// Exact permutation p-value over the sign flips of the (tied) ranks.
fn permutation_p(ranked: &Ranked) -> f64 {
    let counts = sign_pattern_counts(ranked.doubled.iter().copied());
    let observed: u64 = ranked.doubled.iter().zip(&ranked.is_positive).filter(|(_, p)| **p).map(|(d, _)| d).sum();
    two_sided_from_counts(&counts, observed as usize)
}

/// Normal-approximation p-value with the tie correction, no continuity correction.
fn normal_p(ranked: &Ranked, m: usize) -> f64 {
    let m = m as f64;
    let mean = m * (m + 1.0) * 0.25;
    let sigma = ((m * (m + 1.0) * (2.0 * m + 1.0) - ranked.tie_term / 2.0) / 24.0).sqrt();
    let z = (ranked.r_plus - mean) / sigma;
    let normal = Normal::standard();
    (2.0 * normal.sf(z.abs())).min(1.0)
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    #[test]
    fn signed_rank_hand_computed_exact_case() {
        // d = [-1, 2, 3, -4, 5]: R+ = 2 + 3 + 5 = 10, R− = 5. Of the 32 sign
        // patterns, P(R+ ≤ 5) = 10/32 (sums 0..5 of distinct ranks 1..5:
        // 1, 1, 1, 2, 2, 3), so p = 2 · 10/32.
        let test = signed_rank(&[-1.0, 2.0, 3.0, -4.0, 5.0]);
        assert_eq!((test.r_plus, test.r_minus), (10.0, 5.0));
        assert_eq!(test.method, TestMethod::Exact);
        assert_eq!(test.p_value, 20.0 / 32.0);
        assert_eq!(test.statistic(), Some(5.0));
        assert_eq!(test.rank_biserial(), Some(5.0 / 15.0));
    }

    #[test]
    fn signed_rank_ties_and_zeros_use_the_permutation_test_when_small() {
        // d = [0, 1, -1, 2]: zero dropped; |d| ranks 1.5, 1.5, 3; R+ = 4.5.
        // Doubled ranks 3, 3, 6; observed 9. Sums over 8 sign patterns:
        // 0, 3, 3, 6, 6, 9, 9, 12 → P(≥ 9) = 3/8, p = 6/8.
        let test = signed_rank(&[0.0, 1.0, -1.0, 2.0]);
        assert_eq!((test.r_plus, test.r_minus, test.zeros), (4.5, 1.5, 1));
        assert_eq!(test.method, TestMethod::Permutation);
        assert_eq!(test.p_value, 0.75);
    }

    #[test]
    fn signed_rank_large_or_tied_samples_use_the_normal_approximation() {
        // 14 pairs with a tie: too many for the permutation test.
        let mut d: Vec<f64> = (1..=13).map(f64::from).collect();
        d.push(1.0);
        let test = signed_rank(&d);
        assert_eq!(test.method, TestMethod::Normal);
        // m = 14, ranks 1.5, 1.5, 3..14: R+ = 105, mean 52.5, tie term 6.
        let sigma = ((14.0 * 15.0 * 29.0 - 3.0) / 24.0f64).sqrt();
        let expected = 2.0 * Normal::standard().sf((105.0 - 52.5) / sigma);
        assert!((test.p_value - expected).abs() < 1e-15, "{} vs {expected}", test.p_value);
        // 51 distinct pairs: normal although untied.
        let d: Vec<f64> = (1..=51).map(|i| if i % 2 == 0 { f64::from(i) } else { -f64::from(i) }).collect();
        assert_eq!(signed_rank(&d).method, TestMethod::Normal);
        let d: Vec<f64> = (1..=50).map(f64::from).collect();
        assert_eq!(signed_rank(&d).method, TestMethod::Exact);
    }

    #[test]
    fn signed_rank_all_zero_and_empty_differences_are_p_one() {
        for d in [&[][..], &[0.0; 60][..], &[0.0, 0.0, 0.0][..]] {
            let test = signed_rank(d);
            assert_eq!((test.p_value, test.method), (1.0, TestMethod::None));
            assert_eq!((test.rank_biserial(), test.statistic()), (None, None));
            assert_eq!(test.zeros, d.len() as u64);
        }
    }

    #[test]
    fn sign_pattern_counts_match_brute_force() {
        let weights = [3u64, 3, 6, 1];
        let counts = sign_pattern_counts(weights);
        let mut brute = vec![0u64; 14];
        for mask in 0..16u32 {
            let s: u64 = (0..4).filter(|i| mask >> i & 1 == 1).map(|i| weights[i]).sum();
            brute[s as usize] += 1;
        }
        assert_eq!(counts, brute);
    }

    proptest! {
        #[test]
        fn signed_rank_p_is_a_probability_and_sign_symmetric(
            d in proptest::collection::vec(-5i32..=5, 0..80)
        ) {
            let d: Vec<f64> = d.into_iter().map(f64::from).collect();
            let test = signed_rank(&d);
            prop_assert!((0.0..=1.0).contains(&test.p_value));
            prop_assert_eq!(test.r_plus + test.r_minus, {
                let m = (test.positive + test.negative) as f64;
                m * (m + 1.0) / 2.0
            });
            let flipped: Vec<f64> = d.iter().map(|v| -v).collect();
            let mirror = signed_rank(&flipped);
            prop_assert!((mirror.p_value - test.p_value).abs() < 1e-12);
            prop_assert_eq!(mirror.rank_biserial().map(|r| -r), test.rank_biserial());
        }
    }
}
