//! The `indoorsim` command-line tool.

fn main() {}
