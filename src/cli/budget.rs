//! Up-front estimates of long work (`uncertainty`, `sweep`): the number of runs times the
//! measured time of one run of the case, over the threads. Work estimated beyond
//! [`MAX_WALL_S`] is refused unless `--force`; the estimate is printed above the progress bar.

use fender_core::{InputError, Result};
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

/// The longest estimated wall time a command starts without `--force`: one hour.
pub const MAX_WALL_S: f64 = 3600.0;
/// Work estimated beyond this is announced on stderr even where no progress bar is drawn
/// (stderr not a terminal), so that a long run in a script does not start without a word.
pub const ANNOUNCE_WALL_S: f64 = 10.0;

/// How long some work will take: its runs and the measured time of one.
#[derive(Debug, Clone, Copy)]
pub struct Estimate {
    /// Runs the work will make (at most).
    pub runs: u64,
    /// Wall time of one run, measured on the case, s.
    pub per_run_s: f64,
    /// Threads the runs share.
    pub threads: usize,
}

impl Estimate {
    /// Times `one_run` (a run of the case, whose result is not needed: a run that fails takes
    /// time too) and estimates `runs` of them on all threads.
    pub fn measure(runs: u64, one_run: impl FnOnce()) -> Estimate {
        let started = Instant::now();
        one_run();
        Estimate {
            runs,
            per_run_s: started.elapsed().as_secs_f64(),
            threads: std::thread::available_parallelism().map_or(1, usize::from),
        }
    }

    /// The estimated wall time, s.
    pub fn wall_s(&self) -> f64 {
        self.runs as f64 * self.per_run_s / self.threads as f64
    }

    /// "65536 runs × 57.1 ms on 2 threads: about 31 min".
    pub fn describe(&self) -> String {
        format!(
            "{} runs × {} on {} threads: about {}",
            self.runs,
            duration(self.per_run_s),
            self.threads,
            duration(self.wall_s())
        )
    }

    /// Says the estimate on stderr as `WHAT: estimate` where no progress bar shows it (stderr is
    /// not a terminal) and the work is estimated beyond [`ANNOUNCE_WALL_S`].
    pub fn announce_without_bar(&self, what: &str) {
        if !std::io::stderr().is_terminal() && self.wall_s() > ANNOUNCE_WALL_S {
            eprintln!("{what}: {}", self.describe());
        }
    }

    /// Refuses work estimated beyond [`MAX_WALL_S`] unless `force`; `what` names the flags that
    /// set its size.
    ///
    /// # Errors
    ///
    /// An input error naming `case` and `what`, with the estimate.
    pub fn check(&self, case: &Path, what: &str, force: bool) -> Result<()> {
        if force || self.wall_s() <= MAX_WALL_S {
            return Ok(());
        }
        Err(InputError::at(
            case,
            what,
            format!(
                "the work is estimated at {}, more than the {} fender starts without --force",
                self.describe(),
                duration(MAX_WALL_S)
            ),
            "ask for fewer runs, or add --force to run it anyway",
        )
        .into())
    }
}

/// `seconds` in the largest fitting unit ("35 µs", "57.1 ms", "31 min", "2.3 days").
fn duration(seconds: f64) -> String {
    if seconds < 1e-3 {
        format!("{:.0} µs", seconds * 1e6)
    } else if seconds < 1.0 {
        format!("{:.1} ms", seconds * 1e3)
    } else if seconds < 120.0 {
        format!("{seconds:.1} s")
    } else if seconds < 7200.0 {
        format!("{:.0} min", seconds / 60.0)
    } else if seconds < 2.0 * 86_400.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else {
        format!("{:.1} days", seconds / 86_400.0)
    }
}
