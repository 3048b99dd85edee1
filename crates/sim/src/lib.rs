//! The mission loop, scenarios, metrics and the benchmark runner of indoorsim.
