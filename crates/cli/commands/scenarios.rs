//! `indoorsim scenarios`: the built-ins, or one scenario with every default filled in.

use std::io::Write;

use indoorsim_sim::builtin_scenarios;

use super::shared::load_scenario;
use crate::args::ShowArgs;
use crate::output::text_table;

pub(crate) fn run(args: ShowArgs) -> anyhow::Result<()> {
    let mut stdout = std::io::stdout().lock();
    match &args.show {
        None => {
            let mut rows = Vec::new();
            for builtin in builtin_scenarios().entries() {
                let scenario = builtin.parse()?.resolve(None)?;
                let movers = match scenario.movers.len() {
                    0 => "static".to_string(),
                    1 => "1 moving obstacle".to_string(),
                    n => format!("{n} moving obstacles"),
                };
                rows.push(vec![
                    builtin.name().to_string(),
                    builtin.map_file().to_string(),
                    movers,
                    scenario.description,
                ]);
            }
            write!(stdout, "{}", text_table(&["scenario", "map", "obstacles", "description"], &rows))?;
        }
        Some(name) => write!(stdout, "{}", load_scenario(name, args.preset)?.scenario().to_toml())?,
    }
    stdout.flush()?;
    Ok(())
}
