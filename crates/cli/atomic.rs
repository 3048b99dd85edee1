//! Output files written whole or not at all (`--out`, `--trace`, `--plot`,
//! `render -o`, `map convert`).
//!
//! What the output path is decides how it is written:
//! - a regular file, or nothing yet: a temporary file `.NAME.tmp-PID` in the
//!   same directory, synced, then renamed over the path, so a reader sees the
//!   old file or the new one, never half of it;
//! - a symbolic link: the link is followed (to its final target, which may
//!   not exist yet) and that target is written as above, so the link stays a
//!   link;
//! - anything else (a character or block device such as `/dev/null`, a FIFO,
//!   a socket): written straight to it, as a shell redirection would — such
//!   paths cannot be replaced by renaming;
//! - a directory: an error.
//!
//! A temporary file is registered with [`crate::signals`] while it exists, so
//! Ctrl-C (SIGINT) or SIGTERM removes it before the process exits.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::output::bad_input;
use crate::signals;

/// Most symbolic links followed from an output path (as Linux's `ELOOP`).
const MAX_LINKS: usize = 40;

/// An output file being written: staged in a temporary file, or opened
/// straight (devices, FIFOs). Dropping it without [`OutputFile::commit`]
/// leaves the path as it was (the temporary file is removed).
#[derive(Debug)]
pub(crate) struct OutputFile {
    /// The path as given, for messages.
    shown: PathBuf,
    file: Option<BufWriter<File>>,
    /// `(temporary, final)` when staged; `None` when written straight.
    staged: Option<(PathBuf, PathBuf)>,
}

/// How an existing (or absent) output path is written.
#[derive(Debug, PartialEq, Eq)]
enum Target {
    /// Write a temporary file beside this path, then rename it there.
    Replace(PathBuf),
    /// Open this path and write to it directly.
    Direct(PathBuf),
}

/// Follows symbolic links from `path` and classifies what it ends on.
fn resolve(path: &Path) -> anyhow::Result<Target> {
    let mut current = path.to_path_buf();
    for _ in 0..=MAX_LINKS {
        let meta = match std::fs::symlink_metadata(&current) {
            Ok(meta) => meta,
            Err(err) if err.kind() == std::io::ErrorKind::NotFound => return Ok(Target::Replace(current)),
            Err(err) => return Err(cannot_write(path, err)),
        };
        let kind = meta.file_type();
        if kind.is_symlink() {
            let link = std::fs::read_link(&current).map_err(|err| cannot_write(path, err))?;
            current = match current.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
        } else if kind.is_dir() {
            return Err(bad_input(format!("cannot write {}: it is a directory", path.display())));
        } else if kind.is_file() {
            return Ok(Target::Replace(current));
        } else {
            return Ok(Target::Direct(current));
        }
    }
    Err(bad_input(format!("cannot write {}: more than {MAX_LINKS} symbolic links", path.display())))
}

fn cannot_write(path: &Path, err: std::io::Error) -> anyhow::Error {
    anyhow::Error::new(err).context(format!("cannot write {}", path.display()))
}

impl OutputFile {
    /// Opens `path` for writing by the rules of the module docs: creates the
    /// temporary file now (so an unwritable directory fails before any work)
    /// or opens the device or FIFO (which blocks until a FIFO has a reader).
    pub(crate) fn create(path: &Path) -> anyhow::Result<Self> {
        match resolve(path)? {
            Target::Direct(target) => {
                let file = OpenOptions::new().write(true).open(&target).map_err(|err| cannot_write(path, err))?;
                Ok(Self { shown: path.to_path_buf(), file: Some(BufWriter::new(file)), staged: None })
            }
            Target::Replace(target) => {
                let dir = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
                let name = target
                    .file_name()
                    .ok_or_else(|| bad_input(format!("cannot write {}: not a file name", path.display())))?;
                let tmp = dir.join(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id()));
                signals::track_temp_file(&tmp);
                match File::create(&tmp) {
                    Ok(file) => Ok(Self {
                        shown: path.to_path_buf(),
                        file: Some(BufWriter::new(file)),
                        staged: Some((tmp, target)),
                    }),
                    Err(err) => {
                        signals::untrack_temp_file(&tmp);
                        Err(cannot_write(path, err))
                    }
                }
            }
        }
    }

    /// Appends `bytes` (buffered; [`OutputFile::commit`] flushes).
    pub(crate) fn write_all(&mut self, bytes: &[u8]) -> anyhow::Result<()> {
        let file = self.file.as_mut().expect("an output file is open until it is committed");
        file.write_all(bytes).map_err(|err| cannot_write(&self.shown, err))
    }

    /// Finishes the file: syncs and renames a staged file into place, or
    /// flushes a direct one.
    pub(crate) fn commit(mut self) -> anyhow::Result<()> {
        let buffered = self.file.take().expect("an output file is committed once");
        let result =
            buffered.into_inner().map_err(std::io::IntoInnerError::into_error).and_then(|file| match &self.staged {
                Some((tmp, target)) => file.sync_all().and_then(|()| std::fs::rename(tmp, target)),
                None => Ok(()),
            });
        if result.is_ok()
            && let Some((tmp, _)) = self.staged.take()
        {
            signals::untrack_temp_file(&tmp);
        }
        result.map_err(|err| cannot_write(&self.shown, err))
    }
}

impl Drop for OutputFile {
    /// Removes an uncommitted temporary file.
    fn drop(&mut self) {
        drop(self.file.take());
        if let Some((tmp, _)) = self.staged.take() {
            let _ = std::fs::remove_file(&tmp);
            signals::untrack_temp_file(&tmp);
        }
    }
}

/// Writes `bytes` to `path` whole or not at all ([`OutputFile`]).
pub(crate) fn write_whole(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let mut out = OutputFile::create(path)?;
    out.write_all(bytes)?;
    out.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("indoorsim-atomic-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.contains(".tmp-"))
            .collect()
    }

    #[test]
    fn write_whole_replaces_a_regular_file_and_leaves_no_temp_file() {
        let dir = scratch("regular");
        let path = dir.join("o.txt");
        std::fs::write(&path, "old").unwrap();
        write_whole(&path, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        assert!(leftovers(&dir).is_empty());
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn issue_13_symlink_output_writes_the_target_and_keeps_the_link() {
        let dir = scratch("symlink");
        let target = dir.join("real.txt");
        std::fs::write(&target, "old").unwrap();
        let link = dir.join("link.txt");
        std::os::unix::fs::symlink("real.txt", &link).unwrap();
        write_whole(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        // A dangling link creates its target.
        let dangling = dir.join("dangling.txt");
        std::os::unix::fs::symlink("made.txt", &dangling).unwrap();
        write_whole(&dangling, b"made").unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("made.txt")).unwrap(), "made");
        assert!(leftovers(&dir).is_empty());
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn issue_13_a_directory_is_refused_by_name() {
        let dir = scratch("dir");
        let err = write_whole(&dir, b"x").unwrap_err();
        assert!(err.to_string().ends_with("it is a directory"), "{err}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn uncommitted_output_leaves_the_old_file() {
        let dir = scratch("uncommitted");
        let path = dir.join("o.txt");
        std::fs::write(&path, "old").unwrap();
        let mut out = OutputFile::create(&path).unwrap();
        out.write_all(b"half").unwrap();
        assert_eq!(leftovers(&dir).len(), 1);
        drop(out);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert!(leftovers(&dir).is_empty());
        std::fs::remove_dir_all(dir).unwrap();
    }
}
