//! The paper's study (Buchholtz, Freund & Pöschel 2000, sections 4 and 5) reproduced at its
//! protocol: one command per figure.
//!
//! ```text
//! cargo run --release --features serde --example paper -- fig6            # run fig6's tasks, then draw it
//! cargo run --release --features serde --example paper -- fig6 --quick    # minutes: same analysis, labelled QUICK
//! cargo run --release --features serde --example paper -- plan fig6       # list the tasks (Slurm array indices)
//! cargo run --release --features serde --example paper -- run-task fig6 --index 3
//! cargo run --release --features serde --example paper -- collect all     # redraw every figure from data/paper
//! cargo run --release --features serde --example paper -- --help
//! ```
//!
//! Every task is one mill run keyed by its parameters and seed; its small results (JSON, CSV)
//! go into `data/paper/<key>/`. A rerun skips finished tasks (their `result.json` exists) and
//! resumes a killed one from its checkpoint. Tasks run side by side, one core each. See
//! `docs/paper-reproduction.md`.

mod board;
mod collect;
mod files;
mod resume;
mod study;
mod task;

use clap::error::ErrorKind;
use clap::{CommandFactory, Parser};
use std::path::{Path, PathBuf};
use std::process::{Child, Command as Proc, Stdio};
use std::time::{Duration, Instant};
use study::{Study, TaskSpec};

const ABOUT: &str = "\
Reproduces the figures of Buchholtz, Freund & Poeschel (2000), sections 4 and 5, at the
paper's protocol (a transient shown stationary by a test on the run's own series, then
10 s measured per speed). Each task is one mill run; results go to DATA/<task key>/.";

const AFTER_HELP: &str = "\
Commands:
  STUDY                run the study's unfinished tasks, then draw its figures (default)
  plan STUDY           list the tasks: index, key, status (done; running, in another
                       process now; started, then killed: resumes from its checkpoint;
                       stale, done by another runner version or at another time step;
                       todo)
  run STUDY            run the unfinished tasks, do not draw
  run-task STUDY       run one task: --index I (a Slurm array index)
  collect STUDY        draw the figures and tables from the finished tasks

Studies:
  fig4 fig5 fig6 fig7  section 4 (breakage mill); section4 = all four
  fig9 fig10 fig11 fig12 fig13   section 5 (force chains); section5 = all five
  all                  both sections
  sensitivity          the parameters the paper leaves open (quick protocol)
  rule                 the two readings of the fracture rule (quick protocol)
  smoke                three tiny tasks (CI)

Progress goes to stderr; one JSON summary line to stdout. Exit code 2 on bad options.";

/// The command line (clap derive; `--help` from these docs).
#[derive(Parser, Debug)]
#[command(
    name = "paper",
    about = ABOUT,
    override_usage = "cargo run --release --features serde --example paper -- [COMMAND] STUDY [OPTIONS]",
    after_help = AFTER_HELP
)]
struct Cli {
    /// [COMMAND] STUDY: an optional command (plan, run, run-task, collect) and a study
    #[arg(value_name = "COMMAND STUDY", num_args = 1..=2, required = true)]
    words: Vec<String>,
    /// Quick protocol (0.3-0.6 s relaxation, 0.5 s measured; pictures labelled QUICK)
    #[arg(long)]
    quick: bool,
    /// Task folders
    #[arg(long, value_name = "DIR", default_value = "data/paper")]
    data: PathBuf,
    /// Figures and tables [default: docs/img/paper, with --quick target/paper/quick]
    #[arg(long, value_name = "DIR")]
    figures: Option<PathBuf>,
    /// Tasks side by side [default: the number of cores]
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=256))]
    jobs: Option<u16>,
    /// Simulated seconds between a task's checkpoints (0 = none); a killed task resumes
    /// from its checkpoint
    #[arg(long, value_name = "T", default_value_t = task::Checkpointing::default().every,
          value_parser = non_negative_seconds)]
    checkpoint_every: f64,
    /// The task of run-task (a Slurm array index)
    #[arg(long, value_name = "I")]
    index: Option<usize>,
}

fn non_negative_seconds(v: &str) -> Result<f64, String> {
    v.parse::<f64>()
        .ok()
        .filter(|t| t.is_finite() && *t >= 0.0)
        .ok_or_else(|| "expected simulated seconds >= 0".to_string())
}

#[derive(Clone, Debug, PartialEq)]
enum Action {
    Full,
    Plan,
    Run,
    RunTask(usize),
    Collect,
}

#[derive(Clone, Debug)]
struct Opts {
    action: Action,
    study: Study,
    quick: bool,
    data: PathBuf,
    figures: PathBuf,
    jobs: usize,
    checkpoint_every: f64,
}

/// A usage error: clap's message and exit code 2.
fn bad(kind: ErrorKind, msg: impl std::fmt::Display) -> ! {
    Cli::command().error(kind, msg).exit()
}

fn parse() -> Opts {
    let cli = Cli::parse();
    let (command, study) = match cli.words.as_slice() {
        [study] => (None, study),
        [command, study] => (Some(command.as_str()), study),
        _ => bad(ErrorKind::WrongNumberOfValues, "give [COMMAND] STUDY"),
    };
    let study = Study::parse(study).unwrap_or_else(|| {
        bad(
            ErrorKind::InvalidValue,
            format!("unknown study or command `{study}` (see --help)"),
        )
    });
    let action = match command {
        None => Action::Full,
        Some("plan") => Action::Plan,
        Some("run") => Action::Run,
        Some("collect") => Action::Collect,
        Some("run-task") => Action::RunTask(cli.index.unwrap_or_else(|| {
            bad(
                ErrorKind::MissingRequiredArgument,
                "run-task needs --index I",
            )
        })),
        Some(c) => bad(
            ErrorKind::InvalidValue,
            format!("unknown command `{c}` (plan, run, run-task, collect)"),
        ),
    };
    if let (Action::RunTask(i), n) = (&action, study.tasks(cli.quick).len()) {
        if *i >= n {
            bad(
                ErrorKind::ValueValidation,
                format!(
                    "--index {i} is out of range: {} has {n} tasks (0 to {})",
                    study.name(),
                    n - 1
                ),
            );
        }
    }
    let figures = cli.figures.unwrap_or_else(|| {
        PathBuf::from(if cli.quick {
            "target/paper/quick"
        } else {
            "docs/img/paper"
        })
    });
    Opts {
        action,
        study,
        quick: cli.quick,
        data: cli.data,
        figures,
        jobs: cli.jobs.map_or_else(
            || std::thread::available_parallelism().map_or(1, usize::from),
            usize::from,
        ),
        checkpoint_every: cli.checkpoint_every,
    }
}

fn main() {
    let opts = parse();
    let tasks = opts.study.tasks(opts.quick);
    let result = match &opts.action {
        Action::Plan => {
            plan(&opts, &tasks);
            Ok(serde_json::json!({
                "example": "paper",
                "action": "plan",
                "study": opts.study.name(),
                "tasks": tasks.len(),
            })
            .to_string())
        }
        Action::RunTask(i) => run_one(&opts, &tasks[*i]),
        Action::Run => run_all(&opts, &tasks),
        Action::Collect => collect::collect(&opts.study, opts.quick, &opts.data, &opts.figures),
        Action::Full => run_all(&opts, &tasks)
            .and_then(|_| collect::collect(&opts.study, opts.quick, &opts.data, &opts.figures)),
    };
    match result {
        Ok(json) => println!("{json}"),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1);
        }
    }
}

/// Whether the task's folder holds a finished result of this very spec (same parameters and
/// [`study::TASK_VERSION`]) at the time step the current code gives its mill (a change of
/// the library's time-step bound changes every trajectory).
fn finished(data: &Path, t: &TaskSpec) -> bool {
    let Some(v) = std::fs::read_to_string(data.join(t.key()).join("result.json"))
        .ok()
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
    else {
        return false;
    };
    let same_spec = serde_json::from_value::<TaskSpec>(v["spec"].clone()).is_ok_and(|s| s == *t);
    same_spec
        && v["dt"]
            .as_f64()
            .is_some_and(|dt| task::time_step(t).is_ok_and(|now| now == dt))
}

fn status(data: &Path, t: &TaskSpec) -> &'static str {
    let dir = data.join(t.key());
    if finished(data, t) {
        "done"
    } else if dir.join("result.json").exists() {
        "stale"
    } else if running(&dir) {
        "running"
    } else if dir.join("progress.json").exists() || dir.join(resume::FILE).exists() {
        "started"
    } else {
        "todo"
    }
}

/// Whether another process is running the task now: its progress file (rewritten every
/// few seconds while it runs) is younger than a minute, and, when it was written on this
/// host, the process that wrote it is alive (a killed task is resumed at once).
fn running(dir: &Path) -> bool {
    let path = dir.join("progress.json");
    let fresh = std::fs::metadata(&path)
        .and_then(|m| m.modified())
        .ok()
        .and_then(|t| t.elapsed().ok())
        .is_some_and(|age| age < Duration::from_secs(60));
    if !fresh {
        return false;
    }
    let writer = std::fs::read_to_string(&path)
        .ok()
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok());
    match writer {
        Some(v) if v["host"].as_str() == Some(host().as_str()) => {
            !matches!(v["pid"].as_u64(), Some(pid) if !Path::new(&format!("/proc/{pid}")).exists())
        }
        _ => true,
    }
}

/// This machine's name (Linux), empty where unknown.
fn host() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .unwrap_or_default()
}

fn plan(opts: &Opts, tasks: &[TaskSpec]) {
    for (i, t) in tasks.iter().enumerate() {
        eprintln!("{i:3}  {:7}  {}", status(&opts.data, t), t.key());
    }
}

/// Runs one task in this process (skips it when finished): the `run-task` command, and
/// what `run` spawns per task.
fn run_one(opts: &Opts, t: &TaskSpec) -> task::Res<String> {
    let dir = opts.data.join(t.key());
    let done = finished(&opts.data, t);
    if !done {
        let _ = std::fs::remove_file(dir.join("result.json"));
        std::fs::create_dir_all(&dir)?;
        std::fs::write(
            dir.join("spec.json"),
            serde_json::to_string_pretty(t)? + "\n",
        )?;
        let start = Instant::now();
        let progress_file = dir.join("progress.json");
        let ck = task::Checkpointing {
            every: opts.checkpoint_every,
            stop_after_blocks: None,
        };
        // The ETA from this process's own pace (a resumed task starts part-way).
        let mut first: Option<f64> = None;
        let (pid, host) = (std::process::id(), host());
        task::run(t, &dir, ck, |sim_t, planned, phase| {
            let wall = start.elapsed().as_secs_f64();
            let t0 = *first.get_or_insert(sim_t);
            let pace = (sim_t - t0) / wall.max(1e-9);
            let eta = if pace > 0.0 {
                (planned - sim_t).max(0.0) / pace
            } else {
                f64::NAN
            };
            let _ = std::fs::write(
                &progress_file,
                format!(
                    "{{\"phase\":\"{phase}\",\"t\":{sim_t},\"planned\":{planned},\
                     \"wall\":{wall:.1},\"eta\":{eta:.0},\"pid\":{pid},\"host\":{}}}\n",
                    serde_json::Value::from(host.as_str())
                ),
            );
            eprintln!(
                "  {}: {phase} t = {sim_t:.3} of ~{planned:.2} s, {wall:.0} s wall, ETA {eta:.0} s",
                t.key()
            );
        })?;
        let _ = std::fs::remove_file(&progress_file);
    }
    Ok(serde_json::json!({
        "example": "paper",
        "action": "run-task",
        "task": t.key(),
        "reused": done,
    })
    .to_string())
}

/// Runs the unfinished tasks, `--jobs` at a time, each in a child process of this example
/// (`run-task`, one thread), and prints one progress line every few seconds.
fn run_all(opts: &Opts, tasks: &[TaskSpec]) -> task::Res<String> {
    let exe = std::env::current_exe()?;
    // Tasks another process is running now (a second `run` of the same study on the same
    // data, or a Slurm array) are left to it.
    let elsewhere = (0..tasks.len())
        .filter(|&i| status(&opts.data, &tasks[i]) == "running")
        .count();
    let todo: Vec<usize> = (0..tasks.len())
        .filter(|&i| !matches!(status(&opts.data, &tasks[i]), "done" | "running"))
        .collect();
    let reused = tasks.len() - todo.len() - elsewhere;
    if elsewhere > 0 {
        eprintln!("  {elsewhere} task(s) running in another process: left to it");
    }
    eprintln!(
        "paper {}: {} tasks, {reused} finished earlier, {} to run on {} cores",
        opts.study.name(),
        tasks.len(),
        todo.len(),
        opts.jobs
    );
    let start = Instant::now();
    let mut queue = todo.into_iter();
    let mut running: Vec<(usize, Child)> = Vec::new();
    let mut failed = Vec::new();
    let mut board = board::Board::new();
    loop {
        while running.len() < opts.jobs {
            let Some(i) = queue.next() else { break };
            // Another run of the same study may have taken or finished it meanwhile.
            if matches!(status(&opts.data, &tasks[i]), "done" | "running") {
                continue;
            }
            let dir = opts.data.join(tasks[i].key());
            std::fs::create_dir_all(&dir)?;
            let log = std::fs::File::create(dir.join("log.txt"))?;
            let mut cmd = Proc::new(&exe);
            cmd.arg("run-task")
                .arg(opts.study.name())
                .arg("--index")
                .arg(i.to_string())
                .arg("--data")
                .arg(&opts.data)
                .arg("--checkpoint-every")
                .arg(opts.checkpoint_every.to_string())
                .env("RAYON_NUM_THREADS", "1")
                .stdout(Stdio::null())
                .stderr(log);
            if opts.quick {
                cmd.arg("--quick");
            }
            running.push((i, cmd.spawn()?));
            board.started(i, &tasks[i].key());
        }
        if running.is_empty() {
            break;
        }
        std::thread::sleep(Duration::from_millis(200));
        let mut k = 0;
        while k < running.len() {
            if let Some(st) = running[k].1.try_wait()? {
                let (i, _) = running.remove(k);
                if st.success() {
                    board.ended(
                        i,
                        &format!(
                            "  done: {} ({:.0} s)",
                            tasks[i].key(),
                            start.elapsed().as_secs_f64()
                        ),
                    );
                } else {
                    board.ended(
                        i,
                        &format!(
                            "  FAILED: {} (see {})",
                            tasks[i].key(),
                            opts.data.join(tasks[i].key()).join("log.txt").display()
                        ),
                    );
                    failed.push(tasks[i].key());
                }
            } else {
                k += 1;
            }
        }
        board.refresh(
            |i| (tasks[i].key(), opts.data.join(tasks[i].key())),
            queue.len(),
        );
    }
    if !failed.is_empty() {
        return Err(format!("{} task(s) failed: {}", failed.len(), failed.join(", ")).into());
    }
    Ok(serde_json::json!({
        "example": "paper",
        "action": "run",
        "study": opts.study.name(),
        "tasks": tasks.len(),
        "reused": reused,
        "wall_seconds": (start.elapsed().as_secs_f64() * 10.0).round() / 10.0,
    })
    .to_string())
}
