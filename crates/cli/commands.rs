//! One module per subcommand.

pub(crate) mod bench;
pub(crate) mod compare;
pub(crate) mod map;
pub(crate) mod merge;
pub(crate) mod plan;
pub(crate) mod planners;
pub(crate) mod plot;
pub(crate) mod render;
pub(crate) mod report;
pub(crate) mod run;
pub(crate) mod scenarios;
pub(crate) mod shared;
