//! End-to-end tests of indoorsim, one binary organised by area.
mod cli;
mod compare;
mod hostile;
mod informed;
mod local_map;
mod maps;
mod missions;
mod mutants;
mod people;
mod plot;
mod render;
mod report;
mod shards;
mod util;
