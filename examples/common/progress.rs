//! Progress of a long loop on stderr, shared by the examples (`#[path]` module): an
//! indicatif bar when stderr is a terminal; otherwise (a log file, a pipe) one plain line
//! every 10 s, so that logs still show how far a run got.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::time::{Duration, Instant};

/// Seconds between plain lines when stderr is not a terminal.
const PLAIN_EVERY: Duration = Duration::from_secs(10);
/// Seconds between message updates of the bar (the message is formatted only then).
const BAR_EVERY: Duration = Duration::from_millis(200);

/// A progress report over `len` units of work (steps, runs, ...).
pub struct Progress {
    bar: ProgressBar,
    label: String,
    len: u64,
    done: u64,
    start: Instant,
    last: Instant,
}

impl Progress {
    /// Starts a report labelled `label` over `len` units.
    pub fn new(label: &str, len: u64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
        let style =
            ProgressStyle::with_template("{prefix} [{bar:30}] {percent:>3}% {msg} (ETA {eta})")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> ");
        bar.set_style(style);
        bar.set_prefix(label.to_string());
        let now = Instant::now();
        Self {
            bar,
            label: label.to_string(),
            len: len.max(1),
            done: 0,
            start: now,
            last: now,
        }
    }

    /// Reports `done` units; `msg` (what the run is at: time, counts, rates) is formatted
    /// only when it is shown, at most 5 times a second on a terminal and every 10 s in
    /// plain mode, and at the end.
    pub fn set(&mut self, done: u64, msg: impl FnOnce() -> String) {
        self.done = done;
        let hidden = self.bar.is_hidden();
        let every = if hidden { PLAIN_EVERY } else { BAR_EVERY };
        if self.last.elapsed() < every && done < self.len {
            if !hidden {
                self.bar.set_position(done);
            }
            return;
        }
        self.last = Instant::now();
        if hidden {
            let secs = self.start.elapsed().as_secs_f64();
            let eta = secs * (self.len.saturating_sub(done)) as f64 / done.max(1) as f64;
            eprintln!(
                "{}: {:5.1} % {} (ETA {eta:.0} s)",
                self.label,
                100.0 * done as f64 / self.len as f64,
                msg()
            );
        } else {
            self.bar.set_message(msg());
            self.bar.set_position(done);
        }
    }

    /// Reports one more unit done (see [`Progress::set`]).
    #[allow(dead_code)]
    pub fn inc(&mut self, msg: impl FnOnce() -> String) {
        self.done += 1;
        self.set(self.done, msg);
    }

    /// Prints a line above the bar (plainly when there is none).
    #[allow(dead_code)]
    pub fn println(&self, line: impl AsRef<str>) {
        if self.bar.is_hidden() {
            eprintln!("{}", line.as_ref());
        } else {
            self.bar.println(line);
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
