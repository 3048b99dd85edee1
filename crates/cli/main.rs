//! The `indoorsim` command-line tool: parse, dispatch, exit code.

mod args;
mod atomic;
mod commands;
mod output;
mod signals;

use std::process::ExitCode;

use clap::Parser;

use crate::args::{Cli, Command};

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            let code = if err.use_stderr() { 2 } else { 0 };
            let _ = err.print();
            return ExitCode::from(code);
        }
    };
    signals::install();
    let result = match cli.command {
        Command::Bench(args) => commands::bench::run(args),
        Command::Run(args) => commands::run::run(args),
        Command::Render(args) => commands::render::run(args),
        Command::Plot(args) => commands::plot::run(args),
        Command::Compare(args) => commands::compare::run(args),
        Command::Report(args) => commands::report::run(args),
        Command::Plan(args) => commands::plan::run(args),
        Command::Planners(args) => commands::planners::run(args),
        Command::Scenarios(args) => commands::scenarios::run(args),
        Command::Merge(args) => commands::merge::run(args),
        Command::Map(command) => commands::map::run(command),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            if output::is_broken_pipe(&err) {
                return ExitCode::SUCCESS;
            }
            eprintln!("error: {}", output::one_line(&err));
            ExitCode::from(output::exit_code(&err))
        }
    }
}
