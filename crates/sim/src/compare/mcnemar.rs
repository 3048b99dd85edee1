//! The exact McNemar test of paired successes (McNemar 1947, exact form):
//! of the discordant pairs, `b` where only the baseline reached the goal and
//! `c` where only the other planner did, the two-sided binomial test of
//! `b` successes in `b + c` trials with probability ½,
//! `p = min(1, 2 · P(X ≤ min(b, c)))`, `X ~ Binomial(b + c, ½)` — what
//! `scipy.stats.binomtest(b, b + c, 0.5).pvalue` gives (its two-sided rule
//! reduces to this for p = ½). Without a discordant pair, `p = 1`.

use statrs::distribution::{Binomial, DiscreteCDF};

/// Two-sided exact McNemar p-value of `baseline_only` (`b`) and
/// `planner_only` (`c`) discordant pairs, in `[0, 1]`.
///
/// ```
/// use indoorsim_sim::compare::mcnemar::mcnemar;
/// // 0 of 5 discordant pairs for the baseline: 2 · (1/2)^5.
/// assert!((mcnemar(0, 5) - 0.0625).abs() < 1e-15);
/// assert_eq!(mcnemar(0, 0), 1.0);
/// assert_eq!(mcnemar(3, 3), 1.0);
/// ```
pub fn mcnemar(baseline_only: u64, planner_only: u64) -> f64 {
    let trials = baseline_only + planner_only;
    if baseline_only == planner_only {
        return 1.0;
    }
    let fewer = baseline_only.min(planner_only);
    let binomial = Binomial::new(0.5, trials).expect("p = 0.5 is a probability");
    (2.0 * binomial.cdf(fewer)).min(1.0)
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    /// P(X ≤ k) for X ~ Binomial(n, ½) by summing exact binomial
    /// coefficients (n ≤ 60 keeps them exact in u64 and f64).
    fn reference(b: u64, c: u64) -> f64 {
        let n = b + c;
        let mut coefficient = 1u64;
        let mut below = 0u64;
        for i in 0..=b.min(c) {
            below += coefficient;
            coefficient = coefficient * (n - i) / (i + 1);
        }
        (2.0 * below as f64 / 2f64.powi(n as i32)).min(1.0)
    }

    #[test]
    fn mcnemar_hand_computed_cases() {
        // b = 1, c = 4: 2 · (1 + 5) / 32.
        assert!((mcnemar(1, 4) - 12.0 / 32.0).abs() < 1e-15);
        assert!((mcnemar(4, 1) - 12.0 / 32.0).abs() < 1e-15);
        assert_eq!(mcnemar(2, 3), 1.0);
        let tiny = 2.0 / 1_048_576.0;
        assert!((mcnemar(0, 20) - tiny).abs() < 1e-12 * tiny);
    }

    proptest! {
        #[test]
        fn mcnemar_matches_exact_binomial_sums(b in 0u64..30, c in 0u64..30) {
            let p = mcnemar(b, c);
            prop_assert!((0.0..=1.0).contains(&p));
            let expected = reference(b, c);
            prop_assert!((p - expected).abs() <= 1e-12 * expected, "{} vs {}", p, expected);
            prop_assert_eq!(p, mcnemar(c, b));
        }
    }
}
