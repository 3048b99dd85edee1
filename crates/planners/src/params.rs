//! Typed parameters of each planner: one serde struct per planner with its
//! SPEC §12 defaults written once (`DEFAULT`), and one table of parameter
//! descriptors per struct ([`Params::SPECS`]) from which validation, the
//! `describe()` listing (`indoorsim planners --show`) and the parsing of a
//! `KEY=VALUE` override all come.
//!
//! The range λ, the goal tolerance and the budget live in the
//! [`crate::PlanRequest`], not here: they are the same for every planner.

use std::fmt;

use indoorsim_core::Real;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::planner::PlanError;

/// The [`ParamSpec`] of the field `$field` of kind `$kind`: its name,
/// reader and writer all come from the field, so a row cannot name one
/// field and read another.
macro_rules! spec {
    ($field:ident, Count, $unit:expr, $doc:expr) => {
        ParamSpec {
            name: stringify!($field),
            kind: ParamKind::Count,
            unit: $unit,
            doc: $doc,
            get: |p| ParamValue::Count(p.$field),
            set: |p, v| p.$field = count(v),
        }
    };
    ($field:ident, $kind:ident, $unit:expr, $doc:expr) => {
        ParamSpec {
            name: stringify!($field),
            kind: ParamKind::$kind,
            unit: $unit,
            doc: $doc,
            get: |p| ParamValue::Real(p.$field),
            set: |p, v| p.$field = real(v),
        }
    };
}

mod informed;

pub use informed::{BitStarParams, InformedRrtStarParams};

/// One row of a parameter listing.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamDoc {
    /// snake_case name, as accepted by `KEY=VALUE` overrides.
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

/// A parameter's value, typed by its [`ParamKind`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamValue {
    /// A real number.
    Real(Real),
    /// A non-negative count.
    Count(u64),
}

impl fmt::Display for ParamValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Real(v) => write!(f, "{v}"),
            Self::Count(v) => write!(f, "{v}"),
        }
    }
}

/// What values a parameter takes: its text form, its range and its check.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParamKind {
    /// A real number in `[0, 1]`.
    Probability,
    /// A finite real number `≥ 1`.
    Factor,
    /// An integer `≥ 0`.
    Count,
}

impl ParamKind {
    /// The accepted values, as `planners --show` prints them.
    ///
    /// ```
    /// use indoorsim_planners::params::ParamKind;
    /// assert_eq!(ParamKind::Probability.range(), "[0, 1]");
    /// ```
    pub fn range(self) -> &'static str {
        match self {
            Self::Probability => "[0, 1]",
            Self::Factor => ">= 1",
            Self::Count => ">= 0",
        }
    }

    /// The accepted values, as error messages say them.
    fn expected(self) -> &'static str {
        match self {
            Self::Probability => "a number in [0, 1]",
            Self::Factor => "a finite number >= 1",
            Self::Count => "an integer >= 0",
        }
    }

    /// Parses and checks the text form of parameter `name` (an override's
    /// `VALUE`), as `InvalidParameter` on failure.
    ///
    /// ```
    /// use indoorsim_planners::params::{ParamKind, ParamValue};
    /// assert_eq!(ParamKind::Count.parse("refine_samples", " 10 ").unwrap(), ParamValue::Count(10));
    /// assert!(ParamKind::Probability.parse("goal_bias", "1.5").is_err());
    /// ```
    pub fn parse(self, name: &str, text: &str) -> Result<ParamValue, PlanError> {
        let bad = || self.invalid(name, text);
        let value = match self {
            Self::Probability | Self::Factor => ParamValue::Real(text.trim().parse().map_err(|_| bad())?),
            Self::Count => ParamValue::Count(text.trim().parse().map_err(|_| bad())?),
        };
        self.check(name, value)?;
        Ok(value)
    }

    /// Checks `value` of parameter `name`.
    pub fn check(self, name: &str, value: ParamValue) -> Result<(), PlanError> {
        let ok = match (self, value) {
            (Self::Probability, ParamValue::Real(v)) => (0.0..=1.0).contains(&v),
            (Self::Factor, ParamValue::Real(v)) => v.is_finite() && v >= 1.0,
            (Self::Count, ParamValue::Count(_)) => true,
            _ => false,
        };
        if ok { Ok(()) } else { Err(self.invalid(name, value)) }
    }

    fn invalid(self, name: &str, value: impl ToString) -> PlanError {
        PlanError::InvalidParameter { name: name.into(), value: value.to_string(), expected: self.expected().into() }
    }
}

/// The descriptor of one field of a parameter struct `P`: name, kind,
/// unit, doc, and typed access to the field.
#[derive(Debug)]
pub struct ParamSpec<P> {
    /// snake_case name (the serde field name).
    pub name: &'static str,
    /// Accepted values.
    pub kind: ParamKind,
    /// Unit (`""` for a pure number).
    pub unit: &'static str,
    /// What it does.
    pub doc: &'static str,
    /// Reads the field.
    pub get: fn(&P) -> ParamValue,
    /// Writes the field (the value has the spec's kind).
    pub set: fn(&mut P, ParamValue),
}

/// A planner's parameter struct: serde (unknown fields refused), defaults,
/// and the descriptor table every generic operation below reads.
pub trait Params: Clone + Default + PartialEq + fmt::Debug + Serialize + DeserializeOwned + Send + 'static {
    /// One descriptor per field, in listing order.
    const SPECS: &'static [ParamSpec<Self>];

    /// Checks every field against its descriptor.
    fn validate(&self) -> Result<(), PlanError> {
        Self::SPECS.iter().try_for_each(|s| s.kind.check(s.name, (s.get)(self)))
    }

    /// Name, current value, default, range, unit and doc of every field.
    fn describe(&self) -> Vec<ParamDoc> {
        let defaults = Self::default();
        Self::SPECS
            .iter()
            .map(|s| ParamDoc {
                name: s.name,
                value: (s.get)(self).to_string(),
                default: (s.get)(&defaults).to_string(),
                range: s.kind.range(),
                unit: s.unit,
                doc: s.doc,
            })
            .collect()
    }

    /// Parses the override `name=text` into its field; `planner` names the
    /// planner in an `UnknownParameter` error. Unchanged on error.
    fn set_text(&mut self, planner: &str, name: &str, text: &str) -> Result<(), PlanError> {
        let spec = Self::SPECS
            .iter()
            .find(|s| s.name == name)
            .ok_or_else(|| PlanError::UnknownParameter { planner: planner.into(), name: name.into() })?;
        let value = spec.kind.parse(name, text)?;
        (spec.set)(self, value);
        Ok(())
    }
}

pub(crate) const GOAL_BIAS_DOC: &str = "probability that a sample is the goal itself";
pub(crate) const REFINE_DOC: &str =
    "samples drawn after the first solution to improve it (0 = stop at the first solution)";
pub(crate) const REWIRE_DOC: &str =
    "γ = rewire_factor × γ*, γ* = sqrt(2 (1 + 1/d) μ/ζ_d) with μ = the bounds' area (as OMPL)";

pub(crate) fn real(v: ParamValue) -> Real {
    match v {
        ParamValue::Real(v) => v,
        ParamValue::Count(v) => v as Real,
    }
}

pub(crate) fn count(v: ParamValue) -> u64 {
    match v {
        ParamValue::Count(v) => v,
        ParamValue::Real(v) => v as u64,
    }
}

/// Parameters of RRT (SPEC §5).
///
/// ```
/// use indoorsim_planners::RrtParams;
/// use indoorsim_planners::params::Params;
/// let mut p = RrtParams::default();
/// assert_eq!(p.goal_bias, 0.05);
/// p.set_text("rrt", "goal_bias", "0.1").unwrap();
/// assert_eq!(p.goal_bias, 0.1);
/// assert!(p.set_text("rrt", "goal_bias", "1.5").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RrtParams {
    /// Probability that a sample is the goal, in `[0, 1]`.
    pub goal_bias: Real,
}

impl RrtParams {
    /// The SPEC §12 defaults: goal bias 0.05.
    pub const DEFAULT: Self = Self { goal_bias: 0.05 };
}

impl Default for RrtParams {
    /// [`RrtParams::DEFAULT`].
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Params for RrtParams {
    const SPECS: &'static [ParamSpec<Self>] = &[spec!(goal_bias, Probability, "", GOAL_BIAS_DOC)];
}

/// Parameters of RRT* (SPEC §5, §12); RRT-Dynamic uses the same set.
///
/// ```
/// use indoorsim_planners::RrtStarParams;
/// use indoorsim_planners::params::Params;
/// let mut p = RrtStarParams::default();
/// assert_eq!(p.refine_samples, 1_000);
/// p.set_text("rrt-star", "refine_samples", "0").unwrap();
/// assert_eq!(p.refine_samples, 0);
/// assert!(p.set_text("rrt-star", "rewire_factor", "nan").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RrtStarParams {
    /// Probability that a sample is the goal, in `[0, 1]`.
    pub goal_bias: Real,
    /// Samples drawn after the first solution (0 = stop at the first one).
    pub refine_samples: u64,
    /// γ = `rewire_factor` × γ* (OMPL's default 1.1), at least 1.
    pub rewire_factor: Real,
}

impl RrtStarParams {
    /// The SPEC §12 defaults: goal bias 0.05, 1,000 refine samples,
    /// rewire factor 1.1 (OMPL's).
    pub const DEFAULT: Self =
        Self { goal_bias: RrtParams::DEFAULT.goal_bias, refine_samples: 1_000, rewire_factor: 1.1 };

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
        rgg_radius(self.rewire_factor, n, area, range)
    }
}

/// The radius of the random geometric graph over `n` points in the plane
/// (RRT\*'s `near`, BIT\*'s edges): `min(rewire_factor · γ* (ln n / n)^½,
/// range)`, γ* = sqrt(2 (1 + 1/d) μ / ζ_d) with d = 2 and μ = `area`
/// (cells²), as OMPL.
pub(crate) fn rgg_radius(rewire_factor: Real, n: usize, area: Real, range: Real) -> Real {
    let n = (n as Real).max(2.0);
    let d = 2.0;
    let gamma_star = (2.0 * (1.0 + 1.0 / d) * area / std::f64::consts::PI).sqrt();
    (rewire_factor * gamma_star * (n.ln() / n).sqrt()).min(range)
}

impl Default for RrtStarParams {
    /// [`RrtStarParams::DEFAULT`].
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl Params for RrtStarParams {
    const SPECS: &'static [ParamSpec<Self>] = &[
        spec!(goal_bias, Probability, "", GOAL_BIAS_DOC),
        spec!(refine_samples, Count, "samples", REFINE_DOC),
        spec!(rewire_factor, Factor, "", REWIRE_DOC),
    ];
}

/// Parameters of RRT-Connect: none beyond the request's range λ (as OMPL's
/// RRTConnect). Kept as a type so every planner has one.
///
/// ```
/// use indoorsim_planners::RrtConnectParams;
/// use indoorsim_planners::params::Params;
/// assert!(RrtConnectParams::default().describe().is_empty());
/// assert!(RrtConnectParams::default().set_text("rrt-connect", "goal_bias", "0.1").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RrtConnectParams {}

impl Params for RrtConnectParams {
    const SPECS: &'static [ParamSpec<Self>] = &[];
}

/// Parameters of the grid planners (`a-star`, `theta-star`, `d-star-lite`):
/// none. They search the inflated cells exhaustively (no samples, no goal
/// bias) and the request's range λ splits their routes. Kept as a type so
/// every planner has one.
///
/// ```
/// use indoorsim_planners::GridParams;
/// use indoorsim_planners::params::Params;
/// assert!(GridParams::default().describe().is_empty());
/// assert!(GridParams::default().set_text("a-star", "goal_bias", "0.1").is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridParams {}

impl Params for GridParams {
    const SPECS: &'static [ParamSpec<Self>] = &[];
}

/// Parameters of RRT-Dynamic: the RRT* set (its tree is built with RRT*,
/// costs being arrival times).
pub type RrtDynamicParams = RrtStarParams;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_text_rejects_bad_values_and_keeps_old_ones() {
        let mut p = RrtStarParams::default();
        assert_eq!(
            p.set_text("rrt-star", "goal_bias", "-0.1"),
            Err(PlanError::InvalidParameter {
                name: "goal_bias".into(),
                value: "-0.1".into(),
                expected: "a number in [0, 1]".into()
            })
        );
        assert!(matches!(p.set_text("rrt-star", "refine_samples", "-3"), Err(PlanError::InvalidParameter { .. })));
        assert!(matches!(p.set_text("rrt-star", "rewire_factor", "0.5"), Err(PlanError::InvalidParameter { .. })));
        assert_eq!(
            p.set_text("rrt-dynamic", "goal_bais", "0.1"),
            Err(PlanError::UnknownParameter { planner: "rrt-dynamic".into(), name: "goal_bais".into() })
        );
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
    fn serde_names_are_the_descriptor_names_and_unknown_fields_are_refused() {
        // A self-describing round trip through the listing: every descriptor
        // names a serde field, and a field the table lacks is refused.
        let p = RrtStarParams::DEFAULT;
        let names: Vec<_> = RrtStarParams::SPECS.iter().map(|s| s.name).collect();
        let text = format!("{p:?}");
        for name in &names {
            assert!(text.contains(name), "{name} not a field of {text}");
        }
        let err = RrtParams::deserialize(serde::de::value::MapDeserializer::<_, serde::de::value::Error>::new(
            [("goal_bais", 0.1)].into_iter(),
        ))
        .unwrap_err();
        assert!(err.to_string().contains("goal_bais"), "{err}");
        let ok = RrtParams::deserialize(serde::de::value::MapDeserializer::<_, serde::de::value::Error>::new(
            [("goal_bias", 0.25)].into_iter(),
        ))
        .unwrap();
        assert_eq!(ok.goal_bias, 0.25);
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
