//! Typed parameters of each planner, with the SPEC §12 defaults, validation,
//! a `describe()` listing for the CLI's `planners --show`, and setting a
//! parameter by name from text (the CLI's `--param rrt.goal_bias=0.1`).
//!
//! The range λ, the goal tolerance and the sample budget live in the
//! [`crate::PlanRequest`], not here: they are the same for every planner.

use indoorsim_core::Real;

use crate::planner::PlanError;

/// One row of a parameter listing.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamDoc {
    /// snake_case name, as accepted by `set`.
    pub name: &'static str,
    /// The current value, as text.
    pub value: String,
    /// The default value, as text.
    pub default: String,
    /// The accepted values, e.g. `[0, 1]`.
    pub range: &'static str,
    /// Unit (`""` for a pure number).
    pub unit: &'static str,
    /// What it does.
    pub doc: &'static str,
}

fn invalid(name: &str, value: impl ToString, expected: &str) -> PlanError {
    PlanError::InvalidParameter { name: name.into(), value: value.to_string(), expected: expected.into() }
}

const PROBABILITY: &str = "a number in [0, 1]";
const FACTOR: &str = "a finite number >= 1";
const COUNT: &str = "an integer >= 0";

fn parse_real(name: &str, text: &str, expected: &str) -> Result<Real, PlanError> {
    text.trim().parse::<Real>().map_err(|_| invalid(name, text, expected))
}

fn parse_count(name: &str, text: &str) -> Result<u64, PlanError> {
    text.trim().parse::<u64>().map_err(|_| invalid(name, text, COUNT))
}

fn check_probability(name: &str, v: Real) -> Result<(), PlanError> {
    if (0.0..=1.0).contains(&v) { Ok(()) } else { Err(invalid(name, v, PROBABILITY)) }
}

fn check_factor(name: &str, v: Real) -> Result<(), PlanError> {
    if v.is_finite() && v >= 1.0 { Ok(()) } else { Err(invalid(name, v, FACTOR)) }
}

/// Applies `set` to a copy and keeps it only when the whole set validates.
fn set_validated<P: Clone>(
    params: &mut P,
    set: impl FnOnce(&mut P) -> Result<(), PlanError>,
    validate: impl FnOnce(&P) -> Result<(), PlanError>,
) -> Result<(), PlanError> {
    let mut next = params.clone();
    set(&mut next)?;
    validate(&next)?;
    *params = next;
    Ok(())
}

fn unknown(planner: &str, name: &str) -> PlanError {
    PlanError::UnknownParameter { planner: planner.into(), name: name.into() }
}

const GOAL_BIAS_DOC: &str = "probability that a sample is the goal itself";
const REFINE_DOC: &str = "samples drawn after the first solution to improve it (0 = stop at the first solution)";
const REWIRE_DOC: &str = "γ = rewire_factor × γ*, γ* = sqrt(2 (1 + 1/d) μ/ζ_d) with μ = the bounds' area (as OMPL)";

/// Parameters of RRT (SPEC §5).
///
/// ```
/// use indoorsim_planners::RrtParams;
/// let mut p = RrtParams::default();
/// assert_eq!(p.goal_bias, 0.05);
/// p.set("goal_bias", "0.1").unwrap();
/// assert_eq!(p.goal_bias, 0.1);
/// assert!(p.set("goal_bias", "1.5").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtParams {
    /// Probability that a sample is the goal, in `[0, 1]`.
    pub goal_bias: Real,
}

impl Default for RrtParams {
    fn default() -> Self {
        Self { goal_bias: 0.05 }
    }
}

impl RrtParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_probability("goal_bias", self.goal_bias)
    }

    /// Name, current value, default, range, unit and doc of every field.
    pub fn describe(&self) -> Vec<ParamDoc> {
        vec![ParamDoc {
            name: "goal_bias",
            value: self.goal_bias.to_string(),
            default: Self::default().goal_bias.to_string(),
            range: "[0, 1]",
            unit: "",
            doc: GOAL_BIAS_DOC,
        }]
    }

    /// Sets the field `name` from `value`; unchanged on error.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), PlanError> {
        set_validated(
            self,
            |p| match name {
                "goal_bias" => {
                    p.goal_bias = parse_real(name, value, PROBABILITY)?;
                    Ok(())
                }
                _ => Err(unknown("rrt", name)),
            },
            Self::validate,
        )
    }
}

/// Parameters of RRT* (SPEC §5, §12); RRT-Dynamic uses the same set.
///
/// ```
/// use indoorsim_planners::RrtStarParams;
/// let mut p = RrtStarParams::default();
/// assert_eq!(p.refine_samples, 1_000);
/// p.set("refine_samples", "0").unwrap();
/// assert_eq!(p.refine_samples, 0);
/// assert!(p.set("rewire_factor", "nan").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtStarParams {
    /// Probability that a sample is the goal, in `[0, 1]`.
    pub goal_bias: Real,
    /// Samples drawn after the first solution (0 = stop at the first one).
    pub refine_samples: u64,
    /// γ = `rewire_factor` × γ* (OMPL's default 1.1), at least 1.
    pub rewire_factor: Real,
}

impl Default for RrtStarParams {
    fn default() -> Self {
        Self { goal_bias: 0.05, refine_samples: 1_000, rewire_factor: 1.1 }
    }
}

impl RrtStarParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), PlanError> {
        check_probability("goal_bias", self.goal_bias)?;
        check_factor("rewire_factor", self.rewire_factor)
    }

    /// Name, current value, default, range, unit and doc of every field.
    pub fn describe(&self) -> Vec<ParamDoc> {
        let d = Self::default();
        vec![
            ParamDoc {
                name: "goal_bias",
                value: self.goal_bias.to_string(),
                default: d.goal_bias.to_string(),
                range: "[0, 1]",
                unit: "",
                doc: GOAL_BIAS_DOC,
            },
            ParamDoc {
                name: "refine_samples",
                value: self.refine_samples.to_string(),
                default: d.refine_samples.to_string(),
                range: ">= 0",
                unit: "samples",
                doc: REFINE_DOC,
            },
            ParamDoc {
                name: "rewire_factor",
                value: self.rewire_factor.to_string(),
                default: d.rewire_factor.to_string(),
                range: ">= 1",
                unit: "",
                doc: REWIRE_DOC,
            },
        ]
    }

    /// Sets the field `name` from `value`; unchanged on error.
    pub fn set(&mut self, name: &str, value: &str) -> Result<(), PlanError> {
        self.set_for("rrt-star", name, value)
    }

    /// Like [`RrtStarParams::set`], naming `planner` in errors.
    pub(crate) fn set_for(&mut self, planner: &str, name: &str, value: &str) -> Result<(), PlanError> {
        set_validated(
            self,
            |p| match name {
                "goal_bias" => {
                    p.goal_bias = parse_real(name, value, PROBABILITY)?;
                    Ok(())
                }
                "refine_samples" => {
                    p.refine_samples = parse_count(name, value)?;
                    Ok(())
                }
                "rewire_factor" => {
                    p.rewire_factor = parse_real(name, value, FACTOR)?;
                    Ok(())
                }
                _ => Err(unknown(planner, name)),
            },
            Self::validate,
        )
    }

    /// The RRT* neighbour radius for a tree that will hold `n` vertices:
    /// `min(γ (ln n / n)^½, range)` with γ from `area` (cells²), as OMPL.
    ///
    /// ```
    /// use indoorsim_planners::RrtStarParams;
    /// let p = RrtStarParams::default();
    /// assert_eq!(p.radius(1, 307_200.0, 50.0), 50.0);
    /// assert!(p.radius(100_000, 307_200.0, 50.0) < 50.0);
    /// ```
    pub fn radius(&self, n: usize, area: Real, range: Real) -> Real {
        let n = (n as Real).max(2.0);
        let d = 2.0;
        let gamma_star = (2.0 * (1.0 + 1.0 / d) * area / std::f64::consts::PI).sqrt();
        (self.rewire_factor * gamma_star * (n.ln() / n).sqrt()).min(range)
    }
}

/// Parameters of RRT-Connect: none beyond the request's range λ (as OMPL's
/// RRTConnect). Kept as a type so every planner has one.
///
/// ```
/// use indoorsim_planners::RrtConnectParams;
/// assert!(RrtConnectParams::default().describe().is_empty());
/// assert!(RrtConnectParams::default().set("goal_bias", "0.1").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RrtConnectParams {}

impl RrtConnectParams {
    /// Checks every field (there are none).
    pub fn validate(&self) -> Result<(), PlanError> {
        Ok(())
    }

    /// The empty parameter listing.
    pub fn describe(&self) -> Vec<ParamDoc> {
        Vec::new()
    }

    /// Always fails: RRT-Connect has no parameters.
    pub fn set(&mut self, name: &str, _value: &str) -> Result<(), PlanError> {
        Err(unknown("rrt-connect", name))
    }
}

/// Parameters of RRT-Dynamic: the RRT* set (its tree is built with RRT*,
/// costs being arrival times).
pub type RrtDynamicParams = RrtStarParams;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_rejects_bad_values_and_keeps_old_ones() {
        let mut p = RrtStarParams::default();
        assert_eq!(
            p.set("goal_bias", "-0.1"),
            Err(PlanError::InvalidParameter {
                name: "goal_bias".into(),
                value: "-0.1".into(),
                expected: PROBABILITY.into()
            })
        );
        assert!(matches!(p.set("refine_samples", "-3"), Err(PlanError::InvalidParameter { .. })));
        assert!(matches!(p.set("rewire_factor", "0.5"), Err(PlanError::InvalidParameter { .. })));
        assert!(matches!(p.set("goal_bais", "0.1"), Err(PlanError::UnknownParameter { .. })));
        assert_eq!(p, RrtStarParams::default());
        assert!(RrtParams { goal_bias: Real::NAN }.validate().is_err());
    }

    #[test]
    fn describe_lists_defaults() {
        let rows = RrtStarParams::default().describe();
        let names: Vec<_> = rows.iter().map(|r| r.name).collect();
        assert_eq!(names, ["goal_bias", "refine_samples", "rewire_factor"]);
        assert!(rows.iter().all(|r| r.value == r.default));
    }

    #[test]
    fn radius_matches_ompl_formula() {
        // γ* = sqrt(2 · 1.5 · 640·480 / π) ≈ 541.6; n = 1000 → 1.1 γ* sqrt(ln 1000 / 1000).
        let p = RrtStarParams::default();
        let area = 640.0 * 480.0;
        let expected = 1.1 * (3.0 * area / std::f64::consts::PI).sqrt() * (1000f64.ln() / 1000.0).sqrt();
        assert!((p.radius(1000, area, 1e9) - expected).abs() < 1e-9);
        assert!((expected - 49.5).abs() < 1.0);
    }
}
