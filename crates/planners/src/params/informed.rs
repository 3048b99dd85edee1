//! Parameters of the informed sampling planners (`informed-rrt-star`,
//! `bit-star`). Each has its own `refine_samples` default, set to what it
//! needs to come within 1.05 × the exact optimum on scenario A's far pair
//! in at least 95 % of seeds; the scenario key `planner.refine_samples`
//! (the source study's RRT\* and RRT-Dynamic budget) does not override it,
//! `--param <planner>.refine_samples=N` does.

use indoorsim_core::Real;
use serde::{Deserialize, Serialize};

use super::{
    GOAL_BIAS_DOC, ParamKind, ParamSpec, ParamValue, Params, REFINE_DOC, RrtStarParams, count, real, rgg_radius,
};

/// The radius rule of the informed planners: RRT\*'s, with the informed
/// ellipse's area as μ once it is the smaller.
const INFORMED_REWIRE_DOC: &str = "γ = rewire_factor × γ*, γ* = sqrt(2 (1 + 1/d) μ/ζ_d) with μ = the bounds' area, or the \
     informed ellipse's once smaller (OMPL's pruned measure)";

/// Parameters of Informed RRT\*: RRT\*'s set, with 5,000 refinement samples
/// by default.
///
/// ```
/// use indoorsim_planners::InformedRrtStarParams;
/// use indoorsim_planners::params::Params;
/// let mut p = InformedRrtStarParams::default();
/// assert_eq!(p.refine_samples, 5_000);
/// p.set_text("informed-rrt-star", "refine_samples", "0").unwrap();
/// assert_eq!(p.as_rrt_star().refine_samples, 0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InformedRrtStarParams {
    /// Probability that a sample is the goal, in `[0, 1]`.
    pub goal_bias: Real,
    /// Samples drawn after the first solution (0 = stop at the first one).
    pub refine_samples: u64,
    /// γ = `rewire_factor` × γ* (OMPL's default 1.1), at least 1.
    pub rewire_factor: Real,
}

impl InformedRrtStarParams {
    /// The defaults: RRT\*'s goal bias and rewire factor, 5,000 refinement
    /// samples (1,000 reach 1.05 × the optimum on A's far pair in too few
    /// seeds; the README has the figures).
    pub const DEFAULT: Self = Self {
        goal_bias: RrtStarParams::DEFAULT.goal_bias,
        refine_samples: 5_000,
        rewire_factor: RrtStarParams::DEFAULT.rewire_factor,
    };

    /// The same values as RRT\*'s parameter set (the search is RRT\*'s).
    pub fn as_rrt_star(&self) -> RrtStarParams {
        RrtStarParams {
            goal_bias: self.goal_bias,
            refine_samples: self.refine_samples,
            rewire_factor: self.rewire_factor,
        }
    }
}

impl Default for InformedRrtStarParams {
    /// [`InformedRrtStarParams::DEFAULT`].
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Params for InformedRrtStarParams {
    const SPECS: &'static [ParamSpec<Self>] = &[
        spec!(goal_bias, Probability, "", GOAL_BIAS_DOC),
        spec!(refine_samples, Count, "samples", REFINE_DOC),
        spec!(rewire_factor, Factor, "", INFORMED_REWIRE_DOC),
    ];
}

/// Parameters of BIT\*: the sample budget after the first solution and the
/// radius factor of its edges. Batches hold 100 samples (SPEC §13); BIT\*
/// has no goal bias (the goal is a sample of every batch).
///
/// ```
/// use indoorsim_planners::BitStarParams;
/// use indoorsim_planners::params::Params;
/// let p = BitStarParams::default();
/// assert_eq!(p.refine_samples, 5_000);
/// let names: Vec<_> = p.describe().iter().map(|d| d.name).collect();
/// assert_eq!(names, ["refine_samples", "rewire_factor"]);
/// assert!(BitStarParams::default().set_text("bit-star", "goal_bias", "0.1").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct BitStarParams {
    /// Samples drawn after the first solution (0 = stop at the first one).
    pub refine_samples: u64,
    /// γ = `rewire_factor` × γ* of the edge radius (OMPL's default 1.1), at
    /// least 1.
    pub rewire_factor: Real,
}

impl BitStarParams {
    /// The defaults: 5,000 samples after the first solution (50 batches),
    /// rewire factor 1.1.
    pub const DEFAULT: Self = Self { refine_samples: 5_000, rewire_factor: RrtStarParams::DEFAULT.rewire_factor };

    /// The edge radius for a graph of `n` vertices and samples:
    /// `min(γ (ln n / n)^½, range)` with γ from `area` (cells²), RRT\*'s rule.
    ///
    /// ```
    /// use indoorsim_planners::{BitStarParams, RrtStarParams};
    /// let (bit, star) = (BitStarParams::default(), RrtStarParams::default());
    /// assert_eq!(bit.radius(5_000, 307_200.0, 50.0), star.radius(5_000, 307_200.0, 50.0));
    /// ```
    pub fn radius(&self, n: usize, area: Real, range: Real) -> Real {
        rgg_radius(self.rewire_factor, n, area, range)
    }
}

impl Default for BitStarParams {
    /// [`BitStarParams::DEFAULT`].
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Params for BitStarParams {
    const SPECS: &'static [ParamSpec<Self>] =
        &[spec!(refine_samples, Count, "samples", REFINE_DOC), spec!(rewire_factor, Factor, "", INFORMED_REWIRE_DOC)];
}
