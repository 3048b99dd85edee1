//! Which planners a command runs: planner lists as users write them (`all`,
//! comma-separated names) and `PLANNER.KEY=VALUE` parameter overrides, turned
//! into [`PlannerChoice`]s once, at the edge, before any mission starts.

use indoorsim_planners::{all_planner_names, planner_names};

use crate::error::SimError;
use crate::runner::PlannerChoice;

/// Expands `all` (the source study's four planners, not the named variants
/// such as `rrt+shortcut`), trims names, drops empty ones and repeated
/// neighbours, and checks each against the registry.
///
/// ```
/// use indoorsim_sim::selection::expand_planner_names;
/// assert_eq!(expand_planner_names(&["all"]).unwrap().len(), 4);
/// assert_eq!(expand_planner_names(&[" rrt", "rrt+shortcut"]).unwrap(), ["rrt", "rrt+shortcut"]);
/// assert!(expand_planner_names(&["prm"]).is_err());
/// assert!(expand_planner_names(&[""]).is_err());
/// ```
pub fn expand_planner_names<S: AsRef<str>>(names: &[S]) -> Result<Vec<String>, SimError> {
    let mut out = Vec::new();
    for name in names.iter().map(|s| s.as_ref().trim()).filter(|s| !s.is_empty()) {
        if name == "all" {
            out.extend(planner_names().iter().map(|s| s.to_string()));
        } else if all_planner_names().any(|known| known == name) {
            out.push(name.to_string());
        } else {
            return Err(unknown_planner(name));
        }
    }
    if out.is_empty() {
        return Err(SimError::NoPlanner);
    }
    out.dedup();
    Ok(out)
}

/// The choices of `names` (see [`expand_planner_names`]) with the overrides
/// `params` (`PLANNER.KEY=VALUE`; `all.KEY=VALUE` applies to every chosen
/// planner). An override naming an unknown planner or malformed is an
/// error here; an unknown key or bad value is reported when the planner is
/// built.
///
/// ```
/// use indoorsim_sim::selection::planner_choices;
/// let choices = planner_choices(&["rrt,rrt-star"], &["rrt-star.refine_samples=0"]).unwrap();
/// assert_eq!(choices[0].params, []);
/// assert_eq!(choices[1].params, [("refine_samples".to_string(), "0".to_string())]);
/// assert!(planner_choices(&["rrt"], &["rrt.goal_bias"]).is_err());
/// ```
pub fn planner_choices<S: AsRef<str>, P: AsRef<str>>(
    names: &[S],
    params: &[P],
) -> Result<Vec<PlannerChoice>, SimError> {
    let split: Vec<&str> = names.iter().flat_map(|n| n.as_ref().split(',')).collect();
    let overrides = params.iter().map(|p| parse_override(p.as_ref())).collect::<Result<Vec<_>, _>>()?;
    let mut choices = Vec::new();
    for name in expand_planner_names(&split)? {
        let mine: Vec<&Override<'_>> = overrides.iter().filter(|o| o.planner == "all" || o.planner == name).collect();
        let swept = mine.iter().any(|o| o.values.len() > 1);
        // The product of every override's values, the last override fastest.
        let mut points: Vec<Vec<(String, String)>> = vec![Vec::new()];
        for o in &mine {
            points = points
                .iter()
                .flat_map(|point| {
                    o.values.iter().map(move |v| {
                        let mut next = point.clone();
                        next.push((o.key.to_string(), v.to_string()));
                        next
                    })
                })
                .collect();
        }
        for params in points {
            let variant = swept.then(|| {
                let labels: Vec<String> = mine
                    .iter()
                    .zip(&params)
                    .filter(|(o, _)| o.values.len() > 1)
                    .map(|(_, (key, value))| format!("{key}={value}"))
                    .collect();
                format!("{name}[{}]", labels.join(","))
            });
            choices.push(PlannerChoice { name: name.clone(), params, variant });
        }
    }
    Ok(choices)
}

struct Override<'a> {
    planner: &'a str,
    key: &'a str,
    /// One value, or the comma-separated values of a sweep.
    values: Vec<&'a str>,
}

fn parse_override(text: &str) -> Result<Override<'_>, SimError> {
    let malformed = || SimError::BadOverride { text: text.into(), reason: "expected PLANNER.KEY=VALUE".into() };
    let (target, value) = text.split_once('=').ok_or_else(malformed)?;
    let (planner, key) = target.split_once('.').ok_or_else(malformed)?;
    if planner != "all" && !all_planner_names().any(|known| known == planner) {
        return Err(SimError::BadOverride { text: text.into(), reason: format!("unknown planner {planner:?}") });
    }
    let values: Vec<&str> = value.split(',').map(str::trim).collect();
    if values.iter().any(|v| v.is_empty()) {
        return Err(SimError::BadOverride { text: text.into(), reason: "empty value in the sweep list".into() });
    }
    let mut distinct = values.clone();
    distinct.sort_unstable();
    distinct.dedup();
    if distinct.len() != values.len() {
        return Err(SimError::BadOverride { text: text.into(), reason: "a sweep value is repeated".into() });
    }
    Ok(Override { planner, key, values })
}

fn unknown_planner(name: &str) -> SimError {
    SimError::UnknownPlanner { name: name.into(), known: all_planner_names().collect::<Vec<_>>().join(", ") }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_overrides_reach_every_chosen_planner() {
        let choices = planner_choices(&["rrt", "rrt-star"], &["all.goal_bias=0.1", "rrt.goal_bias=0.2"]).unwrap();
        assert_eq!(choices[0].params.len(), 2);
        assert_eq!(choices[1].params, [("goal_bias".to_string(), "0.1".to_string())]);
    }

    #[test]
    fn errors_name_the_offending_text() {
        let err = planner_choices(&["rrt"], &["prm.k=1"]).unwrap_err().to_string();
        assert_eq!(err, r#"--param "prm.k=1": unknown planner "prm""#);
        let err = planner_choices(&["nope"], &[] as &[&str]).unwrap_err().to_string();
        assert!(err.starts_with(r#"unknown planner "nope"; known planners: rrt, "#), "{err}");
        assert_eq!(planner_choices(&[" , "], &[] as &[&str]).unwrap_err(), SimError::NoPlanner);
    }

    #[test]
    fn sweeps_expand_into_labelled_variants_of_their_product() {
        let choices = planner_choices(
            &["rrt,rrt-connect"],
            &["rrt.range=25,50,100", "all.goal_bias=0.05,0.1", "rrt.max_samples=9"],
        )
        .unwrap();
        let rrt: Vec<_> = choices.iter().filter(|c| c.name == "rrt").collect();
        assert_eq!(rrt.len(), 6);
        assert_eq!(rrt[0].variant.as_deref(), Some("rrt[range=25,goal_bias=0.05]"));
        assert_eq!(rrt[5].variant.as_deref(), Some("rrt[range=100,goal_bias=0.1]"));
        assert_eq!(
            rrt[5].params,
            [("range", "100"), ("goal_bias", "0.1"), ("max_samples", "9")].map(|(k, v)| (k.to_string(), v.to_string()))
        );
        let connect: Vec<_> = choices.iter().filter(|c| c.name == "rrt-connect").map(|c| c.variant.clone()).collect();
        assert_eq!(connect, [Some("rrt-connect[goal_bias=0.05]".into()), Some("rrt-connect[goal_bias=0.1]".into())]);
        let plain = planner_choices(&["rrt"], &["rrt.range=25"]).unwrap();
        assert_eq!((plain.len(), plain[0].variant.clone()), (1, None), "one value is an override, not a sweep");
        for bad in ["rrt.range=25,,50", "rrt.range=25,25"] {
            assert!(matches!(planner_choices(&["rrt"], &[bad]), Err(SimError::BadOverride { .. })), "{bad}");
        }
    }

    #[test]
    fn repeated_names_collapse() {
        assert_eq!(expand_planner_names(&["rrt", "rrt"]).unwrap(), ["rrt"]);
    }
}
