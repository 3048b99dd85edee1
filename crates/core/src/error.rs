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
    /// The map file (or a file it refers to) does not exist.
    #[error("{}: no such file", path.display())]
    NotFound {
        /// The file that was looked for.
        path: PathBuf,
    },
    /// The file exists but could not be read.
    #[error("{}: cannot read: {message}", path.display())]
    Io {
        /// The file being read.
        path: PathBuf,
        /// The operating system's message (io errors are stored as text so the
        /// error stays `Clone + PartialEq`).
        message: String,
    },
    /// The file is none of the supported map formats (image, ROS yaml, MovingAI).
    #[error("{}: not a recognised map format (expected an image, a ROS map yaml or a MovingAI .map)", path.display())]
    UnknownFormat {
        /// The file that was inspected.
        path: PathBuf,
    },
    /// The image decoder rejected the file (not an image, truncated, corrupt,
    /// unsupported pixel type).
    #[error("{}: cannot decode image: {message}", path.display())]
    Image {
        /// The image file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// A ROS map yaml is not valid YAML (or not a mapping).
    #[error("{}{}: invalid yaml: {message}", path.display(), line_suffix(*line))]
    Yaml {
        /// The yaml file.
        path: PathBuf,
        /// 1-based line of the problem, when the parser knows it.
        line: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// A required field of a ROS map yaml is absent.
    #[error("{}: missing field `{field}`", path.display())]
    MissingField {
        /// The yaml file.
        path: PathBuf,
        /// The field's name (`resolution`).
        field: String,
    },
    /// A field of a ROS map yaml has the wrong type or an out-of-range value.
    #[error("{}{}: field `{field}` {message}", path.display(), line_suffix(*line))]
    InvalidField {
        /// The yaml file.
        path: PathBuf,
        /// The field's name (`free_thresh`, `origin`).
        field: String,
        /// 1-based line of the field's value, when known.
        line: Option<usize>,
        /// What is wrong, naming the value (`must be > 0, got -0.05`).
        message: String,
    },
    /// The image a ROS map yaml refers to does not exist.
    #[error("{}{}: image `{}` does not exist", path.display(), line_suffix(*line), image.display())]
    ImageNotFound {
        /// The yaml file.
        path: PathBuf,
        /// 1-based line of the `image` field, when known.
        line: Option<usize>,
        /// The resolved image path that was looked for.
        image: PathBuf,
    },
    /// The image a ROS map yaml refers to is a directory.
    #[error("{}{}: image `{}` is a directory, not an image file", path.display(), line_suffix(*line), image.display())]
    ImageIsDirectory {
        /// The yaml file.
        path: PathBuf,
        /// 1-based line of the `image` field, when known.
        line: Option<usize>,
        /// The resolved image path.
        image: PathBuf,
    },
    /// A MovingAI `.map` header line is malformed.
    #[error("{}:{line}: bad movingai header: {message}", path.display())]
    MovingAiHeader {
        /// The `.map` file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What was expected and what was found.
        message: String,
    },
    /// A MovingAI map row has the wrong number of cells.
    #[error("{}:{line}: row has {found} cells, expected {expected}", path.display())]
    RowLength {
        /// The `.map` file.
        path: PathBuf,
        /// 1-based line number of the row.
        line: usize,
        /// The header's width.
        expected: usize,
        /// Cells found on the line.
        found: usize,
    },
    /// A MovingAI map has fewer or more rows than its header says.
    #[error("{}:{line}: map has {found} rows, expected {expected}", path.display())]
    RowCount {
        /// The `.map` file.
        path: PathBuf,
        /// 1-based line where the mismatch shows (the first extra row, or the
        /// line after the last row when rows are missing).
        line: usize,
        /// The header's height.
        expected: usize,
        /// Rows found.
        found: usize,
    },
    /// A MovingAI map row contains a character that is not a terrain code.
    #[error("{}:{line}: unknown terrain character {character:?} in column {column}", path.display())]
    BadCell {
        /// The `.map` file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// 1-based character column on that line.
        column: usize,
        /// The offending character.
        character: char,
    },
    /// A MovingAI `.scen` line is malformed.
    #[error("{}:{line}: bad scenario line: {message}", path.display())]
    Scen {
        /// The `.scen` file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong, naming the field (`start_x`) and value.
        message: String,
    },
}

/// `":<line>"` when the line is known, nothing otherwise.
fn line_suffix(line: Option<usize>) -> String {
    line.map(|l| format!(":{l}")).unwrap_or_default()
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
