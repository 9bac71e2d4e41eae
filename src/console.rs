//! Standard output for the printed results. A closed pipe (`fender simulate c.toml --json o.json
//! | head -1`) is not an error of the command: what was asked is still computed and its files
//! are written; printing simply stops. Any other failure to print is said once on stderr.
//! A command run in memory prints nothing ([`silenced`]): its host has the results.

use std::cell::Cell;
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// Set once standard output has failed: nothing more is printed.
static STDOUT_GONE: AtomicBool = AtomicBool::new(false);

thread_local! {
    /// Set on a thread while it runs a command in memory.
    static SILENT: Cell<bool> = const { Cell::new(false) };
}

/// Runs `work` with [`print`] silenced on this thread (the command runs on the calling thread;
/// its worker threads print nothing).
pub fn silenced<R>(work: impl FnOnce() -> R) -> R {
    /// Restores the thread's setting, also when `work` panics.
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            SILENT.with(|s| s.set(self.0));
        }
    }
    let _restore = Restore(SILENT.with(|s| s.replace(true)));
    work()
}

/// Prints `args` on standard output (see the module doc for a closed pipe), unless this thread
/// runs a command in memory.
pub fn print(args: std::fmt::Arguments<'_>) {
    if SILENT.with(Cell::get) {
        return;
    }
    let mut stdout = std::io::stdout().lock();
    // A failure is reported by `write_stdout` itself; there is nothing more to do here.
    let _ = write_stdout(&mut stdout, |out| out.write_fmt(args));
}

/// Writes `bytes` on standard output (the output `-`). A closed pipe is not an error: the
/// bytes have nowhere to go, and the command's other outputs are written.
///
/// # Errors
///
/// The operating system's error when standard output fails otherwise (a full disk, ...).
pub fn write_bytes(bytes: &[u8]) -> std::io::Result<()> {
    let mut stdout = std::io::stdout().lock();
    write_stdout(&mut stdout, |out| out.write_all(bytes))
}

/// Runs `write` (then a flush) on `stdout` unless it has failed before; a closed pipe marks it
/// gone and counts as success; another error marks it gone, is said once on stderr and
/// returned.
fn write_stdout(
    stdout: &mut std::io::StdoutLock<'_>,
    write: impl FnOnce(&mut std::io::StdoutLock<'_>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    if STDOUT_GONE.load(Ordering::Relaxed) {
        return Ok(());
    }
    match write(stdout).and_then(|()| stdout.flush()) {
        Ok(()) => Ok(()),
        Err(e) => {
            STDOUT_GONE.store(true, Ordering::Relaxed);
            if e.kind() == std::io::ErrorKind::BrokenPipe {
                Ok(())
            } else {
                eprintln!("fender: warning: standard output: {e}; the printed results stop here");
                Err(e)
            }
        }
    }
}
