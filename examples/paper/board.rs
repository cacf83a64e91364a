//! The progress of a study's running tasks on stderr: one indicatif bar per task when
//! stderr is a terminal; otherwise (a log file, a Slurm output, a pipe) one plain line every
//! 10 s naming each running task, its progress and its ETA.

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use std::time::{Duration, Instant};

/// Seconds between plain lines when stderr is not a terminal.
const PLAIN_EVERY: Duration = Duration::from_secs(10);
/// Bar resolution: progress in thousandths of the planned simulated time.
const BAR_LEN: u64 = 1000;

/// A running task's progress as its `progress.json` says: simulated time, planned time and
/// ETA (s).
pub fn read_progress(dir: &Path) -> (f64, f64, f64) {
    std::fs::read_to_string(dir.join("progress.json"))
        .ok()
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
        .map_or((0.0, 0.0, f64::NAN), |v| {
            (
                v["t"].as_f64().unwrap_or(0.0),
                v["planned"].as_f64().unwrap_or(0.0),
                v["eta"].as_f64().unwrap_or(f64::NAN),
            )
        })
}

/// The board of running tasks.
pub struct Board {
    multi: MultiProgress,
    bars: Vec<(usize, ProgressBar)>,
    start: Instant,
    last: Instant,
}

impl Board {
    /// An empty board.
    pub fn new() -> Self {
        Self {
            multi: MultiProgress::with_draw_target(ProgressDrawTarget::stderr()),
            bars: Vec::new(),
            start: Instant::now(),
            last: Instant::now(),
        }
    }

    fn hidden(&self) -> bool {
        self.multi.is_hidden()
    }

    /// Task `i` (`key`) started.
    pub fn started(&mut self, i: usize, key: &str) {
        let bar = self.multi.add(ProgressBar::new(BAR_LEN));
        bar.set_style(
            ProgressStyle::with_template("{prefix:36} [{bar:30}] {percent:>3}% {msg}")
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
        );
        bar.set_prefix(key.to_string());
        self.bars.push((i, bar));
    }

    /// Task `i` ended; `line` says how.
    pub fn ended(&mut self, i: usize, line: &str) {
        if let Some(k) = self.bars.iter().position(|b| b.0 == i) {
            self.bars.remove(k).1.finish_and_clear();
        }
        self.say(line);
    }

    /// A line above the bars (plainly when there are none).
    pub fn say(&self, line: &str) {
        if self.hidden() {
            eprintln!("{line}");
        } else {
            let _ = self.multi.println(line);
        }
    }

    /// Refreshes the bars from the tasks' progress files (`dir` of task `i`), or, without a
    /// terminal, prints the plain line when it is due; `queued` tasks wait.
    pub fn refresh(&mut self, dir: impl Fn(usize) -> (String, std::path::PathBuf), queued: usize) {
        if !self.hidden() {
            for (i, bar) in &self.bars {
                let (t, planned, eta) = read_progress(&dir(*i).1);
                bar.set_position((BAR_LEN as f64 * t / planned.max(1e-9)).min(1.0e3) as u64);
                bar.set_message(format!("t = {t:.2} of {planned:.1} s, ETA {eta:.0} s"));
            }
            return;
        }
        if self.last.elapsed() < PLAIN_EVERY || self.bars.is_empty() {
            return;
        }
        self.last = Instant::now();
        let mut line = format!("  {:.0} s:", self.start.elapsed().as_secs_f64());
        for (i, _) in &self.bars {
            let (key, path) = dir(*i);
            let (t, planned, eta) = read_progress(&path);
            let _ = write!(
                line,
                " [{key} {:.0} % ETA {eta:.0} s]",
                100.0 * t / planned.max(1e-9)
            );
        }
        let _ = write!(line, " + {queued} queued");
        eprintln!("{line}");
        let _ = std::io::stderr().flush();
    }
}
