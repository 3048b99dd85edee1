//! JSON Lines output (`docs/json-schema.md`): one object per line, its
//! `type` first, then the record's own keys in their documented order.
//!
//! ```
//! use indoorsim_sim::{Line, RunMetrics};
//! let record = RunMetrics::new("A", "rrt", 0, 1);
//! let line = Line::Run(&record).to_json();
//! assert!(line.starts_with(r#"{"type":"run","scenario":"A","#));
//! ```

use serde::Serialize;

use crate::compare::Comparison;
use crate::map_info::MapInfo;
use crate::meta::Meta;
use crate::metrics::RunMetrics;
use crate::plan_report::{PlanRecord, PlanSummary};
use crate::summary::BenchSummary;

/// One line of a JSON Lines output, tagged by its `type`.
#[derive(Debug, Clone, Copy, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Line<'a> {
    /// The opening line of every output.
    Meta(&'a Meta),
    /// One mission's record.
    Run(&'a RunMetrics),
    /// Statistics of one (scenario, planner) over its runs.
    Summary(&'a BenchSummary),
    /// One planning query's record (`plan`).
    Plan(&'a PlanRecord),
    /// Statistics of one planner's planning queries (`plan`).
    #[serde(rename = "summary")]
    PlanSummary(&'a PlanSummary),
    /// A map's size and cell counts (`map info`).
    Map(&'a MapInfo),
    /// A paired comparison of a planner with the baseline (`compare`).
    Comparison(&'a Comparison),
}

impl Line<'_> {
    /// The line as compact JSON, without the newline.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("records serialise: string keys, no fallible serialisers")
    }
}

/// Appends `line` and a newline to `out`.
pub fn push_line(out: &mut String, line: Line<'_>) {
    out.push_str(&line.to_json());
    out.push('\n');
}
