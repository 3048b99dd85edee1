//! `indoorsim planners`: the registry, or one planner's parameters.

use std::io::Write;

use indoorsim_sim::{PlannerConfig, all_planner_names, by_name};

use crate::args::ShowArgs;
use crate::output::text_table;

pub(crate) fn run(args: ShowArgs) -> anyhow::Result<()> {
    let mut stdout = std::io::stdout().lock();
    match &args.show {
        None => {
            let rows = all_planner_names()
                .map(|name| by_name(name).map(|p| vec![name.to_string(), p.info().summary.to_string()]))
                .collect::<Result<Vec<_>, _>>()?;
            write!(stdout, "{}", text_table(&["planner", "summary"], &rows))?;
        }
        Some(name) => {
            let config = PlannerConfig::new(name)?;
            let info = config.build().info();
            writeln!(stdout, "{}: {}", info.name, info.summary)?;
            writeln!(stdout, "reference: {}", info.reference)?;
            let params = config.describe();
            if params.is_empty() {
                writeln!(stdout, "no parameters")?;
            } else {
                let rows: Vec<Vec<String>> = params
                    .iter()
                    .map(|p| {
                        vec![
                            p.name.to_string(),
                            p.default.clone(),
                            p.range.to_string(),
                            p.unit.to_string(),
                            p.doc.to_string(),
                        ]
                    })
                    .collect();
                writeln!(stdout)?;
                write!(stdout, "{}", text_table(&["parameter", "default", "range", "unit", "meaning"], &rows))?;
                writeln!(stdout, "\nset with --param {}.KEY=VALUE", info.name)?;
            }
        }
    }
    stdout.flush()?;
    Ok(())
}
