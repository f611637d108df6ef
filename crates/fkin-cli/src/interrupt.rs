//! Ctrl-C, SIGTERM and SIGHUP: a run stopped by a signal leaves no partial
//! output behind.
//!
//! Every output file is written to a temporary file beside its destination
//! (see [`crate::output`]), listed here while it exists. The handler removes
//! the listed files and exits with code 130, the shell's code for an
//! interrupted command. A command that stops cleanly on its own (the
//! viewer's server) asks for the signal as a flag instead.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard};

/// Temporary output files that exist now.
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// Set by [`on_signal_set`]: the signal sets [`STOPPED`] instead of exiting.
static GRACEFUL: AtomicBool = AtomicBool::new(false);
static STOPPED: AtomicBool = AtomicBool::new(false);

/// Exit code of a run stopped by a signal.
pub const EXIT_INTERRUPTED: u8 = 130;

fn temps() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic while the list was held leaves it usable: it is only paths.
    TEMPS.lock().unwrap_or_else(|e| e.into_inner())
}

/// Installs the handler (once, at start). Without it (a platform where it
/// cannot be installed) a signal ends the process as before.
pub fn install() {
    let _ = ctrlc::set_handler(|| {
        if GRACEFUL.load(Ordering::SeqCst) {
            STOPPED.store(true, Ordering::SeqCst);
            return;
        }
        for p in temps().drain(..) {
            let _ = std::fs::remove_file(p);
        }
        warnln!("fkin: interrupted; no partial output was left");
        std::process::exit(i32::from(EXIT_INTERRUPTED));
    });
}

/// From now on a signal sets the returned flag instead of ending the run.
pub fn on_signal_set() -> &'static AtomicBool {
    GRACEFUL.store(true, Ordering::SeqCst);
    &STOPPED
}

/// Lists a temporary file that a signal must remove.
pub fn register(path: &Path) {
    temps().push(path.to_path_buf());
}

/// Takes a temporary file off the list (renamed into place, or removed).
pub fn unregister(path: &Path) {
    let mut list = temps();
    if let Some(i) = list.iter().position(|p| p == path) {
        list.swap_remove(i);
    }
}
