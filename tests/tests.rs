//! End-to-end tests of indoorsim, one binary organised by area.
mod maps;
mod missions;
