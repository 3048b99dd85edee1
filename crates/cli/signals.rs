//! Ctrl-C (SIGINT) and SIGTERM: the one handler of the process.
//!
//! A command that can stop cleanly (the benchmark) registers a cancel flag
//! with [`cancel_on_interrupt`]: the first signal sets it and the command
//! winds down by itself. Otherwise — or on a second signal — every
//! temporary output file still registered ([`track_temp_file`], used by
//! [`crate::atomic::OutputFile`]) is removed and the process exits with 130.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, OnceLock};

/// Exit code after an interrupt (128 + SIGINT, the shell's convention).
const INTERRUPTED: i32 = 130;

/// Temporary files to remove when a signal ends the process.
static TEMP_FILES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// The running command's cancel flag, if it stops cooperatively.
static CANCEL: OnceLock<&'static AtomicBool> = OnceLock::new();

/// Installs the handler (once, at start-up); a failure is a warning.
pub(crate) fn install() {
    if let Err(err) = ctrlc::set_handler(on_signal) {
        eprintln!("warning: cannot install the Ctrl-C handler: {err}");
    }
}

/// Lets the first SIGINT/SIGTERM set `flag` instead of ending the process.
pub(crate) fn cancel_on_interrupt(flag: &'static AtomicBool) {
    let _ = CANCEL.set(flag);
}

/// Registers a temporary file to remove if a signal ends the process.
pub(crate) fn track_temp_file(path: &Path) {
    temp_files().push(path.to_path_buf());
}

/// Forgets a temporary file (renamed into place or removed).
pub(crate) fn untrack_temp_file(path: &Path) {
    let mut files = temp_files();
    if let Some(i) = files.iter().position(|p| p == path) {
        files.swap_remove(i);
    }
}

fn temp_files() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    TEMP_FILES.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Runs on ctrlc's own thread (not in signal context), so it may lock and
/// touch the file system.
fn on_signal() {
    if let Some(flag) = CANCEL.get()
        && !flag.swap(true, Ordering::SeqCst)
    {
        return;
    }
    for path in temp_files().drain(..) {
        let _ = std::fs::remove_file(path);
    }
    std::process::exit(INTERRUPTED);
}
