//! Input files: only regular files (following symbolic links) are opened,
//! and text inputs are read only up to a documented size, so a FIFO, a
//! device such as `/dev/zero` or a huge file given as a map, scenario or
//! plot input fails at once instead of blocking or filling memory.
//!
//! | input | largest size |
//! |---|---|
//! | ROS map `.yaml`, scenario `.toml` | [`MAX_SMALL_TEXT_BYTES`] (1 MiB) |
//! | MovingAI `.scen` | [`MAX_SCEN_BYTES`] (64 MiB) |
//! | MovingAI `.map` | [`max_movingai_map_bytes`] (2 bytes per cell of the cell limit + 1 MiB) |
//! | plot input (bench JSON Lines) | [`MAX_RECORDS_BYTES`] (1 GiB) |

use std::fs::File;
use std::io::Read;
use std::path::Path;

/// Largest ROS map yaml or scenario TOML, bytes.
pub const MAX_SMALL_TEXT_BYTES: u64 = 1 << 20;

/// Largest MovingAI `.scen` file, bytes.
pub const MAX_SCEN_BYTES: u64 = 64 << 20;

/// Largest JSON Lines file of bench records read back (plots), bytes.
pub const MAX_RECORDS_BYTES: u64 = 1 << 30;

/// Largest MovingAI `.map` file for a cell limit of `cell_limit` cells:
/// one byte per cell plus up to one more per cell for line ends, plus 1 MiB
/// of header and slack.
///
/// ```
/// assert_eq!(indoorsim_core::input::max_movingai_map_bytes(100), 200 + (1 << 20));
/// ```
pub fn max_movingai_map_bytes(cell_limit: u64) -> u64 {
    cell_limit.saturating_mul(2).saturating_add(1 << 20)
}

/// Why an input file was not read. The messages leave out the path: the
/// caller's error names it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum InputError {
    /// Nothing at that path.
    #[error("no such file")]
    NotFound,
    /// The path is a directory.
    #[error("is a directory, not a file")]
    Directory,
    /// The path is a FIFO, a device or a socket.
    #[error("not a regular file (a FIFO, device or socket)")]
    NotRegular,
    /// The file is larger than the input's limit.
    #[error("file of {bytes} bytes is larger than the limit of {limit} bytes")]
    TooLarge {
        /// Size of the file, bytes (at least this many).
        bytes: u64,
        /// The limit, bytes.
        limit: u64,
    },
    /// The text is not UTF-8.
    #[error("not utf-8 text (invalid byte at offset {offset})")]
    NotUtf8 {
        /// Byte offset of the first invalid byte.
        offset: usize,
    },
    /// Another operating-system error.
    #[error("{0}")]
    Io(String),
}

impl InputError {
    fn from_io(err: &std::io::Error) -> Self {
        if err.kind() == std::io::ErrorKind::NotFound { InputError::NotFound } else { InputError::Io(err.to_string()) }
    }
}

/// Opens `path` for reading if it is a regular file (symbolic links are
/// followed). A FIFO is refused without being opened, so it never blocks.
///
/// ```
/// use indoorsim_core::input::{open_regular_file, InputError};
/// assert_eq!(open_regular_file(std::path::Path::new("/")).unwrap_err(), InputError::Directory);
/// assert_eq!(open_regular_file(std::path::Path::new("/dev/zero")).unwrap_err(), InputError::NotRegular);
/// ```
pub fn open_regular_file(path: &Path) -> Result<File, InputError> {
    let meta = std::fs::metadata(path).map_err(|e| InputError::from_io(&e))?;
    if meta.is_dir() {
        return Err(InputError::Directory);
    }
    if !meta.is_file() {
        return Err(InputError::NotRegular);
    }
    File::open(path).map_err(|e| InputError::from_io(&e))
}

/// Reads the regular file at `path` whole as UTF-8 text, refusing files over
/// `limit` bytes (checked before reading, and again while reading in case
/// the file grows).
///
/// ```
/// use indoorsim_core::input::{read_text_file, InputError};
/// let err = read_text_file(std::path::Path::new("Cargo.toml"), 10).unwrap_err();
/// assert!(matches!(err, InputError::TooLarge { limit: 10, .. }));
/// ```
pub fn read_text_file(path: &Path, limit: u64) -> Result<String, InputError> {
    read_file(path, limit).and_then(|bytes| {
        String::from_utf8(bytes).map_err(|e| InputError::NotUtf8 { offset: e.utf8_error().valid_up_to() })
    })
}

/// Reads the regular file at `path` whole as bytes, at most `limit` of them.
pub fn read_file(path: &Path, limit: u64) -> Result<Vec<u8>, InputError> {
    let file = open_regular_file(path)?;
    let size = file.metadata().map_err(|e| InputError::from_io(&e))?.len();
    if size > limit {
        return Err(InputError::TooLarge { bytes: size, limit });
    }
    let mut bytes = Vec::with_capacity(size as usize);
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes).map_err(|e| InputError::from_io(&e))?;
    if bytes.len() as u64 > limit {
        return Err(InputError::TooLarge { bytes: bytes.len() as u64, limit });
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn issue_13_a_fifo_is_refused_without_blocking() {
        let dir = std::env::temp_dir().join(format!("indoorsim-input-fifo-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fifo = dir.join("map.yaml");
        let _ = std::fs::remove_file(&fifo);
        let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
        assert!(made.success());
        assert_eq!(read_text_file(&fifo, MAX_SMALL_TEXT_BYTES), Err(InputError::NotRegular));
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn small_files_are_read_whole_and_missing_ones_are_not_found() {
        let text = read_text_file(Path::new("Cargo.toml"), MAX_SMALL_TEXT_BYTES).unwrap();
        assert!(text.contains("[package]"));
        assert_eq!(read_text_file(Path::new("/nonexistent/x"), 10), Err(InputError::NotFound));
    }
}
