//! Holm–Bonferroni adjusted p-values (Holm 1979, "A simple sequentially
//! rejective multiple test procedure"), as
//! `statsmodels.stats.multitest.multipletests(p, method="holm")[1]`:
//! with the `m` p-values sorted ascending, the `j`-th (from 0) is scaled
//! by `m − j`, a running maximum makes the sequence monotone, and values
//! above 1 become 1. Rejecting where the adjusted value is below α keeps
//! the family-wise error rate at α.

/// The Holm-adjusted `p_values`, in the input order.
///
/// ```
/// use indoorsim_sim::compare::holm::holm;
/// // Sorted 1/16, 1/8, 1/4 → 3/16, max(3/16, 2/8), max(1/4, 1/4).
/// let adjusted = holm(&[0.25, 0.0625, 0.125]);
/// assert_eq!(adjusted, vec![0.25, 0.1875, 0.25]);
/// assert!(holm(&[]).is_empty());
/// ```
pub fn holm(p_values: &[f64]) -> Vec<f64> {
    let m = p_values.len();
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|a, b| p_values[*a].total_cmp(&p_values[*b]));
    let mut adjusted = vec![0.0; m];
    let mut running = 0.0f64;
    for (j, i) in order.into_iter().enumerate() {
        running = running.max((m - j) as f64 * p_values[i]);
        adjusted[i] = running.min(1.0);
    }
    adjusted
}

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::*;

    #[test]
    fn holm_worked_examples() {
        // Holm's procedure on four tests: 0.01·4, 0.015·3 = 0.045, 0.03·2, 0.5·1.
        let adjusted = holm(&[0.5, 0.03, 0.01, 0.015]);
        let expected = [0.5, 0.06, 0.04, 0.045];
        for (a, e) in adjusted.iter().zip(expected) {
            assert!((a - e).abs() < 1e-15, "{adjusted:?}");
        }
        // The running maximum: 3 · 1/8 carries over 2 · 5/32.
        assert_eq!(holm(&[0.125, 0.156_25, 0.9]), vec![0.375, 0.375, 0.9]);
        // Capped at 1; ties share their adjusted value.
        assert_eq!(holm(&[0.6, 0.6, 1.0]), vec![1.0, 1.0, 1.0]);
        assert_eq!(holm(&[0.001]), vec![0.001]);
    }

    proptest! {
        #[test]
        fn holm_is_monotone_bounded_and_at_least_the_raw_p(p in proptest::collection::vec(0.0f64..=1.0, 0..40)) {
            let adjusted = holm(&p);
            prop_assert_eq!(adjusted.len(), p.len());
            for (i, (raw, adj)) in p.iter().zip(&adjusted).enumerate() {
                prop_assert!(*adj >= *raw && *adj <= 1.0, "{} -> {}", raw, adj);
                prop_assert!(*adj <= (p.len() as f64 * raw).min(1.0) + 1e-15, "at most Bonferroni");
                for (other_raw, other_adj) in p.iter().zip(&adjusted).skip(i + 1) {
                    if raw < other_raw {
                        prop_assert!(adj <= other_adj, "order kept");
                    }
                }
            }
        }
    }
}
