//! Typed errors of the world model. Messages are lower-case one-liners that
//! name the file, field or value at fault.

use std::path::PathBuf;

/// Everything that can go wrong while reading or building a map.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// An ASCII grid (tests, doctests) has a bad character or ragged rows.
    #[error("ascii map line {line}: {message}")]
    Ascii {
        /// 1-based line among the non-empty lines.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The map has zero width or height.
    #[error("{}: map is empty ({width}x{height} cells)", path.display())]
    Empty {
        /// The file the map came from (`<memory>` for in-memory grids).
        path: PathBuf,
        /// Width in cells.
        width: usize,
        /// Height in cells.
        height: usize,
    },
    /// The map has more cells than the configured limit.
    #[error("{}: map has {cells} cells, over the limit of {limit}", path.display())]
    TooLarge {
        /// The file the map came from.
        path: PathBuf,
        /// Number of cells the map would have.
        cells: u64,
        /// The limit in force.
        limit: u64,
    },
}

/// The error type of the core crate.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CoreError {
    /// A map could not be read or built.
    #[error(transparent)]
    Map(#[from] MapError),
    /// A numeric parameter is out of its range (negative, zero, NaN, …).
    #[error("{name} must be {expected}, got {value}")]
    InvalidParameter {
        /// The parameter's name as the user writes it (`robot.radius`).
        name: String,
        /// The offending value.
        value: f64,
        /// The valid range in words (`>= 0`, `> 0 and finite`).
        expected: String,
    },
}
